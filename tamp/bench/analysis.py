"""Scores and cross-checks over an experiment's records (pure functions, no I/O).

IPC scores per run: quality = best known cost / cost (0 if unsolved); time = 1 if
t <= 1 s, 0 if unsolved or t > timeout, else 1 - log t / log timeout. "Solved" means a
validated plan (status optimal or solved). The best known cost of an instance is the
least validated cost any run found for it, whatever that run's status.
"""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from tamp.planners.results import Status

REL_TOL = 1e-6


@dataclass(frozen=True)
class Run:
    run_id: str
    algorithm: str
    planner: str
    encoding: str
    problem: str
    pieces: int
    status: Status
    cost: float | None  # validated; None without a valid plan
    time_s: float
    timeout: float
    message: str

    @property
    def solved(self) -> bool:
        return self.status.has_plan

    @staticmethod
    def of(rec: Mapping[str, Any]) -> Run:
        return Run(
            run_id=rec["run_id"],
            algorithm=rec["algorithm"],
            planner=rec["planner"],
            encoding=rec["encoding"],
            problem=rec["problem"],
            pieces=int(rec["pieces"]),
            status=Status(rec["status"]),
            cost=rec.get("cost"),
            time_s=float(rec["wall_time_s"]),
            timeout=float(rec["timeout"]),
            message=rec.get("message", "") or "",
        )


@dataclass(frozen=True)
class Disagreement:
    problem: str
    kind: str  # "unsolvable-but-solved" or "optimal-not-optimal"
    algorithm: str
    other: str
    detail: str


@dataclass(frozen=True)
class Summary:
    """One algorithm over the experiment."""

    algorithm: str
    runs: int
    solved: int
    quality: float
    time_score: float
    statuses: Mapping[str, int]


def runs_of(records: Iterable[Mapping[str, Any]]) -> list[Run]:
    return [Run.of(r) for r in records]


def algorithms(runs: Sequence[Run]) -> list[str]:
    """The algorithms in first-seen order."""
    return list(dict.fromkeys(r.algorithm for r in runs))


def best_known(runs: Iterable[Run]) -> dict[str, float]:
    best: dict[str, float] = {}
    for r in runs:
        if r.cost is not None and r.status is not Status.INVALID_PLAN:
            best[r.problem] = min(best.get(r.problem, math.inf), r.cost)
    return best


def quality_score(run: Run, best: Mapping[str, float]) -> float:
    if not run.solved or run.cost is None:
        return 0.0
    ref = best.get(run.problem, run.cost)
    if run.cost <= 0:
        return 1.0
    return min(1.0, ref / run.cost)


def time_score(t: float, timeout: float, solved: bool = True) -> float:
    if not solved or t > timeout:
        return 0.0
    if t <= 1.0:
        return 1.0
    return 1.0 - math.log(t) / math.log(timeout)


def summaries(runs: Sequence[Run]) -> list[Summary]:
    best = best_known(runs)
    out = []
    for algo in algorithms(runs):
        mine = [r for r in runs if r.algorithm == algo]
        statuses: dict[str, int] = defaultdict(int)
        for r in mine:
            statuses[r.status.value] += 1
        out.append(
            Summary(
                algorithm=algo,
                runs=len(mine),
                solved=sum(r.solved for r in mine),
                quality=sum(quality_score(r, best) for r in mine),
                time_score=sum(time_score(r.time_s, r.timeout, r.solved) for r in mine),
                statuses=dict(statuses),
            )
        )
    return out


@dataclass(frozen=True)
class Cell:
    solved: int
    runs: int
    median_time: float | None
    median_cost: float | None


def per_size(runs: Sequence[Run]) -> dict[int, dict[str, Cell]]:
    """pieces -> algorithm -> medians over the solved runs of that size."""
    table: dict[int, dict[str, Cell]] = {}
    for n in sorted({r.pieces for r in runs}):
        row: dict[str, Cell] = {}
        for algo in algorithms(runs):
            mine = [r for r in runs if r.pieces == n and r.algorithm == algo]
            ok = [r for r in mine if r.solved]
            costs = [r.cost for r in ok if r.cost is not None]
            row[algo] = Cell(
                solved=len(ok),
                runs=len(mine),
                median_time=statistics.median(r.time_s for r in ok) if ok else None,
                median_cost=statistics.median(costs) if costs else None,
            )
        table[n] = row
    return table


def disagreements(runs: Sequence[Run], rel_tol: float = REL_TOL) -> list[Disagreement]:
    """Unsolvable claims against a valid plan; optimal claims dearer than a valid plan."""
    by_problem: dict[str, list[Run]] = defaultdict(list)
    for r in runs:
        by_problem[r.problem].append(r)
    out: list[Disagreement] = []
    for problem, group in by_problem.items():
        valid = [r for r in group if r.cost is not None and r.status is not Status.INVALID_PLAN]
        if not valid:
            continue
        cheapest = min(valid, key=lambda r: r.cost if r.cost is not None else math.inf)
        assert cheapest.cost is not None
        for r in group:
            if r.status is Status.UNSOLVABLE:
                out.append(
                    Disagreement(
                        problem,
                        "unsolvable-but-solved",
                        r.algorithm,
                        cheapest.algorithm,
                        f"{r.algorithm} says unsolvable; {cheapest.algorithm} found a valid "
                        f"plan of cost {cheapest.cost:.6g}",
                    )
                )
            elif r.status is Status.OPTIMAL and r.cost is not None:
                others = [o for o in valid if o.algorithm != r.algorithm]
                if not others:
                    continue
                best = min(others, key=lambda o: o.cost if o.cost is not None else math.inf)
                assert best.cost is not None
                if r.cost > best.cost * (1 + rel_tol) + 1e-12:
                    out.append(
                        Disagreement(
                            problem,
                            "optimal-not-optimal",
                            r.algorithm,
                            best.algorithm,
                            f"{r.algorithm} claims optimal cost {r.cost:.6g}; "
                            f"{best.algorithm} found a valid plan of cost {best.cost:.6g}",
                        )
                    )
    return out


def invalid_plans(runs: Sequence[Run]) -> list[Run]:
    return [r for r in runs if r.status is Status.INVALID_PLAN]


def times_by_problem(runs: Sequence[Run], algo: str) -> dict[str, float | None]:
    """problem -> time of a solved run, None where unsolved."""
    return {r.problem: (r.time_s if r.solved else None) for r in runs if r.algorithm == algo}
