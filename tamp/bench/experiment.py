"""Run a suite: every (planner, encoding, instance) once, isolated, never losing a result.

Each finished run is appended to ``OUTDIR/runs.jsonl`` at once (``tamp.bench.runlog``,
the log ``tamp evaluate`` keeps too), so killing the experiment loses at most the runs in
flight; ``resume`` skips the runs already there. A planner that cannot take an encoding
is not run on it: the pair is listed in ``Plan.skipped`` (the report's capability table),
not recorded as a failure.
"""

from __future__ import annotations

import datetime as dt
import json
import shutil
import socket
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tamp.bench.executors import Done, map_unordered
from tamp.bench.runlog import log_as_finished, progress_bar, read_runs
from tamp.bench.suite import DOMAIN, GridPoint, Suite, SuiteError
from tamp.domain.instance import dumps, loads
from tamp.errors import TampError
from tamp.io import InputError, OutputError, check_writable, load_json, write_atomic
from tamp.planners.isolation import Isolation, Task, execute
from tamp.planners.registry import Encoding, get_planner
from tamp.planners.results import PlanResult, Status

RUNS_FILE = "runs.jsonl"
MANIFEST_FILE = "experiment.json"


def algorithm_name(planner: str, encoding: str) -> str:
    return f"{planner}:{encoding}"


def run_id(planner: str, encoding: str, problem: str) -> str:
    """Downward Lab's run id: algorithm, domain and problem joined by '-'."""
    return f"{algorithm_name(planner, encoding)}-{DOMAIN}-{problem}"


@dataclass(frozen=True)
class Job:
    """One run to do. Its ``task()`` (plain data) is what travels to the workers."""

    run_id: str
    planner: str
    encoding: Encoding
    point: GridPoint
    instance: str  # the instance as JSON text
    timeout: float
    memory_mb: int | None
    isolation: Isolation = "auto"

    def task(self) -> Task:
        return Task(
            instance=self.instance,
            planner=self.planner,
            encoding=self.encoding,
            timeout=self.timeout,
            memory_mb=self.memory_mb,
            cost_blind=get_planner(self.planner).cost_blind,
            isolation=self.isolation,
        )


@dataclass(frozen=True)
class Plan:
    """The runs of an experiment, and the (planner, encoding) pairs not run."""

    jobs: tuple[Job, ...]
    skipped: tuple[tuple[str, Encoding, str], ...]  # planner, encoding, why


@dataclass(frozen=True)
class Settings:
    """Everything ``run_experiment`` needs; built and checked by the CLI."""

    suite: Suite
    planners: tuple[str, ...]
    encodings: tuple[Encoding, ...]
    timeout: float
    memory_mb: int | None
    outdir: Path
    jobs: int = 1
    resume: bool = False
    scheduler: str | None = None
    isolation: Isolation = "auto"
    progress: bool = True
    force: bool = False  # start over in a non-empty OUTDIR (its runs are discarded)

    def manifest(self) -> dict[str, Any]:
        return {
            "suite": self.suite.source,
            "name": self.suite.name,
            "description": self.suite.description,
            "planners": list(self.planners),
            "encodings": list(self.encodings),
            "timeout": self.timeout,
            "memory_mb": self.memory_mb,
            "jobs": self.jobs,
            "scheduler": self.scheduler,
        }


@dataclass(frozen=True)
class ExperimentResult:
    """What an experiment left: all its records (old and new), in plan order."""

    records: tuple[dict[str, Any], ...]
    skipped: tuple[tuple[str, Encoding, str], ...]
    ran: int  # runs done by this call
    reused: int  # runs found in runs.jsonl and skipped
    lost: tuple[str, ...]  # runs that could not execute (not recorded; resume reruns them)
    wall_time_s: float  # of this call
    manifest: Mapping[str, Any]  # OUTDIR/experiment.json: settings, total wall time


# ----------------------------------------------------------------------------- planning


def plan_runs(settings: Settings) -> Plan:
    """Every supported (planner, encoding, instance), small instances first."""
    skipped: list[tuple[str, Encoding, str]] = []
    pairs: list[tuple[str, Encoding]] = []
    for planner in settings.planners:
        spec = get_planner(planner)
        for encoding in settings.encodings:
            if encoding in spec.encodings:
                pairs.append((planner, encoding))
            else:
                takes = ", ".join(sorted(spec.encodings))
                skipped.append((planner, encoding, f"takes only {takes}"))
    if not pairs:
        raise SuiteError(
            "encodings",
            f"no chosen planner takes any of {', '.join(settings.encodings)}",
            settings.suite.source,
        )
    jobs: list[Job] = []
    for point in settings.suite.points:
        text = _instance_text(point, settings.suite.source)
        for planner, encoding in pairs:
            jobs.append(
                Job(
                    run_id=run_id(planner, encoding, point.problem),
                    planner=planner,
                    encoding=encoding,
                    point=point,
                    instance=text,
                    timeout=settings.timeout,
                    memory_mb=settings.memory_mb,
                    isolation=settings.isolation,
                )
            )
    return Plan(tuple(jobs), tuple(skipped))


def _instance_text(point: GridPoint, source: str) -> str:
    try:
        return dumps(loads(dumps(point.instance())))  # round trip: validated like a file
    except TampError as e:
        raise SuiteError("grid", f"instance {point.problem}: {e}", source) from None


# ----------------------------------------------------------------------------- one run


def run_job(job: Job) -> dict[str, Any]:
    """Do one run here and return its record. Never raises: a failure is a crash record."""
    return record_of(job, execute(job.task()))


def record_of(job: Job, out: Mapping[str, Any]) -> dict[str, Any]:
    """The record of ``job`` from what ``worker.execute`` returned."""
    return make_record(job, PlanResult.from_json(out["result"]), out["isolation"], out.get("host"))


def make_record(
    job: Job, result: PlanResult, isolation: str, host: str | None = None
) -> dict[str, Any]:
    return {
        "run_id": job.run_id,
        "algorithm": algorithm_name(job.planner, job.encoding),
        "planner": job.planner,
        "encoding": job.encoding,
        "domain": DOMAIN,
        "problem": job.point.problem,
        **job.point.to_json(),
        "timeout": job.timeout,
        "memory_mb": job.memory_mb,
        "status": result.status.value,
        "cost": result.cost,
        "plan_length": len(result.plan) if result.status.has_plan else None,
        "wall_time_s": result.wall_time_s,
        "engine_time_s": result.engine_time_s,
        "engine_status": result.engine_status,
        "cost_blind": result.cost_blind,
        "message": result.message,
        "plan": result.to_json()["plan"],
        "isolation": isolation,
        "host": host or socket.gethostname(),
        "finished_at": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
    }


# ----------------------------------------------------------------------------- experiment


def prepare_outdir(settings: Settings) -> dict[str, Any]:
    """Create OUTDIR, prove it writable, check it against ``--resume``; the manifest."""
    out = settings.outdir
    where = str(out)
    try:
        check_writable(out, directory=True)
        out.mkdir(parents=True, exist_ok=True)
    except (OutputError, OSError) as e:
        raise SuiteError("--output", f"output directory is not writable: {e}", where) from None
    runs = out / RUNS_FILE
    manifest = out / MANIFEST_FILE
    if not settings.resume and any(out.iterdir()):
        if not settings.force:
            raise SuiteError(
                "--output",
                "is not empty: pass --resume to go on with the experiment there, --force to "
                "start over in it, or choose another -o",
                where,
            )
        runs.unlink(missing_ok=True)
    if (
        settings.resume
        and not manifest.exists()
        and any(p.name != RUNS_FILE for p in out.iterdir())
    ):
        raise SuiteError(
            "--resume", f"cannot resume: {out} holds files but no {MANIFEST_FILE}", where
        )
    fresh = settings.manifest()
    if settings.resume and manifest.exists():
        old = _read_manifest(manifest)
        fresh["wall_time_s"] = old.get("wall_time_s", 0.0)
        for key, flag in (("timeout", "--timeout"), ("memory_mb", "--memory")):
            if old.get(key) != settings.manifest()[key]:
                raise SuiteError(
                    flag,
                    f"--resume with {key} {settings.manifest()[key]} but the runs there used "
                    f"{old.get(key)}",
                    where,
                )
    _write_manifest(out, fresh)
    return fresh


def _read_manifest(path: Path) -> dict[str, Any]:
    """The manifest of an experiment to resume; a torn or foreign one is a clean error."""
    try:
        old = load_json(path)
    except InputError as e:
        raise SuiteError("--resume", f"cannot resume: {e}", str(path)) from None
    if not isinstance(old, dict) or "suite" not in old or "planners" not in old:
        raise SuiteError("--resume", "cannot resume: not a tamp compare experiment", str(path))
    return old


def _write_manifest(out: Path, manifest: Mapping[str, Any]) -> None:
    write_atomic(out / MANIFEST_FILE, json.dumps(manifest, indent=2) + "\n")


def run_suite(suite: Suite, outdir: Path, jobs: int = 1, resume: bool = False) -> ExperimentResult:
    """A benchmark script's suite through the harness: every planner and encoding the suite
    names, its own timeout, no memory cap; afresh (the run log under ``outdir`` removed)
    unless ``resume``, because a benchmark measures anew unless told to go on."""
    if not resume:
        shutil.rmtree(outdir, ignore_errors=True)
    settings = Settings(
        suite=suite, planners=suite.planners, encodings=suite.encodings, timeout=suite.timeout,
        memory_mb=None, outdir=outdir, jobs=jobs, resume=True,
    )  # fmt: skip
    return run_experiment(settings)


def run_experiment(settings: Settings, plan: Plan | None = None) -> ExperimentResult:
    """Run what ``runs.jsonl`` lacks, appending each record as it finishes."""
    start = time.perf_counter()
    plan = plan or plan_runs(settings)
    manifest = prepare_outdir(settings)
    path = settings.outdir / RUNS_FILE
    done = {r["run_id"]: r for r in read_runs(path)}
    wanted = {j.run_id for j in plan.jobs}
    todo = [j for j in plan.jobs if j.run_id not in done]
    reused = len(wanted & done.keys())
    bar = progress_bar(
        len(todo), f"compare {settings.suite.name}", "run", reused, settings.progress
    )
    new, lost = log_as_finished(
        path, _execute(settings, todo), bar, to_record=dict,  # records already
        succeeded=lambda r: Status(r["status"]).has_plan, ok_label="solved",
    )  # fmt: skip
    done |= new
    records = tuple(done[j.run_id] for j in plan.jobs if j.run_id in done)
    wall = time.perf_counter() - start
    if todo:  # the experiment's wall time, summed over the calls that ran something
        manifest["wall_time_s"] = round(manifest.get("wall_time_s", 0.0) + wall, 1)
        _write_manifest(settings.outdir, manifest)
    return ExperimentResult(
        records=records,
        skipped=plan.skipped,
        ran=len(todo) - len(lost),
        reused=reused,
        lost=tuple(lost),
        wall_time_s=wall,
        manifest=manifest,
    )


def _execute(settings: Settings, todo: Sequence[Job]) -> Iterator[Done[Job, dict[str, Any]]]:
    """Each job's record as it finishes (``value`` None where it could not execute)."""
    for done in map_unordered(execute, todo, settings.jobs, settings.scheduler, arg=Job.task):
        value = None if done.value is None else record_of(done.item, done.value)
        yield Done(done.item, value, done.error)
