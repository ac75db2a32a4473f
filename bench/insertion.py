"""Physical insertion against the geometric judgement: a sweep of offsets and turns.

    .venv/bin/python bench/insertion.py          # bench/results/insertion.md and .json

For each shape, one Drake world picks the piece, shows it, presents its cavity and pushes
it once at every commanded (offset along the pads, turn about the axis), backing out each
time (``tamp.bench.insertion_sweep``). Each push is decided twice: by what the robot felt
(``sensed in``) and by the outlines on the true start pose (``judge``). The report gives the
agreement per shape, every disagreement, and what a push costs.
"""

from __future__ import annotations

import argparse
import json
import statistics
from collections.abc import Sequence
from pathlib import Path

from tqdm import tqdm

from tamp.bench.insertion_sweep import (
    OFFSETS_MM,
    SHAPES,
    TURNS_DEG,
    Trial,
    agreement,
    as_rows,
    timed_sweep,
)
from tamp.bench.machine import machine_line
from tamp.bench.report import markdown_table, write_markdown
from tamp.io import write_atomic

RESULTS = Path(__file__).resolve().parent / "results"


def _floats(text: str) -> tuple[float, ...]:
    return tuple(float(x) for x in text.split(","))


def parse(argv: Sequence[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--shapes", default=",".join(SHAPES), help="comma-separated shape ids")
    p.add_argument(
        "--offsets", type=_floats, default=OFFSETS_MM, help="commanded shifts along the pads, mm"
    )
    p.add_argument("--turns", type=_floats, default=TURNS_DEG, help="commanded turns, degrees")
    p.add_argument(
        "-o", "--output", type=Path, default=RESULTS / "insertion.md",
        help="the report (its .json beside it)",
    )  # fmt: skip
    return p.parse_args(argv)


def grid(trials: Sequence[Trial], shape: str) -> list[str]:
    """Offsets down, turns across: I/J (sensed in, jammed), f/m (the oracle's fits or not),
    * where they disagree."""
    mine = [t for t in trials if t.shape == shape]
    turns = sorted({t.turn_deg for t in mine})
    rows = []
    for offset in sorted({t.offset_mm for t in mine}):
        cells = []
        for turn in turns:
            t = next(x for x in mine if x.offset_mm == offset and x.turn_deg == turn)
            mark = ("I" if t.sensed_in else "J") + ("f" if t.fits else "m")
            cells.append(mark + ("" if t.agrees else "*"))
        rows.append([f"{offset:g}", *cells])
    return markdown_table(["offset mm \\ turn deg", *(f"{a:g}" for a in turns)], rows)


def report(trials: list[Trial], wall_s: float, args: argparse.Namespace) -> list[str]:
    shapes = list(dict.fromkeys(t.shape for t in trials))
    lines = [
        "# Physical insertion against the geometric judgement",
        "",
        f"`.venv/bin/python bench/insertion.py --shapes {','.join(shapes)}`  ",
        f"Machine: {machine_line()}; {len(trials)} pushes in {wall_s:.0f} s.",
        "",
        "Each push: the held piece is brought to its cavity (facing up) off by the commanded "
        "shift along the pads and turn about the axis, and pushed once with the 2.5 N force "
        "limit. *Sensed in*: the push ran its course (the piece's bottom 8 mm past the collar) "
        "as the joint encoders tell; *fits*: the outlines' judgement on the true start pose "
        "(offset, turn and tilt as the simulator knows them); *upright*: the same judgement with "
        "the piece's tilt in the hand taken out (turned upright about its bottom face), what "
        "a push whose walls may straighten the piece needs.",
        "",
    ]
    rows = []
    for shape in shapes:
        mine = [t for t in trials if t.shape == shape]
        fits = sum(t.fits for t in mine)
        rows.append([shape, str(len(mine)), str(fits), str(sum(t.sensed_in for t in mine)),
                     f"{100 * agreement(mine):.0f}%", f"{100 * agreement(mine, True):.0f}%"])  # fmt: skip
    rows.append(["all", str(len(trials)), str(sum(t.fits for t in trials)),
                 str(sum(t.sensed_in for t in trials)), f"{100 * agreement(trials):.1f}%",
                 f"{100 * agreement(trials, True):.1f}%"])  # fmt: skip
    header = ["shape", "pushes", "oracle fits", "sensed in", "agreement", "agreement, upright"]
    lines += markdown_table(header, rows)
    for shape in shapes:
        lines += ["", f"## {shape}", "", *grid(trials, shape)]
    wrong = [t for t in trials if not t.agrees]
    lines += ["", "## Disagreements", ""]
    if not wrong:
        lines.append("None.")
    for t in wrong:
        lines.append(
            f"- {t.shape} at {t.offset_mm:g} mm / {t.turn_deg:g} deg: the oracle says {t.judged} "
            f"({t.judged_upright} upright) "
            f"(true offset {t.true_offset_mm:.2f} mm, turn {t.true_angle_deg:.2f} deg, tilt "
            f"{t.true_tilt_deg:.1f} deg); the push {'went in' if t.sensed_in else 'jammed'} "
            f"at {t.depth_mm:.1f} mm (truly {t.true_depth_mm:.1f} mm)"
        )
    ins = [t.depth_mm for t in trials if t.sensed_in]
    jams = [t.depth_mm for t in trials if not t.sensed_in]
    lines += [
        "",
        "## What the robot feels, and what it costs",
        "",
        f"- Depth past the collar when the push ends: in {min(ins, default=0):.1f} to "
        f"{max(ins, default=0):.1f} mm; jammed {min(jams, default=0):.1f} to "
        f"{max(jams, default=0):.1f} mm (the threshold is 8 mm).",
        f"- A trial (back out, align, push) takes {statistics.median(t.sim_s for t in trials):.2f} "
        "s simulated (median).",
    ]
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    args = parse(argv)
    shapes = tuple(args.shapes.split(","))
    n = len(shapes) * len(args.offsets) * len(args.turns)
    with tqdm(total=n, unit="push", desc="insertion sweep") as bar:
        trials, wall = timed_sweep(shapes, args.offsets, args.turns, lambda: bar.update(1))
    write_markdown(args.output, report(trials, wall, args))
    data = {"command": f"bench/insertion.py --shapes {args.shapes}", "trials": as_rows(trials)}
    write_atomic(args.output.with_suffix(".json"), json.dumps(data, indent=1) + "\n")
    print(
        f"agreement {100 * agreement(trials):.1f}% over {len(trials)} pushes; wrote {args.output}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
