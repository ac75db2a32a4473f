"""Operating-system primitives for runs that must leave nothing behind: process groups,
watchdogs and kill trees (Linux; each degrades to a no-op elsewhere).

Every exit path kills the whole tree: a caller kills its child's group in a ``finally``
(normal end, timeout, exception, Ctrl-C, and SIGTERM, which ``sigterm_raises`` turns into
an exception); a child dies with its parent (``die_with_parent``: ``PR_SET_PDEATHSIG``),
and ``guard_group`` forks a watchdog that kills the child's whole process group and
removes its working directory the moment the caller's end of a pipe closes, however the
caller died.

This module knows nothing of planners or of the rest of ``tamp`` (an import-linter
contract in pyproject.toml keeps it so): the planners' task runner
(``tamp.planners.isolation``), the benchmarks' executors and the CLI build on it.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import resource
import shutil
import signal
from collections.abc import Callable, Iterator
from typing import Any

import psutil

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


@contextlib.contextmanager
def reap_on_interrupt() -> Iterator[None]:
    """On Ctrl-C, kill the trees of this process's children (a child leading its own
    session never gets the terminal's SIGINT) before the interrupt goes on."""
    try:
        yield
    except KeyboardInterrupt:
        for child in psutil.Process().children():
            kill_tree(child.pid)
        raise


def kill_descendants() -> None:
    """SIGKILL every process this one started, their children included (the CLI's last
    word on every exit path: planner children, pool workers, the resource tracker)."""
    with contextlib.suppress(psutil.Error):
        for child in psutil.Process().children(recursive=True):
            with contextlib.suppress(psutil.Error):
                child.kill()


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
