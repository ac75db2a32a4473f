"""The episode as text: one readable line per event, and a summary.

The lines are made from each event's JSON form (``events.event_json``), the form the
saved log holds, so the text timeline and the replay page (tamp/replay/), which reads a
saved log, say the same thing in the same words.
"""

from __future__ import annotations

from typing import Any

from tamp.executive.events import Episode, EpisodeSummary, event_json

_DECISIVE = ("pick(", "receive_feedback(", "insert(")
"""Actions whose outcome the timeline always prints: a grasp, an answer, a fit."""


def format_timeline(episode: Episode) -> str:
    """The episode as one readable line per event."""
    lines = (event_line(event_json(e)) for e in episode.events)
    return "\n".join(line for line in lines if line is not None)


def event_line(e: dict[str, Any]) -> str | None:
    """One event (its JSON form) as a timeline line; None for events the text leaves out
    (an outcome as planned of a move or a look, and the belief snapshots)."""
    kind = e["kind"]
    if kind == "plan":
        cost = "-" if e["cost"] is None else f"{e['cost']:.3f}"
        return (
            f"== plan {e['index']} ({e['planner']}, {e['encoding']}): {e['status']}, cost "
            f"{cost}, {len(e['actions'])} actions, {e['wall_time_s']:.2f} s"
            + (f": {e['message']}" if e["message"] else "")
        )
    if kind == "action":
        return f"{e['step']:4d}  {e['action']:40s} cost {e['cost']:8.3f}"
    if kind == "observation":
        return f"        {_describe_observation(e)}"
    if kind == "outcome":
        if e["surprise"] or str(e["action"]).startswith(_DECISIVE):
            mark = "!!" if e["surprise"] else "ok"
            return f"        {mark} expected {e['expected']}, got {e['actual']}"
        return None
    if kind == "replan":
        return f"   >> replan ({e['reason']}): {e['detail']}"
    if kind == "end":
        return f"== end: {'success' if e['success'] else 'FAILURE'} ({e['reason']})"
    return None  # "belief": the observations and outcomes above already say it


def _describe_observation(e: dict[str, Any]) -> str:
    v = e["values"]
    if e["sensor"] == "table":
        return (
            f"table: k = {v['k']}, sigma = {v['sigma'] * 1000:.2f} mm, eps_xyz = {v['eps_xyz']:.3g}"
        )
    sims = ", ".join(f"{s} {x:.2f}" for s, x in v["similarity"].items())
    est = "-" if v["estimate_deg"] is None else f"{v['estimate_deg']:.1f}"
    seen = "-" if v["rotation_deg"] is None else f"{v['rotation_deg']:.1f}"  # a failed show
    return (
        f"show {v['blob']}: m = {v['m']}, rotation {seen} deg "
        f"(estimate {est}), eps_rot = {v['eps_rot']:.3g}; S row {sims}; "
        f"ML {v['ml_shape']}, eta {v['eta']:.3f}"
    )


def format_summary(s: EpisodeSummary) -> str:
    first = "-" if s.first_plan_cost is None else f"{s.first_plan_cost:.3f}"
    verdict = "success" if s.success else f"FAILURE: {s.failure}"
    return "\n".join(
        [
            f"episode {s.instance}: {verdict}",
            f"  executed cost {s.executed_cost:.3f} (first plan {first}), {s.actions} actions",
            f"  plans {s.plans} (replans {s.replans}), questions {s.questions}, "
            f"table observations {s.table_observations}, shows {s.shows}",
            f"  grasp failures {s.grasp_failures}, insert failures {s.insert_failures}, "
            f"wrong answers {s.wrong_answers}, rotation misses {s.rotation_misses}",
            f"  planning time {s.planning_time_s:.2f} s, wall time {s.wall_time_s:.2f} s "
            f"({s.planner}, {s.encoding})",
        ]
    )
