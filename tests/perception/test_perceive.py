"""``run_perceive`` writes every stage of a table view and the observation as JSON."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import pytest

from tamp.errors import TampError
from tamp.perception.camera import KinectNoise
from tamp.perception.perceive import run_perceive
from tamp.sim.scenario import PiecePose, Scenario


def test_the_table_view_of_a_scenario_is_written(tmp_path: Path) -> None:
    scenario = Scenario(
        pieces=(
            PiecePose("star6", 0.70, 0.00, 12.0),
            PiecePose("trapezoid", 0.80, 0.20, 100.0),
        ),
        visualise=False,
    )
    report = run_perceive(scenario, tmp_path, frames=3, noise=KinectNoise(), seed=1)
    names = sorted(p.name for p in report.files)
    assert names == [
        "1-camera.png", "2-filtered.png", "3-depth.png", "4-masks.png", "5-markers.png",
        "6-contours.png", "7-templates.png", "observation.json",
    ]  # fmt: skip
    for p in report.files:
        if p.suffix == ".png":
            image = cv2.imread(str(p))
            assert image is not None and image.size > 0
    doc = json.loads((tmp_path / "observation.json").read_text())
    assert doc["view"] == "table" and doc["frames"] == 3
    assert sorted(b["best"] for b in doc["blobs"]) == ["star6", "trapezoid"]
    assert set(doc["timings_ms"]) == {"filter", "segment", "centroid", "match"}


def test_bad_requests_are_refused_before_rendering(tmp_path: Path) -> None:
    empty = Scenario(visualise=False)
    with pytest.raises(TampError, match="view"):
        run_perceive(empty, tmp_path, view="side")  # type: ignore[arg-type]
    with pytest.raises(TampError, match="no piece to show"):
        run_perceive(empty, tmp_path, view="show")
    with pytest.raises(TampError, match="cavity"):
        run_perceive(empty, tmp_path, view="cavity", cavity="circle")
