"""Meshcat: the live viewer on localhost and the self-contained HTML replay of a run.

This is Drake's own Meshcat server (``pydrake.geometry.Meshcat``), which also writes the
replay: ``MeshcatVisualizer`` records a frame every ``publish_period`` of simulated time,
``PublishRecording`` turns the frames into one animation and ``Meshcat.StaticHtml`` writes
the whole scene, meshcat.js and the animation into one HTML file that plays with no server.

Drake 1.51's static page mentions five http(s) addresses, none needed offline: the XHTML
namespace of a ``createElementNS`` call (replaced by the equivalent ``createElement``), the
WebXR controller-profile CDN that three.js would fetch only in a VR session, the WebXR
button's help link, and two links in comments and console messages. ``self_contained``
removes all of them, so the file names no remote address at all; ``external_urls`` is the
check (tests/sim/test_replay.py). ``save`` also drops the animation's keyframes that change
nothing (``tamp.sim.animation``): a ten-piece replay shrinks from 27 MB to about 8 MB.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydrake.geometry import (
    Meshcat,
    MeshcatParams,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Role,
    SceneGraph,
)
from pydrake.systems.framework import DiagramBuilder

from tamp.errors import TampError
from tamp.io import write_atomic
from tamp.sim.animation import compact_page

PUBLISH_PERIOD = 1.0 / 30.0
"""s of simulated time between two published (and recorded) frames."""
REPLAY_CAMERA_EYE = (-0.2, -1.4, 2.2)
REPLAY_CAMERA_TARGET = (1.0, 0.15, 0.9)
"""The replay opens looking from the picker's left, above the table, at both arms."""

_URL = re.compile(r"https?://[^\s\"'`<>)\\]*")
_XHTML_NS = 'document.createElementNS("http://www.w3.org/1999/xhtml",'


def start_meshcat(host: str = "localhost", port: int | None = None) -> Meshcat:
    """Drake's Meshcat server on ``host`` (localhost by default), port ``port`` or the
    first free one from 7000."""
    try:
        return Meshcat(MeshcatParams(host=host, port=port))
    except RuntimeError as e:
        raise TampError(f"cannot start Meshcat on {host}:{port}: {e}") from None


def external_urls(html: str) -> list[str]:
    """Every http(s) address in ``html``."""
    return _URL.findall(html)


def self_contained(html: str) -> str:
    """``html`` without any http(s) address (module docstring)."""
    html = html.replace(_XHTML_NS, "document.createElement(")
    return _URL.sub("", html)


@dataclass(frozen=True)
class ReplayFile:
    path: Path
    size: int
    """Bytes."""


class Recorder:
    """A MeshcatVisualizer of the illustration geometry, recording while ``recording``."""

    def __init__(
        self,
        builder: DiagramBuilder,
        scene_graph: SceneGraph,
        meshcat: Meshcat,
        publish_period: float = PUBLISH_PERIOD,
    ) -> None:
        self.meshcat = meshcat
        params = MeshcatVisualizerParams(role=Role.kIllustration, publish_period=publish_period)
        self.visualizer = MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, params)
        self.recording = False

    def start(self, live: bool = True) -> None:
        """Record every published frame; ``live`` also sends them to open browsers."""
        self.visualizer.StartRecording(set_transforms_while_recording=live)
        self.recording = True

    def stop(self) -> None:
        if self.recording:
            self.visualizer.StopRecording()
            self.visualizer.PublishRecording()
            self.recording = False

    def save(self, path: Path) -> ReplayFile:
        """Stop recording (if on) and write the self-contained replay HTML to ``path``."""
        self.stop()
        eye: Any = np.array(REPLAY_CAMERA_EYE)
        target: Any = np.array(REPLAY_CAMERA_TARGET)
        self.meshcat.SetCameraPose(eye, target)
        html = compact_page(self_contained(self.meshcat.StaticHtml()))
        write_atomic(path, html)  # a large page: never left half-written
        return ReplayFile(path, len(html.encode()))
