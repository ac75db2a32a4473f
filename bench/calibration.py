"""Is the belief calibrated? The thesis's parameters against calibrated noise models.

    .venv/bin/python bench/calibration.py [--targets abstract,drake-default,drake-hard]
        [--scenes 60] [--abstract-scenes 150] [--looks 4] [--seed 60000]
        [--episodes DIR_THESIS,DIR_CALIBRATED]

Writes bench/results/calibration.md, calibration.json (every predicted probability and
outcome, which --report-only rereads) and one plot per target, calibration-TARGET.png.
Each target is a world and its committed noise model (tamp/data/noise-models/TARGET.json,
written by ``tamp calibrate`` on seeds from 70000); the held-out scenes use seeds from
--seed (``tamp.bench.calibration.heldout_abstract``,
``tamp.perception.calibrate.heldout_rendered``). The figures are those of
``tamp.bench.reliability``: (a) P(most likely shape), (b) predicted insertion success
against the judge (the rendered world: the geometric judgement, not physics), (c) the
coverage of the position belief. --episodes adds the closed-loop table from two
``tamp evaluate`` output folders (thesis, calibrated).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tamp.bench.machine import machine_line
from tamp.bench.reliability import Verdict, plot, reliability, verdict
from tamp.domain import noise_model as nm
from tamp.domain.params import Params

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "tamp" / "data" / "noise-models"
TARGETS = ("abstract", "drake-default", "drake-hard")


def measure(target: str, args: argparse.Namespace) -> dict[str, Verdict]:
    """Held-out scenes of the target's world, and both beliefs' figures on them."""
    model = nm.load(MODELS / f"{target}.json")
    if target == "abstract":
        from tamp.bench.calibration import abstract_judge, heldout_abstract

        scenes = heldout_abstract(args.abstract_scenes, args.looks, args.seed)
        judge = abstract_judge(Params(), args.seed)
        world = "abstract"
    else:
        from tamp.perception.calibrate import geometric_judge, heldout_rendered
        from tamp.sim.models import offline_environment

        with tempfile.TemporaryDirectory() as cache:
            os.environ.update(offline_environment(Path(cache)))
            scenes = heldout_rendered(args.scenes, args.looks, args.seed, target.split("-")[1])
        judge, world = geometric_judge, "drake"
    return {
        "thesis": verdict(scenes, None, judge, world),
        "calibrated": verdict(scenes, model, judge, world),
    }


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


def model_rows(target: str) -> str:
    m = nm.load(MODELS / f"{target}.json")
    k = nm.apply(m, Params(), ["cross"])
    from tamp.belief import k_min, m_min

    return (
        f"| {target} | {1000 * m.table.random:.3f} / {1000 * m.table.floor:.3f} | "
        f"{m.show.random:.3f} / {m.show.floor:.3f} | {1000 * m.in_hand.random:.3f} / "
        f"{1000 * m.in_hand.floor:.3f} | {m.fit.true_mean:.3f}, {m.fit.gap:.3f}, "
        f"{m.fit.slope:.3f}, {m.fit.sigma:.3f} | {k_min(k)} / {m_min(k)} |"
    )


def episode_table(dirs: Sequence[Path]) -> list[str]:
    """The closed-loop comparison from two evaluate folders (thesis, calibrated)."""
    from tamp.bench.episodes import EPISODES_FILE, EpisodeRecord
    from tamp.bench.runlog import read_runs

    lines = [
        "| belief | episodes | success | executed cost (mean) | table looks | close-up looks | "
        "questions | wrong insertions |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, d in zip(("thesis", "calibrated"), dirs, strict=True):
        recs = [EpisodeRecord.from_json(r).summary for r in read_runs(d / EPISODES_FILE)]
        n = len(recs)

        def mean(field: str, recs: list[Any] = recs) -> float:
            return sum(getattr(r, field) for r in recs) / max(1, len(recs))

        lines.append(
            f"| {name} | {n} | {sum(r.success for r in recs)} | {mean('executed_cost'):.2f} | "
            f"{mean('table_observations'):.2f} | {mean('shows'):.2f} | {mean('questions'):.2f} | "
            f"{mean('insert_failures'):.2f} |"
        )
    return lines


def markdown(result: dict[str, Any], args: argparse.Namespace) -> str:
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
        "(1 - eps) against the outcome: ECE (cases); (c) position coverage: % of per-axis "
        "errors of the fused table estimate inside 1 / 2 sigma after 1..looks looks (nominal "
        "68.3 / 95.4); the same for the held piece's rotation.",
        "",
        "| world | belief | (a) ECE | (b) ECE | (c) position 1 / 2 sigma | rotation 1 / 2 sigma |",
        "|---|---|---|---|---|---|",
    ]
    for t, v in verdicts.items():
        lines += summary_rows(t, v)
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
    for t in verdicts:
        lines += [f"![{t}](calibration-{t}.png)", ""]
    if result.get("episodes"):
        lines += [
            "## Closed loop: 200 abstract episodes",
            "",
            "`tamp evaluate --pieces 10 --episodes 200 --planners fast-downward` with and "
            "without `--noise-model tamp/data/noise-models/abstract.json` (seeds 0..199).",
            "",
            *result["episodes"],
            "",
        ]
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
    p.add_argument("--seed", type=int, default=60_000, help="first held-out seed (default 60000)")
    p.add_argument(
        "--episodes", default=None,
        help="two tamp evaluate output folders, thesis,calibrated: add the closed-loop table",
    )  # fmt: skip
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
        result = {"targets": {}}
        for t in args.targets.split(","):
            result["targets"][t] = {b: v.to_json() for b, v in measure(t, args).items()}
        result["wall_s"] = time.perf_counter() - start
        result["machine"] = machine_line()
    if args.episodes:
        result["episodes"] = episode_table([Path(d) for d in args.episodes.split(",")])
    for t, d in result["targets"].items():
        plot(
            {b: Verdict.from_json(v) for b, v in d.items()},
            t,
            str(args.out / f"calibration-{t}.png"),
        )
    path.write_text(json.dumps(result, indent=1) + "\n")
    (args.out / "calibration.md").write_text(markdown(result, args))
    print(f"wrote {args.out / 'calibration.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
