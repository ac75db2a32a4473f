"""The perception pipeline on rendered scenes: detection, identity, errors, noise, timing.

    .venv/bin/python bench/perception.py [--layouts 50] [--shows 100] [--repeats 12]

Writes bench/results/perception.md, perception.json (the figures a test re-checks) and the
plots perception-fusion.png and perception-similarity.png. The measurements are
``tamp.perception.benchmark.run_benchmark``; this script is its command line and report.
Every scene is rendered by the station's RgbdSensor (VTK) and observed through the default
Kinect noise (``tamp.perception.camera.KinectNoise``) with the default pipeline (a 5-frame
temporal average and a Gaussian of sigma 1, Algorithm 5, rectified Algorithm 6):

1. table: the generator's layouts ``tamp generate --pieces 1+k%10 --seed k``, k < --layouts,
   one observation each (precision, recall, colour, identity, position and rotation errors);
2. repeatability: --repeat-scenes ten-piece layouts observed --repeats times each (the
   per-observation standard deviations; the fused estimate's error against n);
3. SHOW: --shows pieces held face on at 0.4 to 0.8 m (seeded shape, distance, yaw, a few cm
   off the axis and up to 2 degrees of tilt) over another layout on the table; and
   --repeat-scenes of them observed --repeats times (rotation repeatability);
4. the ten cavities presented by the catcher (IK), once each;
5. time per frame of each stage in a stream (one new frame into a full window), on this
   machine (the load average is recorded).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tamp.bench.report import write_markdown
from tamp.domain.colours import COLOUR_RGB
from tamp.domain.shapes import SHAPE_IDS, shapes_of_colour
from tamp.perception.benchmark import (
    P_SHARPEN,
    THESIS_GOOD_GRIP,
    THESIS_PENTAGON_ROW,
    fusion_curves,
    run_benchmark,
    sharpened_entropy,
)
from tamp.perception.pipeline import STAGES
from tamp.sim.models import offline_environment

ROOT = Path(__file__).resolve().parents[1]


def write_plots(
    out_dir: Path,
    table_series: dict[str, list[np.ndarray]],
    show_series: dict[str, list[np.ndarray]],
    repeats: int,
    result: dict[str, Any],
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = np.arange(1, repeats + 1)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    labels = {"window": "5-frame window", "frame": "one frame"}
    panels = (
        (axes[0], table_series, 1000.0, "mm", "Table: fused 3-D centroid error"),
        (axes[1], show_series, 1.0, "deg", "SHOW: fused rotation error"),
    )
    for ax, data, scale, unit, title in panels:
        for name, series in data.items():
            if not series:
                continue
            total, random = fusion_curves(series, repeats)
            # The per-observation std, all axes together (pooled over pieces or poses).
            pooled = np.concatenate([np.atleast_2d((s - s.mean(axis=0)).T).T for s in series])
            dof = len(pooled) - len(series)
            sigma = scale * float(np.sqrt((pooled**2).sum() / dof))
            (line,) = ax.plot(n, scale * total, "o-", label=f"{labels[name]}: against the truth")
            colour = line.get_color()
            if sigma > 0:  # a sensor-noise-free estimate has no random part to plot
                ax.plot(
                    n, scale * random, "s:", color=colour,
                    label=f"{labels[name]}: random part (against an independent mean)",
                )  # fmt: skip
                ax.plot(
                    n, sigma * np.sqrt(1 / n + 1 / repeats), "--", color=colour, alpha=0.6,
                    label=f"{labels[name]}: sigma sqrt(1/n + 1/{repeats}), "
                    f"sigma = {sigma:.3g} {unit}",
                )  # fmt: skip
            else:
                ax.plot([], [], " ", label=f"{labels[name]}: repeated observations identical")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("observations fused, n")
        ax.set_ylabel(f"RMS error of the fused estimate ({unit})")
        ax.set_title(title)
        ax.legend(fontsize=6)
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_dir / "perception-fusion.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(2, len(COLOUR_RGB), figsize=(13, 6.4))
    for row, view in enumerate(("table", "show")):
        stats = result["similarity"][view]
        for col, colour in enumerate(COLOUR_RGB):
            ids = [s.id for s in shapes_of_colour(colour)]
            m = np.array([[stats.get(t, {}).get(c, {}).get("mean", np.nan) for c in ids]
                          for t in ids])  # fmt: skip
            ax = axes[row, col]
            ax.imshow(m, vmin=0.5, vmax=1.0, cmap="viridis")
            ax.set_xticks(range(len(ids)), ids, rotation=30, fontsize=7)
            ax.set_yticks(range(len(ids)), ids, fontsize=7)
            for i in range(len(ids)):
                for j in range(len(ids)):
                    ax.text(j, i, f"{m[i, j]:.2f}", ha="center", va="center", fontsize=8,
                            color="white" if m[i, j] < 0.8 else "black")  # fmt: skip
            ax.set_title(f"{view}: {colour} (row: true shape)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out_dir / "perception-similarity.png", dpi=110)
    plt.close(fig)


def markdown(result: dict[str, Any], args: argparse.Namespace) -> list[str]:
    t, s, c = result["table"], result["show"], result["cavity"]
    rep, srep = result["repeatability"], result["show_repeatability"]
    tim = result["timing"]
    load = ", ".join(f"{v:.1f}" for v in tim["load_average"])
    lines = [
        "# Perception on rendered scenes",
        "",
        f"`bench/perception.py --layouts {args.layouts} --shows {args.shows} --repeats "
        f"{args.repeats} --repeat-scenes {args.repeat_scenes} --seed {args.seed}`: "
        f"{result['wall_s']:.0f} s wall time. Kinect noise: colour std "
        f"{result['noise']['colour_std']:g}/255, depth std 1.2 mm + 1.9 mm (z - 0.4 m)^2 "
        "quantised to 1/8-pixel disparity steps; pipeline: 5-frame temporal average, Gaussian "
        "sigma 1, Algorithm 5 (HSV from tamp.domain.colours), rectified Algorithm 6 (1-degree "
        "steps over the symmetry period). The raw figures are in perception.json.",
        "",
        "## Detection and identity",
        "",
        "| view | pieces | found | spurious | precision | recall | colour | identity "
        "(argmax = true shape) | position error median / p95 (mm) | rotation error median / "
        "p95 (deg) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, v in (("table", t), ("SHOW (0.4-0.8 m)", s), ("cavity (IK, ~0.55 m)", c)):
        lines.append(
            f"| {name} | {v['pieces']} | {v['found']} | {v['spurious']} | "
            f"{100 * v['precision']:.1f}% | {100 * v['recall']:.1f}% | "
            f"{100 * v['colour_accuracy']:.1f}% | {100 * v['identity_accuracy']:.1f}% | "
            f"{v['position_mm']['median']:.2f} / {v['position_mm']['p95']:.2f} | "
            f"{v['rotation_deg']['median']:.2f} / {v['rotation_deg']['p95']:.2f} |"
        )
    lines += [
        "",
        "Table layouts: `tamp generate --pieces 1+k%10 --seed k`; a blob more than 25 mm from "
        "every placed piece counts as spurious. Position errors are of the piece's 3-D "
        "centroid; table rotations are yaw about the world z axis, SHOW rotations about the "
        "optical axis (the camera sees the bottom face), modulo each shape's symmetry. The "
        "cavity's centre is the thesis's neighbourhood average (its error includes the "
        "sphere's curvature).",
        "",
        "Identity per shape (table / SHOW): "
        + ", ".join(
            f"{sid} {t['per_shape'][sid]['identity']}/{t['per_shape'][sid]['trials']}"
            f" / {s['per_shape'][sid]['identity']}/{s['per_shape'][sid]['trials']}"
            for sid in SHAPE_IDS
        )
        + ".",
        "",
        "## Per-observation noise (for sigma_obs and nu_obs)",
        "",
        "| observation | std x / y / z (mm) | bias x / y / z (mm) | RMS error x / y / z (mm) |",
        "|---|---|---|---|",
    ]
    for name, label in (
        ("window", "table, 5-frame window (default)"),
        ("frame", "table, one frame"),
    ):
        r = rep[name]
        lines.append(
            f"| {label} | {' / '.join(f'{1000 * v:.3f}' for v in r['std_m'])} | "
            f"{' / '.join(f'{1000 * v:.2f}' for v in r['bias_m'])} | "
            f"{' / '.join(f'{1000 * v:.2f}' for v in r['rms_m'])} |"
        )
    lines += [
        "",
        "| SHOW rotation | std (deg) | bias (deg) | RMS error (deg) |",
        "|---|---|---|---|",
    ]
    for name, label in (("window", "5-frame window (default)"), ("frame", "one frame")):
        r = srep[name]
        lines.append(f"| {label} | {r['std_deg']:.3f} | {r['bias_deg']:.3f} | {r['rms_deg']:.3f} |")
    lines += [
        "",
        f"{rep['window']['series']} table pieces ({args.repeat_scenes} ten-piece layouts) and "
        f"{srep['window']['series']} SHOW poses, each observed {2 * args.repeats} times with "
        "fresh noise. The std is the spread of repeated observations of a still scene: what "
        "fusion averages away (the random part in the plot falls as 1/sqrt(n)). The bias is "
        "what it cannot (on the table mostly the top face's edge on the camera's side, lost "
        "to shading; at SHOW the pixel grid), so the fused error against the truth levels off "
        "at once: the noise is far below the systematic error. The defaults sigma_obs = 5 mm "
        "and nu_obs = 5 deg are kept: both are larger than any figure here (a margin for the "
        "real sensor's calibration and grasp errors, which this simulation does not have).",
        "",
        "![fused error](perception-fusion.png)",
        "",
        "## Similarity per colour, next to the thesis",
        "",
        "Mean similarity (eq. 5.1) of a blob of the row's true shape to each template of its "
        "colour (std in brackets).",
        "",
    ]
    for view in ("table", "show"):
        stats = result["similarity"][view]
        lines += [f"**{view}**", "", "| colour | true shape | similarities |", "|---|---|---|"]
        for colour in COLOUR_RGB:
            for sh in shapes_of_colour(colour):
                row = stats.get(sh.id, {})
                cells = ", ".join(f"{c}: {row[c]['mean']:.3f} ({row[c]['std']:.3f})" for c in row)
                lines.append(f"| {colour} | {sh.id} | {cells} |")
        lines.append("")
    show_pent = result["similarity"]["show"].get("pentagon", {})
    ours = [show_pent.get(c, {}).get("mean", math.nan) for c in THESIS_PENTAGON_ROW]
    diag = [result["similarity"]["show"].get(x, {}).get(x, {}).get("mean", math.nan)
            for x in SHAPE_IDS]  # fmt: skip
    lines += [
        "| figure | thesis | here (SHOW) |",
        "|---|---|---|",
        f"| true-shape similarity of a good grip (Fig. 6.1) | {THESIS_GOOD_GRIP} | "
        f"{np.nanmean(diag):.3f} (mean over shapes; {np.nanmin(diag):.3f} to "
        f"{np.nanmax(diag):.3f}) |",
        "| shown pentagon vs pentagon / trapezium / trapezoid | "
        + " / ".join(f"{v}" for v in THESIS_PENTAGON_ROW.values())
        + " | "
        + " / ".join(f"{v:.3f}" for v in ours)
        + " |",
        f"| that row's normalised entropy after p = {P_SHARPEN:g} | "
        f"{sharpened_entropy(list(THESIS_PENTAGON_ROW.values())):.2f} | "
        f"{sharpened_entropy(ours):.2f} |",
        "",
        "Rendered pieces are exact prisms seen without blur, so the true template matches "
        "closely; the thesis's real Kinect images scored lower. Scaled to a common area, "
        "shapes that differ mostly in proportion score high against each other, so the rows "
        "are flat: the argmax is always right, but sharpened with p = 4 they still say "
        "'ask the user' (that row's entropy falls to the thesis's 0.91 only near p = 16: "
        f"{sharpened_entropy(ours, 16):.2f}). The calibrated generator (`tamp generate "
        "--noise-model measured`) draws from the table figures above "
        "(`bench/calibrate_perception.py` fits them on other seeds).",
        "",
        "![similarity](perception-similarity.png)",
        "",
        "## Time per frame",
        "",
        "A stream: one new frame into a full 5-frame window, per stage, over the "
        f"{args.layouts} layouts (median / p95, ms): the wall-clock time, and the CPU time "
        f"the process spent (all its threads). This machine: {tim['cores']} cores, load average "
        f"{load} at the end of the run; where other jobs share the cores the wall-clock "
        "figures are upper bounds, and the CPU figures are the cost of the work itself.",
        "",
        "| stage | wall median | wall p95 | CPU median | CPU p95 | whole 5-frame window, "
        "wall median |",
        "|---|---|---|---|---|---|",
    ]
    for stage in (*STAGES, "total"):
        st, cpu, wi = tim["stream"][stage], tim["stream_cpu"][stage], tim["window"][stage]
        lines.append(
            f"| {stage} | {st['median']:.1f} | {st['p95']:.1f} | {cpu['median']:.1f} | "
            f"{cpu['p95']:.1f} | {wi['median']:.1f} |"
        )
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Benchmark the perception pipeline.")
    p.add_argument(
        "--layouts", type=int, default=50, help="table layouts, one look each (default 50)"
    )
    p.add_argument("--shows", type=int, default=100, help="held pieces shown face on (default 100)")
    p.add_argument(
        "--repeats", type=int, default=12, help="looks per repeatability scene (default 12)"
    )
    p.add_argument(
        "--repeat-scenes",
        type=int,
        default=6,
        help="scenes observed --repeats times, table and SHOW each (default 6)",
    )
    p.add_argument("--seed", type=int, default=0, help="noise and SHOW-pose seed (default 0)")
    p.add_argument(
        "--out",
        type=Path,
        default=ROOT / "bench" / "results",
        help="results dir (default bench/results)",
    )
    p.add_argument(
        "--report-only",
        action="store_true",
        help="rewrite perception.md from the perception.json of an earlier run (same options)",
    )
    args = p.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    if args.report_only:
        result = json.loads((args.out / "perception.json").read_text())
        write_markdown(args.out / "perception.md", markdown(result, args))
        print(f"wrote {args.out / 'perception.md'}")
        return 0
    with tempfile.TemporaryDirectory() as cache:
        os.environ.update(offline_environment(Path(cache)))
        result, table_series, show_series = run_benchmark(
            args.layouts, args.shows, args.repeats, args.repeat_scenes, args.seed
        )
    write_plots(args.out, table_series, show_series, args.repeats, result)
    (args.out / "perception.json").write_text(json.dumps(result, indent=1, default=float) + "\n")
    write_markdown(args.out / "perception.md", markdown(result, args))
    print(f"wrote {args.out / 'perception.md'} ({result['wall_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
