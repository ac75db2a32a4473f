"""Benchmark of the simulation runtime (tamp.sim.simulation): real-time factor, tracking,
grasp success.

    .venv/bin/python bench/sim.py [--seeds 3] [-o bench/results/sim.md]

Writes the Markdown report, ``sim.json`` beside it (tests/sim/test_bench_sim.py reruns its
first grasp trial) and ``replay.png``, a headless-Chromium screenshot of the Meshcat replay
of one recorded pick (the replay itself goes to build/sim-replay.html).

Real-time factors are simulated time over the time spent inside ``Simulator.AdvanceTo``
(the simulation alone: no IK, no rendering), given in CPU seconds of this process and in
wall seconds: on a shared machine the CPU figure is the one another load disturbs least.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import statistics
import tempfile
import time
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import numpy as np

from tamp.domain.shapes import SHAPE_IDS
from tamp.sim import station as st
from tamp.sim.browser import chromium, screenshot
from tamp.sim.controllers import BANDWIDTH, MIN_STIFFNESS, Control
from tamp.sim.models import offline_environment
from tamp.sim.physics_benchmark import PickerIK, PickTrial, joint_move, pick_and_carry
from tamp.sim.recording import start_meshcat
from tamp.sim.scenario import CameraParams, PiecePose, Scenario, ScenarioError, default_scenario
from tamp.sim.simulation import SimConfig, SimStation

MOVE = np.array([0.5, 0.3, -0.3, -0.4, 0.5, 0.5, 0.8])
JITTER = 0.01
"""m: seeded layouts move each default piece by up to this in x and y."""


def scene(seed: int | None, time_step: float = 0.004) -> Scenario:
    """The default ten pieces; for a seed, each jittered and turned at random."""
    base = replace(default_scenario(), camera=CameraParams(enabled=False), time_step=time_step)
    if seed is None:
        return base
    rng = np.random.default_rng(seed)
    while True:
        pieces = tuple(
            PiecePose(p.shape, p.x + rng.uniform(-JITTER, JITTER),
                      p.y + rng.uniform(-JITTER, JITTER), float(rng.uniform(0.0, 360.0)))
            for p in base.pieces
        )  # fmt: skip
        try:
            return replace(base, pieces=pieces)
        except ScenarioError:
            continue


def rtf(sim: SimStation, since: tuple[float, float, float]) -> dict[str, float]:
    s0, c0, w0 = since
    stats = sim.stats
    return {
        "sim_s": stats.sim_time - s0,
        "cpu_rtf": (stats.sim_time - s0) / max(stats.cpu_time - c0, 1e-9),
        "wall_rtf": (stats.sim_time - s0) / max(stats.wall_time - w0, 1e-9),
    }


def mark(sim: SimStation) -> tuple[float, float, float]:
    return sim.stats.sim_time, sim.stats.cpu_time, sim.stats.wall_time


def trial_row(seed: int | None, sim: SimStation, label: str, t: PickTrial) -> dict[str, Any]:
    return {"seed": seed, "shape": sim.truth.shape_of(label), **asdict(t), "success": t.success}


def picks(
    sim: SimStation, ik: PickerIK, seed: int | None, shapes: tuple[str, ...]
) -> tuple[list[dict[str, Any]], dict[str, float]]:
    since = mark(sim)
    rows = [trial_row(seed, sim, label, pick_and_carry(sim, ik, label)) for label in shapes]
    return rows, rtf(sim, since)


def tracking(control: Control) -> dict[str, float]:
    sim = SimStation(scene(None), SimConfig(control=control))
    out: dict[str, float] = {}
    since = mark(sim)
    errors = []
    for arm in (st.PICKER, st.CATCHER):
        q0 = sim.arm_positions(arm)
        errors.append(sim.follow(arm, joint_move(q0, q0 + MOVE, 2.0)))
        errors.append(sim.follow(arm, joint_move(sim.arm_positions(arm), q0, 2.0)))
    out["max_error"] = max(e.max_error for e in errors)
    out["rms_error"] = math.sqrt(statistics.mean(e.rms_error**2 for e in errors))
    out["final_error"] = max(e.final_error for e in errors)
    out.update(rtf(sim, since))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3, help="seeded ten-piece layouts")
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("bench/results/sim.md"),
        help="report to write; sim.json and replay.png go beside it (default bench/results/sim.md)",
    )
    parser.add_argument(
        "--replay",
        type=Path,
        default=Path("build/sim-replay.html"),
        help="Meshcat replay of the pick cycles (default build/sim-replay.html)",
    )
    parser.add_argument(
        "--shapes",
        type=int,
        default=len(SHAPE_IDS),
        help="pick only the first N shapes, for smoke runs (default all ten)",
    )
    args = parser.parse_args()
    shapes = tuple(s for s in SHAPE_IDS if s == "triangle") + tuple(
        s for s in SHAPE_IDS if s != "triangle"
    )
    shapes = shapes[: args.shapes]
    cache = Path(tempfile.mkdtemp(prefix="tamp-bench-sim-"))
    os.environ.update(offline_environment(cache, allow="meshcat"))
    begin = time.perf_counter()
    ik = PickerIK()
    results: dict[str, Any] = {
        "machine": f"{platform.node()} ({os.cpu_count()} CPUs), load {os.getloadavg()[0]:.1f}",
        "config": {"time_step": 0.004, "control": "pd", "bandwidth": BANDWIDTH,
                   "min_stiffness": MIN_STIFFNESS, **asdict(SimConfig())},
    }  # fmt: skip

    # 1. The simulation alone, default scene.
    sim = SimStation(scene(None))
    since = mark(sim)
    sim.advance(5.0)
    results["idle"] = rtf(sim, since)
    since = mark(sim)
    for arm in (st.PICKER, st.CATCHER):
        q0 = sim.arm_positions(arm)
        sim.follow(arm, joint_move(q0, q0 + MOVE, 2.0))
        sim.follow(arm, joint_move(sim.arm_positions(arm), q0, 2.0))
    results["arms_moving"] = rtf(sim, since)
    trials, results["picks"] = picks(sim, ik, None, shapes)
    results["picks"]["mean_awake"] = sim.stats.mean_awake

    # 2. Seeded layouts: grasp success.
    for seed in range(args.seeds):
        rows, _ = picks(SimStation(scene(seed)), ik, seed, shapes)
        trials += rows
    results["trials"] = trials

    # 3. What the choices buy: no sleeping, other steps, the other controller, recording.
    variants: dict[str, Any] = {}
    for name, scenario, config in (
        ("no sleeping", scene(None), SimConfig(sleep=False)),
        ("2 ms step", scene(None, 0.002), SimConfig()),
        ("8 ms step", scene(None, 0.008), SimConfig()),
        ("inverse dynamics controller", scene(None), SimConfig(control=Control.INVERSE_DYNAMICS)),
    ):
        v = SimStation(scenario, config)
        since = mark(v)
        t = pick_and_carry(v, ik, "triangle")
        variants[name] = {**rtf(v, since), "success": t.success, "slip": t.slip,
                          "max_tracking_error": t.max_tracking_error}  # fmt: skip
    meshcat = start_meshcat()
    recorded = SimStation(scene(None), meshcat=meshcat)
    recorded.start_recording(live=False)
    since = mark(recorded)
    t = pick_and_carry(recorded, ik, "triangle")
    variants["Meshcat recording (30 fps)"] = {**rtf(recorded, since), "success": t.success,
        "slip": t.slip, "max_tracking_error": t.max_tracking_error}  # fmt: skip
    replay = recorded.save_replay(args.replay)
    results["variants"] = variants
    results["replay"] = {"path": str(args.replay), "bytes": replay.size, "sim_s": recorded.time}
    png = args.output.with_name("replay.png")
    if chromium() is not None:
        screenshot(args.replay, png, size=(1280, 800))
        results["screenshot"] = png.name

    # 4. Tracking, both controllers.
    results["tracking"] = {c.value: tracking(c) for c in Control}
    results["wall_s"] = time.perf_counter() - begin
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.with_suffix(".json").write_text(json.dumps(results, indent=1) + "\n")
    args.output.write_text(report(results))
    print(f"wrote {args.output} ({results['wall_s']:.0f} s)")


def report(r: dict[str, Any]) -> str:
    trials = r["trials"]
    ok = sum(t["success"] for t in trials)
    slips = [t["slip"] * 1000 for t in trials if t["success"]]
    turns = [t["turn_deg"] for t in trials if t["success"]]
    lines = [
        "# Simulation runtime benchmark",
        "",
        "`.venv/bin/python bench/sim.py` (writes this file, sim.json and replay.png).",
        f"Machine: {r['machine']} at the start; {r['wall_s'] / 60:.0f} min in all.",
        "Real-time factor = simulated time / time inside `Simulator.AdvanceTo` (the simulation",
        "alone), in CPU seconds of the process and in wall seconds; the machine is shared, so",
        "the wall figure is lower by whatever else runs.",
        "",
        "Setup: both WAMs under PD actuators with an inverse-dynamics feed-forward, the",
        "gripper, ten pieces (compliant hydroelastic) on the table, 4 ms step, SAP (lagged),",
        "still pieces asleep.",
        "",
        "## Real-time factor",
        "",
        "| phase | simulated s | RTF (CPU) | RTF (wall) |",
        "|---|---|---|---|",
    ]
    for name, key in (("both arms holding, ten pieces resting", "idle"),
                      ("each arm in turn moving 2 s out and back", "arms_moving"),
                      ("ten pick cycles (grasp, lift, carry, put back)", "picks")):  # fmt: skip
        x = r[key]
        lines.append(f"| {name} | {x['sim_s']:.1f} | {x['cpu_rtf']:.2f} | {x['wall_rtf']:.2f} |")
    lines += [
        "",
        f"During the pick cycles {r['picks']['mean_awake']:.2f} pieces were awake on average.",
        "",
        "## What the choices buy (one pick cycle of the triangle)",
        "",
        "| variant | simulated s | RTF (CPU) | RTF (wall) | success | slip (mm) | max tracking error (rad) |",
        "|---|---|---|---|---|---|---|",
    ]
    base = next(t for t in trials if t["seed"] is None and t["shape"] == "triangle")
    lines.append(
        f"| default (from the ten cycles) | {base['sim_time']:.1f} | - | - | "
        f"{'yes' if base['success'] else 'no'} | {base['slip'] * 1000:.2f} | "
        f"{base['max_tracking_error']:.4f} |"
    )
    for name, v in r["variants"].items():
        lines.append(
            f"| {name} | {v['sim_s']:.1f} | {v['cpu_rtf']:.2f} | {v['wall_rtf']:.2f} | "
            f"{'yes' if v['success'] else 'no'} | {v['slip'] * 1000:.2f} | "
            f"{v['max_tracking_error']:.4f} |"
        )
    lines += [
        "",
        "## Tracking (each arm 2 s out by up to 0.8 rad per joint and back)",
        "",
        "| controller | max error (rad) | RMS error (rad) | after settling (rad) | RTF (CPU) |",
        "|---|---|---|---|---|",
    ]
    for name, t in r["tracking"].items():
        lines.append(
            f"| {name} | {t['max_error']:.4f} | {t['rms_error']:.4f} | {t['final_error']:.1e} | "
            f"{t['cpu_rtf']:.2f} |"
        )
    lines += [
        "",
        "The errors are sampled every 10 ms against the reference at that instant; about",
        "2 mrad of the maximum is the step's own lag (joint speed times half a 4 ms step).",
        "",
        "## Grasp success",
        "",
        f"{len(trials)} pick cycles: the ten shapes in the default layout and in "
        f"{len({t['seed'] for t in trials} - {None})} seeded layouts (each piece moved up to "
        f"{JITTER * 1000:.0f} mm and turned at random).",
        "Success (held after closing, lifted with the gripper, slipped under 5 mm in the",
        f"hand over lift and carry, fell out when opened): **{ok} of {len(trials)}**.",
        f"Slip of the successful ones: median {statistics.median(slips):.2f} mm, max "
        f"{max(slips):.2f} mm; turn in the hand: median {statistics.median(turns):.2f} deg, "
        f"max {max(turns):.2f} deg.",
        "",
        "| seed | shape | success | slip (mm) | turn (deg) | max tracking error (rad) |",
        "|---|---|---|---|---|---|",
    ]
    for t in trials:
        seed = "default" if t["seed"] is None else t["seed"]
        lines.append(
            f"| {seed} | {t['shape']} | {'yes' if t['success'] else 'no'} | "
            f"{t['slip'] * 1000:.2f} | {t['turn_deg']:.2f} | {t['max_tracking_error']:.4f} |"
        )
    rep = r["replay"]
    lines += [
        "",
        "## Replay",
        "",
        f"One recorded pick cycle ({rep['sim_s']:.1f} s simulated, 30 frames/s) makes a "
        f"{rep['bytes'] / 1e6:.1f} MB self-contained HTML file.",
    ]
    if "screenshot" in r:
        lines.append(f"Headless Chromium's screenshot of it: `{r['screenshot']}`.")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
