"""Execute one isolated planning run wherever it lands: ``execute(Task) -> dict``.

The isolation is ``runner.solve``'s (a forked child leading its own process group,
killed with its group at timeout + grace), except inside a daemonic process such as a
Dask worker, which may not fork that child: there each run is a fresh
``python -m tamp.planners.isolation`` in a new session (the task as JSON on stdin, the
``PlanResult`` as JSON on stdout), killed with every descendant should it outlive
its backstop. Each run gets a working directory of its own (Fast Downward writes
``output.sas`` into its cwd).

This module imports no planner at import time, so a Dask worker unpickles a ``Task``
without loading Unified Planning; the child process does that.
"""

from __future__ import annotations

import contextlib
import json
import multiprocessing as mp
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, Literal

import psutil

from tamp.planners.results import PlanResult, Status

Isolation = Literal["auto", "fork", "subprocess"]

# Seconds beyond the run's timeout before a worker subprocess itself is killed: the
# runner's own grace (5 s) plus interpreter start-up, imports and validation.
BACKSTOP_S = 60.0


@dataclass(frozen=True)
class Task:
    """One run as plain data: what travels to a pool or Dask worker."""

    instance: str  # the instance as JSON text
    planner: str
    encoding: str
    timeout: float
    memory_mb: int | None
    cost_blind: bool
    isolation: Isolation = "auto"

    def to_json(self) -> str:
        return json.dumps(self.__dict__)

    @staticmethod
    def from_json(text: str) -> Task:
        return Task(**json.loads(text))


def execute(task: Task) -> dict[str, Any]:
    """Run ``task``; returns {"result": PlanResult JSON, "isolation": the one used, "host"}.

    Never raises: a failure of the machinery itself is a crash result with the error.
    """
    isolation = task.isolation
    if isolation == "auto":
        isolation = "subprocess" if mp.current_process().daemon else "fork"
    start = time.perf_counter()
    try:
        with tempfile.TemporaryDirectory(prefix="tamp-run-") as cwd:
            if isolation == "fork":
                with contextlib.chdir(cwd), _reap_on_interrupt():
                    result = solve_here(task)
            else:
                result = solve_in_subprocess(task, cwd)
    except Exception as e:
        wall = time.perf_counter() - start
        result = failed(task, Status.CRASH, wall, f"{type(e).__name__}: {e}")
    return {"result": result.to_json(), "isolation": isolation, "host": socket.gethostname()}


@contextlib.contextmanager
def _reap_on_interrupt() -> Iterator[None]:
    """On Ctrl-C, kill the planner child ``runner.solve`` forked (it leads its own session,
    so the terminal's SIGINT never reaches it) before the interrupt goes on."""
    try:
        yield
    except KeyboardInterrupt:
        for child in psutil.Process().children():
            kill_tree(child.pid)
        raise


def solve_here(task: Task) -> PlanResult:
    """``runner.solve`` in this process (it forks the isolated child)."""
    from tamp.domain.instance import loads
    from tamp.planners.runner import solve

    return solve(loads(task.instance), task.planner, task.encoding, task.timeout, task.memory_mb)


def solve_in_subprocess(task: Task, cwd: str | None = None) -> PlanResult:
    """Run ``task`` as ``python -m tamp.planners.isolation`` in a session of its own."""
    start = time.perf_counter()
    proc = subprocess.Popen(
        [sys.executable, "-m", "tamp.planners.isolation"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        cwd=cwd,
    )
    try:
        out, err = proc.communicate(task.to_json(), timeout=task.timeout + BACKSTOP_S)
    except subprocess.TimeoutExpired:
        kill_tree(proc.pid)
        proc.communicate()
        wall = time.perf_counter() - start
        return failed(task, Status.TIMEOUT, wall, "worker process killed at its backstop")
    finally:
        kill_tree(proc.pid)
    try:
        return result_from_json(json.loads(out))
    except (ValueError, KeyError, TypeError):
        wall = time.perf_counter() - start
        tail = " | ".join(err.strip().splitlines()[-3:]) if err else ""
        why = f"worker process exited {proc.returncode} without a result: {tail}"
        return failed(task, Status.CRASH, wall, why)


def kill_tree(pid: int) -> None:
    """SIGKILL ``pid``, every descendant (whatever session it leads) and its group."""
    try:
        root = psutil.Process(pid)
        victims = [*root.children(recursive=True), root]
    except psutil.Error:
        victims = []
    for p in victims:
        with contextlib.suppress(psutil.Error):
            p.kill()
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pid, signal.SIGKILL)


def result_from_json(d: dict[str, Any]) -> PlanResult:
    return PlanResult(
        status=Status(d["status"]),
        planner=d["planner"],
        encoding=d["encoding"],
        plan=tuple(d["plan"]),
        encoded_plan=tuple(d["encoded_plan"]),
        cost=d["cost"],
        wall_time_s=d["wall_time_s"],
        engine_time_s=d["engine_time_s"],
        engine_status=d["engine_status"],
        cost_blind=d["cost_blind"],
        message=d.get("message", ""),
    )


def failed(task: Task, status: Status, wall: float, message: str) -> PlanResult:
    """The result of a run that never got the planner's answer."""
    return PlanResult(
        status=status,
        planner=task.planner,
        encoding=task.encoding,
        plan=(),
        encoded_plan=(),
        cost=None,
        wall_time_s=wall,
        engine_time_s=None,
        engine_status="KILLED" if status is Status.TIMEOUT else "WORKER_ERROR",
        cost_blind=task.cost_blind,
        message=message[-2000:],
    )


def main() -> int:
    # Keep stdout for the one JSON answer; whatever an engine prints goes to stderr.
    answer = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    result = solve_here(Task.from_json(sys.stdin.read()))
    answer.write(json.dumps(result.to_json()))
    answer.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
