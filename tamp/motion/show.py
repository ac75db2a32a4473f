"""Show a station state, or motions played one after another, in Meshcat on localhost.

The station is built with free pieces (``tamp.sim.station``), both arms where the state has
them, then each motion is sampled at FPS frames a second into a Meshcat animation (press
play in the browser). The held piece follows the gripper: from the start when the state
holds one, and from the end of a GRASP motion on. ``html`` also writes a self-contained
HTML file of the animation (no server needed to watch it). Library code for ``tamp motion``
(the CLI owns the argument parsing).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tamp.arrays import vec
from tamp.domain.shapes import SHAPE_IDS
from tamp.errors import TampError
from tamp.io import write_atomic
from tamp.motion.model import held_pose_in_tcp
from tamp.motion.types import Arm, HeldPiece, Motion, MotionState, PoseKind
from tamp.processes import Terminated
from tamp.sim import station as st
from tamp.sim.scenario import CameraParams, MeshcatConfig, PiecePose, Scenario

FPS = 30.0


@dataclass(frozen=True)
class Shown:
    url: str
    html: Path | None
    duration: float
    """Seconds of animation."""
    meshcat: Any
    """The Meshcat serving it (the server stops when this is released)."""


PARKING = (1.45, -0.35)
"""Where the held piece starts in the scene before the first frame puts it in the hand."""


def show_motion(
    motions: Sequence[Motion],
    state: MotionState,
    scenario: Scenario | None = None,
    host: str = "localhost",
    port: int | None = None,
    html: Path | None = None,
    serve_s: float | None = 0.0,
    meshcat: Any = None,
) -> Shown:
    """Animate ``motions`` (in order, each from where the previous ended) from ``state``.

    With no motions it shows the state's pose. ``scenario`` gives the time step only (the
    pieces are the state's). ``serve_s`` waits that long after publishing, None until
    Ctrl-C (KeyboardInterrupt ends the wait, not the program); the server lives as long as
    the returned ``Shown.meshcat``. ``meshcat`` reuses a running Meshcat instead of starting
    one on ``host``:``port`` (None: the first free port from 7000)."""
    from pydrake.geometry import Meshcat, MeshcatParams

    scene = _scene(state, scenario or Scenario(), host, port)
    pieces = scene.pieces
    if meshcat is None:
        try:
            meshcat = Meshcat(MeshcatParams(host=host, port=port))
        except RuntimeError as e:
            raise TampError(f"cannot start Meshcat on {host}:{port}: {e}") from None
    station = st.build_station(scene, meshcat=meshcat)
    plant = station.plant
    context = station.diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    tcp = plant.GetFrameByName("gripper_tcp", station.picker_gripper)
    arms = {Arm.PICKER: station.picker, Arm.CATCHER: station.catcher}
    q = {Arm.PICKER: np.array(state.picker), Arm.CATCHER: np.array(state.catcher)}
    plant.SetPositions(plant_context, station.picker_gripper, vec([state.gripper_opening] * 2))
    shapes = {p.label: p.shape for p in pieces}

    def frame(t: float, holding: HeldPiece | None) -> None:
        for arm, instance in arms.items():
            plant.SetPositions(plant_context, instance, vec(q[arm]))
        if holding is not None and holding.label in station.pieces:
            body = plant.GetBodyByName(shapes[holding.label], station.pieces[holding.label])
            X_WP = tcp.CalcPoseInWorld(plant_context).multiply(held_pose_in_tcp(holding))
            plant.SetFreeBodyPose(plant_context, body, X_WP)
        context.SetTime(t)
        station.diagram.ForcedPublish(context)

    held = state.held
    meshcat.StartRecording(FPS, False)
    t0 = 0.0
    frame(t0, held)
    for motion in motions:
        if motion.target.kind is PoseKind.RETREAT:
            held = None  # released into the cavity: it stays where it was let go
        n = max(2, int(np.ceil(motion.duration * FPS)) + 1)
        for t in np.linspace(0.0, motion.duration, n):
            q[motion.arm] = np.array(motion.sample(float(t)))
            frame(t0 + float(t), held)
        t0 += motion.duration
        if motion.target.kind is PoseKind.GRASP and motion.grasp is not None:
            held = motion.grasp
    meshcat.StopRecording()
    meshcat.PublishRecording()
    if html is not None:
        write_atomic(html, meshcat.StaticHtml())
    url = str(meshcat.web_url())
    _serve(serve_s)
    return Shown(url, html, t0, meshcat)


def _scene(state: MotionState, base: Scenario, host: str, port: int | None) -> Scenario:
    """The state's pieces (the held one parked on the table: the first frame moves it into
    the gripper) on ``base``'s time step, no camera, shown on Meshcat."""
    pieces = [PiecePose(p.shape, p.x, p.y, p.yaw_deg, p.label) for p in state.pieces if p.shape]
    if state.held is not None and state.held.shape in SHAPE_IDS:
        pieces.append(PiecePose(state.held.shape, *PARKING, 0.0, state.held.label))
    return Scenario(
        time_step=base.time_step,
        pieces=tuple(pieces),
        camera=CameraParams(enabled=False),
        visualise=True,
        meshcat=MeshcatConfig(host, port),
    )


def _serve(serve_s: float | None) -> None:
    """Keep the server up ``serve_s`` seconds (None: for ever); Ctrl-C ends only the wait.

    Only the wait: a Ctrl-C before it (while the motions are drawn or the file written) is the
    command's interrupt, and SIGTERM is never a normal stop."""
    try:
        if serve_s is None:
            while True:
                time.sleep(1.0)
        elif serve_s > 0:
            time.sleep(serve_s)
    except Terminated:
        raise
    except KeyboardInterrupt:
        pass
