"""Execute one isolated planning run wherever it lands: ``execute(Task) -> dict``.

The isolation is ``runner.solve``'s (a forked child leading its own process group,
killed with its group at timeout + grace), except inside a daemonic process such as a
Dask worker, which may not fork that child: there each run is a fresh Python worker
process running ``tamp.planners.isolation.main`` in a new session (the task as JSON on
stdin, the ``PlanResult`` as JSON on stdout), killed with every descendant should it
outlive its backstop. Each run works in a directory of its own, the runner child's (Fast
Downward writes ``output.sas`` into its cwd).

The process primitives (groups, watchdogs, kill trees) are ``tamp.processes``'; pool
workers and worker subprocesses die with their parents too, so killing ``tamp compare``
with SIGKILL leaves nothing behind.

This module imports no planner at import time, so a Dask worker unpickles a ``Task``
without loading Unified Planning; the child process does that.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import socket
import subprocess
import sys
import time
from dataclasses import dataclass
from typing import Any, Literal

from tamp.planners.results import PlanResult, Status
from tamp.processes import die_with_parent, kill_tree, reap_on_interrupt

Isolation = Literal["auto", "fork", "subprocess"]

# Seconds beyond the run's timeout before a worker subprocess itself is killed: the
# runner's own grace (5 s) plus interpreter start-up, imports and validation.
BACKSTOP_S = 60.0
# The environment variable naming the pid a worker subprocess must die with.
PARENT_ENV = "TAMP_PARENT_PID"
# The worker process's program: not a command of its own (the CLI's are in tamp.cli).
WORKER = "import tamp.planners.isolation as m; raise SystemExit(m.main())"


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
        # No directory of its own here: the runner's child works in one the watchdog
        # removes even when this process is killed.
        if isolation == "fork":
            with reap_on_interrupt():
                result = solve_here(task)
        else:
            result = solve_in_subprocess(task)
    except Exception as e:
        wall = time.perf_counter() - start
        result = failed(task, Status.CRASH, wall, f"{type(e).__name__}: {e}")
    return {"result": result.to_json(), "isolation": isolation, "host": socket.gethostname()}


def solve_here(task: Task) -> PlanResult:
    """``runner.solve`` in this process (it forks the isolated child)."""
    from tamp.domain.instance import loads
    from tamp.planners.runner import solve

    return solve(loads(task.instance), task.planner, task.encoding, task.timeout, task.memory_mb)


def solve_in_subprocess(task: Task, cwd: str | None = None) -> PlanResult:
    """Run ``task`` in a worker process (``main`` below) in a session of its own."""
    start = time.perf_counter()
    env = {**os.environ, PARENT_ENV: str(os.getpid())}
    proc = subprocess.Popen(
        [sys.executable, "-c", WORKER],
        env=env,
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
        return PlanResult.from_json(json.loads(out))
    except (ValueError, KeyError, TypeError):
        wall = time.perf_counter() - start
        tail = " | ".join(err.strip().splitlines()[-3:]) if err else ""
        why = f"worker process exited {proc.returncode} without a result: {tail}"
        return failed(task, Status.CRASH, wall, why)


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
    """The worker process: one ``Task`` as JSON on stdin, its ``PlanResult`` on stdout."""
    if PARENT_ENV in os.environ:
        die_with_parent(int(os.environ[PARENT_ENV]))
    # Keep stdout for the one JSON answer; whatever an engine prints goes to stderr.
    answer = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    result = solve_here(Task.from_json(sys.stdin.read()))
    answer.write(json.dumps(result.to_json()))
    answer.close()
    return 0
