"""Experiments: isolated runs leave no process behind, results survive a SIGKILL, Dask = local."""

from __future__ import annotations

import contextlib
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import psutil
import pytest

from tamp.bench.experiment import (
    RUNS_FILE,
    Job,
    Settings,
    plan_runs,
    run_experiment,
    run_job,
)
from tamp.bench.runlog import read_runs
from tamp.bench.suite import GridPoint, SuiteError, load_suite, parse_suite
from tamp.domain.instance import dumps
from tamp.planners.results import Status

REPO = Path(__file__).resolve().parents[2]
SMOKE = REPO / "bench/suites/smoke.yaml"
TINY = {"name": "tiny", "grid": {"pieces": "1..2", "seeds": [1]}}


def _settings(out: Path, **kw: Any) -> Settings:
    base: dict[str, Any] = {
        "suite": parse_suite(TINY, "tiny.yaml"),
        "planners": ("fast-downward", "pyperplan"),
        "encodings": ("classical", "htn"),
        "timeout": 20.0,
        "memory_mb": 4096,
        "outdir": out,
        "progress": False,
    }
    return Settings(**{**base, **kw})


def _job(point: GridPoint, planner: str, timeout: float, isolation: Any) -> Job:
    return Job(
        run_id=f"test-{planner}-{isolation}",
        planner=planner,
        encoding="classical",
        point=point,
        instance=dumps(point.instance()),
        timeout=timeout,
        memory_mb=None,
        isolation=isolation,
    )


def _watch_descendants(stop: threading.Event, seen: dict[int, float], before: set[int]) -> None:
    me = psutil.Process()
    while not stop.is_set():
        for p in me.children(recursive=True):
            if p.pid not in before:
                with contextlib.suppress(psutil.Error):
                    seen.setdefault(p.pid, p.create_time())
        time.sleep(0.05)


def _alive(pid: int, created: float) -> bool:
    try:
        p = psutil.Process(pid)
        return p.create_time() == created and p.status() != psutil.STATUS_ZOMBIE
    except psutil.Error:
        return False


@pytest.mark.parametrize("isolation", ["fork", "subprocess"])
def test_a_planner_ignoring_its_timeout_is_killed_with_all_its_processes(isolation: str) -> None:
    # tamer ignores UP's timeout: only the hard limit (timeout + grace) stops it.
    point = parse_suite({"grid": {"pieces": 10, "seeds": 1}}).points[0]
    seen: dict[int, float] = {}
    # Processes started earlier in the session (e.g. multiprocessing's resource tracker,
    # which lives as long as the interpreter) are not this run's.
    before = {p.pid for p in psutil.Process().children(recursive=True)}
    stop = threading.Event()
    watcher = threading.Thread(target=_watch_descendants, args=(stop, seen, before), daemon=True)
    watcher.start()
    try:
        start = time.perf_counter()
        rec = run_job(_job(point, "tamer", 1.0, isolation))
        took = time.perf_counter() - start
    finally:
        stop.set()
        watcher.join()
    assert rec["status"] == Status.TIMEOUT.value, rec
    assert rec["isolation"] == isolation
    assert rec["message"]  # the reason is kept
    # The hard limit (timeout + 5 s grace) ended it, not tamer: far below tamer's own
    # minutes on this instance, with slack for a loaded 2-core machine.
    assert took < 1.0 + 5.0 + 30.0
    assert seen, "the run should have had at least one child process"
    time.sleep(0.2)
    survivors = [pid for pid, created in seen.items() if _alive(pid, created)]
    assert survivors == []
    assert [p for p in psutil.Process().children(recursive=True) if p.pid not in before] == []


def test_a_crash_is_a_record_with_the_error_kept() -> None:
    point = parse_suite({"grid": {"pieces": 1, "seeds": 1}}).points[0]
    job = _job(point, "fast-downward", 5.0, "fork")
    bad = Job(**{**job.__dict__, "instance": '{"not": "an instance"}'})
    rec = run_job(bad)
    assert rec["status"] == Status.CRASH.value
    assert "InstanceError" in rec["message"] or "field" in rec["message"]


def test_unsupported_pairs_are_not_run(tmp_path: Path) -> None:
    s = _settings(tmp_path, planners=("fast-downward", "aries"), encodings=("classical",))
    plan = plan_runs(s)
    assert {j.planner for j in plan.jobs} == {"fast-downward"}
    assert [(p, e) for p, e, _ in plan.skipped] == [("aries", "classical")]
    with pytest.raises(SuiteError, match="no chosen planner takes"):
        plan_runs(_settings(tmp_path, planners=("aries",), encodings=("classical",)))


def test_resume_after_sigkill_loses_and_duplicates_nothing(
    tmp_path: Path, kill_after: Callable[..., str], resume: Callable[..., tuple[str, list[str]]]
) -> None:
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "tamp", "compare", str(SMOKE), "-o", str(out), "--no-progress"]
    expected = {j.run_id for j in plan_runs(_settings(out, suite=load_suite(SMOKE))).jobs}
    runs = out / RUNS_FILE
    before = kill_after(cmd, runs, 3, 60)
    done_before = [r["run_id"] for r in read_runs(runs)]
    assert 3 <= len(done_before) < len(expected)

    stdout, ids = resume(cmd, runs, before, 120)
    assert len(ids) == len(expected)
    assert set(ids) == expected
    assert f"{len(expected) - len(done_before)} runs done, {len(done_before)} reused" in stdout
    assert (out / "report.md").exists() and (out / "properties").exists()


def test_dask_cluster_gives_the_local_results(tmp_path: Path) -> None:
    from distributed import LocalCluster

    one = parse_suite({"name": "one", "grid": {"pieces": 1, "seeds": 1}}, "one.yaml")
    local = run_experiment(_settings(tmp_path / "local", suite=one, jobs=1))
    with LocalCluster(
        n_workers=2, processes=True, host="127.0.0.1", dashboard_address=":0"
    ) as cluster:
        remote = run_experiment(
            _settings(tmp_path / "dask", suite=one, scheduler=cluster.scheduler_address, jobs=0)
        )

    assert len(local.records) == 2 and not local.lost and not remote.lost
    mine = {r["run_id"]: r for r in local.records}
    theirs = {r["run_id"]: r for r in remote.records}
    assert mine.keys() == theirs.keys()
    assert {k: r["status"] for k, r in mine.items()} == {k: r["status"] for k, r in theirs.items()}
    assert {k: r["cost"] for k, r in mine.items()} == pytest.approx(
        {k: r["cost"] for k, r in theirs.items()}, rel=1e-9
    )
    assert {r["isolation"] for r in local.records} == {"fork"}
    assert {r["isolation"] for r in remote.records} == {"subprocess"}  # Dask workers are daemons
    assert all(Status(r["status"]).has_plan for r in remote.records)
