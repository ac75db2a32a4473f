"""The event log of an episode: what was planned, done, observed and why it replanned.

Events hold typed values (domain actions, the planning instance); ``Episode.to_json``
writes them as JSON, each action in its printed form, the instance as its JSON object.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field, fields
from enum import StrEnum
from pathlib import Path
from typing import Any

from tamp.domain.actions import Action
from tamp.domain.instance import Instance
from tamp.io import write_atomic
from tamp.planners.results import plan_to_json


class ReplanReason(StrEnum):
    PRECONDITION = "precondition"
    GRASP_FAILED = "grasp-failed"
    WRONG_GUESS = "wrong-guess"
    INCONSISTENT_ANSWER = "inconsistent-answer"
    INSERT_FAILED = "insert-failed"
    POSE_MISS = "pose-miss"
    FORCED_FAILURE = "forced-failure"
    PLAN_EXHAUSTED = "plan-exhausted"


@dataclass(frozen=True)
class PlanEvent:
    index: int
    planner: str
    encoding: str
    status: str
    cost: float | None
    actions: tuple[Action, ...]
    wall_time_s: float
    engine_time_s: float | None
    message: str
    instance: Instance | None = None  # the (truth-free) instance, where no plan came back
    kind: str = field(default="plan", init=False)


@dataclass(frozen=True)
class ActionEvent:
    step: int
    action: Action
    cost: float
    kind: str = field(default="action", init=False)


@dataclass(frozen=True)
class ObservationEvent:
    step: int
    sensor: str  # "table" or "show"
    values: dict[str, Any]
    kind: str = field(default="observation", init=False)


@dataclass(frozen=True)
class OutcomeEvent:
    step: int
    action: Action
    success: bool
    expected: str
    actual: str
    surprise: bool
    kind: str = field(default="outcome", init=False)


@dataclass(frozen=True)
class ReplanEvent:
    step: int
    reason: ReplanReason
    detail: str
    kind: str = field(default="replan", init=False)


@dataclass(frozen=True)
class EndEvent:
    success: bool
    reason: str
    kind: str = field(default="end", init=False)


Event = PlanEvent | ActionEvent | ObservationEvent | OutcomeEvent | ReplanEvent | EndEvent


@dataclass(frozen=True)
class EpisodeSummary:
    """The numbers of one episode; costs by the spec's formulas at execution time."""

    instance: str
    pieces: int
    planner: str
    encoding: str
    success: bool
    failure: str
    executed_cost: float
    first_plan_cost: float | None
    plans: int
    replans: int
    questions: int
    actions: int
    table_observations: int
    shows: int
    grasp_failures: int
    insert_failures: int
    wrong_answers: int
    rotation_misses: int
    planning_time_s: float
    wall_time_s: float
    replan_reasons: tuple[tuple[str, int], ...] = ()
    # Forced failures (thesis 4.3.4; docs/domain-rules.md), insertions that failed on
    # pose, and the identity decisions (ask, or insert without asking) that agree with
    # eq. 4.22 on the live belief (ask exactly when eta >= (1 + zeta)/2 or b_min forces it).
    forced_failures: int = 0
    pose_failures: int = 0
    decisions: int = 0
    decisions_as_predicted: int = 0
    # The chance 1 - (1 - eps_rot)(1 - eps_xyz) that each insertion misses on pose, summed
    # over insertion attempts (its mean is the rate the observation levels promise).
    pose_risk: float = 0.0
    insert_attempts: int = 0


@dataclass(frozen=True)
class Episode:
    summary: EpisodeSummary
    events: tuple[Event, ...] = field(default_factory=tuple)

    def to_json(self) -> dict[str, Any]:
        return {"summary": asdict(self.summary), "events": [event_json(e) for e in self.events]}

    def write(self, path: str | Path) -> None:
        """The event log as JSON, written atomically (the old file or the new, never half)."""
        write_atomic(path, json.dumps(self.to_json(), indent=1) + "\n")


def event_json(event: Event) -> dict[str, Any]:
    """One event as JSON-ready data, its actions in their printed form."""
    out: dict[str, Any] = {}
    for f in fields(event):
        value = getattr(event, f.name)
        if f.name == "actions":
            value = plan_to_json(value)
        elif f.name == "action":
            value = str(value)
        elif isinstance(value, Instance):
            value = value.to_dict()
        out[f.name] = value
    return out
