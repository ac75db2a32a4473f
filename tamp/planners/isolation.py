"""Execute one isolated planning run wherever it lands: ``execute(Task) -> dict``.

The isolation is ``runner.solve``'s (a forked child leading its own process group,
killed with its group at timeout + grace), except inside a daemonic process such as a
Dask worker, which may not fork that child: there each run is a fresh
``python -m tamp.planners.isolation`` in a new session (the task as JSON on stdin, the
``PlanResult`` as JSON on stdout), killed with every descendant should it outlive
its backstop. Each run works in a directory of its own, the runner child's (Fast Downward writes
``output.sas`` into its cwd).

Every exit path kills the whole tree: the runner kills its child's group in a
``finally`` (normal end, timeout, exception, Ctrl-C, and SIGTERM, which ``sigterm_raises``
turns into an exception); a child dies with its parent (``die_with_parent``:
``PR_SET_PDEATHSIG``), and ``guard_group`` forks a watchdog that kills the child's whole
process group (the engines' own subprocesses included) and removes its working directory
the moment the caller's end of a pipe closes, however the caller died. Pool workers and
worker subprocesses die with their parents too, so killing ``tamp compare`` with SIGKILL
leaves nothing behind.

This module imports no planner at import time, so a Dask worker unpickles a ``Task``
without loading Unified Planning; the child process does that.
"""

from __future__ import annotations

import contextlib
import ctypes
import json
import multiprocessing as mp
import os
import resource
import shutil
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any, Literal

import psutil

from tamp.planners.results import PlanResult, Status

Isolation = Literal["auto", "fork", "subprocess"]

# Seconds beyond the run's timeout before a worker subprocess itself is killed: the
# runner's own grace (5 s) plus interpreter start-up, imports and validation.
BACKSTOP_S = 60.0
# The environment variable naming the pid a worker subprocess must die with.
PARENT_ENV = "TAMP_PARENT_PID"
_PR_SET_PDEATHSIG = 1
_PR_SET_CHILD_SUBREAPER = 36


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so every ``finally`` on the way out kills its children."""


def die_with_parent(parent: int | None = None) -> None:
    """Have the kernel SIGKILL this process when its parent dies (Linux; a no-op elsewhere).

    ``parent``: the pid expected as parent; if it is already gone (the race between
    fork and this call), exit at once.
    """
    with contextlib.suppress(OSError, AttributeError):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if parent is not None and os.getppid() != parent:
        os._exit(1)


def watch_pipe() -> tuple[int, int]:
    """A pipe for ``guard_group``: the caller keeps the write end; the child reads."""
    return os.pipe()


def guard_group(read_fd: int, write_fd: int, workdir: str | None = None) -> None:
    """In a freshly forked child that leads its own group, fork a watchdog that SIGKILLs
    this child's whole tree and group (and removes ``workdir``) once ``read_fd`` reaches
    end of file, i.e. once every copy of the caller's ``write_fd`` is closed: at the end of
    the run, or when the caller dies however it dies.

    The child becomes a subreaper, so the engines' subprocesses (UP starts them in
    sessions of their own) stay in its tree even if their own parents die first.
    """
    os.close(write_fd)
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0)
    child = os.getpid()
    group = os.getpgrp()
    if os.fork() == 0:  # the watchdog
        try:
            os.setpgid(0, 0)  # out of the group it will kill
            top = resource.getrlimit(resource.RLIMIT_NOFILE)[0]
            os.closerange(3, read_fd)
            os.closerange(read_fd + 1, top if 0 < top < 65536 else 65536)
            while True:
                try:
                    if not os.read(read_fd, 64):
                        break
                except InterruptedError:
                    continue
            kill_tree(child)
            with contextlib.suppress(OSError):
                os.killpg(group, signal.SIGKILL)
            if workdir:
                shutil.rmtree(workdir, ignore_errors=True)
        finally:
            os._exit(0)
    os.close(read_fd)


@contextlib.contextmanager
def sigterm_raises() -> Iterator[None]:
    """Within the block, SIGTERM raises ``Terminated`` (in the main thread)."""
    try:
        previous: Callable[..., Any] | int | None = signal.signal(signal.SIGTERM, _raise_terminated)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _raise_terminated(signum: int, frame: object) -> None:
    raise Terminated()


def kill_descendants() -> None:
    """SIGKILL every process this one started, their children included (the CLI's last
    word on every exit path: planner children, pool workers, the resource tracker)."""
    with contextlib.suppress(psutil.Error):
        for child in psutil.Process().children(recursive=True):
            with contextlib.suppress(psutil.Error):
                child.kill()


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
            with _reap_on_interrupt():
                result = solve_here(task)
        else:
            result = solve_in_subprocess(task)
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
    env = {**os.environ, PARENT_ENV: str(os.getpid())}
    proc = subprocess.Popen(
        [sys.executable, "-m", "tamp.planners.isolation"],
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


def kill_tree(pid: int) -> None:
    """SIGKILL ``pid``, every descendant (whatever session it leads) and its group."""
    try:
        root = psutil.Process(pid)
        me = os.getpid()  # a watchdog inside the tree kills itself last, by exiting
        victims = [root, *(p for p in root.children(recursive=True) if p.pid != me)]
    except psutil.Error:
        victims = []
    for p in victims:  # the root first: it can start nothing new while the rest go
        with contextlib.suppress(psutil.Error):
            p.kill()
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pid, signal.SIGKILL)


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


if __name__ == "__main__":
    raise SystemExit(main())
