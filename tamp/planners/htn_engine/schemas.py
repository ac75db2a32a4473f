"""Schemas of the HTN engine: actions, methods and the initial network, each compiled
once, and the bindings of their parameters.

Parameters are bound one at a time in an order chosen so that static conditions (fluents
no effect changes, evaluated on the initial state) prune as early as possible; positive
static atoms serve as generators through a lazily built index (``road(?a, ?b)`` with
``?a`` bound yields only the successors of ``?a``), not as filters after a cross product.
The static preconditions of a method's primitive subtasks are lifted into the method,
which is what binds parameters occurring only in subtasks.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from unified_planning.exceptions import UPUnsupportedProblemTypeError, UPUsageError
from unified_planning.model import Action, FNode, InstantaneousAction, Parameter
from unified_planning.model.htn import HierarchicalProblem, Method
from unified_planning.model.metrics import MinimizeActionCosts

from tamp.planners.htn_engine.expressions import (
    ArgsEval,
    Binding,
    Cond,
    Eval,
    ExpressionCompiler,
    Scope,
    conjuncts,
    const,
    param_names,
    single,
    truthy,
)


@dataclass
class Conj:
    """A static conjunct of a schema's precondition with the parameter slots it reads."""

    deps: frozenset[int]
    check: Eval


@dataclass
class Schema:
    params: list[Parameter]
    n_slots: int
    domains: list[tuple[int, ...]]
    domsets: list[frozenset[int]]
    static: list[Conj]
    dynamic: list[Cond]
    # positive static atoms usable as generators: (fluent name, ((is_slot, slot or object), ...))
    atoms: list[tuple[str, tuple[tuple[bool, int], ...]]]
    # equalities usable as generators: (slot, evaluator, slots the evaluator reads)
    eqs: list[tuple[int, Eval, frozenset[int]]]
    # dynamic conjuncts that are plain literals: (positive, fluent, args, value or None)
    lits: list[tuple[bool, str, ArgsEval, Eval | None]]
    plans: dict[frozenset[int], list[tuple[int, Callable[[Binding], Any], list[Eval]]]] = field(
        default_factory=dict
    )


@dataclass
class ActionSchema(Schema):
    effects: list[tuple[bool, str, ArgsEval, Eval]] = field(default_factory=list)
    cost: Eval | None = None


@dataclass
class MethodSchema(Schema):
    method: Method | None = None
    task_slots: list[int] = field(default_factory=list)
    # (is_action, action or task, arguments, identifier)
    subtasks: list[tuple[bool, Any, ArgsEval, str]] = field(default_factory=list)


class SchemaCompiler(ExpressionCompiler):
    """The schemas of a problem, compiled on first use, and their bindings."""

    def __init__(self, problem: HierarchicalProblem) -> None:
        super().__init__(problem)
        self._atom_index: dict[tuple[str, tuple[int, ...], int], dict[tuple[int, ...], Any]] = {}
        # keyed by name: UP's Action/Method hashes walk their whole definition
        self._action_schemas: dict[str, ActionSchema] = {}
        self._method_schemas: dict[str, MethodSchema] = {}

    # -- schemas ----------------------------------------------------------------------------

    def _schema_parts(
        self, params: list[Parameter], conditions: list[FNode], scope: Scope
    ) -> dict[str, Any]:
        static: list[Conj] = []
        dynamic: list[Cond] = []
        lits: list[tuple[bool, str, ArgsEval, Eval | None]] = []
        atoms: list[tuple[str, tuple[tuple[bool, int], ...]]] = []
        eqs: list[tuple[int, Eval, frozenset[int]]] = []
        for c in conjuncts(conditions):
            if self.is_dynamic(c):
                lit = self._literal(c, scope)
                if lit is not None:
                    lits.append(lit)
                else:
                    dynamic.append(self.cond(c, scope))
                continue
            deps = frozenset(scope.names[n] for n in param_names(c, set()))
            ev = self.static_eval(c, scope)
            static.append(Conj(deps, truthy(ev)))
            if c.is_fluent_exp() and all(a.is_parameter_exp() or a.is_object_exp() for a in c.args):
                spec = tuple(
                    (True, scope.names[a.parameter().name])
                    if a.is_parameter_exp()
                    else (False, self.oid[a.object()])
                    for a in c.args
                )
                if self.defaults.get(c.fluent().name) is not True:
                    atoms.append((c.fluent().name, spec))
            elif c.is_equals():
                for side, other in (c.args, reversed(c.args)):
                    if side.is_parameter_exp():
                        slot = scope.names[side.parameter().name]
                        odeps = frozenset(scope.names[n] for n in param_names(other, set()))
                        if slot not in odeps:
                            eqs.append((slot, self.static_eval(other, scope), odeps))
        return {
            "params": params,
            "n_slots": 0,
            "domains": [self.domain(p.type) for p in params],
            "domsets": [frozenset(self.domain(p.type)) for p in params],
            "static": static,
            "dynamic": dynamic,
            "lits": lits,
            "atoms": atoms,
            "eqs": eqs,
        }

    def action_schema(self, action: Action) -> ActionSchema:
        sch = self._action_schemas.get(action.name)
        if sch is not None:
            return sch
        if not isinstance(action, InstantaneousAction):
            raise UPUnsupportedProblemTypeError(f"{action.name} is not an InstantaneousAction")
        params = list(action.parameters)
        scope = Scope({p.name: i for i, p in enumerate(params)}, [len(params)])
        sch = ActionSchema(**self._schema_parts(params, list(action.preconditions), scope))
        for e in action.effects:
            if e.is_conditional() or e.is_forall() or not e.is_assignment():
                raise UPUnsupportedProblemTypeError(f"unsupported effect {e} in {action.name}")
            if self.is_dynamic(e.value):
                raise UPUnsupportedProblemTypeError(f"effect value of {e} is not static")
            name, _ = self._fluent_ref(e.fluent, scope)
            is_bool = e.fluent.type.is_bool_type()
            args = self.args_eval(e.fluent.args, scope)
            sch.effects.append((is_bool, name, args, self.static_eval(e.value, scope)))
        if isinstance(self._metric, MinimizeActionCosts):
            cost = self._metric.get_action_cost(action)
            if cost is None:
                raise UPUsageError(f"MinimizeActionCosts sets no cost for {action.name}")
            if self.is_dynamic(cost):
                raise UPUnsupportedProblemTypeError(f"cost of {action.name} is not static")
            sch.cost = self.static_eval(cost, scope)
        elif self._metric is not None:
            sch.cost = lambda b: 1
        sch.n_slots = scope.counter[0]
        self._action_schemas[action.name] = sch
        return sch

    def method_schema(self, method: Method) -> MethodSchema:
        sch = self._method_schemas.get(method.name)
        if sch is None:
            params = list(method.parameters)
            task = method.achieved_task
            sch = self._network_schema(params, list(method.preconditions), method)
            sch.method = method
            sch.task_slots = [params.index(p) for p in task.parameters]
            self._method_schemas[method.name] = sch
        return sch

    def _network_schema(
        self,
        params: list[Parameter],
        preconditions: list[FNode],
        network: Any,
    ) -> MethodSchema:
        order = network.total_order()
        if order is None:
            raise UPUnsupportedProblemTypeError("only totally ordered task networks are supported")
        # non-temporal network constraints are static by construction (UP asserts it)
        static_constraints = network.non_temporal_constraints()
        scope = Scope({p.name: i for i, p in enumerate(params)}, [len(params)])
        conditions = list(preconditions) + list(static_constraints)
        by_id = {st.identifier: st for st in network.subtasks}
        subtasks = []
        for ident in order:
            st = by_id[ident]
            target = st.task
            is_action = isinstance(target, Action)
            if is_action:
                # the static preconditions of a primitive subtask must hold too: lifting them
                # binds parameters that only occur in subtasks
                target_params = list(target.parameters)
                sub = {
                    self.em.ParameterExp(p): a
                    for p, a in zip(target_params, st.parameters, strict=True)
                }
                for c in conjuncts(list(target.preconditions)):
                    if not self.is_dynamic(c):
                        conditions.append(c.substitute(sub))
            subtasks.append((is_action, target, self.args_eval(st.parameters, scope), ident))
        sch = MethodSchema(**self._schema_parts(params, conditions, scope))
        sch.subtasks = subtasks
        sch.n_slots = scope.counter[0]
        return sch

    # -- binding ----------------------------------------------------------------------------

    def _plan(
        self, sch: Schema, bound: frozenset[int]
    ) -> list[tuple[int, Callable[[Binding], Any], list[Eval]]]:
        """Order the unbound parameters; each level gets a candidate generator and checks."""
        plan = sch.plans.get(bound)
        if plan is not None:
            return plan
        done = set(bound)
        pending = [c for c in sch.static if not c.deps <= done]
        plan = []
        todo = [i for i in range(len(sch.params)) if i not in done]
        while todo:
            best: tuple[tuple[int, int, int], int, Callable[[Binding], Any]] | None = None
            for slot in todo:
                dom = sch.domains[slot]
                options: list[tuple[tuple[int, int, int], Callable[[Binding], Any]]] = [
                    ((2, 0, len(dom)), const(dom))
                ]
                for eslot, ev, deps in sch.eqs:
                    if eslot == slot and deps <= done:
                        options.append(((0, 0, 1), single(ev)))
                for name, spec in sch.atoms:
                    if (True, slot) not in spec:
                        continue
                    known = tuple(
                        j for j, (is_slot, s) in enumerate(spec) if not is_slot or s in done
                    )
                    gen = self._atom_gen(name, spec, slot, known)
                    options.append(((1, -len(known), len(dom)), gen))
                score, gen = min(options, key=lambda o: o[0])
                if best is None or score < best[0]:
                    best = (score, slot, gen)
            assert best is not None
            _, slot, gen = best
            todo.remove(slot)
            done.add(slot)
            checks = [c.check for c in pending if c.deps <= done]
            pending = [c for c in pending if not c.deps <= done]
            plan.append((slot, gen, checks))
        sch.plans[bound] = plan
        return plan

    def _atom_gen(
        self, name: str, spec: tuple[tuple[bool, int], ...], slot: int, known: tuple[int, ...]
    ) -> Callable[[Binding], Any]:
        """Values of ``slot`` consistent with a static atom, given its ``known`` positions."""
        pos = next(j for j, s in enumerate(spec) if s == (True, slot))
        key = (name, known, pos)
        getters = [(spec[j][0], spec[j][1]) for j in known]
        index: dict[tuple[int, ...], Any] | None = None

        def gen(b: Binding) -> Any:
            nonlocal index
            if index is None:  # built on first use and shared by all schemas
                index = self._atom_index.get(key)
                if index is None:
                    groups: dict[tuple[int, ...], dict[int, None]] = {}
                    for tup, val in self.values[name].items():
                        if val is True:
                            groups.setdefault(tuple(tup[j] for j in known), {})[tup[pos]] = None
                    index = {k: tuple(v) for k, v in groups.items()}
                    self._atom_index[key] = index
            vals = tuple(b[s] if is_slot else s for is_slot, s in getters)
            return index.get(vals, ())

        return gen

    def bindings(self, sch: Schema, fixed: dict[int, int]) -> Iterator[Binding]:
        """All bindings of ``sch`` extending ``fixed`` that satisfy its static conditions."""
        b: Binding = [None] * sch.n_slots
        for slot, v in fixed.items():
            if v not in sch.domsets[slot]:  # e.g. a subtask argument of a wider type
                return
            b[slot] = v
        bound = frozenset(fixed)
        for c in sch.static:
            if c.deps <= bound and not c.check(b):
                return
        plan = self._plan(sch, bound)
        if not plan:
            yield b
            return
        domsets = sch.domsets
        last = len(plan) - 1

        def rec(level: int) -> Iterator[Binding]:
            slot, gen, checks = plan[level]
            domset = domsets[slot]
            for v in gen(b):
                if v not in domset:
                    continue
                b[slot] = v
                for c in checks:
                    if not c(b):
                        break
                else:
                    if level == last:
                        yield b
                    else:
                        yield from rec(level + 1)
            b[slot] = None

        yield from rec(0)
