"""The Drake world: the executive's domain actions done by two simulated WAMs, seen through
the simulated Kinect.

The only module that joins the simulation (``tamp.sim.simulation.SimStation``), the motion
layer (``tamp.motion.planner.MotionPlanner``) and perception (``tamp.perception.pipeline``).
Every domain action is a physical behaviour:

* ``assume_pose``: a planned, retimed motion of the arm, followed by its joint controller;
* ``observe_table``: a render of the camera (a window of noisy Kinect frames) through the
  table pipeline; blob ids are kept across looks by an assignment per colour;
* ``pick``: pre-grasp, descend, close, lift; it fails when the fingers hold nothing after the
  lift (then the world looks at the table again to find where the piece lies now);
* ``show_blob``: the picker is at SHOW; the piece is sought where the planned grasp puts
  it, its face compared in the plane of that planned pose, so the measured rotation is the
  turn of the piece in the hand from the planned grasp, its centroid gives the piece's place
  along the pads and its depth in the hand (``_placed``), and the similarity row covers the
  shapes of its colour still to insert;
* ``receive_feedback``: the simulated user names the held piece's shape (wrong with a
  seeded probability), or a person answers through the ``ask`` callback;
* ``insert``: the picker brings the piece before the presented cavity; the piece's pose is
  judged against the cavity (``tamp.sim.insertion``), and where it does not fit the wrist
  feels along the pads in small steps (``_search``); if it fits, the gripper opens and the
  piece leaves the scene inside the sphere; if not, the picker backs out still holding it.

The episode starts from pixels: ``DrakeWorld.start`` renders the table and builds the
planning ``Instance`` from what perception saw (blob ids, colours, similarity rows), with no
truth in it. The truth (which piece is which shape, where) stays in the simulator; the world
reads it only to play the user and to report diagnostics (``pose_error`` says the shape was
right but the pose was not).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Protocol, assert_never

import numpy as np
from pydrake.trajectories import PiecewisePolynomial
from scipy.optimize import linear_sum_assignment

from tamp.belief.gaussian import cyclic_fuse
from tamp.domain.actions import (
    NEUTRAL,
    SHOW,
    Action,
    AssumePose,
    Insert,
    ObserveTable,
    Pick,
    Pose,
    ReceiveFeedback,
    Robot,
    ShowBlob,
)
from tamp.domain.bounds import MIN_SIMILARITY
from tamp.domain.instance import Blob, Instance, ShapeRef
from tamp.domain.observations import Outcome, TableObservation
from tamp.domain.params import Params
from tamp.domain.shapes import SHAPES, get_shape
from tamp.errors import TampError
from tamp.motion.cache import DEFAULT_CACHE_DIR
from tamp.motion.model import held_pose_in_tcp
from tamp.motion.planner import MotionConfig, MotionPlanner
from tamp.motion.poses import squeezed_offset
from tamp.motion.types import (
    Arm,
    HeldPiece,
    Motion,
    MotionError,
    MotionState,
    PoseKind,
    TablePiece,
    Target,
)
from tamp.perception.camera import Frame, KinectNoise, noisy_frames
from tamp.perception.geometry import PinholeCamera
from tamp.perception.observation import PerceivedBlob, TableView, resting_point, show_outcome
from tamp.perception.pipeline import Pipeline
from tamp.sim import station as st
from tamp.sim.insertion import Insertion, InsertionStatus, judge
from tamp.sim.recording import start_meshcat
from tamp.sim.scenario import CameraParams, PiecePose, Scenario
from tamp.sim.scripted import joint_move
from tamp.sim.simulation import SimConfig, SimStation

_DECIMALS = 6
_FINE_KINDS = frozenset({PoseKind.GRASP, PoseKind.PRE_INSERT, PoseKind.INSERT})
LAYOUT_XS = (0.70, 0.85)
LAYOUT_YS = (-0.20, -0.05, 0.10, 0.25, 0.40)
"""The table slots (m): two rows of five inside the picker's top-down reach, as the default
scenario's; a seeded episode puts its pieces on seeded slots with a seeded jitter and yaw."""
LAYOUT_JITTER = 0.015
SHOW_CORRECTION = 0.0
"""Weight of the show's rotation in correcting the planned grasp before an insertion. Off:
measured on a held triangle, the show's rotation relative to the planned grasp carried a
bias of about 1 degree against an in-hand turn of 0.3 degree, so correcting made it worse."""
SERVO_ROUNDS = 3
SERVO_TOLERANCE = 5e-4
"""rad: the joint error the world leaves at a grasp or an insertion."""
SERVO_TIME = 0.2
SEARCH_STEP = 0.0005
SEARCH_REACH = 0.003
"""m: the insertion search's step along the pads and how far it feels either way (the
smallest cavity forgives 0.6 mm, so a 0.5 mm step cannot step over the fit)."""
SEARCH_MOVE_TIME = 0.15
SEARCH_SETTLE = 0.05
RELOCATE_DISTANCE = 0.2
"""m: a blob seen again this far from where it was is still taken for the same blob when its
colour leaves no other candidate (a dropped piece)."""


class Asker(Protocol):
    """A person at the terminal: ``blob`` is held before them, ``guess`` the planner's shape,
    ``candidates`` the shapes it may be; returns the shape they name."""

    def __call__(self, blob: str, guess: str, candidates: Sequence[str]) -> str: ...


Fault = Callable[["DrakeWorld", Action, str], None]
"""A fault injector, called with the action and a phase: ``lifted`` (during a pick, after the
lift and before the held check) and ``done`` (after every action)."""


@dataclass(frozen=True)
class DrakeConfig:
    """How a Drake world is built: the task (``pieces`` of the kit, laid out by ``seed``),
    the user, the sensor and the simulation."""

    pieces: int = 10
    seed: int = 0
    wrong_answer_rate: float = 0.0
    frames: int = 3
    """Noisy Kinect frames per look (the perception's temporal window)."""
    noise: KinectNoise = field(default_factory=KinectNoise)
    time_step: float = 0.004
    motion_budget_s: float = 10.0
    cache_dir: Path | None = DEFAULT_CACHE_DIR
    meshcat: bool = False
    """Serve Drake's Meshcat live on localhost."""
    record: Path | None = None
    """Write the self-contained HTML replay of the episode here (at ``close``)."""
    realtime_rate: float = 0.0
    params: Params = field(default_factory=Params)

    def __post_init__(self) -> None:
        if not 1 <= self.pieces <= len(SHAPES):
            raise TampError(f"--pieces must lie in 1..{len(SHAPES)}, got {self.pieces}")
        if not 0.0 <= self.wrong_answer_rate <= 1.0:
            raise TampError(f"wrong-answer-rate must lie in [0, 1], got {self.wrong_answer_rate}")
        if self.frames < 1:
            raise TampError(f"frames must be >= 1, got {self.frames}")


@dataclass
class DrakeStats:
    """Where the world's wall time went, and what went wrong physically."""

    motion_s: float = 0.0
    perception_s: float = 0.0
    render_s: float = 0.0
    motions: int = 0
    motion_failures: int = 0
    grasp_failures: int = 0
    insert_failures: int = 0
    search_steps: int = 0
    actions: int = 0

    def as_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in vars(self).items()}


def kit_and_layout(pieces: int, seed: int) -> tuple[tuple[str, ...], tuple[PiecePose, ...]]:
    """The kit (shape ids, in the contract's order) and its seeded table layout."""
    rng = np.random.default_rng(seed)
    ids = [s.id for s in SHAPES]
    chosen = sorted(rng.choice(len(ids), size=pieces, replace=False))
    kit = tuple(ids[i] for i in chosen)
    slots = [(x, y) for x in LAYOUT_XS for y in LAYOUT_YS]
    order = rng.permutation(len(slots))[:pieces]
    layout = []
    for shape, slot in zip(rng.permutation(np.array(kit)), order, strict=True):
        x, y = slots[int(slot)]
        dx, dy = rng.uniform(-LAYOUT_JITTER, LAYOUT_JITTER, 2)
        yaw = float(rng.uniform(0.0, get_shape(str(shape)).period_deg))
        layout.append(PiecePose(str(shape), round(x + dx, 4), round(y + dy, 4), round(yaw, 2)))
    return kit, tuple(layout)


@dataclass
class _Tracked:
    """What the world has seen of a blob on the table (its own looks, as reported)."""

    colour: str
    seen: list[tuple[float, float, float]] = field(default_factory=list)
    best: PerceivedBlob | None = None

    @property
    def position(self) -> tuple[float, float, float]:
        p = np.mean(np.asarray(self.seen), axis=0)
        return (float(p[0]), float(p[1]), float(p[2]))


class DrakeWorld:
    """The World protocol on a ``SimStation`` (module docstring). Use as a context manager
    (or call ``close``): closing writes the replay when ``config.record`` is set."""

    def __init__(
        self,
        config: DrakeConfig | None = None,
        ask: Asker | None = None,
        fault: Fault | None = None,
    ) -> None:
        self.config = cfg = config or DrakeConfig()
        self.ask = ask
        self.fault = fault
        self.kit, layout = kit_and_layout(cfg.pieces, cfg.seed)
        scenario = Scenario(
            time_step=cfg.time_step, pieces=layout, camera=CameraParams(), visualise=False
        )
        meshcat = start_meshcat() if (cfg.meshcat or cfg.record is not None) else None
        self.meshcat = meshcat
        self.sim = SimStation(scenario, SimConfig(realtime_rate=cfg.realtime_rate), meshcat)
        if meshcat is not None:
            self.sim.start_recording(live=cfg.meshcat)
        self.motion = MotionPlanner(
            None, MotionConfig(budget_s=cfg.motion_budget_s, cache_dir=cfg.cache_dir, seed=cfg.seed)
        )
        self.pipeline = Pipeline(self._pinhole())
        streams = np.random.SeedSequence(cfg.seed).spawn(3)
        self._rng_sensor, self._rng_user, _ = (np.random.default_rng(s) for s in streams)
        self.stats = DrakeStats()
        self._blobs: dict[str, _Tracked] = {}
        self._remaining = set(self.kit)
        self._held: HeldPiece | None = None
        self._grasp: HeldPiece | None = None  # as planned at the pick
        self._held_blob: str | None = None
        self._shows: list[PerceivedBlob] = []
        self._offsets: list[np.ndarray] = []
        self._instance: Instance | None = None
        self._bias = np.zeros(7)
        self._closed = False

    # --- lifecycle ---------------------------------------------------------------------------

    def __enter__(self) -> DrakeWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        if self.config.record is not None:
            self.sim.save_replay(Path(self.config.record))
        self.sim.__exit__()

    def start(self, name: str | None = None) -> Instance:
        """Look at the table and build the planning instance from what perception saw."""
        view = self._look()
        ids: dict[int, str] = {}
        for i, b in enumerate(sorted(view.blobs, key=lambda b: (b.centroid[0], b.centroid[1]))):
            blob_id = f"d{i + 1}"
            ids[i] = blob_id
            self._blobs[blob_id] = _Tracked(b.colour, [resting_point(b)], b)
        blobs = tuple(Blob(k, t.colour) for k, t in self._blobs.items())
        shapes = tuple(ShapeRef(s, get_shape(s).colour) for s in self.kit)
        rows = []
        for blob in blobs:
            seen = self._blobs[blob.id].best
            assert seen is not None
            row = [
                _similarity(seen.similarity(s.id)) if s.colour == blob.colour else 0.0
                for s in shapes
            ]
            rows.append(tuple(row))
        self._instance = Instance(
            name=name or f"drake-n{self.config.pieces}-s{self.config.seed}",
            blobs=blobs,
            shapes=shapes,
            similarity=tuple(rows),
            params=self.config.params,
        )
        return self._instance

    # --- the World protocol ------------------------------------------------------------------

    def reset(self) -> Instance:
        """The episode's planning instance, perceived at the first call (``start``): a Drake
        world is built for one episode, so a later call returns the same instance."""
        return self._instance if self._instance is not None else self.start()

    def observe_table(self) -> TableObservation:
        view = self._look()
        on_table = {k: t for k, t in self._blobs.items() if k != self._held_blob}
        found = _assign(view.blobs, on_table)
        out = []
        for blob_id, b in found.items():
            point = resting_point(b)
            self._blobs[blob_id].seen.append(point)
            self._blobs[blob_id].best = b
            out.append((blob_id, tuple(round(v, _DECIMALS) for v in point)))
        out.sort(key=lambda item: list(self._blobs).index(item[0]))
        return TableObservation(tuple((k, (p[0], p[1], p[2])) for k, p in out))

    def execute(self, action: Action) -> Outcome:
        self.stats.actions += 1
        try:
            outcome = self._execute(action)
        except MotionError as e:
            self.stats.motion_failures += 1
            outcome = Outcome(False, message=str(e)[:300])
        if self.fault is not None:
            self.fault(self, action, "done")
        return outcome

    # --- actions -----------------------------------------------------------------------------

    def _execute(self, action: Action) -> Outcome:
        match action:
            case ObserveTable():
                return Outcome(True, table=self.observe_table())
            case AssumePose(robot=robot, pose=pose):
                return self._assume_pose(robot, pose)
            case Pick():
                return self._pick(action)
            case ShowBlob(blob=blob):
                return self._show(blob)
            case ReceiveFeedback(blob=blob, shape=guess):
                return self._feedback(blob, guess)
            case Insert(blob=blob, shape=shape):
                return self._insert(blob, shape)
            case _:
                assert_never(action)

    def _assume_pose(self, robot: Robot, pose: Pose) -> Outcome:
        if robot is Robot.PICKER and pose in (NEUTRAL, SHOW):
            self._move(Arm.PICKER, Target.neutral() if pose == NEUTRAL else Target.show())
        elif robot is Robot.CATCHER and pose == NEUTRAL:
            self._move(Arm.CATCHER, Target.neutral())
        elif robot is Robot.CATCHER and pose.cavity is not None:
            self._move(Arm.CATCHER, Target.present_cavity(pose.cavity))
        else:
            raise TampError(f"the Drake world has no pose {str(pose)!r} for the {robot}")
        return Outcome(True)

    def _pick(self, action: Pick) -> Outcome:
        blob = action.blob
        if self._held is not None or blob not in self._blobs:
            return Outcome(False, message=f"cannot pick {blob}: not on the table or hand full")
        self._move(Arm.PICKER, Target.pre_grasp(blob))
        grasp = self._move(Arm.PICKER, Target.grasp(blob))
        grip = self.sim.close_gripper()
        assert grasp.grasp is not None
        self._held, self._held_blob, self._grasp = grasp.grasp, blob, grasp.grasp
        try:
            self._move(Arm.PICKER, Target.lift())
        except MotionError:
            self._held = self._held_blob = None
            self.sim.open_gripper()
            raise
        if self.fault is not None:
            self.fault(self, action, "lifted")
        label = self.sim.held_piece()
        if label is None or grip.held is None:
            self._held = self._held_blob = None
            self.sim.open_gripper()
            self.stats.grasp_failures += 1
            self._relocate(blob)
            return Outcome(False, message="the grasp missed: nothing between the fingers")
        self._shows, self._offsets = [], []
        return Outcome(True)

    def _show(self, blob: str) -> Outcome:
        if self._held is None or self._held_blob != blob:
            return Outcome(False, message=f"cannot show {blob}: not held")
        if self.sim.held_piece() is None:
            return Outcome(False, message=f"{blob} is no longer in the hand")
        X_WP = self.sim.tcp_pose().multiply(held_pose_in_tcp(self._held))
        frames = self._frames()
        t0 = time.perf_counter()
        result = self.pipeline.show(
            frames,
            X_WP.translation(),
            X_WP.rotation().matrix(),
            colour=self._blobs[blob].colour,
        )
        self.stats.perception_s += time.perf_counter() - t0
        view = result.view
        candidates = self._candidates(blob)
        outcome = show_outcome(view, candidates)  # type: ignore[arg-type]
        if not outcome.success or outcome.rotation_deg is None:
            return outcome
        assert view.blobs if isinstance(view, TableView) else view.blob is not None
        if not isinstance(view, TableView) and view.blob is not None:
            self._shows.append(view.blob)
            X_TW = self.sim.tcp_pose().inverse()
            self._offsets.append(np.asarray(X_TW.multiply(np.asarray(view.blob.centroid))))
        similarity = tuple((s, round(_similarity(v), _DECIMALS)) for s, v in outcome.similarity)
        return replace(outcome, rotation_deg=round(outcome.rotation_deg, 4), similarity=similarity)

    def _feedback(self, blob: str, guess: str) -> Outcome:
        label = self.sim.held_piece()
        if self._held_blob != blob or label is None:
            return Outcome(False, message=f"{blob} is not held before the user")
        candidates = self._candidates(blob)
        true = self.sim.shape_of(label)
        if self.ask is not None:
            answer = self.ask(blob, guess, candidates)
            return Outcome(True, answer=answer, wrong_answer=answer != true)
        wrong = sorted(s for s in candidates if s != true)
        lie, pick = self._rng_user.random(2)
        if wrong and lie < self.config.wrong_answer_rate:
            return Outcome(True, answer=wrong[int(pick * len(wrong))], wrong_answer=True)
        return Outcome(True, answer=true)

    def _insert(self, blob: str, shape: str) -> Outcome:
        label = self.sim.held_piece()
        if self._held is None or self._held_blob != blob or label is None:
            return Outcome(False, message=f"cannot insert {blob}: not held")
        self._held = self._aligned(self._grasp or self._held, shape)
        self._move(Arm.PICKER, Target.pre_insert(shape))
        motion = self._move(Arm.PICKER, Target.insert(shape))
        verdict = self._search(label, shape, np.asarray(motion.goal))
        true_shape = self.sim.shape_of(label)
        if verdict.fits:
            self.sim.release_into(shape)
            self._held = self._held_blob = None
            self._remaining.discard(shape)
            del self._blobs[blob]
            self._move(Arm.PICKER, Target.retreat())
            return Outcome(True)
        self.stats.insert_failures += 1
        self._move(Arm.PICKER, Target.retreat())
        detail = (
            f"{blob} does not go into the {shape} cavity ({verdict.status.value}: off "
            f"{1000 * verdict.offset:.1f} mm, turned {verdict.angle_deg:.1f} deg)"
        )
        return Outcome(False, message=detail, pose_error=true_shape == shape)

    def _search(self, label: str, shape: str, goal: np.ndarray) -> Insertion:
        """Push the piece at the cavity, and where it does not go in, feel along the pads (the
        one direction in which the fingers do not fix the piece, and along which it slips
        about 1.5 mm in the moves after the last show, measured) as a compliant wrist would:
        small shifts of the TCP, alternately either side and growing, until the piece drops
        in (what ``judge`` decides, as the sinking piece would tell a real wrist) or the
        search reaches SEARCH_REACH. Stops at once when the piece is not at the cavity at all
        or faces it wrongly: those are no matter of millimetres."""
        model = self.motion.models[Arm.PICKER]
        true_shape = self.sim.shape_of(label)
        for k, shift in enumerate(search_shifts()):
            if k:
                self._step(Arm.PICKER, model.nudged(goal, (shift, 0.0, 0.0)))
                self.stats.search_steps += 1
            verdict = judge(
                true_shape, self.sim.piece_pose(label), shape, self.sim.cavity_pose(shape)
            )
            if verdict.status is not InsertionStatus.MISALIGNED:
                return verdict
        return verdict

    def _step(self, arm: Arm, q: np.ndarray) -> None:
        """A short smooth move to ``q`` (with the bias the last servo needed)."""
        move = joint_move(self.sim.arm_positions(arm.value), q + self._bias, SEARCH_MOVE_TIME)
        self.sim.follow(arm.value, move, settle=SEARCH_SETTLE)

    # --- helpers -----------------------------------------------------------------------------

    def _candidates(self, blob: str) -> tuple[str, ...]:
        colour = self._blobs[blob].colour
        return tuple(s for s in self.kit if s in self._remaining and get_shape(s).colour == colour)

    def _aligned(self, held: HeldPiece, shape: str) -> HeldPiece:
        """The grasp corrected by the fused show rotations for ``shape`` (see ``_show``): a
        turn theta about the piece's z (opposite the TCP's) is -theta about the TCP's z."""
        period = get_shape(shape).period_deg
        mean, var = 0.0, math.inf
        for seen in self._shows:
            score = next((s for s in seen.scores if s.shape == shape), None)
            if score is not None:
                mean, var = cyclic_fuse(mean, var, score.rotation_deg, 1.0, period)
        if not math.isfinite(var):
            return self._placed(held, shape)
        turn = mean if mean <= period / 2 else mean - period
        return self._placed(replace(held, yaw_deg=held.yaw_deg - SHOW_CORRECTION * turn), shape)

    def _placed(self, held: HeldPiece, shape: str) -> HeldPiece:
        """Where ``held`` sits in the fingers as ``shape``: across the fingers where they
        centred it (``squeezed_offset``: exact, the coupled fingers put it there), along the
        pads and the approach axis where the shows saw its centroid. The shows' estimate
        across the fingers is not used: the fingers' shading biases it by up to 4 mm there
        (measured), while along the pads it is within 0.2 mm."""
        across = squeezed_offset(shape, held.yaw_deg)
        if not self._offsets:
            return replace(held, shape=shape, offset=(held.offset[0], across, held.offset[2]))
        seen = np.mean(self._offsets, axis=0)
        return replace(held, shape=shape, offset=(float(seen[0]), across, float(seen[2])))

    def _state(self) -> MotionState:
        pieces = []
        for k, t in self._blobs.items():
            if k == self._held_blob:
                continue
            shape, yaw = None, 0.0
            if t.best is not None:
                shape, yaw = t.best.best.shape, t.best.best.rotation_deg
            x, y, _ = t.position
            pieces.append(TablePiece(k, x, y, yaw, shape))
        return MotionState(
            picker=_joints(self.sim.arm_positions(st.PICKER)),
            catcher=_joints(self.sim.arm_positions(st.CATCHER)),
            pieces=tuple(pieces),
            held=self._held,
            gripper_opening=self.sim.gripper_opening(),
        )

    def _move(self, arm: Arm, target: Target) -> Motion:
        t0 = time.perf_counter()
        try:
            motion = self.motion.plan_motion(self._state(), arm, target)
        finally:
            self.stats.motion_s += time.perf_counter() - t0
            self.stats.motions += 1
        self.sim.follow(arm.value, motion.trajectory)
        if target.kind in _FINE_KINDS:
            self._bias = self._servo(arm, np.asarray(motion.goal))
        return motion

    def _servo(self, arm: Arm, goal: np.ndarray) -> np.ndarray:
        """Take out the joint controller's steady-state error under load (the arm sags a few
        milliradians with a piece in the hand): command the goal plus the error it leaves,
        from the joint encoders, as a short straight move. Returns the command's bias over
        the goal (the same load needs the same bias a few millimetres away)."""
        command = goal.copy()
        for _ in range(SERVO_ROUNDS):
            error = goal - self.sim.arm_positions(arm.value)
            if float(np.max(np.abs(error))) < SERVO_TOLERANCE:
                break
            command = command + error
            q_now = self.sim.arm_positions(arm.value)
            move = PiecewisePolynomial.FirstOrderHold(
                np.array([0.0, SERVO_TIME]), np.column_stack([q_now, command])
            )
            self.sim.follow(arm.value, move)
        return command - goal

    def _frames(self) -> list[Frame]:
        t0 = time.perf_counter()
        images = self.sim.render()
        self.stats.render_s += time.perf_counter() - t0
        clean = Frame(images.rgb, images.depth)
        return noisy_frames(clean, self.config.noise, self._rng_sensor, self.config.frames)

    def _look(self) -> TableView:
        frames = self._frames()
        t0 = time.perf_counter()
        view = self.pipeline.table(frames).view
        self.stats.perception_s += time.perf_counter() - t0
        assert isinstance(view, TableView)
        return view

    def _relocate(self, blob: str) -> None:
        """After a missed grasp: find the blob again (it may have been knocked or dropped),
        so the next pick aims where it lies now. The picker first goes back to neutral: over
        the table it hides the piece from the camera. The executive's belief is not told."""
        self._move(Arm.PICKER, Target.neutral())
        view = self._look()
        found = _assign(view.blobs, {k: t for k, t in self._blobs.items()})
        if blob in found:
            self._blobs[blob].seen = [resting_point(found[blob])]
            self._blobs[blob].best = found[blob]

    def _pinhole(self) -> PinholeCamera:
        station = self.sim.station
        assert station.camera is not None
        info = station.camera.default_color_render_camera().core().intrinsics()
        frame = self.sim.plant.GetFrameByName(st.CAMERA_FRAME, station.picker)
        X_WC = np.asarray(
            frame.CalcPoseInWorld(self.sim.plant.CreateDefaultContext()).GetAsMatrix4()
        )
        return PinholeCamera(
            info.width(), info.height(), info.focal_x(), info.focal_y(),
            info.center_x() - 0.5, info.center_y() - 0.5, X_WC,
        )  # fmt: skip


def search_shifts() -> list[float]:
    """0, +s, -s, +2s, -2s, ... up to SEARCH_REACH (m along the TCP's x, the pads)."""
    n = round(SEARCH_REACH / SEARCH_STEP)
    return [0.0, *(sign * k * SEARCH_STEP for k in range(1, n + 1) for sign in (1, -1))]


def _assign(blobs: Sequence[PerceivedBlob], known: dict[str, _Tracked]) -> dict[str, PerceivedBlob]:
    """Known blob id -> the perceived blob taken for it: per colour, the assignment of least
    total distance; a pair farther than RELOCATE_DISTANCE is not made."""
    out: dict[str, PerceivedBlob] = {}
    for colour in sorted({t.colour for t in known.values()}):
        ids = [k for k, t in known.items() if t.colour == colour]
        seen = [b for b in blobs if b.colour == colour]
        if not ids or not seen:
            continue
        cost = np.array(
            [[np.linalg.norm(np.subtract(resting_point(b), known[k].position)) for b in seen]
             for k in ids]
        )  # fmt: skip
        for r, c in zip(*linear_sum_assignment(cost), strict=True):
            if cost[r, c] <= RELOCATE_DISTANCE:
                out[ids[r]] = seen[c]
    return out


def _similarity(v: float) -> float:
    return float(min(1.0, max(MIN_SIMILARITY * 10, round(v, _DECIMALS))))


def _joints(q: np.ndarray) -> tuple[float, float, float, float, float, float, float]:
    return tuple(float(v) for v in q)  # type: ignore[return-value]


class _Bar(Protocol):
    def update(self, n: int = 1) -> object: ...

    def set_postfix_str(self, s: str = "", refresh: bool = True) -> object: ...


class ProgressWorld:
    """A Drake world that moves a progress bar (tqdm's interface) on every action: actions
    done, the action under way, simulated time."""

    def __init__(self, world: DrakeWorld, bar: _Bar) -> None:
        self.world = world
        self.bar = bar

    def reset(self) -> Instance:
        return self.world.reset()

    def observe_table(self) -> TableObservation:
        return self.world.observe_table()

    def execute(self, action: Action) -> Outcome:
        self.bar.set_postfix_str(f"{action}, sim {self.world.sim.time:.1f} s")
        outcome = self.world.execute(action)
        self.bar.update(1)
        self.bar.set_postfix_str(f"{action}, sim {self.world.sim.time:.1f} s")
        return outcome
