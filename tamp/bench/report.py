"""The experiment's report: report.md, report.html, results.csv and Lab properties.

``properties`` (and an identical ``properties.json``) follow Downward Lab's combined
layout: a dict from run id ("algorithm-domain-problem") to the run's attributes
("id", "algorithm", "domain", "problem", "coverage", "cost", "total_time", "error",
...), so ``lab.reports.Report()(OUTDIR, ...)`` reads OUTDIR as an evaluation directory.
"""

from __future__ import annotations

import csv
import datetime as dt
import html
import io
import json
import shlex
import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tamp.bench.analysis import (
    Disagreement,
    Run,
    Summary,
    algorithms,
    best_known,
    disagreements,
    invalid_plans,
    per_size,
    quality_score,
    runs_of,
    summaries,
    time_score,
)
from tamp.bench.plots import draw_all
from tamp.io import write_atomic
from tamp.planners.registry import PLANNERS
from tamp.planners.results import Status

STATUS_ORDER = tuple(s.value for s in Status)

# Our statuses in Downward Lab's "error" vocabulary.
LAB_ERROR = {
    Status.OPTIMAL: "success",
    Status.SOLVED: "success",
    Status.UNSOLVABLE: "search-unsolvable",
    Status.TIMEOUT: "search-out-of-time",
    Status.MEMOUT: "search-out-of-memory",
    Status.UNSUPPORTED: "search-unsupported",
    Status.CRASH: "search-critical-error",
    Status.INVALID_PLAN: "unexplained-invalid-plan",
}

CSV_FIELDS = (
    "run_id",
    "algorithm",
    "planner",
    "encoding",
    "domain",
    "problem",
    "pieces",
    "colours",
    "noise",
    "zeta",
    "b_min",
    "rho",
    "feedback_guess",
    "seed",
    "timeout",
    "memory_mb",
    "status",
    "cost",
    "best_known_cost",
    "quality_score",
    "time_score",
    "plan_length",
    "wall_time_s",
    "engine_time_s",
    "engine_status",
    "cost_blind",
    "message",
)


@dataclass(frozen=True)
class Table:
    title: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    note: str = ""


@dataclass(frozen=True)
class Report:
    """Everything the report says, before it is rendered."""

    title: str
    settings: tuple[tuple[str, str], ...]
    tables: tuple[Table, ...]
    checks: tuple[str, ...]
    failures: tuple[str, ...]
    plots: tuple[str, ...] = field(default_factory=tuple)

    @property
    def headline(self) -> Table:
        return self.tables[0]


# ----------------------------------------------------------------------------- building


def build(
    records: Sequence[Mapping[str, Any]],
    manifest: Mapping[str, Any],
    skipped: Sequence[tuple[str, str, str]] = (),
    plots: Sequence[str] = (),
    wall_time_s: float | None = None,
) -> Report:
    runs = runs_of(records)
    algos = algorithms(runs)
    problems = sorted({r.problem for r in runs})
    settings = [
        ("suite", f"{manifest.get('name', '?')} ({manifest.get('suite', '?')})"),
        ("planners", ", ".join(manifest.get("planners", []))),
        ("encodings", ", ".join(manifest.get("encodings", []))),
        ("time limit", f"{manifest.get('timeout')} s per run"),
        ("memory limit", f"{manifest.get('memory_mb') or 'none'} MB per run"),
        ("parallel runs", f"{manifest.get('jobs', '?')} ({manifest.get('scheduler') or 'local'})"),
        ("runs", f"{len(runs)} on {len(problems)} instances"),
        ("written", dt.datetime.now(dt.UTC).isoformat(timespec="seconds")),
    ]
    if manifest.get("wall_time_s"):
        settings.append(("wall time of the experiment", f"{manifest['wall_time_s']:.0f} s"))
    if wall_time_s is not None:
        settings.append(("wall time of this call", f"{wall_time_s:.0f} s"))
    found = disagreements(runs)
    checks = [_describe(d) for d in found] + [
        f"invalid plan: {r.algorithm} on {r.problem}: {r.message.splitlines()[0][:200]}"
        for r in invalid_plans(runs)
        if r.message
    ]
    tables = (
        headline_table(summaries(runs)),
        status_table(summaries(runs)),
        *size_tables(runs, algos),
        capability_table(manifest, skipped),
    )
    return Report(
        title=f"Benchmark report: {manifest.get('name', 'experiment')}",
        settings=tuple(settings),
        tables=tables,
        checks=tuple(checks),
        failures=tuple(failure_lines(runs)),
        plots=tuple(plots),
    )


def headline_table(rows: Sequence[Summary]) -> Table:
    return Table(
        "Headline",
        ("algorithm", "runs", "solved", "coverage", "IPC quality", "IPC time"),
        tuple(
            (
                s.algorithm,
                str(s.runs),
                str(s.solved),
                f"{100 * s.solved / s.runs:.0f} %" if s.runs else "-",
                f"{s.quality:.2f}",
                f"{s.time_score:.2f}",
            )
            for s in rows
        ),
        "solved: a validated plan. IPC quality: sum of best known cost / cost (0 if "
        "unsolved). IPC time: sum of 1 if t <= 1 s, 0 if unsolved or t > limit, else "
        "1 - log t / log limit (t: wall time of the isolated run).",
    )


def status_table(rows: Sequence[Summary]) -> Table:
    return Table(
        "Outcomes",
        ("algorithm", *STATUS_ORDER),
        tuple((s.algorithm, *(str(s.statuses.get(k, 0)) for k in STATUS_ORDER)) for s in rows),
    )


def size_tables(runs: Sequence[Run], algos: Sequence[str]) -> tuple[Table, ...]:
    cells = per_size(runs)
    header = ("pieces", *algos)

    def fmt(v: float | None, spec: str) -> str:
        return "-" if v is None else format(v, spec)

    return (
        Table(
            "Solved per size",
            header,
            tuple(
                (str(n), *(f"{row[a].solved}/{row[a].runs}" for a in algos))
                for n, row in cells.items()
            ),
        ),
        Table(
            "Median wall time (s) of the solved runs per size",
            header,
            tuple(
                (str(n), *(fmt(row[a].median_time, ".2f") for a in algos))
                for n, row in cells.items()
            ),
        ),
        Table(
            "Median validated cost of the solved runs per size",
            header,
            tuple(
                (str(n), *(fmt(row[a].median_cost, ".2f") for a in algos))
                for n, row in cells.items()
            ),
            "Medians over different sets of instances where coverage differs.",
        ),
    )


def capability_table(manifest: Mapping[str, Any], skipped: Sequence[tuple[str, str, str]]) -> Table:
    chosen = set(manifest.get("encodings", []))
    not_run = {(p, e) for p, e, _ in skipped}
    rows = []
    for name in manifest.get("planners", []):
        spec = PLANNERS[name]
        cells = []
        for enc in ("classical", "htn"):
            if enc in spec.encodings:
                cells.append("yes" if enc in chosen else "yes (not chosen)")
            else:
                cells.append("unsupported (not run)" if (name, enc) in not_run else "unsupported")
        rows.append(
            (
                name,
                spec.engine,
                *cells,
                spec.costs,
                "yes" if spec.optimal else "no",
                "yes" if spec.numeric else "no",
                "yes" if spec.timeout else "no",
                spec.description,
            )
        )
    return Table(
        "Planner capabilities (from the registry)",
        (
            "planner",
            "engine",
            "classical",
            "htn",
            "costs",
            "optimal",
            "numeric",
            "honours timeout",
            "description",
        ),
        tuple(rows),
        "A planner is not run on an encoding it cannot take; that is not a failure.",
    )


def failure_lines(runs: Sequence[Run], per_algorithm: int = 5) -> list[str]:
    out = []
    bad = (Status.CRASH, Status.MEMOUT, Status.UNSUPPORTED, Status.INVALID_PLAN)
    for algo in algorithms(runs):
        mine = [r for r in runs if r.algorithm == algo and r.status in bad]
        for r in mine[:per_algorithm]:
            first = (r.message.strip().splitlines() or [""])[-1][:200]
            out.append(f"{algo} on {r.problem}: {r.status.value}: {first}")
        if len(mine) > per_algorithm:
            out.append(f"{algo}: {len(mine) - per_algorithm} more (see results.csv)")
    return out


def _describe(d: Disagreement) -> str:
    return f"DISAGREEMENT ({d.kind}) on {d.problem}: {d.detail}"


# ----------------------------------------------------------------------------- rendering


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[str]]) -> list[str]:
    """A Markdown table's lines: the header, the rule and one line a row (a ``|`` inside a
    cell is written ``\\|``)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in rows]
    return lines


def spread(xs: Sequence[float], scale: float = 1.0, digits: int = 1) -> tuple[str, str, str]:
    """The median, 90th percentile and maximum of ``xs`` times ``scale``, as table cells
    (``-`` each when there are none)."""
    if not xs:
        return ("-", "-", "-")
    ys = [x * scale for x in xs]
    p90 = float(np.percentile(ys, 90))
    return (f"{statistics.median(ys):.{digits}f}", f"{p90:.{digits}f}", f"{max(ys):.{digits}f}")


def script_command(
    script: str, argv: Sequence[str], skip: Sequence[str] = ("--resume", "--report-only")
) -> str:
    """The command line that regenerates a script's report: ``script`` and its arguments,
    without those in ``skip`` (going on with a run log or rewriting its report changes no
    figure)."""
    return " ".join([script, *(shlex.quote(a) for a in argv if a not in skip)])


def reading_lines(report: Path) -> list[str]:
    """The hand-written reading kept beside ``report`` (``<stem>-reading.md``), to append to
    it; none when there is no such file."""
    reading = report.with_name(report.stem + "-reading.md")
    return reading.read_text().splitlines() if reading.exists() else []


def write_markdown(path: Path, lines: Sequence[str]) -> str:
    """Write ``lines`` as the report at ``path`` (its folder made); returns the text."""
    text = "\n".join(lines) + "\n"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return text


def to_markdown(rep: Report) -> str:
    lines = [f"# {rep.title}", ""]
    lines += [f"- **{k}**: {v}" for k, v in rep.settings] + [""]
    for t in rep.tables:
        lines += [f"## {t.title}", ""]
        lines += markdown_table(t.header, t.rows)
        lines += ["", t.note, ""] if t.note else [""]
    lines += ["## Cross-checks", ""]
    lines += (
        [f"- {c}" for c in rep.checks]
        if rep.checks
        else ["Every plan was validated; no planner contradicts another."]
    )
    lines.append("")
    if rep.failures:
        lines += ["## Failures (last line of the engine's message)", ""]
        lines += [f"- {f}" for f in rep.failures] + [""]
    if rep.plots:
        lines += ["## Plots", ""] + [f"![{Path(p).stem}]({p})" for p in rep.plots] + [""]
    return "\n".join(lines)


def to_html(rep: Report) -> str:
    e = html.escape
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{e(rep.title)}</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}"
        "table{border-collapse:collapse;margin:0.5em 0}th,td{border:1px solid #ccc;"
        "padding:3px 8px;text-align:right}th{background:#eee}td:first-child{text-align:left}"
        ".note{color:#555;font-size:90%}.bad{color:#b00}img{max-width:100%}</style>",
        f"</head><body><h1>{e(rep.title)}</h1><ul>",
        *(f"<li><b>{e(k)}</b>: {e(v)}</li>" for k, v in rep.settings),
        "</ul>",
    ]
    for t in rep.tables:
        parts.append(f"<h2>{e(t.title)}</h2><table><tr>")
        parts += [f"<th>{e(h)}</th>" for h in t.header]
        parts.append("</tr>")
        for row in t.rows:
            parts.append("<tr>" + "".join(f"<td>{e(c)}</td>" for c in row) + "</tr>")
        parts.append("</table>")
        if t.note:
            parts.append(f'<p class="note">{e(t.note)}</p>')
    parts.append("<h2>Cross-checks</h2>")
    if rep.checks:
        parts.append("<ul>" + "".join(f'<li class="bad">{e(c)}</li>' for c in rep.checks))
        parts.append("</ul>")
    else:
        parts.append("<p>Every plan was validated; no planner contradicts another.</p>")
    if rep.failures:
        parts.append("<h2>Failures (last line of the engine's message)</h2><ul>")
        parts += [f"<li>{e(f)}</li>" for f in rep.failures]
        parts.append("</ul>")
    if rep.plots:
        parts.append("<h2>Plots</h2>")
        parts += [f'<p><img src="{e(p)}" alt="{e(Path(p).stem)}"></p>' for p in rep.plots]
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


# ----------------------------------------------------------------------------- data files


def scored_rows(records: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    runs = runs_of(records)
    best = best_known(runs)
    out = []
    for rec, run in zip(records, runs, strict=True):
        row = {k: rec.get(k) for k in CSV_FIELDS}
        row["best_known_cost"] = best.get(run.problem)
        row["quality_score"] = round(quality_score(run, best), 6)
        row["time_score"] = round(time_score(run.time_s, run.timeout, run.solved), 6)
        row["message"] = " ".join((rec.get("message") or "").split())[:300]
        out.append(row)
    return out


def write_csv(records: Sequence[Mapping[str, Any]], path: Path) -> Path:
    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, fieldnames=CSV_FIELDS)
    w.writeheader()
    w.writerows(scored_rows(records))
    return write_atomic(path, buf.getvalue())


def lab_properties(records: Sequence[Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """Downward Lab's combined properties: run id -> attributes (None values left out)."""
    out: dict[str, dict[str, Any]] = {}
    for row, rec in zip(scored_rows(records), records, strict=True):
        status = Status(rec["status"])
        solved = status.has_plan
        error = LAB_ERROR[status]
        if status is Status.TIMEOUT and rec.get("cost") is not None:
            error = "search-plan-found-and-out-of-time"
        if status is Status.UNSOLVABLE and rec.get("engine_status") == "UNSOLVABLE_INCOMPLETELY":
            error = "search-unsolvable-incomplete"
        props = {
            "id": [rec["algorithm"], rec["domain"], rec["problem"]],
            "algorithm": rec["algorithm"],
            "domain": rec["domain"],
            "problem": rec["problem"],
            "coverage": int(solved),
            "unsolvable": int(status is Status.UNSOLVABLE),
            "cost": rec.get("cost") if solved else None,
            "plan_length": rec.get("plan_length") if solved else None,
            "total_time": rec["wall_time_s"],
            "planner_time": rec.get("engine_time_s"),
            "error": error,
            "status": status.value,
            "engine_status": rec.get("engine_status"),
            "planner": rec["planner"],
            "encoding": rec["encoding"],
            "pieces": rec["pieces"],
            "seed": rec["seed"],
            "time_limit": rec["timeout"],
            "memory_limit": rec.get("memory_mb"),
            "quality_score": row["quality_score"],
            "time_score": row["time_score"],
            "message": row["message"] or None,
        }
        out[rec["run_id"]] = {k: v for k, v in props.items() if v is not None}
    return out


def write_all(
    records: Sequence[Mapping[str, Any]],
    manifest: Mapping[str, Any],
    outdir: Path,
    skipped: Sequence[tuple[str, str, str]] = (),
    pair: tuple[str, str] | None = None,
    wall_time_s: float | None = None,
) -> Report:
    """Write report.md, report.html, results.csv, properties(.json) and the plots."""
    runs = runs_of(records)
    plots = [p.name for p in draw_all(runs, outdir, pair)] if runs else []
    rep = build(records, manifest, skipped, plots, wall_time_s)
    write_atomic(outdir / "report.md", to_markdown(rep))
    write_atomic(outdir / "report.html", to_html(rep))
    write_csv(records, outdir / "results.csv")
    props = json.dumps(lab_properties(records), indent=2, sort_keys=True) + "\n"
    write_atomic(outdir / "properties", props)
    write_atomic(outdir / "properties.json", props)
    return rep


def headline_text(rep: Report) -> str:
    """The headline table as aligned plain text, for the terminal."""
    t = rep.headline
    widths = [max([len(h), *(len(r[i]) for r in t.rows)]) for i, h in enumerate(t.header)]
    fmt = "  ".join(f"{{:{'<' if i == 0 else '>'}{w}}}" for i, w in enumerate(widths))
    return "\n".join([fmt.format(*t.header), *(fmt.format(*r) for r in t.rows)])
