"""Compile a total-order UP ``HierarchicalProblem`` into integer-indexed ground tasks.

Grounding is top-down: only the tasks reachable from the initial task network are
instantiated, each method is bound with its task's arguments already fixed, and the
remaining parameters are bound one at a time in an order chosen so that static conditions
(fluents no effect changes, evaluated on the initial state) prune as early as possible.
Positive static atoms serve as generators through a lazily built index (``road(?a, ?b)``
with ``?a`` bound yields only the successors of ``?a``), not as filters after a cross
product.  The static preconditions of a method's primitive subtasks are lifted into the
method, which is what binds parameters occurring only in subtasks.  Network constraints
(static by construction in UP) are static conditions too, and the initial network's
variables are the parameters of a virtual root method.

UP expressions are compiled once per schema into closures over a binding list, so the
search never sees an FNode.  A dynamic fact is one bit of a Python int: a boolean fluent
instance ``f(o1, o2)`` or an object-fluent value ``f(o1) = o2`` (assigning ``f(o1)`` clears
its other values).  Preconditions become DNFs of ``(pos_mask, neg_mask)`` pairs, so
disjunctions and quantifiers over finite types are exact; costs (constants or static
fluents of the action's parameters, int or real) are evaluated per ground action.

The phases live in modules of their own, each building on the one before: the formulas
and their DNFs (formulas.py), the problem's facts and compiled expressions
(expressions.py), the schemas and their bindings (schemas.py), and here the grounding
of reachable tasks, methods and actions into a ``GroundProblem`` (problem.py).
"""

from __future__ import annotations

import time
from fractions import Fraction
from typing import Any

from unified_planning.exceptions import UPUnsupportedProblemTypeError
from unified_planning.model import Action
from unified_planning.model.htn import HierarchicalProblem, Method, Task

from tamp.planners.htn_engine.expressions import Binding, Scope
from tamp.planners.htn_engine.formulas import Dnf, and_, minimise, to_dnf
from tamp.planners.htn_engine.problem import (
    GroundingTimeoutError,
    GroundMethod,
    GroundOperator,
    GroundProblem,
    GroundTask,
)
from tamp.planners.htn_engine.schemas import MethodSchema, Schema, SchemaCompiler


class Grounder(SchemaCompiler):
    """Top-down grounding of one problem; use :func:`ground`."""

    def __init__(self, problem: HierarchicalProblem, deadline: float | None = None) -> None:
        super().__init__(problem)
        self.deadline = deadline
        self._methods_of: dict[str, list[Method]] = {}
        for m in problem.methods:
            self._methods_of.setdefault(m.achieved_task.task.name, []).append(m)
        self.actions: list[GroundOperator] = []
        self._action_ids: dict[tuple[str, tuple[int, ...]], int | None] = {}
        self.methods: list[GroundMethod] = []
        self.tasks: list[GroundTask] = []
        self._task_ids: dict[tuple[str, tuple[int, ...]], int] = {}

    def _dnf(self, sch: Schema, b: Binding) -> Dnf:
        pos = neg = 0
        index = self.fact_index
        for positive, name, args, value in sch.lits:
            key = (name, args(b)) if value is None else (name, args(b), value(b))
            i = index.get(key)
            if i is None:
                i = self.fact(key)
            if positive:
                pos |= 1 << i
            else:
                neg |= 1 << i
        if pos & neg:
            return ()
        if not sch.dynamic:
            return ((pos, neg),)
        rest = to_dnf(and_([c(b) for c in sch.dynamic]))
        return minimise([(p | pos, n | neg) for p, n in rest if not ((p | pos) & (n | neg))])

    def ground_action(self, action: Action, args: tuple[int, ...]) -> int | None:
        """Id of the ground action, or None if it can never be applied."""
        key = (action.name, args)
        gid = self._action_ids.get(key, -1)
        if gid != -1:
            return gid
        gid = self._new_action(action, args)
        self._action_ids[key] = gid
        return gid

    def _new_action(self, action: Action, args: tuple[int, ...]) -> int | None:
        sch = self.action_schema(action)
        # all parameters are given: check types and static conditions directly
        for v, d in zip(args, sch.domsets, strict=True):
            if v not in d:
                return None
        b: Binding = list(args)
        b.extend([None] * (sch.n_slots - len(args)))
        for c in sch.static:
            if not c.check(b):
                return None
        pre = self._dnf(sch, b)
        if not pre:
            return None
        add = delete = 0
        assigned: dict[tuple[str, tuple[int, ...]], Any] = {}
        for is_bool, name, args_of, value in sch.effects:
            fargs = args_of(b)
            v = value(b)
            if is_bool:
                bit = 1 << self.fact((name, fargs))
                if v:
                    add |= bit
                else:
                    delete |= bit
            else:
                if assigned.setdefault((name, fargs), v) != v:
                    return None  # two values for one fluent: UP rejects the action
                bit = 1 << self.fact((name, fargs, v))
                add |= bit
                delete |= self.group(name, fargs) & ~bit
        cost = 0 if sch.cost is None else sch.cost(b)
        if not isinstance(cost, int | Fraction):
            raise UPUnsupportedProblemTypeError(f"non-numeric cost for {action.name}")
        if cost < 0:
            raise UPUnsupportedProblemTypeError(f"negative cost for {action.name}{args}")
        # add after delete, as in PDDL and UP's simulator
        self.actions.append(GroundOperator(action, args, pre, add, delete & ~add, cost))
        return len(self.actions) - 1

    def task_id(self, task: Task, args: tuple[int, ...]) -> int:
        key = (task.name, args)
        tid = self._task_ids.get(key)
        if tid is None:
            tid = len(self.tasks)
            self._task_ids[key] = tid
            self.tasks.append(GroundTask(task, args))
        return tid

    def _expand(self, tid: int, sch: MethodSchema, fixed: dict[int, int]) -> None:
        n_params = len(sch.params)
        idents = tuple(s[3] for s in sch.subtasks)
        task_methods = self.tasks[tid].methods
        for b in self.bindings(sch, fixed):
            pre = self._dnf(sch, b)
            if not pre:
                continue
            subtasks: list[int] = []
            for is_action, target, args_of, _ in sch.subtasks:
                args = args_of(b)
                if is_action:
                    aid = self.ground_action(target, args)
                    if aid is None:
                        break
                    subtasks.append(~aid)
                else:
                    subtasks.append(self.task_id(target, args))
            else:
                task_methods.append(len(self.methods))
                gm = GroundMethod(
                    sch.method, tuple(b[:n_params]), tid, pre, tuple(subtasks), idents
                )
                self.methods.append(gm)

    def run(self) -> GroundProblem:
        start = time.perf_counter()
        tn = self.pb.task_network
        root_schema = self._network_schema(list(tn.variables), [], tn)
        root = len(self.tasks)
        self.tasks.append(GroundTask(None, ()))
        self._expand(root, root_schema, {})
        i = 1
        while i < len(self.tasks):  # tasks appended during expansion are expanded in turn
            if self.deadline is not None and time.perf_counter() > self.deadline:
                raise GroundingTimeoutError
            gt = self.tasks[i]
            assert gt.task is not None
            for m in self._methods_of.get(gt.task.name, []):
                sch = self.method_schema(m)
                fixed: dict[int, int] = {}
                domsets = sch.domsets
                ok = True
                for slot, v in zip(sch.task_slots, gt.args, strict=True):
                    if fixed.get(slot, v) != v or v not in domsets[slot]:
                        ok = False
                        break
                    fixed[slot] = v
                if ok:
                    self._expand(i, sch, fixed)
            i += 1
        goal_scope = Scope({}, [0])
        goal_cond = self.cond(self.em.And(*self.pb.goals), goal_scope)
        goal = to_dnf(goal_cond([None] * goal_scope.counter[0]))
        return GroundProblem(
            objects=self.objects,
            fact_keys=self.fact_keys,
            init=self.init,
            goal=goal,
            actions=self.actions,
            methods=self.methods,
            tasks=self.tasks,
            root=root,
            has_metric=self._metric is not None,
            grounding_time=time.perf_counter() - start,
            groups=list(self._groups.values()),
        )


def ground(problem: HierarchicalProblem, deadline: float | None = None) -> GroundProblem:
    """Ground ``problem``.

    :raises UPUnsupportedProblemTypeError: on a construct the planner cannot handle.
    :raises GroundingTimeoutError: when ``time.perf_counter()`` passes ``deadline``.
    """
    return Grounder(problem, deadline).run()
