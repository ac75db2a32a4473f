"""The report of an evaluation: statistics per setting, the ml/any comparison, the plots.

It reads ``EpisodeRecord``s, wherever they come from (a run log being written, a resumed
one, or records in memory), and writes ``report.md``, ``summary.png`` and the event log of
each failed episode under ``failed/``.
"""

from __future__ import annotations

import json
import math
import re
import statistics
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tamp.bench.episodes import EpisodeRecord
from tamp.executive.events import EpisodeSummary
from tamp.io import write_atomic

# ----------------------------------------------------------------------------- statistics


@dataclass(frozen=True)
class GroupStats:
    """Aggregates of one (experiment, planner, encoding, faults, feedback_guess) group.

    Costs average the successful episodes only (a failed episode's cost is partial).
    """

    experiment: str
    planner: str
    encoding: str
    faults: str
    feedback_guess: str
    episodes: int
    successes: int
    mean_cost: float
    std_cost: float
    mean_replans: float
    mean_questions: float
    mean_table_observations: float
    mean_planning_s: float
    mean_wall_s: float
    grasp_failures: int
    insert_failures: int
    wrong_answers: int
    rotation_misses: int
    inserts: int
    replan_reasons: tuple[tuple[str, int], ...]
    forced_failures: int = 0
    pose_failures: int = 0
    insert_attempts: int = 0
    mean_pose_risk: float = math.nan
    decisions: int = 0
    decisions_as_predicted: int = 0

    @property
    def success_rate(self) -> float:
        return self.successes / self.episodes if self.episodes else math.nan


def _mean(xs: Iterable[float]) -> float:
    values = list(xs)
    return statistics.fmean(values) if values else math.nan


def summarise(records: Sequence[EpisodeRecord]) -> list[GroupStats]:
    groups: dict[tuple[str, str, str, str, str], list[EpisodeSummary]] = {}
    for r in records:
        groups.setdefault(r.group, []).append(r.summary)
    out = []
    for (experiment, planner, encoding, faults, guess), runs in groups.items():
        ok = [s for s in runs if s.success]
        costs = [s.executed_cost for s in ok]
        attempts = sum(s.insert_attempts for s in runs)
        out.append(
            GroupStats(
                experiment=experiment,
                planner=planner,
                encoding=encoding,
                faults=faults,
                feedback_guess=guess,
                episodes=len(runs),
                successes=len(ok),
                mean_cost=_mean(costs),
                std_cost=statistics.stdev(costs) if len(costs) > 1 else math.nan,
                mean_replans=_mean(s.replans for s in runs),
                mean_questions=_mean(s.questions for s in runs),
                mean_table_observations=_mean(s.table_observations for s in runs),
                mean_planning_s=_mean(s.planning_time_s for s in runs),
                mean_wall_s=_mean(s.wall_time_s for s in runs),
                grasp_failures=sum(s.grasp_failures for s in runs),
                insert_failures=sum(s.insert_failures for s in runs),
                wrong_answers=sum(s.wrong_answers for s in runs),
                rotation_misses=sum(s.rotation_misses for s in runs),
                inserts=sum(s.pieces for s in ok),
                replan_reasons=tuple(
                    sorted(sum((Counter(dict(s.replan_reasons)) for s in runs), Counter()).items())
                ),
                forced_failures=sum(s.forced_failures for s in runs),
                pose_failures=sum(s.pose_failures for s in runs),
                insert_attempts=sum(s.insert_attempts for s in runs),
                mean_pose_risk=sum(s.pose_risk for s in runs) / attempts if attempts else math.nan,
                decisions=sum(s.decisions for s in runs),
                decisions_as_predicted=sum(s.decisions_as_predicted for s in runs),
            )
        )
    return out


@dataclass(frozen=True)
class GuessComparison:
    """feedback_guess ml against any on the seeds both solved, within one setting."""

    experiment: str
    planner: str
    faults: str
    seeds: int
    both_succeeded: int
    success_ml: float
    success_any: float
    cost_ml: float
    cost_any: float
    questions_ml: float
    questions_any: float
    replans_ml: float
    replans_any: float


def compare_guesses(records: Sequence[EpisodeRecord]) -> list[GuessComparison]:
    by: dict[tuple[str, str, str], dict[str, dict[int, EpisodeSummary]]] = {}
    for r in records:
        key = (r.spec.experiment, f"{r.spec.planner} ({r.spec.encoding})", r.spec.faults.label)
        by.setdefault(key, {}).setdefault(r.spec.feedback_guess, {})[r.spec.seed] = r.summary
    out = []
    for (experiment, planner, faults), guesses in by.items():
        ml, anyg = guesses.get("ml"), guesses.get("any")
        if not ml or not anyg:
            continue
        seeds = sorted(set(ml) & set(anyg))
        both = [s for s in seeds if ml[s].success and anyg[s].success]
        out.append(
            GuessComparison(
                experiment=experiment,
                planner=planner,
                faults=faults,
                seeds=len(seeds),
                both_succeeded=len(both),
                success_ml=_mean(float(ml[s].success) for s in seeds),
                success_any=_mean(float(anyg[s].success) for s in seeds),
                cost_ml=_mean(ml[s].executed_cost for s in both),
                cost_any=_mean(anyg[s].executed_cost for s in both),
                questions_ml=_mean(ml[s].questions for s in seeds),
                questions_any=_mean(anyg[s].questions for s in seeds),
                replans_ml=_mean(ml[s].replans for s in seeds),
                replans_any=_mean(anyg[s].replans for s in seeds),
            )
        )
    return out


# ----------------------------------------------------------------------------- report


def _f(x: float, digits: int = 2) -> str:
    return "-" if x is None or math.isnan(x) else f"{x:.{digits}f}"


def _setting(g: GroupStats) -> str:
    return f"{g.planner} ({g.encoding})"


def stats_table(stats: Sequence[GroupStats], with_experiment: bool = False) -> str:
    """The Markdown table of a list of group statistics."""
    head = ["planner", "faults", "guess", "episodes", "success", "mean cost (sd)", "replans",
            "questions", "as eq. 4.22", "forced", "table obs", "planning s", "wall s",
            "grasp fail", "insert fail", "pose miss (expected)", "wrong answers",
            "rotation > alpha", "replan reasons"]  # fmt: skip
    if with_experiment:
        head.insert(0, "experiment")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for g in stats:
        miss = f"{g.rotation_misses}/{g.inserts}" if g.inserts else "-"
        agree = f"{g.decisions_as_predicted}/{g.decisions}" if g.decisions else "-"
        pose = "-"
        if g.insert_attempts:
            pose = (f"{g.pose_failures}/{g.insert_attempts} "
                    f"({g.insert_attempts * g.mean_pose_risk:.1f})")  # fmt: skip
        row = [_setting(g), g.faults, g.feedback_guess, str(g.episodes),
               f"{100 * g.success_rate:.1f}%", f"{_f(g.mean_cost)} ({_f(g.std_cost)})",
               _f(g.mean_replans), _f(g.mean_questions), agree, str(g.forced_failures),
               _f(g.mean_table_observations, 1),
               _f(g.mean_planning_s), _f(g.mean_wall_s), str(g.grasp_failures),
               str(g.insert_failures), pose, str(g.wrong_answers), miss,
               ", ".join(f"{k} {n}" for k, n in g.replan_reasons) or "-"]  # fmt: skip
        if with_experiment:
            row.insert(0, g.experiment)
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def guess_table(rows: Sequence[GuessComparison]) -> str:
    head = ["planner", "faults", "seeds", "both solved", "success ml / any",
            "cost ml / any (both solved)", "questions ml / any", "replans ml / any"]  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for c in rows:
        lines.append(
            f"| {c.planner} | {c.faults} | {c.seeds} | {c.both_succeeded} | "
            f"{100 * c.success_ml:.1f}% / {100 * c.success_any:.1f}% | "
            f"{_f(c.cost_ml)} / {_f(c.cost_any)} | {_f(c.questions_ml)} / "
            f"{_f(c.questions_any)} | {_f(c.replans_ml)} / {_f(c.replans_any)} |"
        )
    return "\n".join(lines)


def failures_section(records: Sequence[EpisodeRecord], limit: int = 10) -> str:
    failed = [r for r in records if not r.summary.success]
    if not failed:
        return "No episode failed."
    lines = [f"{len(failed)} episode(s) failed; the first {min(limit, len(failed))}:", ""]
    for r in failed[:limit]:
        where = f"{r.spec.experiment}, " if r.spec.experiment else ""
        lines.append(f"- {where}{r.summary.instance} ({r.spec.planner}, {r.spec.faults.label}, "
                     f"guess {r.spec.feedback_guess}): {r.summary.failure}")  # fmt: skip
    return "\n".join(lines)


def write_report(
    records: Sequence[EpisodeRecord],
    outdir: str | Path,
    title: str = "Evaluation",
    wall_time_s: float | None = None,
    command: str | None = None,
) -> list[Path]:
    """Write report.md, the plots and each failed episode's event log (``failed/``) into
    ``outdir``, next to the run log; return the paths of the report and the plots."""
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    plots = write_plots(records, out)
    failed = [r for r in records if r.log is not None]
    if failed:  # each failed episode's full log, to reproduce and debug it
        (out / "failed").mkdir(exist_ok=True)
        for r in failed:
            s = r.spec
            setting = f"{s.experiment} {s.faults.label} {s.feedback_guess}".lower()
            slug = re.sub(r"[^a-z0-9.]+", "-", setting).strip("-")
            name = f"{r.summary.instance}-{s.planner}-{slug}"
            write_atomic(out / "failed" / f"{name}.json", json.dumps(r.log, indent=1) + "\n")
    report = out / "report.md"
    write_atomic(report, render_report(records, title, wall_time_s, command, plots))
    return [report, *plots]


def render_report(
    records: Sequence[EpisodeRecord],
    title: str,
    wall_time_s: float | None = None,
    command: str | None = None,
    plots: Sequence[Path] = (),
) -> str:
    stats = summarise(records)
    experiments = {g.experiment for g in stats}
    parts = [f"# {title}", ""]
    if command:
        parts += [f"Command: `{command}`", ""]
    pieces = sorted({r.summary.pieces for r in records})
    seeds = sorted({r.spec.seed for r in records})
    seed_range = f"{seeds[0]}..{seeds[-1]}" if seeds else "-"
    parts.append(
        f"{len(records)} episodes in the abstract world; pieces {pieces}; seeds {seed_range}."
    )
    if wall_time_s is not None:
        parts.append(f"Wall time of the whole run: {wall_time_s:.1f} s.")
    parts += [
        "",
        "Success: every piece inserted within the replanning budget. Cost: the executed "
        "cost (spec formulas at execution time, failed actions included), over successful "
        "episodes. Planning s: summed planner wall time per episode. Rotation > alpha: "
        "insertions whose fused rotation estimate was off by more than alpha (eps_rot <= "
        "eps_max bounds this rate). As eq. 4.22: identity decisions (ask, or insert without "
        "asking) that agree with eq. 4.22 on the live belief. Forced: forced failures "
        "(thesis 4.3.4). Pose miss: insertions of the right shape that missed on pose (with "
        "the pose-error model), against the number 1 - (1 - eps_rot)(1 - eps_xyz) predicts.",
        "",
        stats_table(stats, with_experiment=len(experiments) > 1 or "" not in experiments),
        "",
    ]
    guesses = compare_guesses(records)
    if guesses:
        parts += ["## feedback_guess ml versus any (same seeds)", "", guess_table(guesses), ""]
    parts += ["## Failures", "", failures_section(records), ""]
    if any(r.log is not None for r in records):
        parts += ["The event log of each failed episode is in `failed/`.", ""]
    if plots:
        parts += ["## Plots", ""] + [f"![{p.stem}]({p.name})" for p in plots] + [""]
    return "\n".join(parts)


def write_plots(records: Sequence[EpisodeRecord], outdir: Path) -> list[Path]:
    """summary.png: success, cost, replans and questions per group (Agg backend).

    One row per group, labelled by what varies between the groups.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    stats = summarise(records)
    if not stats:
        return []
    parts = [(g.experiment, _setting(g), g.faults, f"guess {g.feedback_guess}") for g in stats]
    varying = [i for i in range(4) if len({p[i] for p in parts}) > 1] or [1]
    labels = [", ".join(p[i] for i in varying) for p in parts]
    groups: dict[tuple[str, str, str, str, str], list[EpisodeSummary]] = {}
    for r in records:
        groups.setdefault(r.group, []).append(r.summary)
    runs = list(groups.values())
    y = np.arange(len(stats))[::-1]  # the first group on top
    fig, axes = plt.subplots(
        1, 4, figsize=(18, 1.2 + 0.32 * len(stats)), sharey=True, constrained_layout=True
    )
    axes[0].barh(y, [100 * g.success_rate for g in stats], color="tab:green")
    axes[0].set_xlabel("success rate (%)")
    axes[0].set_xlim(0, 105)
    costs = [[s.executed_cost for s in rs if s.success] or [math.nan] for rs in runs]
    axes[1].boxplot(costs, positions=y, orientation="horizontal", widths=0.6)
    axes[1].set_xlabel("executed cost (successes)")
    for ax, key, name in ((axes[2], "replans", "replans"), (axes[3], "questions", "questions")):
        values = [[getattr(s, key) for s in rs] for rs in runs]
        sem = [float(np.std(v)) / math.sqrt(len(v)) for v in values]
        ax.barh(y, [_mean(v) for v in values], xerr=sem, capsize=2)
        ax.set_xlabel(f"{name} / episode (mean, s.e.)")
        ax.set_xlim(left=0)
    axes[0].set_yticks(y, labels, fontsize=8)
    for ax in axes:
        ax.grid(axis="x", alpha=0.3)
    path = outdir / "summary.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return [path]
