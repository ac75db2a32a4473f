"""The online POMDP policy measured: decision times, and its comparison with replanning.

``decision_timings`` runs the episodes ``tamp run --planner pomcp`` runs and times every
decision; ``comparison_specs`` and ``anytime_specs`` are the seeded episodes of
bench/pomdp.py (the same instances, tables, grasps and users for every planner);
``compare`` aggregates them: success, executed cost with a 95% interval, questions,
replans and decision time per step. bench/pomdp_decisions.py and bench/pomdp.py are the
thin scripts that write the reports.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence
from dataclasses import dataclass

from tamp.bench.episodes import EpisodeRecord, EpisodeSpec, default_encoding
from tamp.domain.generate import generate
from tamp.executive.events import PlanEvent
from tamp.executive.loop import ExecutiveConfig, ForcedFailures, run_episode
from tamp.planners.pomdp.config import DEFAULT_SIMULATIONS, DecisionBudget
from tamp.worlds.abstract import AbstractWorld, FaultConfig

POLICY = "pomcp"
REPLANNERS = ("tamp-htn", "fast-downward")
COMPARISON_FAULTS = FaultConfig(
    wrong_answer_rate=0.05, grasp_failure_rate=0.05, poor_grasp_rate=0.1
)
"""The faults of the comparison: the rates the policy's model assumes (ModelFaults)."""
ANYTIME_SIMULATIONS = (100, 300, 1000, 3000, 10_000)


# ----------------------------------------------------------------------------- decision times


@dataclass(frozen=True)
class DecisionTiming:
    """One decision of an episode: its seed, index, macro, simulations and wall time."""

    seed: int
    index: int
    macro: str
    simulations: int
    wall_time_s: float

    @property
    def searched(self) -> bool:
        """A search ran (more than one macro was legal)."""
        return self.simulations > 0


def decision_timings(
    pieces: int, seeds: Sequence[int], budget: DecisionBudget | None = None
) -> tuple[list[DecisionTiming], list[tuple[int, bool, float]]]:
    """Every decision of the abstract episodes ``tamp run --planner pomcp --pieces N --seed
    S`` runs (no faults), and per episode (seed, success, executed cost)."""
    timings, episodes = [], []
    for seed in seeds:
        inst = generate(pieces, seed)
        config = ExecutiveConfig(planner=POLICY, budget=budget, seed=seed)
        episode = run_episode(AbstractWorld(inst, seed), config)
        for e in episode.events:
            if isinstance(e, PlanEvent):
                macro, _, rest = e.message.partition(": ")
                sims = int(rest.rsplit(" simulations", 1)[0].rsplit(" ", 1)[-1])
                timings.append(DecisionTiming(seed, e.index, macro, sims, e.wall_time_s))
        s = episode.summary
        episodes.append((seed, s.success, s.executed_cost))
    return timings, episodes


def quantile(xs: Sequence[float], q: float) -> float:
    """The q-quantile (linear interpolation); nan for no values."""
    if not xs:
        return math.nan
    ys = sorted(xs)
    pos = q * (len(ys) - 1)
    lo = math.floor(pos)
    hi = min(lo + 1, len(ys) - 1)
    return ys[lo] + (ys[hi] - ys[lo]) * (pos - lo)


# ----------------------------------------------------------------------------- the comparison


def comparison_specs(
    episodes: int,
    pieces: int = 10,
    simulations: int = DEFAULT_SIMULATIONS,
    first_seed: int = 0,
    world: str = "abstract",
) -> list[EpisodeSpec]:
    """pomcp against the replanners on the same seeded episodes with faults. The policy runs
    with forced failures off (its ask-or-insert choices are its own); the replanners with
    the thesis's, which make them follow eq. 4.22 (docs/domain.md section 5)."""
    faults = COMPARISON_FAULTS if world == "abstract" else FaultConfig(wrong_answer_rate=0.05)
    out = []
    for planner in (POLICY, *REPLANNERS):
        forced: ForcedFailures = "off" if planner == POLICY else "thesis"
        for seed in range(first_seed, first_seed + episodes):
            out.append(
                EpisodeSpec(
                    pieces=pieces,
                    seed=seed,
                    planner=planner,
                    encoding=default_encoding(planner),
                    faults=faults,
                    forced_failures=forced,
                    experiment="comparison" if world == "abstract" else "drake",
                    world=world,  # type: ignore[arg-type]
                    simulations=simulations if planner == POLICY else None,
                    timeout_s=60.0,
                )
            )
    return out


def anytime_specs(
    episodes: int, pieces: int = 10, simulations: Sequence[int] = ANYTIME_SIMULATIONS
) -> list[EpisodeSpec]:
    """pomcp at each budget on the first seeds of the comparison (fewer episodes per point
    as the budget grows: at most ``episodes``, and 10^4 simulations get a fifth of them)."""
    out = []
    for sims in simulations:
        count = max(1, episodes if sims <= 1000 else episodes // (2 if sims <= 3000 else 5))
        for seed in range(count):
            out.append(
                EpisodeSpec(
                    pieces=pieces,
                    seed=seed,
                    planner=POLICY,
                    encoding=default_encoding(POLICY),
                    faults=COMPARISON_FAULTS,
                    forced_failures="off",
                    experiment=f"anytime-{sims}",
                    simulations=sims,
                )
            )
    return out


@dataclass(frozen=True)
class Row:
    """One planner's figures over its episodes (costs over the successful ones)."""

    planner: str
    episodes: int
    successes: int
    mean_cost: float
    ci95: float  # half-width of the normal 95% interval of the mean cost
    questions: float
    replans: float
    decisions: float
    decision_s: float  # mean seconds per decision (a plan, or a policy's step)
    per_action_s: float  # deciding seconds per executed action
    wrong_answers: float
    grasp_failures: float


def row(planner: str, records: Sequence[EpisodeRecord]) -> Row:
    runs = [r.summary for r in records]
    ok = [s for s in runs if s.success]
    costs = [s.executed_cost for s in ok]
    sd = statistics.stdev(costs) if len(costs) > 1 else math.nan
    deciding = sum(s.planning_time_s for s in runs)
    return Row(
        planner=planner,
        episodes=len(runs),
        successes=len(ok),
        mean_cost=statistics.fmean(costs) if costs else math.nan,
        ci95=1.96 * sd / math.sqrt(len(costs)) if len(costs) > 1 else math.nan,
        questions=statistics.fmean(s.questions for s in runs),
        replans=statistics.fmean(s.replans for s in runs),
        decisions=statistics.fmean(s.plans for s in runs),
        decision_s=deciding / max(1, sum(s.plans for s in runs)),
        per_action_s=deciding / max(1, sum(s.actions for s in runs)),
        wrong_answers=statistics.fmean(s.wrong_answers for s in runs),
        grasp_failures=statistics.fmean(s.grasp_failures for s in runs),
    )


def compare(records: Sequence[EpisodeRecord]) -> list[Row]:
    """One row per planner (experiment by experiment, in order of first appearance)."""
    groups: dict[tuple[str, str], list[EpisodeRecord]] = {}
    for r in records:
        groups.setdefault((r.spec.experiment, r.spec.planner), []).append(r)
    return [row(planner, rs) for (_, planner), rs in groups.items()]


def paired_differences(
    records: Sequence[EpisodeRecord], a: str, b: str
) -> tuple[int, float, float]:
    """Over the seeds both planners finished: (count, mean cost of a minus b, its 95%
    half-width), a paired comparison on the same instances and faults."""
    cost: dict[tuple[str, int], float] = {
        (r.spec.planner, r.spec.seed): r.summary.executed_cost for r in records if r.summary.success
    }
    diffs = [cost[(a, s)] - cost[(b, s)] for (p, s) in cost if p == a and (b, s) in cost]
    if len(diffs) < 2:
        return len(diffs), math.nan, math.nan
    half = 1.96 * statistics.stdev(diffs) / math.sqrt(len(diffs))
    return len(diffs), statistics.fmean(diffs), half
