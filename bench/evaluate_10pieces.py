"""The ten-piece Monte Carlo evaluation of both planners, with pose errors, as one script.

    .venv/bin/python bench/evaluate_10pieces.py [--episodes 30] [--jobs 2]

Writes bench/results/evaluate-10pieces.md and evaluate-10pieces.jsonl (one summary per
episode, which tests/bench/test_committed_results.py reruns in part). Every episode:
ten pieces, default parameters, perception noise 0.05, a user wrong with rate 0.05, the
pose-error model on (an insertion of the right shape misses with a chance that grows
with the position and rotation error left in the belief), the thesis's forced failures.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path

from tamp import belief as bq
from tamp.bench.benchmarks import TEN_PIECE_FAULTS, ten_piece_specs
from tamp.bench.episode_report import failures_section, stats_table, summarise
from tamp.bench.episodes import EpisodeRecord, evaluate
from tamp.bench.machine import machine_line
from tamp.cli.bench_options import episode_options, write_episode_report
from tamp.domain.params import Params

ROOT = Path(__file__).resolve().parents[1]


def render(records: Sequence[EpisodeRecord], wall: float, episodes: int) -> str:
    p = Params()
    k, m = bq.k_min(p), bq.m_min(p)
    predicted = 1 - (1 - bq.eps_rot(m, p)) * (1 - bq.eps_xyz(k, p))
    stats = summarise(records)
    lines = [
        "# Ten pieces in the abstract world: both planners, pose errors, forced failures",
        "",
        f"`bench/evaluate_10pieces.py --episodes {episodes}`: {len(records)} episodes, "
        f"{wall:.0f} s wall time, seeds 0..{episodes - 1} (the same instances, tables and "
        f"users for both planners). Faults: {TEN_PIECE_FAULTS.label}; forced failures: thesis. "
        f"Machine: {machine_line()}.",
        "",
        stats_table(stats),
        "",
        "- Questions: with the thesis's forced failures both planners ask where eq. 4.22 "
        "says, on the live belief (column *as eq. 4.22*: decisions that agree / all "
        "decisions); fast-downward (lama-first, cost-blind in effect) gets there through "
        "forced failures, tamp-htn (optimal) plans it.",
        f"- Pose misses: the belief promises at most 1 - (1 - eps_rot(m_min))(1 - "
        f"eps_xyz(k_min)) = {predicted:.4f} per insertion at the least levels (eps_max = "
        f"{p.eps_max}); the column gives misses / insertion attempts and, in brackets, the "
        "number the belief at each attempt predicts. Each miss was replanned (reason "
        "pose-miss): the shape kept, the piece shown again.",
        "",
    ]
    lines += ["## Failures", "", failures_section(records, limit=20)]
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    episode_options(ap, "planner", ROOT / "bench" / "results")
    args = ap.parse_args(argv)
    start = time.perf_counter()
    records = evaluate(ten_piece_specs(args.episodes, args.timeout), args.jobs)
    wall = time.perf_counter() - start
    args.out.mkdir(parents=True, exist_ok=True)
    rows = [{"spec": asdict(r.spec), "summary": asdict(r.summary)} for r in records]
    (args.out / "evaluate-10pieces.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    text = render(records, wall, args.episodes)
    return write_episode_report(args.out / "evaluate-10pieces.md", text, len(records), wall)


if __name__ == "__main__":
    raise SystemExit(main())
