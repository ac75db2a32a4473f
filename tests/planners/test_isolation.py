"""Interrupts with real signals: whatever ends a command (Ctrl-C, SIGTERM, SIGKILL of the
caller itself), no process it started survives and its temporary directories go.

Each test starts ``tamp`` in a session of its own, waits until the planner's processes
exist, signals it, and then checks by process tree (psutil) that every process it
started is gone. pyperplan on ten pieces is the planner: it ignores its own timeout.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import psutil
import pytest

from tamp.domain.generate import generate
from tamp.domain.instance import dump

TAMP = [sys.executable, "-m", "tamp"]


@pytest.fixture(scope="module")
def ten_pieces(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("iso") / "p10.json"
    dump(generate(10, 3), path)
    return path


def _default_sigint() -> None:
    # A background job of a non-interactive shell starts with SIGINT ignored and its
    # children inherit that (rightly: tamp keeps an inherited SIG_IGN), so Ctrl-C would
    # never reach the child: give it the default a terminal's foreground job has.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(argv: list[str], tmpdir: Path) -> subprocess.Popen[bytes]:
    env = {**os.environ, "TMPDIR": str(tmpdir)}  # its temporary directories land here
    proc = subprocess.Popen(
        [*TAMP, *argv], start_new_session=True, env=env, preexec_fn=_default_sigint,
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
    )  # fmt: skip
    with open(f"/proc/{proc.pid}/status") as f:
        ignored = next(int(x.split()[1], 16) for x in f if x.startswith("SigIgn:"))
    assert not ignored & (1 << (signal.SIGINT - 1)), "the tamp child ignores SIGINT"
    return proc


def _wait_for_tree(
    proc: subprocess.Popen[bytes], least: int, timeout: float = 90
) -> list[psutil.Process]:
    """The process and its descendants, once there are at least ``least`` of them."""
    root = psutil.Process(proc.pid)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        tree = [root, *root.children(recursive=True)]
        if len(tree) >= least:
            time.sleep(1.0)  # let the planner get going
            return [root, *root.children(recursive=True)]
        assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
        time.sleep(0.2)
    raise AssertionError(f"the planner never started: {tree}")


def _survivors(tree: list[psutil.Process], within: float = 15) -> list[psutil.Process]:
    deadline = time.monotonic() + within
    while True:
        alive = [p for p in tree if _alive(p)]
        if not alive or time.monotonic() > deadline:
            return alive
        time.sleep(0.2)


def _alive(p: psutil.Process) -> bool:
    try:
        return p.is_running() and p.status() != psutil.STATUS_ZOMBIE
    except psutil.Error:
        return False


@pytest.fixture
def cleanup() -> Iterator[list[psutil.Process]]:
    """Whatever a failing test leaves is killed afterwards (the test has already failed)."""
    left: list[psutil.Process] = []
    yield left
    for p in left:
        with contextlib.suppress(psutil.Error):
            p.kill()


def _check_gone(tree: list[psutil.Process], tmpdir: Path, cleanup: list[psutil.Process]) -> None:
    alive = _survivors(tree)
    cleanup.extend(alive)
    assert not alive, [" ".join(p.cmdline())[-80:] for p in alive]
    deadline = time.monotonic() + 10
    while any(tmpdir.iterdir()) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not any(tmpdir.iterdir()), sorted(p.name for p in tmpdir.iterdir())


def _signal_and_check(
    argv: list[str],
    tmp_path: Path,
    cleanup: list[psutil.Process],
    least: int,
    sig: signal.Signals = signal.SIGKILL,
    code: int | None = None,
    track: bool = False,
) -> None:
    """Start ``tamp argv``, wait for ``least`` processes, send ``sig``, and check that it
    exits with ``code`` (when given) leaving no process and no temporary directory;
    ``track``: the whole tree is killed afterwards should the test fail."""
    tmpdir = tmp_path / "tmp"
    tmpdir.mkdir()
    proc = _start(argv, tmpdir)
    cleanup.append(psutil.Process(proc.pid))
    tree = _wait_for_tree(proc, least=least)
    if track:
        cleanup.extend(tree)
    os.kill(proc.pid, sig)
    exit_code = proc.wait(timeout=20)
    if code is not None:
        assert exit_code == code
    _check_gone(tree, tmpdir, cleanup)


@pytest.mark.parametrize(
    ("sig", "code"),
    [
        (signal.SIGINT, 130),
        pytest.param(signal.SIGTERM, 143, marks=pytest.mark.slow),
        (signal.SIGKILL, -9),
    ],
    ids=["SIGINT", "SIGTERM", "SIGKILL"],
)
def test_plan_interrupted_leaves_nothing(
    sig: signal.Signals, code: int, ten_pieces: Path, tmp_path: Path,
    cleanup: list[psutil.Process],
) -> None:  # fmt: skip
    argv = ["plan", str(ten_pieces), "--planner", "pyperplan", "--timeout", "60"]
    # tamp, the planner child, its watchdog
    _signal_and_check(argv, tmp_path, cleanup, least=3, sig=sig, code=code)


@pytest.mark.slow
def test_plan_with_engine_subprocesses_killed_leaves_nothing(
    ten_pieces: Path, tmp_path: Path, cleanup: list[psutil.Process]
) -> None:
    """Fast Downward runs in sessions of its own (UP starts it so): still found and killed."""
    argv = ["plan", str(ten_pieces), "--planner", "fast-downward-opt", "--timeout", "60"]
    _signal_and_check(argv, tmp_path, cleanup, least=5)


@pytest.mark.slow
def test_compare_with_two_jobs_killed_leaves_no_worker(
    ten_pieces: Path, tmp_path: Path, cleanup: list[psutil.Process]
) -> None:
    """SIGKILL of ``tamp compare --jobs 2``: pool workers, their planners and the
    resource tracker all go."""
    suite = tmp_path / "slow.yaml"
    suite.write_text(
        "grid: {pieces: [9], seeds: [1, 2, 3]}\nplanners: [pyperplan]\n"
        "encodings: [classical]\ntimeout: 60\n"
    )
    argv = ["compare", str(suite), "--jobs", "2", "-o", str(tmp_path / "out"), "--no-progress"]
    # tamp, the resource tracker, two workers, and a planner child and watchdog for each
    _signal_and_check(argv, tmp_path, cleanup, least=8, track=True)


@pytest.mark.slow
def test_dask_worker_killed_leaves_no_planner(
    ten_pieces: Path, tmp_path: Path, cleanup: list[psutil.Process]
) -> None:
    """On a Dask worker (a LocalCluster on loopback) each run is a worker subprocess; when
    the worker dies, the subprocess, its planner child and the engine die with it."""
    from distributed import Client, LocalCluster

    from tamp.planners.isolation import Task, execute

    task = Task(ten_pieces.read_text(), "pyperplan", "classical", 60.0, None, True)
    me = psutil.Process()
    cluster = LocalCluster(
        n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
        dashboard_address=None,
    )  # fmt: skip
    try:
        with Client(cluster) as client:
            future = client.submit(execute, task, pure=False)
            deadline = time.monotonic() + 90
            runs: list[psutil.Process] = []
            while not runs and time.monotonic() < deadline:
                runs = [
                    p for p in me.children(recursive=True)
                    if "tamp.planners.isolation" in " ".join(p.cmdline())
                ]  # fmt: skip
                time.sleep(0.3)
            assert runs, "the run never started on the worker"
            tree = [runs[0]]
            while len(tree) < 3 and time.monotonic() < deadline:
                time.sleep(0.3)  # the subprocess, its planner child, the watchdog
                tree = [runs[0], *runs[0].children(recursive=True)]
            assert len(tree) >= 3, tree
            cleanup.extend(tree)
            for w in me.children(recursive=True):
                if runs[0] in w.children():
                    w.kill()  # the Dask worker process, as an OOM killer would
            future.cancel()
    finally:
        cluster.close(timeout=10)
    alive = _survivors(tree)
    assert not alive, [" ".join(p.cmdline())[-80:] for p in alive]
