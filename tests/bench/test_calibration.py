"""``tamp calibrate`` on the abstract world: it measures the noise the world has; the
committed calibration report (bench/results/calibration.json) against a rerun of a part."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from tamp.bench.calibration import heldout_verdicts
from tamp.bench.reliability import Verdict, targets
from tamp.cli.main import main
from tamp.domain import noise_model as nm

RESULTS = Path(__file__).resolve().parents[2] / "bench" / "results"


def test_calibrate_abstract_recovers_the_worlds_noise(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    out = tmp_path / "m.json"
    args = ["calibrate", "--world", "abstract", "--scenes", "30", "--looks", "6",
            "--trials", "50", "--no-progress", "-o", str(out)]  # fmt: skip
    assert main(args) == 0
    model = nm.load(out)
    assert model.table.random == pytest.approx(0.005, rel=0.1) and model.table.floor == 0.0
    assert model.show.random == pytest.approx(5.0, rel=0.15) and model.show.floor == 0.0
    assert model.fit.sigma == pytest.approx(0.05, rel=0.3)
    assert model.made_by.world == "abstract" and "--scenes 30" in model.made_by.command
    first = out.read_bytes()
    assert main(args) == 0
    assert out.read_bytes() == first  # same options, same bytes


def test_calibrate_refuses_a_profile_for_the_abstract_world(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    out = tmp_path / "m.json"
    assert main(["calibrate", "--world", "abstract", "--profile", "hard", "-o", str(out)]) == 2
    assert "--profile" in capsys.readouterr().err and not out.exists()


def _committed() -> dict[str, Any]:
    return json.loads((RESULTS / "calibration.json").read_text())


def assert_prefix_of_committed(target: str, scenes: int) -> None:
    """The first ``scenes`` held-out scenes of ``target``, measured afresh, give the first
    predictions and outcomes of the committed calibration.json, for both beliefs."""
    committed = _committed()
    opts = committed["options"]
    fresh = heldout_verdicts(target, scenes, opts["looks"], opts["seed"])
    for belief, v in fresh.items():
        saved = committed["targets"][target][belief]
        for what in ("match", "insertion"):
            cases = getattr(v, what)
            n = len(cases.predicted)
            assert n > 0, (target, belief, what)
            assert saved[what]["predicted"][:n] == pytest.approx(cases.predicted, abs=1e-9)
            assert tuple(saved[what]["observed"][:n]) == cases.observed, (target, belief, what)


def test_the_committed_report_reruns_its_first_abstract_scenes() -> None:
    assert_prefix_of_committed("abstract", 4)


@pytest.mark.slow
@pytest.mark.parametrize("target", ["drake-default", "drake-hard"])
def test_the_committed_report_reruns_its_first_rendered_scenes(
    target: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from tamp.sim.models import offline_environment

    for k, v in offline_environment(tmp_path / "drake-cache").items():
        monkeypatch.setenv(k, v)
    assert_prefix_of_committed(target, 2)


def test_the_committed_report_meets_the_issue_targets_calibrated_on_the_default_sensor() -> None:
    """The bars the calibrated belief meets on the default sensor profile (the report says
    which it misses on the hard one, and why)."""
    v = Verdict.from_json(_committed()["targets"]["drake-default"]["calibrated"])
    met = targets(v)
    assert met["a"] and met["b"] and met["c2"], met
