"""Shared by the harness tests: killing a run of ``tamp compare`` or ``tamp evaluate`` with
SIGKILL once its run log holds some records, and resuming it, to test that ``--resume``
loses nothing."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import psutil
import pytest

KillAfter = Callable[[Sequence[str], Path, int, float], str]
Resume = Callable[[Sequence[str], Path, str, float], tuple[str, list[str]]]


def _kill_after(cmd: Sequence[str], log: Path, lines: int, within_s: float) -> str:
    """Run ``cmd`` until ``log`` has ``lines`` lines, then SIGKILL it and the processes it
    started (orphaned by the kill, they would go on); the log's text at that moment."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + within_s
    family: list[psutil.Process] = []
    while time.monotonic() < deadline:
        with contextlib.suppress(psutil.Error):
            family = psutil.Process(proc.pid).children(recursive=True)
        if log.exists() and log.read_text().count("\n") >= lines:
            break
        time.sleep(0.02)
    else:
        proc.kill()
        pytest.fail(f"{' '.join(cmd[2:4])} did not record {lines} runs in {within_s:.0f} s")
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    for p in family:
        with contextlib.suppress(psutil.Error):
            p.kill()
    return log.read_text()


@pytest.fixture
def kill_after() -> KillAfter:
    """``kill_after(cmd, log, lines, within_s)``: see ``_kill_after``."""
    return _kill_after


def _resume(cmd: Sequence[str], log: Path, before: str, timeout_s: float) -> tuple[str, list[str]]:
    """Run ``cmd --resume`` after a kill that left ``log`` as ``before``: it succeeds,
    touches no record finished before and duplicates none; its stdout and the run ids."""
    resumed = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=timeout_s)
    assert resumed.returncode == 0, resumed.stderr
    after = log.read_text()
    complete = [line for line in before.splitlines(keepends=True) if line.endswith("\n")]
    assert after.startswith("".join(complete))  # nothing finished before was touched
    ids = [json.loads(line)["run_id"] for line in after.splitlines()]
    assert len(ids) == len(set(ids))
    return resumed.stdout, ids


@pytest.fixture
def resume() -> Resume:
    """``resume(cmd, log, before, timeout_s) -> (stdout, run ids)``: see ``_resume``."""
    return _resume
