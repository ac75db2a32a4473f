"""Seeded episodes in the Drake world: success, wall and simulated time, where the time goes.

    .venv/bin/python bench/drake_world.py --episodes 10 --pieces 10 --seed 0 \
        -o bench/results/drake-world.md

Each episode builds its DrakeWorld (seeded layout, the instance from the first table look)
and runs the executive with tamp-htn on the htn encoding. Reported per episode: success,
wall time, simulated time, the simulation's real-time factor (simulated time over the wall
time inside the simulator), replans, questions, grasp and insertion failures, and the wall
time in planning, motion planning, perception (rendering plus the pipeline) and simulation.
CPU seconds are given beside wall seconds: on a shared machine they are the fairer cost.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

from tqdm import tqdm

from tamp.bench.machine import machine_line
from tamp.executive.loop import ExecutiveConfig, run_episode
from tamp.worlds.drake import DrakeConfig, DrakeWorld


def one(pieces: int, seed: int, timeout_s: float) -> dict[str, object]:
    wall0, cpu0 = time.perf_counter(), time.process_time()
    with DrakeWorld(DrakeConfig(pieces=pieces, seed=seed)) as world:
        build_s = time.perf_counter() - wall0
        executive = ExecutiveConfig(planner="tamp-htn", encoding="htn", timeout_s=timeout_s)
        episode = run_episode(world, executive)
        s, w = episode.summary, world.stats
        sim = world.sim.stats
    return {
        "seed": seed,
        "success": s.success,
        "failure": s.failure,
        "wall_s": time.perf_counter() - wall0,
        "cpu_s": time.process_time() - cpu0,
        "build_s": build_s,
        "sim_time_s": sim.sim_time,
        "sim_wall_s": sim.wall_time,
        "rtf": sim.realtime_factor,
        "replans": s.replans,
        "questions": s.questions,
        "actions": s.actions,
        "grasp_failures": s.grasp_failures,
        "insert_failures": s.insert_failures,
        "planning_s": s.planning_time_s,
        "motion_s": w.motion_s,
        "perception_s": w.perception_s + w.render_s,
        "motion_failures": w.motion_failures,
        "search_steps": w.search_steps,
        "sim_cpu_s": sim.cpu_time,
    }


def _median(rows: list[dict[str, object]], key: str) -> float:
    return statistics.median(float(r[key]) for r in rows)  # type: ignore[arg-type]


def report(rows: list[dict[str, object]], args: argparse.Namespace, machine: str) -> str:
    cpu_rtf = statistics.median(float(r["sim_time_s"]) / float(r["sim_cpu_s"]) for r in rows)  # type: ignore[arg-type]
    ok = sum(bool(r["success"]) for r in rows)
    head = (
        "| seed | ok | wall s | cpu s | sim s | RTF | replans | questions | grasp fail | "
        "insert fail | planning s | motion s | perception s | simulation s |"
    )
    lines = [
        "# Drake world: seeded episodes",
        "",
        f"`.venv/bin/python bench/drake_world.py --episodes {args.episodes} --pieces "
        f"{args.pieces} --seed {args.seed} -o {args.output}`",
        "",
        f"Machine: {machine}. Planner tamp-htn (htn encoding), "
        f"{args.pieces} pieces per episode, seeds {args.seed}..{args.seed + args.episodes - 1}.",
        "",
        f"**{ok} of {len(rows)} episodes succeeded.** Medians over the episodes: "
        f"{_median(rows, 'wall_s'):.0f} s wall ({_median(rows, 'cpu_s'):.0f} s CPU) per episode, "
        f"{_median(rows, 'sim_time_s'):.0f} s simulated, the simulation alone at "
        f"{_median(rows, 'rtf'):.2f}x real time (simulated time over its wall time; "
        f"{cpu_rtf:.2f}x over its CPU time); "
        f"{_median(rows, 'search_steps'):.0f} insertion search steps per episode.",
        "",
        head,
        "|" + "---|" * 14,
    ]
    for r in rows:
        lines.append(
            f"| {r['seed']} | {'yes' if r['success'] else 'no'} | {r['wall_s']:.0f} | "
            f"{r['cpu_s']:.0f} | {r['sim_time_s']:.0f} | {r['rtf']:.2f} | {r['replans']} | "
            f"{r['questions']} | {r['grasp_failures']} | {r['insert_failures']} | "
            f"{r['planning_s']:.1f} | {r['motion_s']:.1f} | {r['perception_s']:.1f} | "
            f"{r['sim_wall_s']:.0f} |"
        )
    lines += ["", "Failures:", ""]
    lines += [f"- seed {r['seed']}: {r['failure']}" for r in rows if not r["success"]] or ["- none"]
    lines += ["", "Raw rows (JSON):", "", "```"]
    lines += [json.dumps(r) for r in rows]
    lines += ["```", ""]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=10, help="episodes, one seed each (default 10)")
    ap.add_argument("--pieces", type=int, default=10, help="pieces per episode (default 10)")
    ap.add_argument(
        "--seed", type=int, default=0, help="first seed; episode i uses seed + i (default 0)"
    )
    ap.add_argument(
        "--timeout", type=float, default=60.0, help="seconds per planning call (default 60)"
    )
    ap.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("bench/results/drake-world.md"),
        help="report to write (default bench/results/drake-world.md)",
    )
    args = ap.parse_args()
    rows = []
    seeds = range(args.seed, args.seed + args.episodes)
    for seed in tqdm(seeds, desc="episodes", unit="episode"):
        rows.append(one(args.pieces, seed, args.timeout))
        tqdm.write(json.dumps(rows[-1]))
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(report(rows, args, machine_line()))
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
