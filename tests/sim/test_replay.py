"""The Meshcat replay of a simulated run: one self-contained HTML file (no remote address)
holding the animation; headless Chromium opens it from a file:// URL and finds both arms
in Meshcat's scene."""

from __future__ import annotations

import base64
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tamp.sim import station as st
from tamp.sim.browser import chromium, dump_dom, scene_tree, screenshot
from tamp.sim.physics_benchmark import joint_move
from tamp.sim.recording import external_urls, self_contained, start_meshcat
from tamp.sim.scenario import CameraParams, default_scenario
from tamp.sim.simulation import SimStation

ARMS = ("picker", "catcher")


@pytest.fixture(scope="module")
def replay(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Both arms move in turn for 1 s each, recorded."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("DRAKE_ALLOW_NETWORK", "meshcat")
        meshcat = start_meshcat()
    scenario = replace(default_scenario(), camera=CameraParams(enabled=False))
    with SimStation(scenario, meshcat=meshcat) as sim:
        path = tmp_path_factory.mktemp("replay") / "run.html"
        with sim.recording(path, live=False):
            for arm in (st.PICKER, st.CATCHER):
                q0 = sim.arm_positions(arm)
                sim.follow(arm, joint_move(q0, q0 + np.array([0.5, 0.3, 0, -0.3, 0, 0, 0]), 1.0))
    assert meshcat.web_url().startswith("http://localhost:")
    return path


def _commands(html: str) -> bytes:
    """The decoded Meshcat commands the page embeds (base64 data URLs)."""
    blobs = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    return b"".join(base64.b64decode(b) for b in blobs)


def test_the_replay_is_self_contained_and_holds_the_animation(replay: Path) -> None:
    html = replay.read_text()
    assert external_urls(html) == []
    assert "<script" in html and "MeshCat" in html  # meshcat.js is inlined
    commands = _commands(html)
    assert b"set_animation" in commands
    for arm in ARMS:
        assert f"/drake/visualizer/{arm}/wam_link7".encode() in commands
    # Compacted (tamp.sim.animation): what stands still keeps two keys, what moved keeps more.
    (animation,) = (c for c in _decoded(html) if c.get("type") == "set_animation")
    keys = {
        a["path"]: max(len(t["keys"]) for t in a["clip"]["tracks"]) for a in animation["animations"]
    }
    assert keys["/drake/visualizer/table/table"] == 2
    assert keys["/drake/visualizer/picker/wam_link7"] > 20


def _decoded(html: str) -> list[dict[str, object]]:
    import msgpack

    blobs = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    return [msgpack.unpackb(base64.b64decode(b), strict_map_key=False) for b in blobs]


def test_self_contained_strips_every_address() -> None:
    page = (
        'x=document.createElementNS("http://www.w3.org/1999/xhtml",A);'
        'this.path="https://cdn.jsdelivr.net/npm/@webxr-input-profiles/assets@1.0/dist/profiles";'
        "// See https://beej.us/blog/data/javascript-gamepad/ for a tutorial."
    )
    out = self_contained(page)
    assert external_urls(out) == []
    assert "document.createElement(A)" in out and 'this.path=""' in out


@pytest.mark.skipif(
    chromium() is None, reason="chromium is not installed (apt-get install chromium)"
)
def test_chromium_finds_both_arms_in_the_scene(replay: Path, tmp_path: Path) -> None:
    tree = scene_tree(dump_dom(replay))
    for arm in ARMS:
        links = {f"Scene/drake/visualizer/{arm}/wam_link{i}" for i in range(1, 8)}
        assert links <= tree, sorted(links - tree)
    assert "Scene/drake/visualizer/picker_gripper" in tree
    assert "Scene/drake/visualizer/catcher_sphere" in tree
    assert any(p.endswith("Animations") for p in tree)
    png = screenshot(replay, tmp_path / "replay.png", size=(640, 400))
    import cv2

    image = cv2.imread(str(png))
    assert image.shape == (400, 640, 3)
    # The scene, not a blank page: the table, arms and bases make many distinct greys.
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 500
