"""``SimStation``: the station under physics, both arms under joint control, the gripper,
the camera, and a Meshcat replay of everything that happened.

The world's truth is this simulator's state: the Drake world asks it to follow the motion
layer's trajectories (``follow``), to close and open the gripper, to render the camera, and
reads back only what a robot measures: joint positions and efforts, the finger opening, the
camera's images, and poses computed from the joint encoders (the TCP, the cavities). The
truth (true piece poses and shapes, which body touches which) is behind one seam,
``SimStation.truth`` (``tamp.sim.truth``), for the simulated user, recording and metrics.

Physics (measured in bench/results/sim.md): a discrete MultibodyPlant at the scenario's
``time_step`` (4 ms by default) with Drake's SAP solver in its "lagged" approximation and
hydroelastic contact: compliant pieces (``tamp.sim.models``) against rigid table, ball and
finger pads. Arms: ``tamp.sim.controllers``; fingers: ``tamp.sim.gripper``; still pieces
sleep (``tamp.sim.sleeping``). A grasp is real: the pads squeeze the piece and friction
alone carries it.

The ball is a hollow shell with ten through-holes (``tamp.sim.models.shell_mesh``): a piece
passes a cavity or jams by contact alone. Once a piece has physically fallen inside the ball
(its centroid deeper than ``INSIDE_DEPTH`` below the shell's inner surface, a check of its
state every ``CHECK_PERIOD``), the station parks it: ``PARK_DEPTH`` below the floor (beyond
the camera's clipping range, out of Meshcat's view), its joint locked and its collisions
filtered, so ten pieces do not ride awake in a moving ball. The arm controllers compensate a
payload the caller sets (``set_payload``: the world's own grasp state).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydrake.geometry import Meshcat
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import ModelInstanceIndex, RigidBody
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.trajectories import Trajectory

from tamp.arrays import vec
from tamp.errors import TampError, one_line
from tamp.sim import station as st
from tamp.sim.controllers import ArmController, ArmDynamics, Control, Reference, arm_gains
from tamp.sim.controllers import set_pd_gains as set_arm_gains
from tamp.sim.gripper import CLOSED, ContactWatch, GripperController, set_finger_gains
from tamp.sim.models import SHELL_INNER_RADIUS
from tamp.sim.recording import PUBLISH_PERIOD, Recorder, ReplayFile
from tamp.sim.render import CameraImages
from tamp.sim.scenario import Scenario
from tamp.sim.sleeping import CHECK_PERIOD, PieceSleeper
from tamp.sim.truth import GroundTruth

ARMS = (st.PICKER, st.CATCHER)
SETTLE = 0.1
"""s the simulation runs on after a trajectory ends, at its last point."""
START_TOLERANCE = 0.05
"""rad: a trajectory must start this close to where the arm is."""
CLOSE_TIME = 0.6
OPEN_TIME = 0.6
"""s the gripper is given to close (squeeze) or open before the next command."""
PARK_DEPTH = 20.0
"""m below the floor where removed pieces are parked (one per 0.1 m along x)."""
INSIDE_DEPTH = 0.01
"""m: a piece whose centroid is this far inside the shell's inner surface is in the ball."""


Guard = Callable[[np.ndarray, float], "np.ndarray | None"]
"""A guarded move's check (``SimStation.follow``): measured joints and seconds since the
start -> None to go on, or the joints to hold from now on."""


class DivergedError(TampError):
    """The contact solver produced a non-finite state (Drake stops the step): the scene can
    no longer be simulated, so whatever runs in it ends here."""


@dataclass(frozen=True)
class SimConfig:
    """How to simulate (the scenario says what: the pieces, the camera, the step)."""

    control: Control = Control.PD
    sleep: bool = True
    """Let still pieces sleep (tamp.sim.sleeping); False simulates every piece always."""
    contact_approximation: str = "lagged"
    """MultibodyPlantConfig.discrete_contact_approximation (sap, lagged, similar, tamsi)."""
    settle: float = SETTLE
    realtime_rate: float = 0.0
    """0: as fast as possible; 1: paced to the wall clock (for watching live)."""
    publish_period: float = PUBLISH_PERIOD


@dataclass(frozen=True)
class Tracking:
    """How one arm followed one trajectory (errors in rad, max over the seven joints)."""

    arm: str
    duration: float
    """s of the trajectory (the settle time comes on top)."""
    max_error: float
    rms_error: float
    final_error: float
    """After settling."""
    sim_time: float
    wall_time: float
    """s of wall clock inside the simulator (the Python checks excluded)."""


@dataclass(frozen=True)
class GripResult:
    opening: float
    """m: mean finger position (distance of a pad from the centre line)."""


@dataclass
class SimStats:
    sim_time: float = 0.0
    wall_time: float = 0.0
    """s inside ``Simulator.AdvanceTo``."""
    cpu_time: float = 0.0
    """s of this process's CPU time inside ``Simulator.AdvanceTo`` (the measure that other
    work on a shared machine disturbs least)."""
    steps: int = 0
    awake_piece_steps: int = 0
    """Sum over checks of awake pieces, for the mean below."""
    checks: int = 0

    @property
    def realtime_factor(self) -> float:
        return self.sim_time / self.wall_time if self.wall_time > 0 else math.inf

    @property
    def cpu_realtime_factor(self) -> float:
        return self.sim_time / self.cpu_time if self.cpu_time > 0 else math.inf

    @property
    def mean_awake(self) -> float:
        return self.awake_piece_steps / self.checks if self.checks else 0.0


@dataclass
class _Parts:
    plant: MultibodyPlant
    instances: Mapping[str, ModelInstanceIndex]
    pieces: Mapping[str, RigidBody]
    shapes: Mapping[str, str]
    recorder: Recorder | None = None
    controllers: dict[str, ArmController] = field(default_factory=dict)


class SimStation:
    """The simulated station (module docstring). A context manager: leaving it stops a
    recording in progress."""

    def __init__(
        self,
        scenario: Scenario,
        config: SimConfig | None = None,
        meshcat: Meshcat | None = None,
    ) -> None:
        self.scenario = scenario
        self.config = config or SimConfig()
        cfg = self.config
        models = {st.PICKER: ArmDynamics("gripper"), st.CATCHER: ArmDynamics("sphere")}
        neutral = {st.PICKER: vec(st.NEUTRAL_PICKER), st.CATCHER: vec(st.NEUTRAL_CATCHER)}
        gains = {a: arm_gains(models[a], neutral[a], cfg.control) for a in ARMS}

        def before_finalize(plant: MultibodyPlant) -> None:
            if cfg.control is Control.PD:
                for a in ARMS:
                    set_arm_gains(plant, plant.GetModelInstanceByName(a), gains[a])
            set_finger_gains(plant, plant.GetModelInstanceByName(st.PICKER_GRIPPER))

        plant_config = MultibodyPlantConfig(
            time_step=scenario.time_step,
            discrete_contact_approximation=cfg.contact_approximation,
            contact_model="hydroelastic_with_fallback",
            use_sampled_output_ports=False,
            contact_surface_representation="polygon",
        )
        builder = DiagramBuilder()
        station = st.add_station(
            builder, scenario, None, before_finalize=before_finalize, plant_config=plant_config
        )
        self.station = station
        plant = station.plant
        instances = {
            st.PICKER: station.picker,
            st.CATCHER: station.catcher,
            st.PICKER_GRIPPER: station.picker_gripper,
        }
        shapes = {p.label: p.shape for p in scenario.pieces}
        pieces = {
            label: plant.GetBodyByName(shapes[label], instance)
            for label, instance in station.pieces.items()
        }
        self._parts = _Parts(plant, instances, pieces, shapes)
        for a in ARMS:
            self._parts.controllers[a] = ArmController(
                builder, plant, instances[a], models[a], cfg.control, gains[a], neutral[a]
            )
        self._gripper = GripperController(
            builder, plant, station.picker_gripper, st.GRIPPER_OPEN[0]
        )
        if meshcat is not None:
            self._parts.recorder = Recorder(
                builder, station.scene_graph, meshcat, cfg.publish_period
            )
        self.diagram = builder.Build()
        self.diagram.set_name("sim_station")
        self.simulator = Simulator(self.diagram)
        self.simulator.set_target_realtime_rate(cfg.realtime_rate)
        self.context = self.simulator.get_mutable_context()
        self._plant_context = plant.GetMyMutableContextFromRoot(self.context)
        self._contacts = ContactWatch(
            plant, station.picker_gripper, {k: int(b.index()) for k, b in pieces.items()}
        )
        robots = [station.picker, station.picker_gripper, station.catcher, station.catcher_sphere]
        self._sleeper = PieceSleeper(plant, station.scene_graph, pieces, robots)
        self._truth = GroundTruth(
            plant, self._plant_context, pieces, shapes, self._contacts,
            self._place, lambda: self._sleeper.asleep, lambda: self.parked,
        )  # fmt: skip
        self._payload = 0.0
        self._gains = gains
        self._parked: set[str] = set()
        self.stats = SimStats()
        self.simulator.Initialize()
        if cfg.sleep:
            for label in pieces:
                self._sleeper.sleep(self.context, label)

    # --- context manager -------------------------------------------------------------------

    def __enter__(self) -> SimStation:
        return self

    def __exit__(self, *exc: object) -> None:
        recorder = self._parts.recorder
        if recorder is not None:
            recorder.stop()

    # --- state ------------------------------------------------------------------------------

    @property
    def plant(self) -> MultibodyPlant:
        return self._parts.plant

    @property
    def time(self) -> float:
        return float(self.context.get_time())

    @property
    def pieces(self) -> tuple[str, ...]:
        return tuple(self._parts.pieces)

    @property
    def truth(self) -> GroundTruth:
        """The simulator's ground truth (``tamp.sim.truth``): for the simulated user,
        recording and metrics only, never for a decision."""
        return self._truth

    @property
    def parked(self) -> frozenset[str]:
        """Pieces the station has taken out of the scene (fallen into the ball)."""
        return frozenset(self._parked)

    def arm_positions(self, arm: str) -> np.ndarray:
        return np.asarray(self.plant.GetPositions(self._plant_context, self._arm(arm))).copy()

    def arm_stiffness(self, arm: str) -> np.ndarray:
        """The joint servo's spring constants (N m/rad per joint): the robot's own gains."""
        return np.asarray(self._gains[self._arm_name(arm)].kp, dtype=float)

    def arm_efforts(self, arm: str) -> np.ndarray:
        """The joint torques the arm's actuators apply now (N m), as the WAM's motor
        currents report them."""
        port = self.plant.get_net_actuation_output_port(self._arm(arm))
        return np.asarray(port.Eval(self._plant_context)).copy()

    def gripper_opening(self) -> float:
        return self._gripper.opening(self._plant_context)

    def tcp_pose(self) -> RigidTransform:
        frame = self.plant.GetFrameByName("gripper_tcp", self._parts.instances[st.PICKER_GRIPPER])
        return frame.CalcPoseInWorld(self._plant_context)

    def cavity_pose(self, shape: str) -> RigidTransform:
        """X_WC of cavity ``shape`` on the sphere the catcher holds (from the catcher's
        joint encoders and its model, as a robot computes it)."""
        frame = self.plant.GetFrameByName(f"cavity_{shape}", self.station.catcher_sphere)
        return frame.CalcPoseInWorld(self._plant_context)

    def set_payload(self, mass: float) -> None:
        """The mass the picker's controller compensates from its next command on: the
        caller's grasp state (what it believes it holds), not the simulator's."""
        self._payload = float(mass)

    # --- acting -----------------------------------------------------------------------------

    def advance(self, duration: float) -> None:
        """Run the simulation for ``duration`` s with the current commands."""
        self._run_until(self.time + duration, None)

    def follow(
        self,
        arm: str,
        trajectory: Trajectory,
        settle: float | None = None,
        until: Guard | None = None,
    ) -> Tracking:
        """Track ``trajectory`` (7 rows, any Drake Trajectory) with ``arm`` from now until it
        ends plus ``settle`` s; the arm then holds its last point. ``until`` (a guarded move)
        is asked after every CHECK_PERIOD with the arm's measured joints and the time since
        the start; when it returns joints, the arm holds those from then on and the move
        ends (after ``settle``)."""
        controller = self._parts.controllers[self._arm_name(arm)]
        q_now = self.arm_positions(arm)
        start = np.asarray(trajectory.value(trajectory.start_time()))[:, 0]
        gap = float(np.max(np.abs(start - q_now)))
        if gap > START_TOLERANCE:
            raise TampError(
                f"the {arm}'s trajectory starts {gap:.3f} rad from where the arm is "
                f"(tolerance {START_TOLERANCE} rad)"
            )
        if arm == st.PICKER:
            controller.model.set_payload(self._payload)
        reference = Reference.sample(trajectory, controller.model, self.time)
        controller.command(reference)
        settle = self.config.settle if settle is None else settle
        wall0, sim0 = self.stats.wall_time, self.time
        errors = self._run_until(reference.end_time + settle, (arm, reference), until, settle)
        err = np.asarray(errors) if errors else np.zeros(1)
        return Tracking(
            arm=arm,
            duration=reference.end_time - reference.start_time,
            max_error=float(err.max()),
            rms_error=float(np.sqrt(np.mean(err**2))),
            final_error=float(err[-1]),
            sim_time=self.time - sim0,
            wall_time=self.stats.wall_time - wall0,
        )

    def hold(self, arm: str) -> None:
        """Hold the arm where it is."""
        controller = self._parts.controllers[self._arm_name(arm)]
        if arm == st.PICKER:
            controller.model.set_payload(self._payload)
        controller.command(Reference.hold(self.arm_positions(arm), controller.model, self.time))

    def close_gripper(self, duration: float = CLOSE_TIME) -> GripResult:
        """Close the fingers (speed and force limited, tamp.sim.gripper); wait ``duration``."""
        self._gripper.command(self.context, CLOSED)
        self.advance(duration)
        return GripResult(self.gripper_opening())

    def open_gripper(
        self, opening: float = st.GRIPPER_OPEN[0], duration: float = OPEN_TIME
    ) -> GripResult:
        self._gripper.command(self.context, opening)
        self.advance(duration)
        return GripResult(self.gripper_opening())

    def remove_piece(self, label: str) -> None:
        """The piece leaves the scene (module docstring)."""
        index = list(self._parts.pieces).index(label) if label in self._parts.pieces else -1
        park = RigidTransform(vec([0.1 * index, 0.0, -PARK_DEPTH]))
        self._place(label, park)
        self._sleeper.remove(self.context, label)
        self._parked.add(label)

    def _place(self, label: str, X_WP: RigidTransform) -> None:
        """Put a piece at X_WP at rest (awake, back in the scene if it had been removed)."""
        body = self._body(label)
        self._sleeper.restore(self.context, label)
        self._parked.discard(label)
        self.plant.SetFreeBodyPose(self._plant_context, body, X_WP)
        self.plant.SetFreeBodySpatialVelocity(self._plant_context, body, _zero_velocity())

    def _park_fallen_in(self) -> None:
        """Park every awake piece that has fallen inside the ball (module docstring)."""
        centre = self.plant.GetFrameByName("sphere_centre", self.station.catcher_sphere)
        p_centre = np.asarray(centre.CalcPoseInWorld(self._plant_context).translation())
        asleep = self._sleeper.asleep
        for label, body in self._parts.pieces.items():
            if label in asleep or label in self._parked:
                continue
            p = np.asarray(body.EvalPoseInWorld(self._plant_context).translation())
            if np.linalg.norm(p - p_centre) < SHELL_INNER_RADIUS - INSIDE_DEPTH:
                self.remove_piece(label)

    # --- rendering and recording --------------------------------------------------------------

    def render(self) -> CameraImages:
        """The Kinect's colour, depth and label images of the current state."""
        camera = self.station.camera
        if camera is None:
            raise TampError("the scenario's camera is disabled (camera.enabled: false)")
        context = camera.GetMyContextFromRoot(self.context)

        def image(port: Any) -> Any:
            return np.array(port.Eval(context).data, copy=True)

        rgba = image(camera.color_image_output_port())
        depth = image(camera.depth_image_32F_output_port())
        label = image(camera.label_image_output_port())
        return CameraImages(rgba[:, :, :3], depth[:, :, 0], label[:, :, 0])

    def start_recording(self, live: bool = True) -> None:
        self._recorder().start(live)

    def save_replay(self, path: Path) -> ReplayFile:
        """Write the self-contained HTML replay of everything recorded so far."""
        return self._recorder().save(path)

    @contextmanager
    def recording(self, path: Path, live: bool = True) -> Iterator[None]:
        self.start_recording(live)
        try:
            yield
        finally:
            self.save_replay(path)

    # --- internals ----------------------------------------------------------------------------

    def _recorder(self) -> Recorder:
        if self._parts.recorder is None:
            raise TampError("this SimStation has no Meshcat (pass meshcat= to record)")
        return self._parts.recorder

    def _arm_name(self, arm: str) -> str:
        if arm not in ARMS:
            raise TampError(f"unknown arm {arm!r} (known: {', '.join(ARMS)})")
        return arm

    def _arm(self, arm: str) -> ModelInstanceIndex:
        return self._parts.instances[self._arm_name(arm)]

    def _body(self, label: str) -> RigidBody:
        try:
            return self._parts.pieces[label]
        except KeyError:
            known = ", ".join(self._parts.pieces) or "none"
            raise TampError(f"no piece {label!r} in the scene (pieces: {known})") from None

    def _run_until(
        self,
        t_end: float,
        track: tuple[str, Reference] | None,
        until: Guard | None = None,
        settle: float = 0.0,
    ) -> list[float]:
        """Advance in CHECK_PERIOD chunks, checking sleep and (optionally) tracking and a
        guard (``follow``)."""
        errors: list[float] = []
        stats = self.stats
        start = self.time
        while self.time < t_end - 1e-9:
            t0 = self.time
            t1 = min(t_end, t0 + CHECK_PERIOD)
            w0, c0 = time.perf_counter(), time.process_time()
            try:
                self.simulator.AdvanceTo(t1)
            except RuntimeError as e:
                if "non-finite" not in str(e):
                    raise
                raise DivergedError(
                    f"the physics diverged at {self.time:.2f} s simulated ({one_line(str(e))})"
                ) from e
            stats.wall_time += time.perf_counter() - w0
            stats.cpu_time += time.process_time() - c0
            stats.sim_time += self.time - t0
            stats.steps += round((self.time - t0) / self.scenario.time_step)
            if self.config.sleep:
                self._sleeper.update(self.context, self.time - t0)
            self._park_fallen_in()
            stats.checks += 1
            stats.awake_piece_steps += len(self._parts.pieces) - len(self._sleeper.asleep)
            if track is not None:
                arm, reference = track
                q = self.arm_positions(arm)
                errors.append(float(np.max(np.abs(q - reference.desired(self.time)))))
                hold = None if until is None else until(q, self.time - start)
                if hold is not None:
                    controller = self._parts.controllers[arm]
                    controller.command(Reference.hold(vec(hold), controller.model, self.time))
                    track, until, t_end = None, None, self.time + settle
        return errors


def _zero_velocity() -> Any:
    from pydrake.multibody.math import SpatialVelocity

    return SpatialVelocity(vec(np.zeros(3)), vec(np.zeros(3)))
