"""Is the belief calibrated? The thesis's parameters against calibrated noise models.

    .venv/bin/python bench/calibration.py [--targets abstract,drake-default,drake-hard]
        [--scenes 60] [--abstract-scenes 150] [--looks 4] [--seed 60000]
        [--drake-episodes THESIS,CALIBRATED] [--abstract-episodes THESIS,CALIBRATED]

Writes bench/results/calibration.md, calibration.json (every predicted probability and
outcome, which --report-only rereads) and one plot per target, calibration-TARGET.png.
Each target is a world and its committed noise model (tamp/data/noise-models/TARGET.json,
written by ``tamp calibrate`` on seeds from 70000); the held-out scenes use seeds from
--seed (``tamp.bench.calibration.heldout_abstract``,
``tamp.perception.calibrate.heldout_rendered``). The figures are those of
``tamp.bench.reliability``: (a) P(most likely shape), (b) predicted insertion success
against the judge (the rendered world: the geometric judgement, not physics), (c) the
coverage of the position belief. --drake-episodes and --abstract-episodes add the
closed-loop tables from two episode folders each (thesis, calibrated).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from tamp.belief import k_min, m_min
from tamp.bench.calibration import HELDOUT_SEED, MODELS, TARGETS, heldout_verdicts
from tamp.bench.machine import machine_line
from tamp.bench.reliability import (
    COVERAGE_POINTS,
    ECE_TARGET,
    Verdict,
    plot,
    reliability,
    targets,
)
from tamp.domain import noise_model as nm
from tamp.domain.params import Params

ROOT = Path(__file__).resolve().parents[1]


def measure(target: str, args: argparse.Namespace) -> dict[str, Verdict]:
    """Held-out scenes of the target's world, and both beliefs' figures on them."""
    if target == "abstract":
        return heldout_verdicts(target, args.abstract_scenes, args.looks, args.seed)
    from tamp.sim.models import offline_environment

    with tempfile.TemporaryDirectory() as cache:
        os.environ.update(offline_environment(Path(cache)))
        return heldout_verdicts(target, args.scenes, args.looks, args.seed)


def summary_rows(name: str, v: dict[str, Verdict]) -> list[str]:
    out = []
    for belief, x in v.items():
        a, b = reliability(x.match), reliability(x.insertion)
        out.append(
            f"| {name} | {belief} | {a[2]:.3f} ({len(x.match.predicted)}) | "
            f"{b[2]:.3f} ({len(x.insertion.predicted)}) | {100 * x.position[1]:.1f} / "
            f"{100 * x.position[2]:.1f} | {100 * x.rotation[1]:.1f} / {100 * x.rotation[2]:.1f} |"
        )
    return out


HARD_MISSES = [
    "**Why the harder sensor misses** (diagnosed on the calibration samples; a Gaussian "
    "belief cannot represent them, so they remain): (a) the likelihood's means are pooled "
    "over shapes (own template, gap, slope), while under the hard profile a shape's own "
    "template need not score highest: in the table view a cross scores 0.73 on its own "
    "template and 0.88 on the circular sector's, a pentagon 0.87 on its own and 0.91 on the "
    "trapezoid's (the file's similarity.rows); a likelihood with per-pair, per-view means "
    "(which the file already records) would fix it, but the belief's parameters carry four "
    "numbers. (b) the close-up errors are heavy-tailed: one 145-degree flip among 40 "
    "calibration scenes makes the Gaussian rotation floor 23.7 degrees, where the other 39 "
    "lie within 28 (most within 5), so the belief predicts far too few insertions in; no "
    "single floor from 2.3 to 23.7 degrees brings (b) under 0.17 on the held-out scenes. "
    "(c) the table errors' tails are heavy too (kurtosis 5.7 in the plane; per-scene light "
    "scales them), so a variance-matched normal holds too many of them inside 1 sigma. The "
    "hard profile's 3.8 mm table floor also leaves eps_xyz above eps_max at the grasp's 5 mm "
    "however many looks (k_min none): the planner refuses it (`tamp generate --noise-model "
    "drake-hard.json` exits 2 naming params.sigma_floor).",
]


def target_rows(verdicts: dict[str, dict[str, Verdict]]) -> list[str]:
    """Issue 22's bars, met or missed, per target and belief."""
    lines = [
        "Against the bars (`tamp.bench.reliability.targets`: ECE at most "
        f"{ECE_TARGET:g}, coverage within {COVERAGE_POINTS:g} points of 68.3 and 95.4):",
        "",
        "| world | belief | (a) | (b) | (c) 1 sigma | (c) 2 sigma |",
        "|---|---|---|---|---|---|",
    ]
    for t, v in verdicts.items():
        for belief, x in v.items():
            met = targets(x)
            cells = " | ".join("met" if met[k] else "**missed**" for k in ("a", "b", "c1", "c2"))
            lines.append(f"| {t} | {belief} | {cells} |")
    return lines


def model_rows(target: str) -> str:
    m = nm.load(MODELS / f"{target}.json")
    k = nm.apply(m, Params(), ["cross"])
    return (
        f"| {target} | {1000 * m.table.random:.3f} / {1000 * m.table.floor:.3f} | "
        f"{m.show.random:.3f} / {m.show.floor:.3f} | {1000 * m.in_hand.random:.3f} / "
        f"{1000 * m.in_hand.floor:.3f} | {m.fit.true_mean:.3f}, {m.fit.gap:.3f}, "
        f"{m.fit.slope:.3f}, {m.fit.sigma:.3f} | {level(k_min, k)} / {level(m_min, k)} |"
    )


def level(least: Callable[[Params], int], params: Params) -> str:
    """k_min or m_min, or why there is none (a floor above what eps_max allows)."""
    try:
        return str(least(params))
    except ValueError:
        return "none (floor)"


EPISODE_COLUMNS = (
    ("success", "success", "{:.0f}", sum),
    ("executed cost", "executed_cost", "{:.2f}", statistics.median),
    ("actions", "actions", "{:.0f}", statistics.median),
    ("table looks", "table_observations", "{:.0f}", statistics.median),
    ("close-up looks", "shows", "{:.0f}", statistics.median),
    ("questions", "questions", "{:.0f}", statistics.median),
    ("wrong insertions", "insert_failures", "{:.0f}", sum),
    ("wall s", "wall_time_s", "{:.0f}", statistics.median),
)


def episode_table(dirs: Sequence[Path]) -> list[str]:
    """The closed-loop comparison from two episode folders (thesis, calibrated): per belief
    the successes and wrong insertions summed, the rest the median over the episodes."""
    from tamp.bench.drake_report import expected_calibration_error, insertions
    from tamp.bench.episodes import EPISODES_FILE, EpisodeRecord
    from tamp.bench.runlog import read_runs

    lines = [
        "| belief | episodes | " + " | ".join(c[0] for c in EPISODE_COLUMNS) + " |",
        "|---|---|" + "---|" * len(EPISODE_COLUMNS),
    ]
    physical = []
    for name, d in zip(("thesis", "calibrated"), dirs, strict=True):
        records = [EpisodeRecord.from_json(r) for r in read_runs(d / EPISODES_FILE)]
        recs = [r.summary for r in records]
        cells = [
            fmt.format(agg([float(getattr(r, f)) for r in recs])) if recs else "-"
            for _, f, fmt, agg in EPISODE_COLUMNS
        ]
        lines.append(f"| {name} | {len(recs)} | " + " | ".join(cells) + " |")
        tried = insertions(records)
        if tried:
            ece = expected_calibration_error(tried)
            went_in = sum(bool(a["sensed_in"]) for a in tried)
            physical.append(f"{name} ECE {ece:.3f} ({went_in} of {len(tried)} went in)")
    if physical:
        lines += [
            "",
            "The belief's predicted success of each insertion in these episodes against the "
            "physical outcome (what the robot sensed; `tamp.bench.drake_report`): "
            + "; ".join(physical)
            + ".",
        ]
    return lines


def markdown(result: dict[str, Any]) -> str:
    args = argparse.Namespace(**result["options"])
    verdicts = {
        t: {b: Verdict.from_json(v) for b, v in d.items()} for t, d in result["targets"].items()
    }
    lines = [
        "# Calibration: does the belief mean what it says?",
        "",
        f"`bench/calibration.py --targets {','.join(result['targets'])} --scenes {args.scenes} "
        f"--abstract-scenes {args.abstract_scenes} --looks {args.looks} --seed {args.seed}`: "
        f"{result['wall_s']:.0f} s. {result['machine']}",
        "",
        "Held-out scenes (seeds from "
        f"{args.seed}; the noise models were fitted on seeds from 70000 by `tamp calibrate`, "
        "tamp/data/noise-models/). **thesis**: the spec's parameters (5 mm and 5 deg per look, "
        "5 mm and 5 deg tolerances, Sinkhorn of S^4). **calibrated**: the target's noise model "
        "(docs/noise-model.md): the measured noise with its floor, the cavities' tolerances, "
        "the exact match posterior.",
        "",
        "## The noise models",
        "",
        "| model | table random / floor (mm) | close-up random / floor (deg) | in-hand random / "
        "floor (mm) | similarity fit: own, gap, slope, std | k_min / m_min (a cross) |",
        "|---|---|---|---|---|---|",
        *[model_rows(t) for t in result["targets"]],
        "",
        "## Calibration on held-out scenes",
        "",
        "(a) P(most likely shape is true): ECE (cases); (b) predicted insertion success "
        "(1 - eps) against the outcome: ECE (cases); (c) position coverage: % of the per-axis "
        "errors in the table plane (x, y) of the fused table estimate inside 1 / 2 sigma "
        "after 1..looks looks (nominal 68.3 / 95.4); the same for the held piece's rotation.",
        "",
        "| world | belief | (a) ECE | (b) ECE | (c) position 1 / 2 sigma | rotation 1 / 2 sigma |",
        "|---|---|---|---|---|---|",
    ]
    for t, v in verdicts.items():
        lines += summary_rows(t, v)
    lines += ["", *target_rows(verdicts)]
    lines += [
        "",
        "Decision points of (a): the first planning belief (every blob, from its table row) "
        "and the held piece's belief after its first close-up look. (b) in the rendered world "
        "is judged by the **geometric judgement** `tamp.sim.insertion.judge` at the fused "
        "in-hand offset (x, y) and rotation error, not by physics; the thesis predicts "
        "(1 - eps_xyz(k_min))(1 - eps_rot(m)), a noise model (1 - eps_hand(m))(1 - "
        "eps_rot(m)) with the shape's own tolerances. In the abstract world (b) is judged by "
        "the world's own pose model (docs/domain-rules.md), whose soft edge the eps formulas "
        "ignore.",
        "",
    ]
    lines += [*HARD_MISSES, ""] if "drake-hard" in verdicts else []
    for t in verdicts:
        lines += [f"![{t}](calibration-{t}.png)", ""]
    for world, what in (("drake", "10 Drake episodes"), ("abstract", "abstract episodes")):
        if world in result.get("episodes", {}):
            ep = result["episodes"][world]
            lines += [f"## Closed loop: {what}", "", ep["about"], "", *ep["table"], ""]
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Calibration of the belief, thesis against models.")
    p.add_argument(
        "--targets", default=",".join(TARGETS),
        help=f"comma-separated worlds and their models (default {','.join(TARGETS)})",
    )  # fmt: skip
    p.add_argument("--scenes", type=int, default=60, help="held-out rendered scenes (default 60)")
    p.add_argument(
        "--abstract-scenes", type=int, default=150, help="held-out abstract scenes (default 150)"
    )
    p.add_argument("--looks", type=int, default=4, help="looks per scene (default 4)")
    p.add_argument(
        "--seed",
        type=int,
        default=HELDOUT_SEED,
        help=f"first held-out seed (default {HELDOUT_SEED})",
    )
    for world in ("drake", "abstract"):
        p.add_argument(
            f"--{world}-episodes", default=None, metavar="THESIS,CALIBRATED",
            help=f"two {world} episode folders (tamp evaluate -o, bench/drake_world.py -o): "
            "add the closed-loop table",
        )  # fmt: skip
        p.add_argument(
            f"--{world}-about", default="", help=f"what the {world} episodes were, the commands"
        )
    p.add_argument(
        "--out", type=Path, default=ROOT / "bench" / "results", help="results dir (default "
        "bench/results)",
    )  # fmt: skip
    p.add_argument(
        "--report-only", action="store_true",
        help="rewrite calibration.md and the plots from calibration.json",
    )  # fmt: skip
    args = p.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "calibration.json"
    if args.report_only:
        result = json.loads(path.read_text())
    else:
        start = time.perf_counter()
        options = {k: getattr(args, k) for k in ("scenes", "abstract_scenes", "looks", "seed")}
        result = {"options": options, "targets": {}}
        for t in args.targets.split(","):
            result["targets"][t] = {b: v.to_json() for b, v in measure(t, args).items()}
        result["wall_s"] = time.perf_counter() - start
        result["machine"] = machine_line()
    for world in ("drake", "abstract"):
        dirs = getattr(args, f"{world}_episodes")
        if dirs:
            table = episode_table([Path(d) for d in dirs.split(",")])
            about = getattr(args, f"{world}_about")
            result.setdefault("episodes", {})[world] = {"about": about, "table": table}
    for t, d in result["targets"].items():
        plot(
            {b: Verdict.from_json(v) for b, v in d.items()},
            t,
            str(args.out / f"calibration-{t}.png"),
        )
    path.write_text(json.dumps(result, indent=1) + "\n")
    (args.out / "calibration.md").write_text(markdown(result))
    print(f"wrote {args.out / 'calibration.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
