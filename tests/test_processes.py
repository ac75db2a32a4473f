"""tamp.processes on real processes: a kill tree takes every descendant, SIGTERM becomes an
exception in the block that asks for it, and a guarded group dies when its caller's pipe
closes."""

from __future__ import annotations

import os
import signal
import subprocess
import time

import psutil
import pytest

from tamp.processes import Terminated, guard_group, kill_tree, sigterm_raises, watch_pipe

# a shell that starts a sleeping child in a session of its own, then sleeps itself
TREE = "setsid sleep 60 & sleep 60"


def _gone(pids: list[int], within: float = 10) -> bool:
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        alive = [p for p in pids if psutil.pid_exists(p) and _running(p)]
        if not alive:
            return True
        time.sleep(0.1)
    return False


def _running(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.Error:
        return False


def _tree(proc: subprocess.Popen[bytes], least: int) -> list[int]:
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        pids = [proc.pid, *(c.pid for c in psutil.Process(proc.pid).children(recursive=True))]
        if len(pids) >= least:
            return pids
        time.sleep(0.05)
    raise AssertionError("the tree never started")


def test_kill_tree_takes_descendants_in_other_sessions() -> None:
    proc = subprocess.Popen(["sh", "-c", TREE])
    pids = _tree(proc, 3)
    kill_tree(proc.pid)
    proc.wait(timeout=10)
    assert _gone(pids)


def test_sigterm_raises_terminated_inside_the_block_only() -> None:
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(Terminated), sigterm_raises():
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)  # the signal interrupts this
    assert signal.getsignal(signal.SIGTERM) == before


def test_a_guarded_group_dies_when_the_callers_pipe_closes() -> None:
    read_fd, write_fd = watch_pipe()
    pid = os.fork()
    if pid == 0:  # the child: lead a group, guard it, start a tree, wait
        try:
            os.setsid()
            guard_group(read_fd, write_fd)
            subprocess.Popen(["sh", "-c", TREE])
            time.sleep(60)
        finally:
            os._exit(0)
    os.close(read_fd)
    try:
        deadline = time.monotonic() + 10
        pids: list[int] = []
        while time.monotonic() < deadline and len(pids) < 4:  # watchdog, sh, 2 sleeps
            pids = [c.pid for c in psutil.Process(pid).children(recursive=True)]
            time.sleep(0.05)
        assert len(pids) >= 3, pids
        os.close(write_fd)  # as when the caller dies
        assert _gone([pid, *pids])
    finally:
        os.waitpid(pid, 0)
        kill_tree(pid)
