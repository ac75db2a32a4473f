"""The thesis's chapter 6 experiments, run in the abstract world as one scripted evaluation.

    .venv/bin/python bench/chapter6.py [--episodes 30] [--jobs 2] [--scheduler tcp://...]

Writes bench/results/chapter6.md and chapter6.png. The episodes go to the run log
build/chapter6/episodes.jsonl as they finish (``tamp.bench.episodes.run_episodes``), so
``--resume`` goes on with an interrupted run (by default it starts over). The thesis ran four
experiments on the real robots (section 6.1) and reported qualitative notes on two
(section 6.2); here each is a seeded Monte Carlo evaluation under the same contingencies
(poorly held or missed pieces, a fallible user), so the notes become numbers.
"""

from __future__ import annotations

import argparse
import shutil
from collections.abc import Sequence
from pathlib import Path

from tamp.bench.benchmarks import (
    CHAPTER6_FAULTS,
    CHAPTER6_OPTIMAL,
    chapter6_settings,
    chapter6_specs,
)
from tamp.bench.episode_report import (
    GroupStats,
    compare_guesses,
    failures_section,
    guess_table,
    stats_table,
    summarise,
    write_plots,
)
from tamp.bench.episodes import EpisodeRecord, run_episodes
from tamp.bench.machine import machine_line
from tamp.cli.bench_options import episode_options, write_episode_report

ROOT = Path(__file__).resolve().parents[1]
THESIS = {
    "1.": "Thesis: the number of table observations before acting follows from delta and "
    "eps_max, and rho only adds extra ones; b_min = 0 or 1 makes the system never or always "
    "ask; a precarious grasp shows a low similarity, so even a lone piece is confirmed.",
    "2.": "Thesis: much like several single-piece runs; colour alone identifies each blob.",
    "3.": "Thesis (planned, not run): matrix scaling and the entropy should control the "
    "tendency to ask for feedback. Eq. 4.22: ask exactly when eta(d) >= (1 + zeta)/2 (or "
    "b_min forces it); with the thesis's forced failures (4.3.4) every planner does, "
    "column *as eq. 4.22* (decisions that agree on the live belief / all decisions).",
    "4.": "Thesis (planned, not run): all the elements at once.",
}


def findings(stats: Sequence[GroupStats]) -> list[str]:
    """One line per group on what the thesis looked at: observations, questions, replans."""
    return [
        f"- {g.experiment}, {g.planner}, guess {g.feedback_guess}: "
        f"{g.mean_table_observations:.1f} table observations, "
        f"{g.mean_questions:.2f} questions ({g.decisions_as_predicted}/{g.decisions} "
        f"decisions as eq. 4.22), {g.mean_replans:.2f} replans, "
        f"success {100 * g.success_rate:.0f}%"
        for g in stats
    ]


def render(records: Sequence[EpisodeRecord], wall: float, episodes: int) -> str:
    parts = [
        "# Chapter 6 experiments in the abstract world",
        "",
        f"`bench/chapter6.py --episodes {episodes}`: {len(records)} episodes, "
        f"{wall:.0f} s wall time. Seeds 0..{episodes - 1} for every setting. Faults unless "
        f"noted: {CHAPTER6_FAULTS.label}, poor grasps scale similarities by 0.5-0.8. Costs over "
        f"successful episodes, by the spec's formulas at execution time. Machine: "
        f"{machine_line()}.",
        "",
    ]
    for prefix, title in (("1.", "Test with a single piece"),
                          ("2.", "Test with one piece per colour"),
                          ("3.", "Several pieces of one colour"),
                          ("4.", "Mixed colours, several pieces per colour")):  # fmt: skip
        rows = [r for r in records if r.spec.experiment.startswith(prefix)]
        if not rows:
            continue
        stats = summarise(rows)
        parts += [f"## {prefix} {title}", "", THESIS[prefix], "", "Here:", ""]
        parts += [*findings(stats), "", stats_table(stats, with_experiment=True), ""]
        guesses = compare_guesses(rows)
        if guesses:
            parts += [
                "feedback_guess ml versus any on the same seeds:",
                "",
                guess_table(guesses),
                "",
            ]
    parts += ["## Failures", "", failures_section(records, limit=20)]
    parts += ["", "![chapter 6](chapter6.png)", ""]
    return "\n".join(parts)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    episode_options(ap, "setting", ROOT / "bench" / "results")
    ap.add_argument("--scheduler", default=None, help="tcp://HOST:PORT of a Dask scheduler")
    ap.add_argument("--planner", default="fast-downward", help="satisficing planner")
    ap.add_argument(
        "--optimal",
        default=CHAPTER6_OPTIMAL,
        help="optimal planner for the small experiments ('' skips)",
    )
    ap.add_argument(
        "--resume", action="store_true", help="go on with an interrupted run's episodes"
    )
    args = ap.parse_args(argv)
    cfgs = chapter6_settings(args.planner, args.optimal or None)
    specs = [spec for s in cfgs for spec in chapter6_specs(s, args.episodes, args.timeout)]
    raw = ROOT / "build" / "chapter6"
    if not args.resume:  # a benchmark measures afresh unless told to go on
        shutil.rmtree(raw, ignore_errors=True)
    done = run_episodes(specs, raw, args.jobs, args.scheduler, resume=True)
    if done.lost:
        print(f"{len(done.lost)} episodes could not execute; run again to retry them")
        return 1
    records, wall = list(done.records), done.total_wall_time_s
    args.out.mkdir(parents=True, exist_ok=True)
    for plot in write_plots(records, raw):
        plot.replace(args.out / "chapter6.png")
    text = render(records, wall, args.episodes)
    return write_episode_report(args.out / "chapter6.md", text, len(records), wall)


if __name__ == "__main__":
    raise SystemExit(main())
