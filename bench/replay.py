"""The replay page of a ten-piece Drake episode: its size, how fast it opens in headless
Chromium, and what its panel shows at three moments (a table look, a question, an
insertion), each checked against the event log and shot as a PNG.

    .venv/bin/python bench/replay.py          # bench/results/replay.md, bench/results/replay/

The episode is ``tamp run --world drake --pieces 10 --seed 0 --record ... --log ...`` (a few
minutes of CPU), whose page carries the panel; ``--reuse`` takes the page and log already in
``--work``. Opening is timed in fresh browsers: the first full frame (every scene command
handled, then drawn), in ms after navigation start, by the page's own clock
(``tamp.replay.check``). Exit 1 when the page is over ``--max-mb`` or opens slower than
``--max-open-s``, or when a moment does not show what the log has.
"""

from __future__ import annotations

import argparse
import shlex
import statistics
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from tamp.bench.machine import machine_line
from tamp.bench.report import write_markdown
from tamp.replay.check import MomentCheck, OpenTime, check_moments, expected, open_time
from tamp.replay.model import build_model, read_log

RESULTS = Path(__file__).resolve().parent / "results"


def parse(argv: Sequence[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pieces", type=int, default=10, help="pieces (default 10)")
    p.add_argument("--seed", type=int, default=0, help="episode seed (default 0)")
    p.add_argument(
        "--work", type=Path, default=Path("build/bench-replay"),
        help="where the episode's page and log go (default build/bench-replay)",
    )  # fmt: skip
    p.add_argument("--reuse", action="store_true", help="use the page and log in --work")
    p.add_argument("--runs", type=int, default=3, help="timed openings (default 3)")
    p.add_argument("--max-mb", type=float, default=40.0, help="size limit (default 40 MB)")
    p.add_argument("--max-open-s", type=float, default=5.0, help="open limit (default 5 s)")
    p.add_argument(
        "-o", "--output", type=Path, default=RESULTS / "replay.md",
        help="the report; screenshots go to the folder of its name (default "
        "bench/results/replay.md and bench/results/replay/)",
    )  # fmt: skip
    return p.parse_args(argv)


def run_episode(args: argparse.Namespace, page: Path, log: Path) -> None:
    command = [sys.executable, "-m", "tamp", "run", "--world", "drake", "--pieces"]
    command += [str(args.pieces), "--seed", str(args.seed), "--quiet"]
    command += ["--record", str(page), "--log", str(log)]
    print("running", " ".join(shlex.quote(c) for c in command[2:]), flush=True)
    # Exit 1 is an episode that did not finish its kit: still a replay to watch and measure.
    code = subprocess.run(command, check=False).returncode
    if code not in (0, 1) or not page.exists() or not log.exists():
        raise SystemExit(f"the episode ended with exit {code}: no page to measure")


def moment_rows(checks: list[MomentCheck], model: dict[str, object]) -> list[str]:
    rows = [
        "| moment | step | action running | sim s (log) | Meshcat s (page) | eps_xyz | eps_rot "
        "| blob: eta (threshold) | last event listed | matches the log |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in checks:
        want, shown = expected(model, c.moment.step), c.shown  # type: ignore[arg-type]
        blob = c.moment.action.partition("(")[2].partition(",")[0].rstrip(")")
        row = shown["blobs"].get(blob)
        eta = f"{blob}: {row['eta']['text']} ({shown['threshold']['text']})" if row else "-"
        last = shown["last_events"][-1].strip().replace("|", "\\|")
        meshcat = "-" if shown["meshcat_time"] is None else f"{shown['meshcat_time']:.3f}"
        rows.append(
            f"| {c.moment.label} | {c.moment.step} | `{c.moment.action}` | "
            f"{want['sim_time']:.3f} | {meshcat} | {shown['eps_xyz']['text']} | "
            f"{shown['eps_rot']['text']} | {eta} | `{last}` | "
            f"{'yes' if c.ok else 'NO: ' + '; '.join(c.problems)} |"
        )
    return rows


def report(
    args: argparse.Namespace, page: Path, size: int, timing: OpenTime, checks: list[MomentCheck]
) -> list[str]:
    model = build_model(read_log(args.work / "episode-log.json"))
    mb, open_s = size / 1e6, timing.median_ms / 1000
    runs = ", ".join(f"{t / 1000:.2f}" for t in timing.first_frame_ms)
    cpu = timing.cpu_s or (0.0,)
    command = "python bench/replay.py " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    s = model["summary"]
    lines = [
        "# Replay page: size, opening time and three moments",
        "",
        f"`{command.strip()}`",
        "",
        f"Machine: {machine_line()}. Chromium headless (software WebGL), window 1400x900.",
        "",
        f"Episode: `tamp run --world drake --pieces {args.pieces} --seed {args.seed}`: "
        f"{s['instance']}, {'success' if s['success'] else 'FAILURE'}, {s['actions']} actions, "
        f"{s['plans']} plan(s), {s['questions']} questions, {model['sim_duration']:.1f} s "
        f"simulated; the page plays it in {model['duration']:.1f} s (actions that take no "
        "simulated time are held 0.6 s, each plan 1.2 s).",
        "",
        "| figure | measured | limit | within |",
        "|---|---|---|---|",
        f"| page size | {mb:.1f} MB | {args.max_mb:g} MB | {'yes' if mb <= args.max_mb else 'NO'} |",
        f"| first frame drawn (median of {len(timing.first_frame_ms)}: {runs} s) | "
        f"{open_s:.2f} s | {args.max_open_s:g} s | {'yes' if open_s <= args.max_open_s else 'NO'} |",
        f"| Chromium's CPU time to that frame, all processes (median of {len(cpu)}: "
        f"{', '.join(f'{c:.2f}' for c in cpu)} s) | {statistics.median(cpu):.2f} s | | |",
        "",
        "The first frame is timed by the page itself (`performance.now()` at the first "
        "render after every embedded scene command was handled, from navigation start); "
        "the CPU time is what that opening costs whatever else the machine is doing, the "
        "wall time grows with the machine's load (above).",
        "",
        "Each moment is the middle of the action named (`page.html#step=N`); the browser "
        "reads the panel's DOM and `tamp.replay.check.compare` holds it against the log: the "
        "running action and its highlighted plan row, every belief number (eps levels, and "
        "per blob eta, the similarity row S and P(match)), the events listed, and Meshcat's "
        "animation time.",
        "",
        *moment_rows(checks, model),
        "",
    ]
    for c in checks:
        if c.screenshot is not None:
            rel = c.screenshot.relative_to(args.output.parent)
            lines += [
                f"**{c.moment.label}** (step {c.moment.step}):",
                "",
                f"![{c.moment.label}]({rel})",
                "",
            ]
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    args = parse(argv)
    page, log = args.work / "episode.html", args.work / "episode-log.json"
    if not (args.reuse and page.is_file() and log.is_file()):
        args.work.mkdir(parents=True, exist_ok=True)
        run_episode(args, page, log)
    size = page.stat().st_size
    timing = open_time(page, args.runs)
    checks = check_moments(page, read_log(log), shots=args.output.with_suffix(""))
    lines = report(args, page, size, timing, checks)
    write_markdown(args.output, lines)
    print("\n".join(lines[:18]))
    print(f"wrote {args.output}")
    within = size / 1e6 <= args.max_mb and timing.median_ms / 1000 <= args.max_open_s
    return 0 if within and all(c.ok for c in checks) else 1


if __name__ == "__main__":
    raise SystemExit(main())
