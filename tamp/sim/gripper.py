"""The picker's parallel gripper: a speed- and force-limited servo per finger, and which
piece it holds.

Each finger is a PD-controlled actuator in the plant (implicit, so stiff contact at a 4 ms
step stays stable) whose set-point ramps at ``FINGER_SPEED`` (the URDF's 0.1 m/s) to the
commanded opening. ``close`` ramps towards fully closed: the fingers meet the piece at
0.1 m/s, the ramp runs on, and the servo's force (``FINGER_KP`` times the lag) saturates at
the finger's effort limit, ``GRIP_FORCE`` = 25 N from gripper.urdf: the grip is the same
for every piece, whatever its width. With the pads' friction of 1.0 that holds a hundred times
a piece's weight, and the pressure patches of the hydroelastic pads resist the piece turning
about the squeeze axis. A coupler constraint keeps the fingers symmetric about the TCP (one
mechanism, as in a real parallel gripper): a piece gripped off its squeeze centre is pushed
across the table until both pads touch it, and a held piece cannot slide along the squeeze
axis (two independent force-limited fingers would carry it sideways at the first jerk).

``ContactWatch.held`` asks the contact results: a piece is held when both pads touch it.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from pydrake.multibody.plant import ContactResults, MultibodyPlant
from pydrake.multibody.tree import BodyIndex, ModelInstanceIndex, PdControllerGains
from pydrake.systems.framework import Context, DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from tamp.arrays import vec

FINGERS = ("gripper_left", "gripper_right")
FINGER_BODIES = ("gripper_left_finger", "gripper_right_finger")
FINGER_SPEED = 0.1
"""m/s of the set-point ramp."""
FINGER_KP = 5000.0
"""N/m: the servo's spring (5 mm of lag already saturates it)."""
FINGER_KD = 20.0
"""N s/m: its damper (the 30 g finger is overdamped)."""
GRIP_FORCE = 25.0
"""N per finger: the effort limit of the finger actuators in gripper.urdf."""
CLOSED = 0.0
OPEN_MAX = 0.045
"""m: the fingers' joint limits."""


def set_finger_gains(plant: MultibodyPlant, gripper: ModelInstanceIndex) -> None:
    """Make both finger actuators PD-controlled and couple the fingers (call before the
    plant is finalised)."""
    for name in FINGERS:
        actuator = plant.GetJointActuatorByName(f"{name}_m", gripper)
        actuator.set_controller_gains(PdControllerGains(p=FINGER_KP, d=FINGER_KD))
    left, right = (plant.GetJointByName(name, gripper) for name in FINGERS)
    plant.AddCouplerConstraint(left, right, gear_ratio=1.0, offset=0.0)


def _ramp(t0: float, q0: float, q1: float) -> PiecewisePolynomial:
    duration = max(abs(q1 - q0) / FINGER_SPEED, 1e-3)
    knots = np.array([[q0, q1], [q0, q1]])
    return PiecewisePolynomial.FirstOrderHold(vec([t0, t0 + duration]), knots)


class GripperController:
    """The finger set-points (a source the plant reads); change them in a running
    simulation with ``command``."""

    def __init__(
        self, builder: DiagramBuilder, plant: MultibodyPlant, gripper: ModelInstanceIndex,
        opening: float,
    ) -> None:  # fmt: skip
        self._plant = plant
        self._gripper = gripper
        self._source = TrajectorySource(
            _ramp(0.0, opening, opening), output_derivative_order=1,
            zero_derivatives_beyond_limits=True,
        )  # fmt: skip
        builder.AddSystem(self._source)
        self._source.set_name("gripper_setpoint")
        zero = ConstantVectorSource(vec(np.zeros(len(FINGERS))))
        builder.AddSystem(zero)
        zero.set_name("gripper_feed_forward")
        builder.Connect(self._source.get_output_port(), plant.get_desired_state_input_port(gripper))
        builder.Connect(zero.get_output_port(), plant.get_actuation_input_port(gripper))
        self.target = opening

    def command(self, root_context: Context, opening: float) -> None:
        """Ramp both fingers from where they are to ``opening`` (m from the centre line)."""
        plant_context = self._plant.GetMyContextFromRoot(root_context)
        start = self.opening(plant_context)
        self._source.UpdateTrajectory(_ramp(root_context.get_time(), start, opening))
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
