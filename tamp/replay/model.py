"""An episode log read into the replay model: what the panel shows at every moment.

The page has one clock, display time. Each action occupies an interval of it: its
simulated duration where the log carries the world's clock (the Drake world's belief
events are stamped with simulated time), stretched to at least ``HOLD_ACTION_S`` so that
an action that takes no simulated time (a table look, a show, a question) can still be
seen; a plan is held for ``HOLD_PLAN_S``. Segments map display time to simulated time
(piecewise linear, monotone), which is Meshcat's animation time.

Every entry of the event list is the event's line of the text timeline
(``tamp.executive.timeline.event_line``), so the page and the text say the same thing.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tamp.errors import TampError
from tamp.executive.timeline import event_line

HOLD_ACTION_S = 0.6
"""Display seconds an action lasts at least (one that takes no simulated time)."""
HOLD_PLAN_S = 1.2
"""Display seconds a new plan is shown before its first action."""
MODEL_VERSION = 1

FIELDS: dict[str, tuple[str, ...]] = {
    "plan": ("index", "planner", "encoding", "status", "cost", "actions", "message"),
    "action": ("step", "action", "cost"),
    "observation": ("step", "sensor", "values"),
    "outcome": ("step", "action", "success", "expected", "actual", "surprise"),
    "replan": ("step", "reason", "detail"),
    "belief": ("step", "sim_time_s", "eps_xyz", "eps_rot", "threshold", "holding", "blobs"),
    "end": ("success", "reason"),
}
"""The fields the page reads, by event kind."""
SUMMARY_FIELDS = ("instance", "pieces", "planner", "encoding", "success", "actions", "plans")


class LogError(TampError):
    """A file that is not a complete episode log."""


def read_log(path: Path) -> dict[str, Any]:
    """The episode log at ``path``, checked: a ``LogError`` names the file and the fault."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise LogError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise LogError(f"{path}: cannot read it as text: {e}") from None
    if not text.strip():
        raise LogError(f"{path}: empty file, not an episode log")
    try:
        log = json.loads(text)
    except json.JSONDecodeError as e:
        where = f"{e.msg} (line {e.lineno}, column {e.colno})"
        # The text ends where JSON was still expected, or inside a string it opened.
        if e.pos >= len(text.rstrip()) - 1 or e.msg.startswith("Unterminated string"):
            raise LogError(f"{path}: truncated: its JSON stops early: {where}") from None
        raise LogError(f"{path}: not JSON, so not an episode log: {where}") from None
    check_log(log, str(path))
    return log  # type: ignore[no-any-return]


def check_log(log: object, name: str) -> None:
    """Raise ``LogError`` unless ``log`` has the shape of ``Episode.to_json``."""
    if not isinstance(log, dict) or not isinstance(log.get("events"), list):
        raise LogError(f"{name}: not an episode log (no 'events' list; tamp run --log writes one)")
    summary = log.get("summary")
    if not isinstance(summary, dict):
        raise LogError(f"{name}: not an episode log (no 'summary' object)")
    missing = [f for f in SUMMARY_FIELDS if f not in summary]
    if missing:
        raise LogError(f"{name}: summary lacks {', '.join(missing)}")
    events = log["events"]
    if not events:
        raise LogError(f"{name}: the log has no events")
    for i, e in enumerate(events):
        kind = e.get("kind") if isinstance(e, dict) else None
        if kind not in FIELDS:
            raise LogError(f"{name}: events[{i}]: unknown event kind {kind!r}")
        lacking = [f for f in FIELDS[kind] if f not in e]
        if lacking:
            raise LogError(f"{name}: events[{i}] ({kind}) lacks {', '.join(lacking)}")
    if events[-1]["kind"] != "end":
        raise LogError(
            f"{name}: truncated: the last of {len(events)} events is a {events[-1]['kind']} "
            "event, not the episode's end"
        )


@dataclass
class _Cursor:
    """Where the walk through the log is: display time, simulated time, plan position."""

    d: float = 0.0
    s: float = 0.0
    plan: int = 0
    pos: int = 0


def _entry_class(e: dict[str, Any]) -> str:
    """The entry's class in the event list (its colour and its tick on the scrubber)."""
    kind = e["kind"]
    action = str(e.get("action", ""))
    if kind == "plan":
        return "plan" if e["index"] == 1 else "replan"
    if kind == "action":
        return "question" if action.startswith("receive_feedback(") else "action"
    if kind == "observation":
        return "table" if e["sensor"] == "table" else "show"
    if kind == "outcome":
        if e["surprise"]:
            return "failure"
        if action.startswith("receive_feedback("):
            return "answer"
        return "inserted" if action.startswith("insert(") else "ok"
    return kind  # replan, end


def _action_end(events: list[dict[str, Any]], i: int, s: float) -> float:
    """Simulated time at the end of the action ``events[i]``: that of the first belief
    event after it and before the next action (``s``, its start, where none is stamped)."""
    for e in events[i + 1 :]:
        if e["kind"] == "action":
            break
        if e["kind"] == "belief" and e["sim_time_s"] is not None:
            return max(s, float(e["sim_time_s"]))
    return s


def build_model(log: dict[str, Any], source: str = "") -> dict[str, Any]:
    """The replay model of a checked log (``read_log``): JSON data for the page."""
    events: list[dict[str, Any]] = log["events"]
    clock = any(e["kind"] == "belief" and e["sim_time_s"] is not None for e in events)
    c = _Cursor()
    segments: list[list[float | str]] = []
    plans: list[dict[str, Any]] = []
    actions: list[dict[str, Any]] = []
    beliefs: list[dict[str, Any]] = []
    entries: list[dict[str, Any]] = []
    for i, e in enumerate(events):
        kind = e["kind"]
        line = event_line(e)
        if line is not None:
            step = e.get("step", actions[-1]["step"] if actions else 0)
            entries.append({"d": c.d, "cls": _entry_class(e), "text": line, "step": step})
        if kind == "plan":
            c.plan, c.pos = int(e["index"]), 0
            plans.append({**{k: e[k] for k in FIELDS["plan"]}, "d": c.d})
            segments.append([c.d, c.d + HOLD_PLAN_S, c.s, c.s, f"plan {c.plan}"])
            c.d += HOLD_PLAN_S
        elif kind == "action":
            s1 = _action_end(events, i, c.s)
            d1 = c.d + max(s1 - c.s, HOLD_ACTION_S)
            actions.append(
                {"step": e["step"], "action": e["action"], "cost": e["cost"], "plan": c.plan,
                 "pos": c.pos, "d0": c.d, "d1": d1, "s0": c.s, "s1": s1}
            )  # fmt: skip
            segments.append([c.d, d1, c.s, s1, f"step {e['step']}"])
            c.d, c.s, c.pos = d1, s1, c.pos + 1
        elif kind == "belief":
            t = e["sim_time_s"]
            if t is not None and t > c.s:  # the world's clock ran outside any action
                segments.append([c.d, c.d + (t - c.s), c.s, float(t), "idle"])
                c.d, c.s = c.d + (t - c.s), float(t)
            beliefs.append({**e, "d": c.d})
    return {
        "version": MODEL_VERSION,
        "source": source,
        "summary": log["summary"],
        "clock": clock,
        "duration": c.d,
        "sim_duration": c.s,
        "segments": segments,
        "plans": plans,
        "actions": actions,
        "beliefs": beliefs,
        "entries": entries,
    }


def moment(model: dict[str, Any], step: int) -> float:
    """Display time in the middle of action ``step``: the moment ``#step=N`` opens at."""
    for a in model["actions"]:
        if a["step"] == step:
            return float(a["d0"] + a["d1"]) / 2
    raise TampError(f"the episode has no action {step} (it has {len(model['actions'])})")
