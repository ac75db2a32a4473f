"""``DrakeWorld``: the executive's domain actions done by two simulated WAMs, seen through the
simulated Kinect, decided from what the robot measures (``tamp.worlds.drake`` says how)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import assert_never

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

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
from tamp.domain.precision import DECIMALS
from tamp.domain.shapes import PIECE_MASS, get_shape
from tamp.errors import TampError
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
from tamp.perception.camera import Frame, noisy_frames
from tamp.perception.geometry import PinholeCamera
from tamp.perception.observation import PerceivedBlob, TableView, resting_point, show_outcome
from tamp.perception.pipeline import Pipeline
from tamp.sim import station as st
from tamp.sim.recording import start_meshcat
from tamp.sim.scenario import CameraParams, Scenario
from tamp.sim.simulation import DivergedError, SimConfig, SimStation
from tamp.worlds.drake.config import DrakeConfig, DrakeStats, kit_and_layout
from tamp.worlds.drake.hand import HELD_OPENING, SHOW_CORRECTION, SHOW_TO_INSERT_DRIFT, SLIP_CLOSE
from tamp.worlds.drake.metrics import InsertionRecord, Metrics
from tamp.worlds.drake.touch import Push, Search, Toucher
from tamp.worlds.drake.tracking import Tracked, assign, unclaimed
from tamp.worlds.drake.user import Asker, SimulatedUser

_FINE_KINDS = frozenset({PoseKind.GRASP, PoseKind.PRE_INSERT, PoseKind.INSERT})
SERVO_ROUNDS = 3
SERVO_TOLERANCE = 5e-4
"""rad: the joint error the world leaves at a grasp or an insertion."""
SERVO_TIME = 0.2
MISSES_BEFORE_LOST = 3
"""Grasps in a row that close on nothing where the camera sees the blob before the robot gives
the piece up (it lies where the fingers cannot close on it: on its side, against the ball)."""
RELEASE_WAIT = 0.3
"""s the picker waits above the cavity after letting go (the piece drops into the ball)."""

Fault = Callable[["DrakeWorld", Action, str], None]
"""A fault injector, called with the action and a phase: ``lifted`` (during a pick, after the
lift and before the held check) and ``done`` (after every action)."""


class DrakeWorld:
    """The World protocol on a ``SimStation`` (``tamp.worlds.drake``). Use as a context manager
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
        streams = np.random.SeedSequence(cfg.seed).spawn(4)
        self._rng_sensor, rng_user, _, rng_disturb = (np.random.default_rng(s) for s in streams)
        self.user = SimulatedUser(self.sim.truth, cfg.wrong_answer_rate, rng_user)
        self.metrics = Metrics(self.sim.truth, cfg.disturbances, rng_disturb)
        self.toucher = Toucher(
            self.sim, self.motion.models[Arm.PICKER], st.PICKER, lambda q: q + self._bias
        )
        self.stats = DrakeStats()
        self._blobs: dict[str, Tracked] = {}
        self._remaining = set(self.kit)
        self._held: HeldPiece | None = None
        self._grasp: HeldPiece | None = None  # as planned at the pick
        self._held_blob: str | None = None
        self._grip_opening = 0.0
        self._misses: dict[str, int] = {}  # grasps in a row that closed on nothing, per blob
        self._shows: list[PerceivedBlob] = []
        self._offsets: list[np.ndarray] = []
        self._instance: Instance | None = None
        self._bias = np.zeros(7)
        self._closed = False

    # --- lifecycle ---------------------------------------------------------------------------

    def __enter__(self) -> DrakeWorld:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, *exc: object) -> None:
        self.close(record=exc_type is None)

    def close(self, record: bool = True) -> None:
        """Write the replay (``config.record``; not when ``record`` is False: an episode an
        error or a signal cut short leaves no file) and release the simulator."""
        if self._closed:
            return
        self._closed = True
        if record and self.config.record is not None:
            self.sim.save_replay(Path(self.config.record))
        self.sim.__exit__()

    def clock(self) -> float:
        """Simulated seconds since the episode began (the replay's animation time)."""
        return self.sim.time

    def start(self, name: str | None = None) -> Instance:
        """Look at the table and build the planning instance from what perception saw."""
        view = self._look()
        for i, b in enumerate(sorted(view.blobs, key=lambda b: (b.centroid[0], b.centroid[1]))):
            self._blobs[f"d{i + 1}"] = Tracked(b.colour, [resting_point(b)], b)
        blobs = tuple(Blob(k, t.colour) for k, t in self._blobs.items())
        shapes = tuple(ShapeRef(s, get_shape(s).colour) for s in self.kit)
        rows = []
        for blob in blobs:
            seen = self._blobs[blob.id].best
            assert seen is not None
            rows.append(
                tuple(
                    _similarity(seen.similarity(s.id)) if s.colour == blob.colour else 0.0
                    for s in shapes
                )
            )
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
        found = assign(view.blobs, on_table)
        out = []
        for blob_id, b in found.items():
            point = resting_point(b)
            self._blobs[blob_id].seen.append(point)
            self._blobs[blob_id].best = b
            out.append((blob_id, tuple(round(v, DECIMALS) for v in point)))
        out.sort(key=lambda item: list(self._blobs).index(item[0]))
        return TableObservation(tuple((k, (p[0], p[1], p[2])) for k, p in out))

    def execute(self, action: Action) -> Outcome:
        self.stats.actions += 1
        try:
            outcome = self._execute(action)
        except MotionError as e:
            self.stats.motion_failures += 1
            outcome = Outcome(False, message=str(e)[:300])
        except DivergedError as e:  # nothing more can be simulated: end the episode
            self.stats.diverged = 1
            return Outcome(False, message=str(e)[:300], lost=True)
        if self.fault is not None:
            self.fault(self, action, "done")
        if self.metrics.disturb():
            self.stats.disturbances += 1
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
                if not self._holding(blob):
                    return self._lost(blob)
                return self.user.answer(blob, guess, self._candidates(blob), self.ask)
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
        """Pre-grasp, descend, close, lift. The fingers tell whether it holds: closed to
        nothing at the close (a miss), or closing on after the lift (a slip)."""
        blob = action.blob
        if self._held is not None or blob not in self._blobs:
            return Outcome(False, message=f"cannot pick {blob}: not on the table or hand full")
        self._move(Arm.PICKER, Target.pre_grasp(blob))
        grasp = self._move(Arm.PICKER, Target.grasp(blob))
        assert grasp.grasp is not None
        closed = self.sim.close_gripper().opening
        if closed < HELD_OPENING:
            return self._missed(blob, "the grasp missed: the fingers closed on nothing")
        self._take(blob, grasp.grasp, closed)
        self.metrics.picked(blob)
        try:
            self._move(Arm.PICKER, Target.lift())
        except MotionError:
            self._let_go()
            raise
        if self.fault is not None:
            self.fault(self, action, "lifted")
        if not self._holding(blob):
            self.stats.slips += 1
            self._let_go()
            return self._missed(blob, "the piece slipped from the fingers during the lift")
        self._shows, self._offsets = [], []
        self._misses[blob] = 0
        return Outcome(True)

    def _show(self, blob: str) -> Outcome:
        if self._held is None or self._held_blob != blob:
            return Outcome(False, message=f"cannot show {blob}: not held")
        if not self._holding(blob):
            return self._lost(blob)
        X_WP = self.sim.tcp_pose().multiply(held_pose_in_tcp(self._held))
        frames = self._frames()
        t0 = time.perf_counter()
        result = self.pipeline.show(
            frames, X_WP.translation(), X_WP.rotation().matrix(), colour=self._blobs[blob].colour
        )
        self.stats.perception_s += time.perf_counter() - t0
        view = result.view
        outcome = show_outcome(view, self._candidates(blob))  # type: ignore[arg-type]
        if not outcome.success or outcome.rotation_deg is None:
            return outcome
        if not isinstance(view, TableView) and view.blob is not None:
            self._shows.append(view.blob)
            X_TW = self.sim.tcp_pose().inverse()
            self._offsets.append(np.asarray(X_TW.multiply(np.asarray(view.blob.centroid))))
        similarity = tuple((s, round(_similarity(v), DECIMALS)) for s, v in outcome.similarity)
        return replace(outcome, rotation_deg=round(outcome.rotation_deg, 4), similarity=similarity)

    def _insert(self, blob: str, shape: str) -> Outcome:
        """Bring the piece above the presented cavity, push and search by touch
        (``tamp.worlds.drake.touch``); in: open the fingers (the piece drops through) and
        retreat; not in: back out still holding it. ``pose_error`` says the piece entered
        part of the way before it stuck (the shape is right, the pose is not); then the piece
        is set down where it was picked, to be grasped again (``_set_down``)."""
        if self._held is None or self._held_blob != blob:
            return Outcome(False, message=f"cannot insert {blob}: not held")
        if not self._holding(blob):
            return self._lost(blob)
        self.stats.insertions += 1
        self._held = self._aligned(self._grasp or self._held, shape)
        self._move(Arm.PICKER, Target.pre_insert(shape))
        motion = self._move(Arm.PICKER, Target.insert(shape))
        q_insert = np.asarray(motion.goal)
        record = self.metrics.before_insert(blob, shape, self.sim.cavity_pose(shape))
        search = self.toucher.search(q_insert)
        self._count(search)
        if search.went_in:
            self.sim.open_gripper()
            self._let_go()
            self._remaining.discard(shape)
            del self._blobs[blob]
            self.sim.advance(RELEASE_WAIT)
            if self.metrics.after_insert(record, search).wrong_cavity:
                self.stats.true_wrong_insertions += 1
            self._move(Arm.PICKER, Target.retreat())
            return Outcome(True)
        self.stats.insert_failures += 1
        self._shows, self._offsets = [], []  # the pushes moved the piece: the shows are stale
        self.toucher.back_out(q_insert)
        self.metrics.after_insert(record, search)
        self._move(Arm.PICKER, Target.retreat())
        how = "entered part of the way and stuck" if search.partial else "did not enter"
        detail = (
            f"{blob} does not go into the {shape} cavity: it {how} (deepest "
            f"{1000 * search.deepest:+.1f} mm past the rim, {len(search.pushes)} pushes)"
        )
        failed = Outcome(False, message=detail, pose_error=search.partial)
        return self._set_down(blob, failed) if search.partial else failed

    def probe_insertion(
        self, shape: str, shift: float, turn_deg: float
    ) -> tuple[Push, InsertionRecord]:
        """An experiment, not a domain action: with a piece held and cavity ``shape``
        presented, bring the piece to the cavity turned by ``turn_deg`` about its axis and
        shifted ``shift`` m along the pads from where the world would put it, push once
        (``touch``), back out still holding it. Returns the push and the experimenter's
        record of the true pose at its start (``metrics.InsertionRecord``)."""
        if self._held is None or self._held_blob is None:
            raise TampError("probe_insertion needs a held piece")
        aligned = self._aligned(self._grasp or self._held, shape)
        self._held = replace(aligned, yaw_deg=aligned.yaw_deg + turn_deg)
        self._move(Arm.PICKER, Target.pre_insert(shape))
        q_insert = np.asarray(self._move(Arm.PICKER, Target.insert(shape)).goal)
        q_start = self.toucher.model.nudged(q_insert, (shift, 0.0, 0.0)) if shift else q_insert
        self.toucher.back_out(q_start)
        record = self.metrics.before_insert(self._held_blob, shape, self.sim.cavity_pose(shape))
        push = self.toucher.push(q_start, shift)
        self.metrics.after_insert(record, Search([push]))
        self.toucher.back_out(q_start)
        self._move(Arm.PICKER, Target.pre_insert(shape))
        self._held = aligned
        return push, record

    def _count(self, search: Search) -> None:
        self.stats.jams += search.jams
        self.stats.search_steps += max(0, len(search.pushes) - 1)

    # --- the hand ----------------------------------------------------------------------------

    def _take(self, blob: str, grasp: HeldPiece, opening: float) -> None:
        self._held, self._held_blob, self._grasp = grasp, blob, grasp
        self._grip_opening = opening
        self.sim.set_payload(PIECE_MASS)

    def _let_go(self) -> None:
        self._held = self._held_blob = None
        self.sim.set_payload(0.0)

    def _set_down(self, blob: str, failed: Outcome) -> Outcome:
        """After a partial jam: put the piece back where it was picked, let go, lift and look
        for it, so that its next pick is a fresh grip (a jammed search moves a piece between
        the pads, and another search from that grip only moves it further: measured, a star5
        8 to 10 mm along the pads and 18 to 30 degrees turned after one search, tilted 42 to
        77 degrees after the next). The executive is told of a drop (the hand empty, both arms
        at neutral) with the jam's ``pose_error``. Where the way down cannot be planned, the
        hand keeps the piece and ``failed`` is returned as it is."""
        try:
            self._arms_to_neutral()  # as for a pick: the ball out of the way
            for target in (Target.pre_grasp(blob), Target.grasp(blob)):
                self._move(Arm.PICKER, target, self._state(set_down=blob))
        except MotionError:
            return failed
        self.stats.set_downs += 1
        self.sim.open_gripper()
        self._let_go()
        self._move(Arm.PICKER, Target.lift())
        message = f"{failed.message}; set down on the table to grasp again"
        if not self._relocate(blob):
            gone = Outcome(False, message=f"{message}, and not in sight", lost=True)
            return self._give_up(blob, gone)
        return replace(failed, message=message, dropped=True)

    def _holding(self, blob: str) -> bool:
        """The fingers still hold ``blob``: it is the one taken and the finger encoders say
        something still spans the pads. Fingers that closed on by ``SLIP_CLOSE`` while still
        held moved the piece: the shows are forgotten and the grip's opening is the new one."""
        if self._held_blob != blob:
            return False
        opening = self.sim.gripper_opening()
        if opening < HELD_OPENING:
            return False
        if opening < self._grip_opening - SLIP_CLOSE:
            self.stats.shifts_in_hand += 1
            self._grip_opening = opening
            self._shows, self._offsets = [], []
        return True

    def _missed(self, blob: str, why: str) -> Outcome:
        """Open, look for the blob again; give it up when the camera no longer sees it or
        ``MISSES_BEFORE_LOST`` grasps in a row closed on nothing where it lies."""
        self.sim.open_gripper()
        self.stats.grasp_failures += 1
        misses = self._misses[blob] = self._misses.get(blob, 0) + 1
        if not self._relocate(blob):
            return self._give_up(blob, Outcome(False, message=f"{why}; {blob} is not in sight"))
        if misses >= MISSES_BEFORE_LOST:
            why = f"{why}; {misses} grasps in a row closed on nothing where {blob} lies"
            return self._give_up(blob, Outcome(False, message=why))
        return Outcome(False, message=why)

    def _lost(self, blob: str) -> Outcome:
        """The piece fell from the hand on the way: open, look where it went."""
        self.stats.drops += 1
        self._let_go()
        self.sim.open_gripper()
        self.metrics.lost(blob, "dropped")
        dropped = Outcome(False, message=f"{blob} fell from the hand", dropped=True)
        if not self._relocate(blob):
            return self._give_up(blob, replace(dropped, message=f"{dropped.message}, out of sight"))
        return dropped

    def _give_up(self, blob: str, outcome: Outcome) -> Outcome:
        """No grasp can reach the piece: the episode cannot finish its kit."""
        self.stats.lost += 1
        self.metrics.lost(blob, "given up")
        return replace(outcome, lost=True)

    # --- helpers -----------------------------------------------------------------------------

    def _candidates(self, blob: str) -> tuple[str, ...]:
        colour = self._blobs[blob].colour
        return tuple(s for s in self.kit if s in self._remaining and get_shape(s).colour == colour)

    def _aligned(self, held: HeldPiece, shape: str) -> HeldPiece:
        """The grasp corrected by the fused show rotations for ``shape`` (see ``_show``), by
        its ``SHOW_CORRECTION`` weight: a turn theta about the piece's z (opposite the TCP's)
        is -theta about the TCP's z."""
        weight = SHOW_CORRECTION.get(shape, 0.0)
        if weight == 0.0:
            return self._placed(held, shape)
        period = get_shape(shape).period_deg
        mean, var = 0.0, math.inf
        for seen in self._shows:
            score = next((s for s in seen.scores if s.shape == shape), None)
            if score is not None:
                mean, var = cyclic_fuse(mean, var, score.rotation_deg, 1.0, period)
        if not math.isfinite(var):
            return self._placed(held, shape)
        turn = mean if mean <= period / 2 else mean - period
        return self._placed(replace(held, yaw_deg=held.yaw_deg - weight * turn), shape)

    def _placed(self, held: HeldPiece, shape: str) -> HeldPiece:
        """Where ``held`` sits in the fingers as ``shape``: across the fingers where they
        centred it (``squeezed_offset``: exact, the coupled fingers put it there), along the
        pads and the approach axis where the shows of this try saw its centroid, moved by
        the drift the arm's moves bring (``SHOW_TO_INSERT_DRIFT``). The shows' estimate
        across the fingers is not used: the fingers' shading biases it by up to 4 mm there
        (measured), while along the pads it is within 0.5 mm."""
        across = squeezed_offset(shape, held.yaw_deg)
        if not self._offsets:
            return replace(held, shape=shape, offset=(held.offset[0], across, held.offset[2]))
        seen = np.mean(self._offsets, axis=0) + np.asarray(SHOW_TO_INSERT_DRIFT)
        return replace(held, shape=shape, offset=(float(seen[0]), across, float(seen[2])))

    def _state(self, set_down: str | None = None) -> MotionState:
        """What the motion planner is told: the blobs on the table where the world has seen
        them, the held piece and the finger opening. ``set_down``: the held blob drawn where
        it was picked, the hand empty and open, so putting it down is planned as a grasp of
        that twin (the held piece ends where the twin is; the planner would see them
        collide)."""
        pieces = []
        for k, t in self._blobs.items():
            if k == self._held_blob and k != set_down:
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
            held=None if set_down else self._held,
            gripper_opening=st.GRIPPER_OPEN[0] if set_down else self.sim.gripper_opening(),
        )

    def _move(self, arm: Arm, target: Target, state: MotionState | None = None) -> Motion:
        t0 = time.perf_counter()
        try:
            motion = self.motion.plan_motion(state or self._state(), arm, target)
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

    def _relocate(self, blob: str) -> bool:
        """After a miss, a slip or a drop: find the blob again (it may have been knocked or
        dropped), so the next pick aims where it lies now. Both arms first go back to
        neutral: the picker over the table and the presented ball hide pieces from the camera
        (a piece dropped at the cavity lands under the ball). The executive's belief is told
        only of a drop (``Outcome.dropped``: both arms neutral). True if the camera found it."""
        self._arms_to_neutral()
        view = self._look()
        seen = assign(view.blobs, dict(self._blobs)).get(blob) or unclaimed(
            view.blobs, self._blobs, blob
        )
        if seen is None:
            return False
        self._blobs[blob].restart(seen)
        return True

    def _arms_to_neutral(self) -> None:
        """The picker to neutral, then the catcher if it presents a cavity (the picker works
        over the presented ball)."""
        self._move(Arm.PICKER, Target.neutral())
        if self._catcher_away():
            self._move(Arm.CATCHER, Target.neutral())

    def _catcher_away(self) -> bool:
        q = self.sim.arm_positions(st.CATCHER)
        return float(np.max(np.abs(q - np.asarray(st.NEUTRAL_CATCHER)))) > 1e-2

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


def _similarity(v: float) -> float:
    return float(min(1.0, max(MIN_SIMILARITY * 10, round(v, DECIMALS))))


def _joints(q: np.ndarray) -> tuple[float, float, float, float, float, float, float]:
    return tuple(float(v) for v in q)  # type: ignore[return-value]
