"""The episode as text: one readable line per event, and a summary."""

from __future__ import annotations

from tamp.domain.actions import Insert, Pick, ReceiveFeedback
from tamp.executive.events import (
    ActionEvent,
    Episode,
    EpisodeSummary,
    ObservationEvent,
    OutcomeEvent,
    PlanEvent,
    ReplanEvent,
)


def format_timeline(episode: Episode) -> str:
    """The episode as one readable line per event."""
    lines = []
    for e in episode.events:
        if isinstance(e, PlanEvent):
            cost = "-" if e.cost is None else f"{e.cost:.3f}"
            lines.append(
                f"== plan {e.index} ({e.planner}, {e.encoding}): {e.status}, cost {cost}, "
                f"{len(e.actions)} actions, {e.wall_time_s:.2f} s"
                + (f": {e.message}" if e.message else "")
            )
        elif isinstance(e, ActionEvent):
            lines.append(f"{e.step:4d}  {e.action!s:40s} cost {e.cost:8.3f}")
        elif isinstance(e, ObservationEvent):
            lines.append(f"        {_describe_observation(e)}")
        elif isinstance(e, OutcomeEvent):
            if e.surprise or isinstance(e.action, Pick | ReceiveFeedback | Insert):
                mark = "!!" if e.surprise else "ok"
                lines.append(f"        {mark} expected {e.expected}, got {e.actual}")
        elif isinstance(e, ReplanEvent):
            lines.append(f"   >> replan ({e.reason.value}): {e.detail}")
        else:
            lines.append(f"== end: {'success' if e.success else 'FAILURE'} ({e.reason})")
    return "\n".join(lines)


def _describe_observation(e: ObservationEvent) -> str:
    v = e.values
    if e.sensor == "table":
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
