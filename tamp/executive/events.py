"""The event log of an episode: what was planned, done, observed and why it replanned.

Events hold typed values (domain actions, the planning instance); ``Episode.to_json``
writes them as JSON, each action in its printed form, the instance as its JSON object.

A ``BeliefEvent`` follows every plan and every action: the belief per blob at that
moment, stamped with the world's simulated time where the world has a clock (a
``clock()`` method returning seconds; see ``tamp.executive.clock``). These stamps map the log
onto a recording's animation time: an action runs from the belief event before it to
the one after it (the replay page, tamp/replay/, reads them).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, fields
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tamp import belief as bq
from tamp.domain.actions import Action
from tamp.domain.instance import Instance
from tamp.io import write_atomic
from tamp.planners.results import plan_to_json

if TYPE_CHECKING:
    from tamp.belief.state import BeliefState


class ReplanReason(StrEnum):
    PRECONDITION = "precondition"
    GRASP_FAILED = "grasp-failed"
    WRONG_GUESS = "wrong-guess"
    INCONSISTENT_ANSWER = "inconsistent-answer"
    INSERT_FAILED = "insert-failed"
    POSE_MISS = "pose-miss"
    DROPPED = "dropped"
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


@dataclass(frozen=True)
class BlobBelief:
    """One blob on the table or in the hand: its live similarity row (shapes of its
    colour), the row of P(M), the normalised entropy eta and the shape the plan assumes."""

    similarity: dict[str, float]
    probability: dict[str, float]
    eta: float
    ml_shape: str
    committed: bool


@dataclass(frozen=True)
class BeliefEvent:
    """The belief after ``step`` actions (after a plan: the belief it was made from)."""

    step: int
    sim_time_s: float | None  # the world's clock; None for a world without one
    eps_xyz: float
    eps_rot: float
    eps_max: float  # the largest eps_xyz a pick and eps_rot an insertion accept
    threshold: float  # eta at or above it: ask before inserting (4.22)
    holding: str | None
    inserted: tuple[str, ...]
    blobs: dict[str, BlobBelief]
    kind: str = field(default="belief", init=False)
    # What the rows depend on (S, the commitments, exclusions, insertions): an event whose
    # basis is the last one's reuses its rows instead of solving P(M) again. Not logged.
    basis: tuple[Any, ...] = field(default=(), repr=False, compare=False)


Event = (
    PlanEvent | ActionEvent | ObservationEvent | OutcomeEvent | ReplanEvent | BeliefEvent | EndEvent
)


def world_clock(world: object) -> float | None:
    """The world's simulated time (its ``clock()``), or None where it keeps none."""
    clock = getattr(world, "clock", None)
    return float(clock()) if callable(clock) else None


def belief_event(
    step: int, belief: BeliefState, world: object, log: Sequence[Event] = ()
) -> BeliefEvent:
    """The belief of ``belief`` per blob, stamped with ``world``'s clock; the rows of the
    last belief event in ``log`` are reused when nothing they depend on changed (a move,
    a pick or a table look leaves P(M) as it was)."""
    basis = (belief.similarity, belief.committed, belief.excluded, belief.inserted)
    last = next((e for e in reversed(log) if isinstance(e, BeliefEvent)), None)
    blobs = last.blobs if last is not None and last.basis == basis else _blob_rows(belief)
    return BeliefEvent(
        step=step,
        sim_time_s=world_clock(world),
        eps_xyz=belief.eps_xyz,
        eps_rot=belief.eps_rot,
        eps_max=belief.base.params.eps_max,
        threshold=bq.decision_threshold(belief.base.params),
        holding=belief.holding,
        inserted=tuple(b for b, _ in belief.inserted),
        blobs=blobs,
        basis=basis,
    )


def _blob_rows(belief: BeliefState) -> dict[str, BlobBelief]:
    blobs: dict[str, BlobBelief] = {}
    if belief.done:
        return blobs
    inst = belief.planning_instance
    committed = {b for b, _ in belief.committed}
    for blob in inst.blobs:
        shapes = [s.id for s in inst.shapes if s.colour == blob.colour]
        blobs[blob.id] = BlobBelief(
            similarity={s: belief.s_value(blob.id, s) for s in shapes},
            probability={s: belief.probability(blob.id, s) for s in shapes},
            eta=belief.eta(blob.id),
            ml_shape=belief.ml_shape(blob.id),
            committed=blob.id in committed,
        )
    return blobs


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
        if f.name == "basis":
            continue
        value = getattr(event, f.name)
        if f.name == "actions":
            value = plan_to_json(value)
        elif f.name == "action":
            value = str(value)
        elif isinstance(value, Instance):
            value = value.to_dict()
        elif f.name == "blobs":
            value = {b: asdict(v) for b, v in value.items()}
        elif f.name == "inserted":
            value = list(value)
        out[f.name] = value
    return out
