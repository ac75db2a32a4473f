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
from pathlib import Path

from tamp.bench.episodes import EpisodeRecord, EpisodeSpec, default_encoding
from tamp.bench.runlog import read_runs
from tamp.domain.generate import generate
from tamp.executive.events import PlanEvent
from tamp.executive.loop import ExecutiveConfig, run_episode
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
    episodes: int, pieces: int = 10, simulations: int = DEFAULT_SIMULATIONS, first_seed: int = 0
) -> list[EpisodeSpec]:
    """pomcp against the replanners on the same seeded abstract episodes with faults. The
    policy runs with forced failures off (its ask-or-insert choices are its own); the
    replanners with the thesis's, which make them follow eq. 4.22 (docs/domain.md section 5)."""
    out = []
    for planner in (POLICY, *REPLANNERS):
        for seed in range(first_seed, first_seed + episodes):
            out.append(
                EpisodeSpec(
                    pieces=pieces,
                    seed=seed,
                    planner=planner,
                    encoding=default_encoding(planner),
                    faults=COMPARISON_FAULTS,
                    forced_failures="off" if planner == POLICY else "thesis",
                    experiment="comparison",
                    simulations=simulations if planner == POLICY else None,
                    timeout_s=60.0,
                )
            )
    return out


def drake_specs(
    episodes: int,
    planners: Sequence[str] = (POLICY, "fast-downward"),
    pieces: int = 10,
    simulations: int = DEFAULT_SIMULATIONS,
) -> list[EpisodeSpec]:
    """The Drake world's comparison: seeds 0..episodes-1 of the default scene, as
    bench/drake_world.py runs tamp-htn (``drake_reference_specs``), for other planners
    (pomcp with forced failures off, its budget in simulations)."""
    return [
        EpisodeSpec(
            pieces,
            seed,
            planner,
            default_encoding(planner),
            world="drake",
            forced_failures="off" if planner == POLICY else "thesis",
            simulations=simulations if planner == POLICY else None,
        )
        for planner in planners
        for seed in range(episodes)
    ]


def drake_reference_specs(episodes: int, pieces: int = 10) -> list[EpisodeSpec]:
    """tamp-htn's Drake episodes exactly as bench/drake_world.py writes them."""
    return [EpisodeSpec(pieces, seed, "tamp-htn", "htn", world="drake") for seed in range(episodes)]


def records_in(log: Path, specs: Sequence[EpisodeSpec]) -> list[EpisodeRecord]:
    """The records of ``specs`` a run log holds (read only), in the specs' order."""
    found = {r["run_id"]: r for r in read_runs(log)}
    return [EpisodeRecord.from_json(found[s.run_id]) for s in specs if s.run_id in found]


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
    if not diffs:
        return 0, math.nan, math.nan
    if len(diffs) == 1:  # a mean, but no spread to bound it
        return 1, diffs[0], math.nan
    half = 1.96 * statistics.stdev(diffs) / math.sqrt(len(diffs))
    return len(diffs), statistics.fmean(diffs), half


def anytime_points(records: Sequence[EpisodeRecord]) -> list[tuple[int, Row]]:
    """(simulations per decision, the row of its episodes), by budget."""
    groups: dict[int, list[EpisodeRecord]] = {}
    for r in records:
        if r.spec.simulations is not None:
            groups.setdefault(r.spec.simulations, []).append(r)
    return [(sims, row(POLICY, rs)) for sims, rs in sorted(groups.items())]


def plot_comparison(rows: Sequence[Row], path: Path) -> Path:
    """Executed cost (mean, 95% interval) and success rate per planner."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.4))
    names = [r.planner for r in rows]
    ax.bar(names, [r.mean_cost for r in rows], yerr=[r.ci95 for r in rows], capsize=4,
           color="#8ab")  # fmt: skip
    ax.set_ylabel("executed cost (successful episodes)")
    lo = min(r.mean_cost - 3 * r.ci95 for r in rows)
    ax.set_ylim(max(0.0, lo), None)
    bx.bar(names, [r.successes / r.episodes for r in rows], color="#ba8")
    bx.set_ylabel("success rate")
    bx.set_ylim(0, 1.05)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def anytime_gaps(
    anytime: Sequence[EpisodeRecord], comparison: Sequence[EpisodeRecord], other: str
) -> list[tuple[int, int, float, float]]:
    """Per budget: (simulations, seeds, mean, 95% half-width) of pomcp's executed cost minus
    ``other``'s in the comparison, over the seeds both finished: the anytime points ran on
    different numbers of seeds, so only the paired gap compares them."""
    theirs = [r for r in comparison if r.spec.planner == other]
    out = []
    for sims, _ in anytime_points(anytime):
        at = [r for r in anytime if r.spec.simulations == sims]
        out.append((sims, *paired_differences([*at, *theirs], POLICY, other)))
    return out


def plot_anytime(
    points: Sequence[tuple[int, Row]], gaps: Sequence[tuple[int, int, float, float]], other: str,
    path: Path,
) -> Path:  # fmt: skip
    """pomcp's executed cost minus ``other``'s on the same seeds, and the seconds per
    decision, against simulations per decision."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.4))
    ax.errorbar([g[0] for g in gaps], [g[2] for g in gaps], yerr=[g[3] for g in gaps],
                marker="o", capsize=4, label="pomcp")  # fmt: skip
    ax.axhline(0.0, linestyle="--", color="grey", label=other)
    ax.set_xscale("log")
    ax.set_xlabel("simulations per decision")
    ax.set_ylabel(f"executed cost minus {other}'s\n(same seeds, mean, 95%)")
    ax.legend(fontsize=8)
    xs = [s for s, _ in points]
    bx.plot(xs, [r.decision_s for _, r in points], marker="o")
    bx.set_xscale("log")
    bx.set_yscale("log")
    bx.set_xlabel("simulations per decision")
    bx.set_ylabel("seconds per decision (mean)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
