"""Typed planning results with a closed set of statuses.

A plan is a tuple of typed domain actions from the runner to the executive; this module
is the only place it becomes text (``plan_to_json``, used by ``PlanResult.to_json`` and
the episode log) and is read back (``plan_from_json``), at the edges of processes and
files (a worker subprocess, a Dask worker, a run log).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from tamp.domain.actions import Action, parse_action
from tamp.encodings.ground import GroundAction


class Status(StrEnum):
    """What came of one planning run.

    optimal: a validated plan from a planner that proves optimality; solved: a
    validated plan without that proof; unsolvable: the planner says there is none;
    timeout/memout: a limit was hit (a plan found before may still be attached);
    unsupported: the planner refused the problem; crash: the planner failed or died;
    invalid-plan: the planner returned a plan that does not validate.
    """

    OPTIMAL = "optimal"
    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    MEMOUT = "memout"
    UNSUPPORTED = "unsupported"
    CRASH = "crash"
    INVALID_PLAN = "invalid-plan"

    @property
    def has_plan(self) -> bool:
        return self in (Status.OPTIMAL, Status.SOLVED)


@dataclass(frozen=True)
class PlanResult:
    """One planning run. ``cost`` is the validated cost under the real formulas."""

    status: Status
    planner: str
    encoding: str
    plan: tuple[Action, ...]
    encoded_plan: tuple[GroundAction, ...]
    cost: float | None
    wall_time_s: float
    engine_time_s: float | None
    engine_status: str
    cost_blind: bool
    message: str = ""

    def to_json(self) -> dict[str, Any]:
        return {
            "status": self.status.value,
            "planner": self.planner,
            "encoding": self.encoding,
            "plan": plan_to_json(self.plan),
            "encoded_plan": [str(a) for a in self.encoded_plan],
            "cost": self.cost,
            "wall_time_s": self.wall_time_s,
            "engine_time_s": self.engine_time_s,
            "engine_status": self.engine_status,
            "cost_blind": self.cost_blind,
            "message": self.message,
        }

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> PlanResult:
        return cls(
            status=Status(d["status"]),
            planner=d["planner"],
            encoding=d["encoding"],
            plan=plan_from_json(d["plan"]),
            encoded_plan=tuple(GroundAction.parse(a) for a in d["encoded_plan"]),
            cost=d["cost"],
            wall_time_s=d["wall_time_s"],
            engine_time_s=d["engine_time_s"],
            engine_status=d["engine_status"],
            cost_blind=d["cost_blind"],
            message=d.get("message", ""),
        )


def plan_to_json(plan: Sequence[Action]) -> list[str]:
    """A plan as JSON: each action in its printed form (``pick(d1)``)."""
    return [str(a) for a in plan]


def plan_from_json(data: Iterable[str]) -> tuple[Action, ...]:
    """The typed plan ``plan_to_json`` wrote."""
    return tuple(parse_action(a) for a in data)
