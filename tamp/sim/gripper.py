"""The picker's parallel gripper: a force-limited servo per finger, and which piece it holds.

Each finger is a PD-controlled actuator in the plant (implicit, so stiff contact at a 4 ms
step stays stable). ``close`` servos both fingers towards ``-CLOSE_OVERTRAVEL``, a point
beyond closed, through a soft spring (``FINGER_KP``) and a heavy damper (``FINGER_KD``): the
fingers approach at about 0.15 m/s, stop on the piece and then squeeze it with
FINGER_KP * (opening + CLOSE_OVERTRAVEL), 6.1 N (the 23 mm trapezoid) to 7.3 N (the 46 mm
star8) per finger, whatever the piece's width. With the pads' friction of 1.0 that holds
twelve times the piece's weight, and the pressure patches of the hydroelastic pads resist
the piece turning about the squeeze axis. The fingers move independently, so a piece
gripped off its squeeze centre is pushed across the table until both pads touch it (as by a
real parallel gripper).

``held_piece`` asks the contact results: a piece is held when both finger pads touch it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from pydrake.multibody.plant import ContactResults, MultibodyPlant
from pydrake.multibody.tree import BodyIndex, ModelInstanceIndex, PdControllerGains
from pydrake.systems.framework import Context, DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from tamp.sim.controllers import vec

FINGERS = ("gripper_left", "gripper_right")
FINGER_BODIES = ("gripper_left_finger", "gripper_right_finger")
FINGER_KP = 100.0
"""N/m: the finger servo's spring."""
FINGER_KD = 40.0
"""N s/m: its damper (overdamped: the 30 g finger settles in FINGER_KD / FINGER_KP s)."""
CLOSE_OVERTRAVEL = 0.05
"""m: a closing finger aims this far beyond closed, so it keeps squeezing on contact."""
OPEN_MAX = 0.045
"""m: the fingers' upper joint limit."""


def set_finger_gains(plant: MultibodyPlant, gripper: ModelInstanceIndex) -> None:
    """Make both finger actuators PD-controlled (call before the plant is finalised)."""
    for name in FINGERS:
        actuator = plant.GetJointActuatorByName(f"{name}_m", gripper)
        actuator.set_controller_gains(PdControllerGains(p=FINGER_KP, d=FINGER_KD))


class GripperController:
    """The finger set-points (a source the plant reads); change them in a running
    simulation with ``command``."""

    def __init__(
        self, builder: DiagramBuilder, plant: MultibodyPlant, gripper: ModelInstanceIndex,
        opening: float,
    ) -> None:  # fmt: skip
        self._plant = plant
        self._gripper = gripper
        self._source = ConstantVectorSource(self._setpoint(opening))
        builder.AddSystem(self._source)
        self._source.set_name("gripper_setpoint")
        zero = builder.AddSystem(ConstantVectorSource(vec(np.zeros(len(FINGERS)))))
        zero.set_name("gripper_feed_forward")
        builder.Connect(self._source.get_output_port(), plant.get_desired_state_input_port(gripper))
        builder.Connect(zero.get_output_port(), plant.get_actuation_input_port(gripper))
        self.target = opening

    @staticmethod
    def _setpoint(opening: float) -> Any:
        return vec([opening, opening, 0.0, 0.0])

    def command(self, root_context: Context, opening: float) -> None:
        """Servo both fingers to ``opening`` (m from the centre line; negative: beyond
        closed, i.e. squeeze)."""
        context = self._source.GetMyMutableContextFromRoot(root_context)
        self._source.get_mutable_source_value(context).set_value(self._setpoint(opening))
        self.target = opening

    def opening(self, plant_context: Context) -> float:
        """The mean finger position (m from the centre line)."""
        q = self._plant.GetPositions(plant_context, self._gripper)
        return float(np.mean(q))


class ContactWatch:
    """Which watched bodies touch which: the fingers and the pieces, from the plant's
    contact results (hydroelastic patches and point pairs alike)."""

    def __init__(
        self, plant: MultibodyPlant, gripper: ModelInstanceIndex, pieces: Mapping[str, int]
    ) -> None:
        """``pieces``: label -> body index."""
        self._plant = plant
        self.fingers = tuple(int(plant.GetBodyByName(b, gripper).index()) for b in FINGER_BODIES)
        self._label = {body: label for label, body in pieces.items()}
        self._body_of: dict[object, int] = {}
        for body in (*self.fingers, *self._label):
            for g in plant.GetCollisionGeometriesForBody(plant.get_body(BodyIndex(body))):
                self._body_of[g] = body

    def pairs(self, results: ContactResults) -> list[tuple[int, int]]:
        """(body, body) of every contact between watched bodies or with others."""
        out = []
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            out.append((int(info.bodyA_index()), int(info.bodyB_index())))
        for i in range(results.num_hydroelastic_contacts()):
            surface = results.hydroelastic_contact_info(i).contact_surface()
            a, b = self._body_of.get(surface.id_M(), -1), self._body_of.get(surface.id_N(), -1)
            out.append((a, b))
        return out

    def held(self, results: ContactResults) -> str | None:
        """The piece both finger pads touch (None if none; the first label if two)."""
        touch: dict[int, set[str]] = {f: set() for f in self.fingers}
        for a, b in self.pairs(results):
            for x, y in ((a, b), (b, a)):
                if x in touch and y in self._label:
                    touch[x].add(self._label[y])
        both = touch[self.fingers[0]] & touch[self.fingers[1]]
        return min(both) if both else None
