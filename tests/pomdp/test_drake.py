"""The online policy in the Drake world: ``tamp run --planner pomcp --world drake``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tamp.cli import main

ONE_PIECE_SEED = 7  # the hexagon, the widest cavity clearance (tests/worlds/test_drake.py)


def test_tamp_run_pomcp_in_the_drake_world_inserts_the_piece(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "log.json"
    argv = ["run", "--planner", "pomcp", "--world", "drake", "--pieces", "1"]
    argv += ["--seed", str(ONE_PIECE_SEED), "--simulations", "100", "--log", str(log)]
    assert main(argv) == 0
    assert "success" in capsys.readouterr().out
    logged = json.loads(log.read_text())
    assert logged["summary"]["success"] and logged["summary"]["encoding"] == "pomdp"
    plans = [e for e in logged["events"] if e["kind"] == "plan"]
    assert plans and {(e["planner"], e["encoding"]) for e in plans} == {("pomcp", "pomdp")}
    macros = [e["message"].partition(":")[0] for e in plans]
    assert macros[0].startswith("look until") and macros[-1].startswith("insert")
