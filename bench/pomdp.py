"""The online POMDP policy against replanning, in closed loop, on the same seeded episodes.

    .venv/bin/python bench/pomdp.py --jobs 2 [--resume]

pomcp (300 simulations per decision), tamp-htn and fast-downward on 200 ten-piece abstract
episodes with faults (wrong answers, grasp failures, poor grasps); an anytime curve of pomcp
at 100 to 10,000 simulations per decision on the first seeds; and the Drake world's ten
seeded episodes: pomcp (and fast-downward) run here, tamp-htn's taken from the run log of
bench/drake_world.py (bench/results/drake-world/episodes.jsonl) where it holds them. The
abstract episodes go to run logs under build/bench-pomdp/, the Drake ones to
bench/results/pomdp-drake/episodes.jsonl (``--resume`` goes on with both). Writes
bench/results/pomdp.md, pomdp.png, pomdp-anytime.png and pomdp.jsonl (one summary per
episode, which tests/pomdp/test_bench.py reruns in part), and the Drake episodes' report
bench/results/pomdp-drake.md (``--drake-only`` runs and writes that part alone:

    .venv/bin/python bench/pomdp.py --drake-only --drake-planners pomcp --jobs 2
).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path

from tamp.bench.episodes import EPISODES_FILE, EpisodeRecord, EpisodeSpec, run_episodes
from tamp.bench.machine import machine_line
from tamp.bench.pomdp import (
    ANYTIME_SIMULATIONS,
    COMPARISON_FAULTS,
    POLICY,
    REPLANNERS,
    Row,
    anytime_gaps,
    anytime_points,
    anytime_specs,
    compare,
    comparison_specs,
    drake_reference_specs,
    drake_specs,
    paired_differences,
    plot_anytime,
    plot_comparison,
    records_in,
)
from tamp.bench.report import markdown_table, reading_lines, script_command, write_markdown

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"


def parse(argv: Sequence[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--episodes", type=int, default=200, help="abstract episodes per planner (default 200)"
    )
    p.add_argument(
        "--anytime-episodes",
        type=int,
        default=20,
        help="episodes per budget up to 1000 simulations, half at 3000, a fifth at 10000 (default 20)",
    )
    p.add_argument(
        "--budgets",
        type=str,
        default=",".join(map(str, ANYTIME_SIMULATIONS)),
        help="the anytime curve's simulations per decision, comma-separated",
    )
    p.add_argument(
        "--simulations",
        type=int,
        default=300,
        help="pomcp's budget in the comparisons (default 300)",
    )
    p.add_argument(
        "--drake-episodes",
        type=int,
        default=10,
        help="Drake episodes per planner (default 10; 0: none)",
    )
    p.add_argument(
        "--drake-planners",
        type=str,
        default=f"{POLICY},fast-downward",
        help="the planners run here in the Drake world (default pomcp,fast-downward)",
    )
    p.add_argument(
        "--drake-only", action="store_true",
        help="run only the Drake episodes and write only their report (--drake-output)",
    )  # fmt: skip
    p.add_argument(
        "--drake-output", type=Path, default=RESULTS / "pomdp-drake.md",
        help="the Drake episodes' report (default bench/results/pomdp-drake.md)",
    )  # fmt: skip
    p.add_argument("--jobs", type=int, default=2, help="episodes at once (default 2)")
    p.add_argument("--resume", action="store_true", help="go on with the run logs")
    p.add_argument(
        "--report-only", action="store_true",
        help="run nothing: write the report from the episodes the run logs hold",
    )  # fmt: skip
    p.add_argument(
        "--runs",
        type=Path,
        default=ROOT / "build" / "bench-pomdp",
        help="the abstract run logs' folder (default build/bench-pomdp)",
    )
    p.add_argument(
        "--drake-runs",
        type=Path,
        default=RESULTS / "pomdp-drake",
        help="the Drake run log's folder (default bench/results/pomdp-drake)",
    )
    p.add_argument(
        "--drake-reference",
        type=Path,
        default=RESULTS / "drake-world" / "episodes.jsonl",
        help="the run log holding tamp-htn's Drake episodes (bench/drake_world.py's)",
    )
    p.add_argument(
        "--reading",
        type=Path,
        default=RESULTS / "pomdp-reading.md",
        help="Markdown appended to the report: the reading of the figures (default "
        "bench/results/pomdp-reading.md, where it exists)",
    )
    p.add_argument("-o", "--output", type=Path, default=RESULTS / "pomdp.md", help="the report")
    return p.parse_args(argv)


def _ci(r: Row) -> str:
    if not r.successes:  # no executed cost to average
        return "-"
    ci = "-" if math.isnan(r.ci95) else f"{r.ci95:.2f}"
    return f"{r.mean_cost:.2f} ± {ci}"


HEADER = ("planner", "success", "cost (mean ± 95%)", "questions", "replans", "decisions",
          "s per decision", "s per action", "wrong answers", "grasp failures")  # fmt: skip


def table(rows: Sequence[Row]) -> list[str]:
    cells = [
        (r.planner, f"{r.successes}/{r.episodes}", _ci(r), f"{r.questions:.2f}",
         f"{r.replans:.2f}", f"{r.decisions:.1f}", f"{r.decision_s:.3f}",
         f"{r.per_action_s:.3f}", f"{r.wrong_answers:.2f}", f"{r.grasp_failures:.2f}")
        for r in rows
    ]  # fmt: skip
    return markdown_table(HEADER, cells)


def pairs_line(records: Sequence[EpisodeRecord], others: Sequence[str]) -> str:
    parts = []
    for b in others:
        n, d, h = paired_differences(records, POLICY, b)
        parts.append(f"vs {b}: {d:+.2f} ± {h:.2f} over {n}" if n else f"vs {b}: no seed")
    return (
        "Paired on the seeds both finished (pomcp's executed cost minus the other's, mean ± 95%): "
        + "; ".join(parts) + "."
    )  # fmt: skip


def abstract_section(args: argparse.Namespace, records: Sequence[EpisodeRecord]) -> list[str]:
    return [
        f"## {args.episodes} ten-piece abstract episodes with faults",
        "",
        f"Seeds 0..{args.episodes - 1}, the same instances, tables, grasps and users for every "
        f"planner. Faults: {COMPARISON_FAULTS.label} (the rates the policy's model assumes). "
        f"pomcp: {args.simulations} simulations per decision, forced failures off (its "
        "ask-or-insert choices are its own); tamp-htn and fast-downward: plan, execute, "
        "replan on every surprise, with the thesis's forced failures. Costs are those executed, "
        "over the successful episodes; a decision is a plan (replanners) or a macro (pomcp); "
        "seconds per decision and per action are means.",
        "",
        *table(compare(records)),
        "",
        pairs_line(records, REPLANNERS),
        "",
        "![comparison](pomdp.png)",
        "",
    ]


def anytime_section(
    args: argparse.Namespace, records: Sequence[EpisodeRecord], comparison: Sequence[EpisodeRecord]
) -> list[str]:
    gaps = anytime_gaps(records, comparison, "tamp-htn")
    rows = [
        (str(s), str(r.episodes), f"{r.successes}/{r.episodes}", _ci(r),
         f"{g[2]:+.2f} ± {g[3]:.2f} over {g[1]}", f"{r.decision_s:.3f}")
        for (s, r), g in zip(anytime_points(records), gaps, strict=True)
    ]  # fmt: skip
    header = ("simulations", "episodes", "success", "cost (mean ± 95%)",
              "minus tamp-htn (same seeds)", "s per decision")  # fmt: skip
    return [
        "## Anytime: executed cost against simulations per decision",
        "",
        f"pomcp on the first seeds of the comparison, the same faults: {args.anytime_episodes} "
        "episodes per budget up to 1000 simulations, half of them at 3000 and a fifth at "
        "10,000 (the CPU time of the larger budgets). The points ran on different seeds, so "
        "their means compare only through the paired gap to tamp-htn's executed cost on the "
        "same seeds (the comparison's episodes).",
        "",
        *markdown_table(header, rows),
        "",
        "![anytime](pomdp-anytime.png)",
        "",
    ]


def drake_section(
    args: argparse.Namespace, records: Sequence[EpisodeRecord], reference: int
) -> list[str]:
    if not records:
        return []
    planners = list(dict.fromkeys(r.spec.planner for r in records))
    ran = "; ".join(
        f"{p} seeds {', '.join(str(r.spec.seed) for r in records if r.spec.planner == p)}"
        for p in planners
    )
    others = [p for p in ("tamp-htn", "fast-downward") if p in planners]
    per_episode = [
        (r.spec.planner, str(r.spec.seed), "yes" if r.summary.success else "no",
         r.summary.failure.splitlines()[0][:90] if r.summary.failure else "",
         str(r.summary.grasp_failures), str(r.summary.replans), f"{r.summary.wall_time_s:.0f}")
        for r in sorted(records, key=lambda r: (planners.index(r.spec.planner), r.spec.seed))
    ]  # fmt: skip
    header = ("planner", "seed", "ok", "failure", "grasp failures", "replans", "wall s")
    return [
        f"## Drake world: seeded ten-piece episodes (seeds 0..{args.drake_episodes - 1} asked)",
        "",
        "The default scene laid out by each seed, as bench/drake_world.py runs tamp-htn; no "
        "wrong answers, grasps and insertions fail by physics. Episodes run: "
        f"{ran} (tamp-htn's {reference} read from {args.drake_reference.relative_to(ROOT)}). "
        f"pomcp: {args.simulations} simulations per decision, forced failures off. Why "
        "episodes fail in this world, whatever the planner: bench/results/drake-world.md "
        "(its reading).",
        "",
        *table(compare(records)),
        "",
        pairs_line(records, others) if others else "",
        "",
        *markdown_table(header, per_episode),
        "",
    ]


def summaries(records: Sequence[EpisodeRecord]) -> str:
    lines = [
        {"experiment": r.spec.experiment, "world": r.spec.world, "planner": r.spec.planner,
         "seed": r.spec.seed, "simulations": r.spec.simulations, "summary": asdict(r.summary)}
        for r in records
    ]  # fmt: skip
    return "".join(json.dumps(s) + "\n" for s in lines)


def episodes(
    specs: Sequence[EpisodeSpec], folder: Path, args: argparse.Namespace
) -> tuple[list[EpisodeRecord], int, float]:
    """The records of ``specs`` (run where the log lacks them, unless --report-only), how
    many could not run, and the wall time the log's calls took."""
    if args.report_only:
        manifest = folder / "evaluation.json"
        wall = json.loads(manifest.read_text())["wall_time_s"] if manifest.exists() else 0.0
        return records_in(folder / EPISODES_FILE, specs), 0, float(wall)
    run = run_episodes(specs, folder, args.jobs, resume=args.resume, force=not args.resume)
    return list(run.records), len(run.lost), run.total_wall_time_s


def drake_part(args: argparse.Namespace, command: str) -> tuple[list[EpisodeRecord], int]:
    """Run (or read) the Drake episodes and write their report (``command`` regenerates
    it); the records and how many episodes could not run."""
    reference = records_in(args.drake_reference, drake_reference_specs(args.drake_episodes))
    drake: list[EpisodeRecord] = []
    lost, wall = 0, 0.0
    if args.drake_episodes > 0:
        planners = args.drake_planners.split(",")
        d_specs = drake_specs(args.drake_episodes, planners, simulations=args.simulations)
        drake, lost, wall = episodes(d_specs, args.drake_runs, args)
    lines = [
        "# The online POMDP policy against replanning in the Drake world",
        "",
        f"`{command}`: {wall:.0f} s of wall time over the calls that ran its episodes. "
        f"Machine: {machine_line()}.",
        "",
        *drake_section(args, [*reference, *drake], len(reference)),
    ]
    lines += reading_lines(args.drake_output)
    if reference or drake:
        write_markdown(args.drake_output, lines)
        print(f"wrote {args.drake_output} ({len(reference) + len(drake)} episodes)")
    return [*reference, *drake], lost


def main(argv: Sequence[str] | None = None) -> int:
    args = parse(argv)
    command = script_command(".venv/bin/python bench/pomdp.py", argv or sys.argv[1:])
    if args.drake_only:
        return 1 if drake_part(args, command)[1] else 0
    start = time.perf_counter()
    specs = comparison_specs(args.episodes, simulations=args.simulations)
    comparison, lost, total = episodes(specs, args.runs / "comparison", args)
    budgets = tuple(int(b) for b in args.budgets.split(","))
    any_specs = anytime_specs(args.anytime_episodes, simulations=budgets)
    anytime, lost2, total2 = episodes(any_specs, args.runs / "anytime", args)
    wall_abstract = total + total2
    drake, lost3 = drake_part(args, command)
    wall = time.perf_counter() - start
    out = args.output
    lines = [
        "# The online POMDP policy against replanning",
        "",
        f"`{command}`: {wall_abstract:.0f} s of wall time "
        f"over the calls that ran its abstract episodes. Machine: {machine_line()}.",
        "",
        f"The Drake world's episodes have their own report: {args.drake_output.name}.",
        "",
        *abstract_section(args, comparison),
        *anytime_section(args, anytime, comparison),
    ]  # fmt: skip
    if args.reading.exists():
        lines += args.reading.read_text().splitlines()
    rows = compare(comparison)
    plot_comparison(rows, out.with_name("pomdp.png"))
    gaps = anytime_gaps(anytime, comparison, "tamp-htn")
    plot_anytime(anytime_points(anytime), gaps, "tamp-htn", out.with_name("pomdp-anytime.png"))
    all_records = [*comparison, *anytime, *drake]
    out.with_suffix(".jsonl").write_text(summaries(all_records))
    write_markdown(out, lines)
    print(f"wrote {out} ({len(all_records)} episodes, {wall:.0f} s)")
    return 1 if lost + lost2 + lost3 else 0


if __name__ == "__main__":
    raise SystemExit(main())
