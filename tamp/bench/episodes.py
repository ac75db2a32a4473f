"""Monte Carlo evaluation: many seeded episodes in the abstract world, on a run log.

An episode is fully described by an ``EpisodeSpec`` (plain data, so it pickles to any
worker); its instance comes from ``tamp.domain.generate`` with the episode's seed, and its
world's random streams from the same seed, so a run is reproducible and two settings
(e.g. feedback_guess ml and any) meet the same tables and users.

``run_episodes`` appends each finished episode to ``OUTDIR/episodes.jsonl`` at once, on
the same run log as ``tamp compare`` (``tamp.bench.runlog``): a killed evaluation loses
only the episodes in flight, and ``resume`` runs only those the log lacks.
``tamp.bench.episode_report`` turns the records into the report.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from collections.abc import Iterator, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np

from tamp.belief.state import without_pieces
from tamp.bench.executors import AllowedToFork, Done, check_executors, map_unordered, map_values
from tamp.bench.runlog import log_as_finished, progress_bar, read_runs
from tamp.domain.generate import generate
from tamp.domain.instance import COLOURS, Instance
from tamp.domain.params import FeedbackGuess, Params
from tamp.errors import TampError
from tamp.executive.events import Episode, EpisodeSummary
from tamp.executive.loop import ExecutiveConfig, ForcedFailures, run_episode
from tamp.io import (
    InputError,
    OutputError,
    check_output_dir,
    check_writable,
    load_json,
    write_atomic,
)
from tamp.planners.pomdp.config import decision_budget
from tamp.planners.registry import get_planner
from tamp.worlds.abstract import AbstractWorld, FaultConfig

WorldName = Literal["abstract", "drake"]
WORLDS: tuple[WorldName, ...] = ("abstract", "drake")


@dataclass(frozen=True)
class EpisodeSpec:
    """One episode to run. ``one_per_colour`` keeps one random piece of each colour.

    ``world``: the abstract world samples the contract's model from a generated instance's
    truth; the Drake world (``tamp.worlds.drake``) lays out ``pieces`` pieces by ``seed``
    and builds the instance from its first look, so of the faults only the wrong-answer
    rate applies there (grasps, poses and perception fail by physics and pixels)."""

    pieces: int
    seed: int
    planner: str = "fast-downward"
    encoding: str = "classical"
    faults: FaultConfig = field(default_factory=FaultConfig)
    feedback_guess: FeedbackGuess = "ml"
    params: Params = field(default_factory=Params)
    colours: tuple[str, ...] | None = None
    one_per_colour: bool = False
    timeout_s: float = 60.0
    max_replans: int = 20
    experiment: str = ""
    forced_failures: ForcedFailures = "thesis"
    world: WorldName = "abstract"
    # An online policy's budget per decision (None: the policy's default).
    simulations: int | None = None
    decision_s: float | None = None
    # The Drake world's disturbances (tamp.worlds.drake.Disturbances): pushes of table pieces
    # by up to ``disturbance`` m after an action with probability ``disturbance_rate``.
    disturbance: float = 0.0
    disturbance_rate: float = 0.1

    def __post_init__(self) -> None:
        if self.world not in WORLDS:
            raise TampError(f"world: expected one of {', '.join(WORLDS)}, got {self.world!r}")
        if self.world == "abstract" and self.disturbance > 0.0:
            raise TampError("disturbance: the abstract world has no table to push pieces on")
        if self.world == "drake":
            default = asdict(FaultConfig(wrong_answer_rate=self.faults.wrong_answer_rate))
            given = [k for k, v in asdict(self.faults).items() if v != default[k]]
            given += ["colours"] if self.colours is not None else []
            given += ["one_per_colour"] if self.one_per_colour else []
            if given:
                raise TampError(
                    f"the Drake world fails by physics and pixels: {', '.join(given)} apply "
                    "to the abstract world only"
                )

    @property
    def run_id(self) -> str:
        """Names the episode in a run log: readable, and unique to every field of the spec."""
        fields = asdict(self)
        fields["params"] = self.params.to_dict()  # calibration fields only where set
        if self.world == "abstract":
            del fields["world"]  # so the logs written before the field existed still resume
        for name in ("simulations", "decision_s"):  # as for world
            if fields[name] is None:
                del fields[name]
        if self.disturbance == 0.0:  # as for world
            del fields["disturbance"], fields["disturbance_rate"]
        digest = hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()
        where = "" if self.world == "abstract" else f"{self.world}:"
        return f"{where}{self.planner}:{self.encoding}-s{self.seed}-{digest[:12]}"

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> EpisodeSpec:
        faults = dict(d["faults"], poor_grasp_factor=tuple(d["faults"]["poor_grasp_factor"]))
        colours = d.get("colours")
        return cls(
            **{k: v for k, v in d.items() if k not in ("faults", "params", "colours")},
            faults=FaultConfig(**faults),
            params=Params(**d["params"]),
            colours=None if colours is None else tuple(colours),
        )


@dataclass(frozen=True)
class EpisodeRecord:
    """An episode's spec and summary; ``log`` keeps the full event log of a failed one;
    ``world`` the Drake world's own figures (``drake_figures``)."""

    spec: EpisodeSpec
    summary: EpisodeSummary
    log: dict[str, Any] | None = None
    world: dict[str, Any] | None = None

    @property
    def group(self) -> tuple[str, str, str, str, str]:
        s = self.spec
        return (s.experiment, s.planner, s.encoding, s.faults.label, s.feedback_guess)

    def to_json(self) -> dict[str, Any]:
        """The record as a line of the run log."""
        return {
            "run_id": self.spec.run_id,
            "spec": asdict(self.spec),
            "summary": asdict(self.summary),
            "log": self.log,
            **({} if self.world is None else {"world": self.world}),
        }

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> EpisodeRecord:
        summary = dict(d["summary"])
        summary["replan_reasons"] = tuple(tuple(x) for x in summary["replan_reasons"])
        return cls(
            EpisodeSpec.from_json(d["spec"]), EpisodeSummary(**summary), d.get("log"),
            d.get("world"),
        )  # fmt: skip


def default_encoding(planner: str) -> str:
    """The classical encoding where the planner takes it, else its own (htn, pomdp)."""
    encodings = get_planner(planner).encodings
    return "classical" if "classical" in encodings else min(encodings)


def make_instance(spec: EpisodeSpec) -> Instance:
    """The truth-bearing instance of an episode."""
    params = replace(spec.params, feedback_guess=spec.feedback_guess)
    noise = spec.faults.perception_noise
    if not spec.one_per_colour:
        return generate(spec.pieces, spec.seed, spec.colours, noise, params)
    colours = spec.colours or COLOURS
    full = generate(10, spec.seed, colours, noise, params, name=f"one-per-colour-s{spec.seed}")
    assert full.truth is not None
    rng = np.random.default_rng([spec.seed, 2])
    keep = {str(rng.choice([b.id for b in full.blobs if b.colour == c])) for c in colours}
    drop = [(t.blob, t.shape) for t in full.truth.blobs if t.blob not in keep]
    return without_pieces(full, drop)


def run_spec(spec: EpisodeSpec) -> EpisodeRecord:
    """Run one episode; an unexpected error is a failed episode, not a crashed evaluation."""
    config = ExecutiveConfig(
        planner=spec.planner,
        encoding=spec.encoding,
        timeout_s=spec.timeout_s,
        max_replans=spec.max_replans,
        forced_failures=spec.forced_failures,
        budget=decision_budget(spec.simulations, spec.decision_s),
        seed=spec.seed,
    )
    start = time.perf_counter()
    inst = make_instance(spec) if spec.world == "abstract" else None
    name, pieces = (
        (inst.name, inst.n) if inst else (f"drake-n{spec.pieces}-s{spec.seed}", spec.pieces)
    )
    figures: dict[str, Any] | None = None
    try:
        if inst is None:
            episode, figures = _drake_episode(spec, config)
        else:
            episode = run_episode(AbstractWorld(inst, spec.seed, spec.faults), config)
    except Exception as e:  # keep the other episodes; the record says what went wrong
        why = f"{type(e).__name__}: {e}"
        episode = _crashed(name, pieces, spec, why, time.perf_counter() - start)
    log = None if episode.summary.success else episode.to_json()
    return EpisodeRecord(spec, episode.summary, log, figures)


def _drake_episode(spec: EpisodeSpec, config: ExecutiveConfig) -> tuple[Episode, dict[str, Any]]:
    # Imported here: pydrake, the motion layer and perception load only for Drake episodes.
    from tamp.bench.drake_figures import drake_figures
    from tamp.worlds.drake import Disturbances, DrakeConfig, DrakeWorld

    world_config = DrakeConfig(
        pieces=spec.pieces,
        seed=spec.seed,
        wrong_answer_rate=spec.faults.wrong_answer_rate,
        params=replace(spec.params, feedback_guess=spec.feedback_guess),
        disturbances=Disturbances(spec.disturbance, spec.disturbance_rate),
    )
    wall, cpu = time.perf_counter(), time.process_time()
    with DrakeWorld(world_config) as world:
        episode = run_episode(world, config)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        return episode, drake_figures(world, episode, wall, cpu)


def _crashed(name: str, pieces: int, spec: EpisodeSpec, why: str, wall: float) -> Episode:
    summary = EpisodeSummary(
        instance=name,
        pieces=pieces,
        planner=spec.planner,
        encoding=spec.encoding,
        success=False,
        failure=f"error: {why[:300]}",
        executed_cost=math.nan,
        first_plan_cost=None,
        plans=0,
        replans=0,
        questions=0,
        actions=0,
        table_observations=0,
        shows=0,
        grasp_failures=0,
        insert_failures=0,
        wrong_answers=0,
        rotation_misses=0,
        planning_time_s=0.0,
        wall_time_s=wall,
    )
    return Episode(summary)


def _run_indexed(job: tuple[int, EpisodeSpec]) -> tuple[int, EpisodeRecord]:
    return job[0], run_spec(job[1])


def evaluate(
    specs: Sequence[EpisodeSpec],
    jobs: int = 1,
    scheduler: str | None = None,
    progress: bool = True,
) -> list[EpisodeRecord]:
    """Run every spec (in parallel when asked); records come back in the specs' order."""
    desc = "episodes" if progress else None
    done = dict(map_values(_run_indexed, list(enumerate(specs)), jobs, scheduler, desc))
    return [done[i] for i in range(len(specs))]


# ----------------------------------------------------------------------------- the run log

EPISODES_FILE = "episodes.jsonl"
MANIFEST_FILE = "evaluation.json"  # the evaluation's wall time, summed over its calls


@dataclass(frozen=True)
class EpisodeRun:
    """What ``run_episodes`` left: every record asked for (old and new), in the specs' order."""

    records: tuple[EpisodeRecord, ...]
    ran: int  # episodes run by this call
    reused: int  # episodes found in the log and skipped
    lost: tuple[str, ...]  # episodes that could not execute (not logged; resume reruns them)
    wall_time_s: float  # of this call
    total_wall_time_s: float  # of every call that ran episodes into this log


def prepare_outdir(outdir: Path, resume: bool = False, force: bool = False) -> Path:
    """Create OUTDIR and prove it writable before any episode runs; the run log's path.

    A non-empty OUTDIR needs ``resume`` (go on with its log) or ``force`` (start over:
    its log is discarded)."""
    log = outdir / EPISODES_FILE
    if resume:
        if outdir.is_dir() and any(outdir.iterdir()) and not log.exists():
            raise OutputError(str(outdir), f"cannot resume: it holds files but no {EPISODES_FILE}")
        check_writable(outdir, directory=True)
    else:
        check_output_dir(outdir, force, "--resume to go on with it, --force")
        log.unlink(missing_ok=True)
        (outdir / MANIFEST_FILE).unlink(missing_ok=True)
    try:
        outdir.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutputError(str(outdir), f"cannot create the output directory: {e}") from None
    return log


def run_episodes(
    specs: Sequence[EpisodeSpec],
    outdir: Path,
    jobs: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    force: bool = False,
    progress: bool = True,
) -> EpisodeRun:
    """Run the episodes ``OUTDIR/episodes.jsonl`` lacks, appending each as it finishes."""
    start = time.perf_counter()
    check_executors(jobs, scheduler)
    ids = [s.run_id for s in specs]
    if len(set(ids)) != len(ids):
        raise TampError("the same episode is asked for twice")
    path = prepare_outdir(outdir, resume, force)
    wanted = set(ids)
    done = {
        r["run_id"]: EpisodeRecord.from_json(r) for r in read_runs(path) if r["run_id"] in wanted
    }
    todo = [s for s in specs if s.run_id not in done]
    reused = len(done)
    bar = progress_bar(len(todo), "episodes", "ep", reused, progress)
    new, lost = log_as_finished(
        path, _execute(todo, jobs, scheduler), bar, to_record=EpisodeRecord.to_json,
        succeeded=lambda r: r.summary.success, ok_label="success",
    )  # fmt: skip
    done |= new
    records = tuple(done[i] for i in ids if i in done)
    wall = time.perf_counter() - start
    total = _total_wall_time(outdir) + (wall if todo else 0.0)
    write_atomic(outdir / MANIFEST_FILE, json.dumps({"wall_time_s": round(total, 1)}) + "\n")
    return EpisodeRun(records, len(todo) - len(lost), reused, tuple(lost), wall, total)


def _total_wall_time(outdir: Path) -> float:
    """The wall time the evaluation's earlier calls recorded (0 when there were none)."""
    try:
        data = load_json(outdir / MANIFEST_FILE)
    except InputError:
        return 0.0
    value = data.get("wall_time_s") if isinstance(data, dict) else None
    return float(value) if isinstance(value, int | float) else 0.0


def _execute(
    todo: Sequence[EpisodeSpec], jobs: int, scheduler: str | None
) -> Iterator[Done[EpisodeSpec, EpisodeRecord]]:
    # Dask workers are daemons: let them fork the planner processes (AllowedToFork).
    work = run_spec if scheduler is None else AllowedToFork(run_spec)
    yield from map_unordered(work, todo, jobs, scheduler)
