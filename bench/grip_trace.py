"""The held piece in the fingers, action by action, in one seeded Drake episode.

    .venv/bin/python bench/grip_trace.py                 # bench/results/grip-trace.md
    .venv/bin/python bench/grip_trace.py --seed 3

The experimenter's trace (``tamp.bench.grip_trace``): after every action, where the piece the
picker last held truly sits in the TCP frame, its tilt, and the finger opening the robot
measures. On seed 8 of bench/drake_world.py the circular sector tilts 13 degrees in the
fingers before its insertion (which still goes in), and every piece slides along the pads
between its shows and its insertion (the drift the world aims for, ``SHOW_TO_INSERT_DRIFT``).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from tamp.bench.grip_trace import CELLS, trace_episode
from tamp.bench.machine import machine_line
from tamp.bench.report import markdown_table, script_command, write_markdown

RESULTS = Path(__file__).resolve().parent / "results"


def parse(argv: Sequence[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pieces", type=int, default=10, help="pieces of the kit (default 10)")
    p.add_argument("--seed", type=int, default=8, help="the episode's seed (default 8)")
    p.add_argument(
        "--max-rows", type=int, default=80, help="rows of the table at most (default 80)"
    )
    p.add_argument(
        "-o", "--output", type=Path, default=RESULTS / "grip-trace.md",
        help="the report (default bench/results/grip-trace.md)",
    )  # fmt: skip
    return p.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> int:
    args = parse(argv)
    samples, episode = trace_episode(args.pieces, args.seed)
    command = script_command("python bench/grip_trace.py", sys.argv[1:])
    rows = [s.cells() for s in samples[: args.max_rows]]
    s = episode.summary
    lines = [
        f"# The held piece in the fingers: seed {args.seed}, {args.pieces} pieces",
        "",
        f"`{command}`  ",
        f"Machine: {machine_line()}.",
        "",
        f"The episode: {'success' if s.success else 'failure: ' + s.failure}; {s.actions} "
        f"actions, {s.insert_failures} failed insertions, {s.grasp_failures} failed grasps.",
        "",
        "After every action (from the first grasp on): the piece the picker last held, in the "
        "TCP frame, from the simulator's truth: along the pads (x), across them (y), below the "
        "TCP (z), its tilt from the approach axis; the finger opening is what the encoders "
        "measure. Held: both pads touch it.",
        "",
        *markdown_table(CELLS, rows),
    ]
    if len(samples) > args.max_rows:
        lines += ["", f"({len(samples) - args.max_rows} more rows left out.)"]
    write_markdown(args.output, lines)
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
