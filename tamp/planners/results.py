"""Typed planning results with a closed set of statuses."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from enum import StrEnum
from typing import Any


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
    plan: tuple[str, ...]
    encoded_plan: tuple[str, ...]
    cost: float | None
    wall_time_s: float
    engine_time_s: float | None
    engine_status: str
    cost_blind: bool
    message: str = ""

    def to_json(self) -> dict[str, Any]:
        d = asdict(self)
        d["status"] = self.status.value
        d["plan"] = list(self.plan)
        d["encoded_plan"] = list(self.encoded_plan)
        return d
