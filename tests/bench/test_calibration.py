"""``tamp calibrate`` on the abstract world: it measures the noise the world has."""

from __future__ import annotations

from pathlib import Path

import pytest

from tamp.cli.main import main
from tamp.domain import noise_model as nm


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
