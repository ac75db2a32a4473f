"""The report's PNG plots, drawn on bare ``Figure`` objects (no pyplot, no global state).

cactus.png: solved runs against time; time_vs_pieces.png: each algorithm's solved times
and their median per size; cost_ratio.png: cost / best known cost of the solved runs;
scatter.png: per-instance times of two algorithms, unsolved runs on the border.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from pathlib import Path

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from tamp.bench.analysis import Run, algorithms, best_known, times_by_problem

_MARKERS = "osD^v<>pXh*"


def draw_all(runs: Sequence[Run], outdir: Path, pair: tuple[str, str] | None) -> list[Path]:
    """Write every plot that the runs allow; returns the files written."""
    files = [
        cactus(runs, outdir / "cactus.png"),
        time_vs_pieces(runs, outdir / "time_vs_pieces.png"),
        cost_ratio(runs, outdir / "cost_ratio.png"),
    ]
    algos = algorithms(runs)
    if pair is None and len(algos) >= 2:
        pair = (algos[0], algos[1])
    if pair is not None:
        files.append(scatter(runs, pair, outdir / "scatter.png"))
    return files


def _save(fig: Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def _timeout(runs: Sequence[Run]) -> float:
    return max((r.timeout for r in runs), default=1.0)


def cactus(runs: Sequence[Run], path: Path) -> Path:
    fig = Figure(figsize=(7, 4.5))
    ax = fig.add_subplot()
    for i, algo in enumerate(algorithms(runs)):
        times = sorted(r.time_s for r in runs if r.algorithm == algo and r.solved)
        if times:
            ax.step(
                times,
                range(1, len(times) + 1),
                where="post",
                label=algo,
                color=f"C{i % 10}",
                marker=_MARKERS[i % len(_MARKERS)],
                markersize=3,
            )
    ax.set_xscale("log")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.axvline(_timeout(runs), color="grey", linestyle=":", linewidth=1)
    _label(ax, "Cactus plot: instances solved within a time", "wall time (s)", "instances solved")
    _legend(ax)
    return _save(fig, path)


def time_vs_pieces(runs: Sequence[Run], path: Path) -> Path:
    fig = Figure(figsize=(7, 4.5))
    ax = fig.add_subplot()
    algos = algorithms(runs)
    for i, algo in enumerate(algos):
        ok = [r for r in runs if r.algorithm == algo and r.solved]
        if not ok:
            continue
        shift = (i - (len(algos) - 1) / 2) * 0.06
        colour = f"C{i % 10}"
        xs, ys = [r.pieces + shift for r in ok], [r.time_s for r in ok]
        ax.scatter(xs, ys, s=10, alpha=0.4, color=colour)
        sizes = sorted({r.pieces for r in ok})
        med = [statistics.median(r.time_s for r in ok if r.pieces == n) for n in sizes]
        ax.plot(sizes, med, marker=_MARKERS[i % len(_MARKERS)], label=algo, color=colour)
    ax.set_yscale("log")
    ax.axhline(_timeout(runs), color="grey", linestyle=":", linewidth=1)
    title = "Time against size (points: runs, lines: medians)"
    _label(ax, title, "pieces", "wall time of solved runs (s)")
    _legend(ax)
    return _save(fig, path)


def cost_ratio(runs: Sequence[Run], path: Path) -> Path:
    best = best_known(runs)
    fig = Figure(figsize=(7, 4.5))
    ax = fig.add_subplot()
    algos = algorithms(runs)
    data = []
    for algo in algos:
        data.append(
            [
                r.cost / best[r.problem]
                for r in runs
                if r.algorithm == algo and r.solved and r.cost is not None and best[r.problem] > 0
            ]
        )
    labels = [a for a, d in zip(algos, data, strict=True) if d]
    values = [d for d in data if d]
    if values:
        ax.boxplot(values, showmeans=True)
        ax.set_xticks(range(1, len(labels) + 1), labels, rotation=20, ha="right")
    ax.axhline(1.0, color="grey", linestyle=":", linewidth=1)
    ax.set_ylabel("cost / best known cost")
    ax.set_title("Plan cost relative to the best known plan (solved runs)")
    ax.grid(True, axis="y", alpha=0.3)
    return _save(fig, path)


def scatter(runs: Sequence[Run], pair: tuple[str, str], path: Path) -> Path:
    a, b = pair
    ta, tb = times_by_problem(runs, a), times_by_problem(runs, b)
    common = [p for p in ta if p in tb]
    limit = _timeout(runs) * 2  # where unsolved runs are drawn
    xs = [ta[p] or limit for p in common]
    ys = [tb[p] or limit for p in common]
    fig = Figure(figsize=(5.5, 5.5))
    ax = fig.add_subplot()
    ax.scatter(xs, ys, s=14, alpha=0.7)
    lo = min([*xs, *ys, 0.1]) / 1.5
    ax.plot([lo, limit * 1.2], [lo, limit * 1.2], color="grey", linewidth=1)
    ax.axvline(limit, color="red", linestyle=":", linewidth=1)
    ax.axhline(limit, color="red", linestyle=":", linewidth=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(lo, limit * 1.2)
    ax.set_ylim(lo, limit * 1.2)
    _label(ax, "Per-instance time (dotted: unsolved)", f"{a}: wall time (s)", f"{b}: wall time (s)")
    return _save(fig, path)


def _label(ax: Axes, title: str, xlabel: str, ylabel: str) -> None:
    """The title, the axis labels and a grid on both scales' ticks."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)


def _legend(ax: Axes) -> None:
    handles, _ = ax.get_legend_handles_labels()
    if handles:
        ax.legend(fontsize=8)
