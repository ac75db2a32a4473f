"""What grounding yields: integer-indexed ground operators, methods and tasks."""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from unified_planning.model import InstantaneousAction, Object
from unified_planning.model.htn import Method, Task

from tamp.planners.htn_engine.formulas import Dnf


class GroundingTimeoutError(Exception):
    """The deadline passed while grounding."""


@dataclass(slots=True)
class GroundOperator:
    """One ground primitive action: its precondition, add and delete masks and its cost."""

    action: InstantaneousAction
    args: tuple[int, ...]
    pre: Dnf
    add: int
    delete: int
    cost: int | Fraction


@dataclass(slots=True)
class GroundMethod:
    method: Method | None  # None for the virtual root that stands for the initial network
    args: tuple[int, ...]
    task: int
    pre: Dnf
    subtasks: tuple[int, ...]  # in execution order; >= 0: ground task id, < 0: ~action id
    idents: tuple[str, ...]  # subtask identifiers, parallel to ``subtasks``


@dataclass
class GroundTask:
    task: Task | None
    args: tuple[int, ...]
    methods: list[int] = field(default_factory=list)


@dataclass
class GroundProblem:
    objects: list[Object]
    fact_keys: list[tuple[Any, ...]]
    init: int
    goal: Dnf
    actions: list[GroundOperator]
    methods: list[GroundMethod]
    tasks: list[GroundTask]
    root: int
    has_metric: bool
    grounding_time: float
    # masks of facts of which at most one holds in any state: the values of one
    # object-fluent instance
    groups: list[int] = field(default_factory=list)
