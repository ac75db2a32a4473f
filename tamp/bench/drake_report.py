"""The Drake world's report, from the records of ``tamp evaluate --world drake`` (each
carries the world's figures, ``tamp.bench.drake_figures``): per episode what happened
physically as the robot sensed it, where the time went, and over every insertion the
belief's predicted chance of success against the physical outcome, binned."""

from __future__ import annotations

import itertools
import math
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tamp.bench.episodes import EpisodeRecord
from tamp.bench.report import markdown_table

BINS = (0.0, 0.5, 0.8, 0.9, 0.95, 0.99, 1.0)
"""Edges of the predicted-success bins (most insertions are predicted above 0.9)."""


def _world(r: EpisodeRecord) -> dict[str, Any]:
    return r.world or {}


def _stat(r: EpisodeRecord, key: str) -> float:
    return float(_world(r).get("stats", {}).get(key, 0.0))


def episode_rows(records: Sequence[EpisodeRecord]) -> list[list[str]]:
    rows = []
    for r in records:
        w, s = _world(r), r.summary
        ins = w.get("insertions", [])
        jams = sum(not i["sensed_in"] for i in ins)
        partial = sum(i["partial"] and not i["sensed_in"] for i in ins)
        sim, sim_wall = float(w.get("sim_time_s", 0.0)), float(w.get("sim_wall_s", math.nan))
        rows.append(
            [
                str(r.spec.seed), "yes" if s.success else "no", str(len(ins)),
                f"{jams} ({partial} partial)", str(sum(i["pushes"] for i in ins)),
                str(int(_stat(r, "drops"))), str(s.grasp_failures),
                str(int(_stat(r, "disturbances"))), str(s.replans), str(s.questions),
                f"{float(w.get('wall_s', s.wall_time_s)):.0f}", f"{sim:.0f}",
                f"{sim / sim_wall:.2f}" if sim_wall > 0 else "-",
                f"{sim / float(w['cpu_s']):.2f}" if w.get("cpu_s") else "-",
            ]
        )  # fmt: skip
    return rows


EPISODE_HEADER = (
    "seed", "ok", "insertions", "failed (sensed)", "pushes", "drops", "grasp fail",
    "pushes by the world", "replans", "questions", "wall s", "sim s", "sim RTF",
    "episode RTF (CPU)",
)  # fmt: skip


def time_rows(records: Sequence[EpisodeRecord]) -> list[list[str]]:
    """Median seconds per episode by part, and each part's share of the wall time."""
    parts: dict[str, list[float]] = {
        "simulation (AdvanceTo)": [], "task planning (planner processes)": [],
        "motion planning (IK, trajectory optimisation)": [], "camera rendering": [],
        "perception (OpenCV pipeline)": [], "the rest (executive, belief, validation, start-up)": [],
    }  # fmt: skip
    for r in records:
        w = _world(r)
        wall = float(w.get("wall_s", r.summary.wall_time_s))
        known = [
            float(w.get("sim_wall_s", 0.0)), r.summary.planning_time_s, _stat(r, "motion_s"),
            _stat(r, "render_s"), _stat(r, "perception_s"),
        ]  # fmt: skip
        for values, v in zip(parts.values(), [*known, wall - sum(known)], strict=True):
            values.append(v)
    walls = [float(_world(r).get("wall_s", r.summary.wall_time_s)) for r in records]
    total = statistics.median(walls) if walls else math.nan
    return [
        [name, f"{statistics.median(v):.1f}", f"{100 * statistics.median(v) / total:.0f}%"]
        for name, v in parts.items()
        if v
    ]


def step_line(records: Sequence[EpisodeRecord]) -> str:
    """What one simulation step costs, and what the contact costs on top of a step at rest."""
    steps = sum(int(_world(r).get("steps", 0)) for r in records)
    cpu = sum(float(_world(r).get("sim_cpu_s", 0.0)) for r in records)
    sim = sum(float(_world(r).get("sim_time_s", 0.0)) for r in records)
    if not steps or not sim:
        return "No simulation steps were recorded."
    return (
        f"The simulator took {steps} steps over {sim:.0f} s simulated, "
        f"{1000 * cpu / steps:.3f} ms of CPU per step ({sim / cpu:.2f}x real time by the "
        "simulator's own CPU clock)."
    )


def insertions(records: Sequence[EpisodeRecord]) -> list[dict[str, Any]]:
    return [i for r in records for i in _world(r).get("insertions", [])]


def reliability(attempts: Sequence[dict[str, Any]]) -> list[tuple[str, int, float, float]]:
    """Per bin of predicted success: (bin, attempts, mean predicted, observed rate)."""
    out = []
    for lo, hi in itertools.pairwise(BINS):
        inside = [
            a for a in attempts
            if math.isfinite(a.get("predicted", math.nan))
            and (lo <= a["predicted"] < hi or (hi == 1.0 and a["predicted"] == 1.0))
        ]  # fmt: skip
        if inside:
            pred = statistics.mean(a["predicted"] for a in inside)
            seen = sum(a["sensed_in"] for a in inside) / len(inside)
            out.append((f"[{lo:g}, {hi:g})", len(inside), pred, seen))
    return out


def expected_calibration_error(attempts: Sequence[dict[str, Any]]) -> float:
    rows = reliability(attempts)
    n = sum(k for _, k, _, _ in rows)
    return sum(k * abs(p - o) for _, k, p, o in rows) / n if n else math.nan


def report_lines(
    records: Sequence[EpisodeRecord], title: str, command: str, machine: str
) -> list[str]:
    ok = sum(r.summary.success for r in records)
    attempts = insertions(records)
    wall = [float(_world(r).get("wall_s", r.summary.wall_time_s)) for r in records]
    cpu = [float(_world(r).get("cpu_s", math.nan)) for r in records]
    sim = [float(_world(r).get("sim_time_s", 0.0)) for r in records]
    sim_wall = [float(_world(r).get("sim_wall_s", math.nan)) for r in records]
    lines = [
        f"# {title}",
        "",
        f"`{command}`  ",
        f"Machine: {machine}.",
        "",
        f"**{ok} of {len(records)} episodes succeeded.** Medians per episode: "
        f"{statistics.median(wall):.0f} s wall ({statistics.median(cpu):.0f} s CPU), "
        f"{statistics.median(sim):.0f} s simulated; the simulation at "
        f"{statistics.median(s / w for s, w in zip(sim, sim_wall, strict=True)):.2f}x real "
        f"time by the wall clock inside the simulator, the whole episode at "
        f"{statistics.median(s / c for s, c in zip(sim, cpu, strict=True)):.2f}x by its CPU time.",
        "",
        "Insertion is physical: the piece passes the hollow ball's hole or jams by contact, the "
        "robot tells which from its joint encoders (a push that runs its course is in; one that "
        "stops at the force limit jammed, *partial* when it got 2 mm past the rim first). A "
        "failed insertion is retried by the executive after a replan.",
        "",
        *markdown_table(EPISODE_HEADER, episode_rows(records)),
        "",
        "## Where the time goes",
        "",
        *markdown_table(["part", "median s per episode", "share of wall"], time_rows(records)),
        "",
        step_line(records),
        "",
        "## Predicted against observed insertion success",
        "",
        f"{len(attempts)} insertion attempts. Predicted: the belief's chance of success just "
        "before the insertion, P(M) x (1 - eps_xyz)(1 - eps_rot); observed: the physical "
        "outcome as sensed. Expected calibration error "
        f"{expected_calibration_error(attempts):.3f}.",
        "",
        *markdown_table(
            ["predicted", "attempts", "mean predicted", "observed"],
            [[b, str(k), f"{p:.3f}", f"{o:.3f}"] for b, k, p, o in reliability(attempts)],
        ),
        "",
        "## Failures",
        "",
    ]
    failed = [r for r in records if not r.summary.success]
    lines += [f"- seed {r.spec.seed}: {r.summary.failure}" for r in failed] or ["- none"]
    lines += [
        "",
        "Where the pieces the robot dropped or gave up truly lay (the simulator's truth, "
        "which no decision reads):",
        "",
    ]
    lines += [
        f"- seed {r.spec.seed}: {loss['blob']} ({loss['true_shape'] or 'unknown'}) "
        f"{loss['event']}, {loss['where']}"
        for r in records
        for loss in _world(r).get("losses", [])
    ] or ["- none"]
    return lines + _sensed_against_true(attempts)


def _sensed_against_true(attempts: Sequence[dict[str, Any]]) -> list[str]:
    """The insertions the robot sensed otherwise than they truly ended (the experimenter's
    record), and which of its sensed passes were in the ball by the episode's end."""
    wrong = [i for i in attempts if i["sensed_in"] != i["true_in"]]
    late = [i for i in wrong if i["sensed_in"] and i.get("in_ball_at_end")]
    lines = [
        "",
        f"Sensed against true outcome: {len(attempts) - len(wrong)} of {len(attempts)} "
        "insertions were sensed as they really ended (in the ball or not) at the release "
        f"check, just after the fingers opened; {len(late)} of the others were "
        "sensed in, still sliding through the hole then, and inside the ball by the "
        "episode's end.",
    ]
    lines += [
        f"- {i['blob']} into {i['cavity']}: sensed {'in' if i['sensed_in'] else 'not in'}, "
        f"truly {'in' if i['true_in'] else 'not in'} (deepest {i['deepest_mm']:.1f} mm, tilt "
        f"{i['tilt_deg']:.1f} deg; bottom {i['true_depth_mm']:.1f} mm past the collar"
        f"{', in the ball by the end' if i.get('in_ball_at_end') else ''})"
        for i in wrong
    ]
    return lines


def reliability_plot(records: Sequence[EpisodeRecord], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = reliability(insertions(records))
    fig, ax = plt.subplots(figsize=(4.2, 4.0))
    ax.plot([0, 1], [0, 1], color="0.6", lw=1, ls="--", label="calibrated")
    ax.scatter([p for _, _, p, _ in rows], [o for _, _, _, o in rows],
               s=[12 + 4 * k for _, k, _, _ in rows], color="C0", label="bins (size: attempts)")  # fmt: skip
    ax.set_xlabel("predicted insertion success")
    ax.set_ylabel("observed (physical, sensed)")
    ax.set_xlim(0, 1.02)
    ax.set_ylim(0, 1.02)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
