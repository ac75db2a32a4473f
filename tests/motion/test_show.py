"""A whole grasp-and-insert cycle plans, and ``show_motion`` serves it on localhost and
writes a self-contained HTML file with its animation (the held piece riding in the
gripper)."""

from __future__ import annotations

import os
import socket
import urllib.request
from pathlib import Path
from typing import Any

import pytest

from tamp.motion.cycle import grasp_and_insert
from tamp.motion.show import show_motion
from tamp.sim.models import offline_environment


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return int(s.getsockname()[1])


def test_show_motion_writes_an_animation(
    planner: Any, tmp_path: Path, drake_offline: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    for k, v in offline_environment(drake_offline, allow="meshcat").items():
        monkeypatch.setenv(k, v)
    state = planner.initial_state()
    cycle = grasp_and_insert(planner, state, "cross")
    assert [m.target.kind.value for m in cycle.motions][:3] == ["pre_grasp", "grasp", "lift"]
    assert cycle.final.held is None and all(p.label != "cross" for p in cycle.final.pieces)
    port = free_port()
    html = tmp_path / "motion.html"
    shown = show_motion(cycle.motions, state, port=port, html=html)
    assert shown.url == f"http://localhost:{port}"
    assert shown.duration == pytest.approx(cycle.duration)
    page = urllib.request.urlopen(shown.url, timeout=10).read().decode()
    assert "meshcat" in page.lower()
    text = html.read_text()
    assert "set_animation" in text and len(text) > 100_000
    assert os.environ["DRAKE_ALLOW_NETWORK"] == "meshcat"
