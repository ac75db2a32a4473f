"""``tamp view`` serves Meshcat on localhost and stops on Ctrl-C; ``tamp render`` writes a PNG
showing the table and the coloured pieces (with ``--pose neutral`` the arms are out of view;
test_sim_render.py covers the default presentation pose, which shows both arms)."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import cv2
import numpy as np

from tamp.cli import main
from tamp.domain.shapes import COLOUR_RGB, get_shape
from tamp.sim.models import TABLE_RGBA, offline_environment
from tamp.sim.render import render_station
from tamp.sim.scenario import default_scenario
from tamp.sim.station import build_station


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return int(s.getsockname()[1])


def _default_sigint() -> None:
    # A background job of a non-interactive shell starts with SIGINT ignored and its
    # children inherit that (rightly: tamp keeps an inherited SIG_IGN), so the Ctrl-C below
    # would never arrive: give the child the default a terminal's foreground job has.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _ignores_sigint(pid: int) -> bool:
    with open(f"/proc/{pid}/status") as f:
        ignored = next(int(x.split()[1], 16) for x in f if x.startswith("SigIgn:"))
    return bool(ignored & (1 << (signal.SIGINT - 1)))


def test_view_serves_meshcat_on_localhost_until_ctrl_c(cache: Path) -> None:
    port = free_port()
    env = {**os.environ, **offline_environment(cache, allow="meshcat")}
    cmd = [sys.executable, "-m", "tamp", "view", "--port", str(port), "--duration", "60"]
    proc = subprocess.Popen(
        cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        preexec_fn=_default_sigint,
    )  # fmt: skip
    try:
        assert not _ignores_sigint(proc.pid), "the tamp child ignores SIGINT"
        assert proc.stdout is not None
        line = ""
        deadline = time.monotonic() + 60
        while "meshcat:" not in line and time.monotonic() < deadline:
            line = proc.stdout.readline()
            assert line or proc.poll() is None, "tamp view exited early"
        assert f"http://localhost:{port}" in line
        html = urllib.request.urlopen(f"http://localhost:{port}", timeout=10).read().decode()
        assert "meshcat" in html.lower()
        proc.send_signal(signal.SIGINT)  # Ctrl-C
        # Generous: on a loaded 2-core machine the scene may still be building.
        assert proc.wait(timeout=120) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def _near(rgb: np.ndarray, colour: tuple[float, ...], tol: int = 40) -> np.ndarray:
    target = np.array([round(255 * c) for c in colour[:3]])
    return np.all(np.abs(rgb.astype(int) - target) <= tol, axis=-1)


def test_render_shows_the_table_and_every_piece_colour(tmp_path: Path) -> None:
    out = tmp_path / "scene.png"
    assert main(["render", "-o", str(out)]) == 0
    bgr = cv2.imread(str(out))
    assert bgr is not None and bgr.shape == (480, 640, 3)
    rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    assert _near(rgb, TABLE_RGBA).mean() > 0.5  # the table fills most of the view
    counts = {c: int(_near(rgb, rgb_c, tol=60).sum()) for c, rgb_c in COLOUR_RGB.items()}
    pieces = {get_shape(p.shape).colour for p in default_scenario().pieces}
    # Over 100 pixels each: the ball (cavity up, at the insertion point) hides part of a
    # piece in the slot beside it.
    assert all(counts[c] > 100 for c in pieces), counts
    print(counts)


def test_camera_sees_every_piece_and_no_arm() -> None:
    station = build_station(default_scenario())
    images = render_station(station)
    assert images.rgb.shape == (480, 640, 3) and images.depth.shape == (480, 640)
    # Depth: the table top is about 1.07 m below the camera.
    assert 1.0 < float(np.median(images.depth[np.isfinite(images.depth)])) < 1.2
    plant = station.plant
    seen = {int(v) for v in np.unique(images.label)}
    arm_instances = {
        station.picker,
        station.picker_gripper,
        station.catcher,
        station.catcher_sphere,
    }
    arm_bodies = {int(b) for inst in arm_instances for b in plant.GetBodyIndices(inst)}
    assert seen.isdisjoint(arm_bodies)
    for label, instance in station.pieces.items():
        (body,) = plant.GetBodyIndices(instance)
        assert int(body) in seen, label
