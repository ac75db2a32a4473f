"""``tamp run/evaluate --planner pomcp``: the budget options, bad budgets, Ctrl-C."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from tamp.cli.main import main

TAMP = [sys.executable, "-m", "tamp"]


@pytest.mark.parametrize(
    "option",
    [
        ["--simulations", "0"],
        ["--simulations", "-5"],
        ["--simulations", "nan"],
        ["--simulations", "10000000"],
        ["--simulations", "1e3"],
        ["--decision-seconds", "nan"],
        ["--decision-seconds", "0"],
        ["--decision-seconds", "-1"],
        ["--decision-seconds", "1e9"],
        ["--decision-seconds", "inf"],
    ],
)
@pytest.mark.parametrize("command", ["run", "evaluate"])
def test_a_bad_budget_is_exit_2_with_one_line(
    command: str, option: list[str], tmp_path: Path
) -> None:
    argv = [command, "--planner" if command == "run" else "--planners", "pomcp", *option]
    argv += ["--pieces", "2"] + (["-o", str(tmp_path / "out")] if command == "evaluate" else [])
    result = subprocess.run([*TAMP, *argv], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and option[0] in lines[0], lines
    assert not (tmp_path / "out").exists()


def test_both_budgets_at_once_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["run", "--planner", "pomcp", "--pieces", "1", "--simulations", "10"]
    assert main([*argv, "--decision-seconds", "1"]) == 2
    assert "not allowed with" in capsys.readouterr().err


def test_run_pomcp_logs_its_decisions(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    log = tmp_path / "log.json"
    argv = ["run", "--planner", "pomcp", "--pieces", "3", "--seed", "2", "--simulations", "50"]
    assert main([*argv, "--log", str(log), "--wrong-answer-rate", "0.2"]) == 0
    out = capsys.readouterr().out
    assert "(pomcp, pomdp)" in out and "50 simulations" in out
    events = json.loads(log.read_text())["events"]
    plans = [e for e in events if e["kind"] == "plan"]
    assert plans and all(e["planner"] == "pomcp" and e["actions"] for e in plans)


def test_evaluate_pomcp_runs_seeded_episodes(tmp_path: Path) -> None:
    out = tmp_path / "out"
    argv = ["evaluate", "--pieces", "2", "--episodes", "2", "--planners", "pomcp,fast-downward"]
    assert main([*argv, "--simulations", "40", "--no-progress", "-o", str(out)]) == 0
    rows = [json.loads(x) for x in (out / "episodes.jsonl").read_text().splitlines()]
    pomcp = [r for r in rows if r["spec"]["planner"] == "pomcp"]
    assert len(pomcp) == 2 and all(r["summary"]["success"] for r in pomcp)
    assert {r["spec"]["encoding"] for r in pomcp} == {"pomdp"}
    assert {r["spec"]["simulations"] for r in pomcp} == {40}


def test_an_interrupted_pomdp_episode_exits_130_and_leaves_no_process(tmp_path: Path) -> None:
    argv = ["run", "--planner", "pomcp", "--world", "abstract", "--pieces", "10"]
    argv += ["--simulations", "1000000", "--log", str(tmp_path / "log.json")]
    proc = subprocess.Popen(
        [*TAMP, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    try:
        time.sleep(6)  # the imports, the first look, then a decision of a million simulations
        assert proc.poll() is None, proc.communicate()
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1].endswith("interrupted")
    assert not (tmp_path / "log.json").exists()  # nothing half-written
    left = [p for p in psutil.process_iter(["pid"]) if _in_group(p, proc.pid)]
    assert not left, left


def _in_group(p: psutil.Process, pgid: int) -> bool:
    try:
        return os.getpgid(p.pid) == pgid
    except (ProcessLookupError, psutil.Error):
        return False
