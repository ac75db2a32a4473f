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
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from fractions import Fraction
from itertools import product
from operator import itemgetter
from typing import Any

from unified_planning.exceptions import UPUnsupportedProblemTypeError, UPUsageError
from unified_planning.model import Action, Fluent, FNode, InstantaneousAction, Object, Parameter
from unified_planning.model.htn import HierarchicalProblem, Method, Task
from unified_planning.model.metrics import MinimizeActionCosts, MinimizeSequentialPlanLength
from unified_planning.model.operators import OperatorKind as Op
from unified_planning.model.types import Type

# A ground condition before DNF conversion: True/False, a literal (2*fact for a positive
# literal, 2*fact + 1 for a negative one), or ("&" | "|", operands).
Formula = bool | int | tuple[str, tuple[Any, ...]]
Binding = list[Any]
Eval = Callable[[Binding], Any]
Cond = Callable[[Binding], Formula]
ArgsEval = Callable[[Binding], tuple[Any, ...]]
# Disjunctive normal form: the condition holds iff some (pos, neg) pair has all pos bits set
# and no neg bit set.
Dnf = tuple[tuple[int, int], ...]

MAX_DISJUNCTS = 4096


class GroundingTimeoutError(Exception):
    """The deadline passed while grounding."""


@dataclass(slots=True)
class GroundAction:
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
    actions: list[GroundAction]
    methods: list[GroundMethod]
    tasks: list[GroundTask]
    root: int
    has_metric: bool
    grounding_time: float
    # masks of facts of which at most one holds in any state: the values of one
    # object-fluent instance
    groups: list[int] = field(default_factory=list)


# ---------------------------------------------------------------------------------------------
# Formula helpers


def _and(items: list[Formula]) -> Formula:
    out: list[Formula] = []
    for f in items:
        if f is True:
            continue
        if f is False:
            return False
        if isinstance(f, tuple) and f[0] == "&":
            out.extend(f[1])
        else:
            out.append(f)
    if not out:
        return True
    return out[0] if len(out) == 1 else ("&", tuple(out))


def _or(items: list[Formula]) -> Formula:
    out: list[Formula] = []
    for f in items:
        if f is False:
            continue
        if f is True:
            return True
        if isinstance(f, tuple) and f[0] == "|":
            out.extend(f[1])
        else:
            out.append(f)
    if not out:
        return False
    return out[0] if len(out) == 1 else ("|", tuple(out))


def _neg(f: Formula) -> Formula:
    if f is True:
        return False
    if f is False:
        return True
    if isinstance(f, int):
        return f ^ 1
    op, items = f
    negated = [_neg(x) for x in items]
    return _or(negated) if op == "&" else _and(negated)


def to_dnf(f: Formula) -> Dnf:
    """Convert a ground formula to a DNF without contradictory or duplicate disjuncts."""
    if f is True:
        return ((0, 0),)
    if f is False:
        return ()
    if isinstance(f, int):
        bit = 1 << (f >> 1)
        return ((0, bit),) if f & 1 else ((bit, 0),)
    op, items = f
    if op == "|":
        seen: dict[tuple[int, int], None] = {}
        for item in items:
            for d in to_dnf(item):
                seen[d] = None
        return _minimise(list(seen))
    pos = neg = 0
    rest: list[Formula] = []
    for item in items:  # merge plain literals first, so conjunctions stay cheap
        if isinstance(item, int) and not isinstance(item, bool):
            if item & 1:
                neg |= 1 << (item >> 1)
            else:
                pos |= 1 << (item >> 1)
        else:
            rest.append(item)
    if pos & neg:
        return ()
    acc = [(pos, neg)]
    for item in rest:
        acc = [(p | q, n | m) for p, n in acc for q, m in to_dnf(item) if not ((p | q) & (n | m))]
        if not acc:
            return ()
        if len(acc) > MAX_DISJUNCTS:
            raise UPUnsupportedProblemTypeError(
                f"a ground condition has more than {MAX_DISJUNCTS} disjuncts"
            )
    return _minimise(list(dict.fromkeys(acc)))


def _minimise(ds: list[tuple[int, int]]) -> Dnf:
    """Drop disjuncts subsumed by a weaker one (quadratic, but DNFs here are small)."""
    if len(ds) <= 1 or len(ds) > 256:
        return tuple(ds)
    ds.sort(key=lambda d: (d[0] | d[1]).bit_count())
    keep: list[tuple[int, int]] = []
    for p, n in ds:
        if not any(q & ~p == 0 and m & ~n == 0 for q, m in keep):
            keep.append((p, n))
    return tuple(keep)


# ---------------------------------------------------------------------------------------------
# Schemas: actions, methods and the initial network, compiled once


@dataclass
class _Conj:
    """A static conjunct of a schema's precondition with the parameter slots it reads."""

    deps: frozenset[int]
    check: Eval


@dataclass
class _Schema:
    params: list[Parameter]
    n_slots: int
    domains: list[tuple[int, ...]]
    domsets: list[frozenset[int]]
    static: list[_Conj]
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
class _ActionSchema(_Schema):
    effects: list[tuple[bool, str, ArgsEval, Eval]] = field(default_factory=list)
    cost: Eval | None = None


@dataclass
class _MethodSchema(_Schema):
    method: Method | None = None
    task_slots: list[int] = field(default_factory=list)
    # (is_action, action or task, arguments, identifier)
    subtasks: list[tuple[bool, Any, ArgsEval, str]] = field(default_factory=list)


class _Scope:
    """Maps parameter and quantified-variable names to binding slots."""

    def __init__(self, names: dict[str, int], counter: list[int]) -> None:
        self.names = names
        self.counter = counter

    def extend(self, var_names: list[str]) -> tuple[_Scope, list[int]]:
        names = dict(self.names)
        slots = []
        for n in var_names:
            names[n] = self.counter[0]
            slots.append(self.counter[0])
            self.counter[0] += 1
        return _Scope(names, self.counter), slots


def _param_names(node: FNode, out: set[str]) -> set[str]:
    if node.is_parameter_exp():
        out.add(node.parameter().name)
    for a in node.args:
        _param_names(a, out)
    return out


def _conjuncts(nodes: list[FNode]) -> list[FNode]:
    out: list[FNode] = []
    stack = list(reversed(nodes))
    while stack:
        n = stack.pop()
        if n.is_and():
            stack.extend(reversed(n.args))
        elif not n.is_true():
            out.append(n)
    return out


class Grounder:
    """Top-down grounding of one problem; use :func:`ground`."""

    def __init__(self, problem: HierarchicalProblem, deadline: float | None = None) -> None:
        self.pb = problem
        self.deadline = deadline
        self.em = problem.environment.expression_manager
        self.fve = problem.environment.free_vars_extractor
        self.objects: list[Object] = list(problem.all_objects)
        self.oid: dict[Object, int] = {o: i for i, o in enumerate(self.objects)}
        self._domains: dict[Type, tuple[int, ...]] = {}
        self.static: set[Fluent] = set(problem.get_static_fluents())
        self.values: dict[str, dict[tuple[int, ...], Any]] = {}
        self.defaults: dict[str, Any] = {}
        self.fluents: dict[str, Fluent] = {f.name: f for f in problem.fluents}
        self._dynamic_cache: dict[FNode, bool] = {}
        self.fact_index: dict[tuple[Any, ...], int] = {}
        self.fact_keys: list[tuple[Any, ...]] = []
        self.init = 0
        self._groups: dict[tuple[str, tuple[int, ...]], int] = {}
        self._atom_index: dict[tuple[str, tuple[int, ...], int], dict[tuple[int, ...], Any]] = {}
        # keyed by name: UP's Action/Method hashes walk their whole definition
        self._action_schemas: dict[str, _ActionSchema] = {}
        self._method_schemas: dict[str, _MethodSchema] = {}
        self._methods_of: dict[str, list[Method]] = {}
        for m in problem.methods:
            self._methods_of.setdefault(m.achieved_task.task.name, []).append(m)
        self.actions: list[GroundAction] = []
        self._action_ids: dict[tuple[str, tuple[int, ...]], int | None] = {}
        self.methods: list[GroundMethod] = []
        self.tasks: list[GroundTask] = []
        self._task_ids: dict[tuple[str, tuple[int, ...]], int] = {}
        self._metric = self._read_metric()
        self._read_initial_state()

    # -- problem data ---------------------------------------------------------------------

    def _read_metric(self) -> MinimizeActionCosts | MinimizeSequentialPlanLength | None:
        metrics = self.pb.quality_metrics
        if not metrics:
            return None
        if len(metrics) > 1:
            raise UPUnsupportedProblemTypeError("tamp-htn handles one quality metric at most")
        m = metrics[0]
        if not isinstance(m, MinimizeActionCosts | MinimizeSequentialPlanLength):
            raise UPUnsupportedProblemTypeError(f"tamp-htn cannot optimise {m}")
        return m

    def _value(self, node: FNode) -> Any:
        if node.is_object_exp():
            return self.oid[node.object()]
        if node.is_bool_constant():
            return node.bool_constant_value()
        if node.is_int_constant():
            return node.int_constant_value()
        if node.is_real_constant():
            return Fraction(node.real_constant_value())
        raise UPUnsupportedProblemTypeError(f"unsupported initial value {node}")

    def _read_initial_state(self) -> None:
        for f in self.pb.fluents:
            if f.type.is_int_type() or f.type.is_real_type():
                if f not in self.static:
                    raise UPUnsupportedProblemTypeError(
                        f"numeric fluent {f.name} is changed by an effect"
                    )
            elif not (f.type.is_bool_type() or f.type.is_user_type()):
                raise UPUnsupportedProblemTypeError(f"unsupported fluent type {f.type}")
            if not all(p.type.is_user_type() for p in f.signature):
                raise UPUnsupportedProblemTypeError(f"fluent {f.name} has non-object arguments")
            self.values[f.name] = {}
        for f, v in self.pb.fluents_defaults.items():
            self.defaults[f.name] = self._value(v)
        for fe, v in self.pb.explicit_initial_values.items():
            args = tuple(self.oid[a.object()] for a in fe.args)
            self.values[fe.fluent().name][args] = self._value(v)

    def domain(self, t: Type) -> tuple[int, ...]:
        d = self._domains.get(t)
        if d is None:
            if not t.is_user_type():
                raise UPUnsupportedProblemTypeError(f"parameters of type {t} are not supported")
            d = tuple(self.oid[o] for o in self.pb.objects(t))
            self._domains[t] = d
        return d

    def is_dynamic(self, node: FNode) -> bool:
        r = self._dynamic_cache.get(node)
        if r is None:
            r = any(fe.fluent() not in self.static for fe in self.fve.get(node))
            self._dynamic_cache[node] = r
        return r

    # -- facts ----------------------------------------------------------------------------

    def fact(self, key: tuple[Any, ...]) -> int:
        """Index of a dynamic fact, allocated on first use (object fluents by whole group)."""
        i = self.fact_index.get(key)
        if i is not None:
            return i
        name, args = key[0], key[1]
        if len(key) == 2:
            return self._new_fact(key, self.values[name].get(args, self.defaults.get(name)) is True)
        self.group(name, args)
        return self.fact_index[key]

    def _new_fact(self, key: tuple[Any, ...], initially: bool) -> int:
        i = len(self.fact_keys)
        self.fact_index[key] = i
        self.fact_keys.append(key)
        if initially:
            self.init |= 1 << i
        return i

    def group(self, name: str, args: tuple[int, ...]) -> int:
        """Mask of all value facts of the object-fluent instance ``name(args)``."""
        g = self._groups.get((name, args))
        if g is None:
            current = self.values[name].get(args, self.defaults.get(name))
            g = 0
            for v in self.domain(self.fluents[name].type):
                g |= 1 << self._new_fact((name, args, v), v == current)
            self._groups[(name, args)] = g
        return g

    # -- expression compilation ------------------------------------------------------------

    def static_eval(self, node: FNode, scope: _Scope) -> Eval:
        """Compile a static expression into a closure over a binding."""
        k = node.node_type
        if k == Op.PARAM_EXP or k == Op.VARIABLE_EXP:
            name = node.parameter().name if k == Op.PARAM_EXP else node.variable().name
            i = scope.names[name]
            return lambda b: b[i]
        if k in (Op.OBJECT_EXP, Op.BOOL_CONSTANT, Op.INT_CONSTANT, Op.REAL_CONSTANT):
            c = self._value(node)
            return lambda b: c
        if k == Op.FLUENT_EXP:
            f = node.fluent()
            if f not in self.static:
                raise UPUnsupportedProblemTypeError(f"{node} is not static")
            table, default = self.values[f.name], self.defaults.get(f.name)
            getters = [self.static_eval(a, scope) for a in node.args]
            if all(a.is_parameter_exp() for a in node.args):
                idx = [scope.names[a.parameter().name] for a in node.args]
                if len(idx) == 1:
                    (i0,) = idx
                    return lambda b: table.get((b[i0],), default)
                if len(idx) == 2:
                    i0, i1 = idx
                    return lambda b: table.get((b[i0], b[i1]), default)
            return lambda b: table.get(tuple(g(b) for g in getters), default)
        if k in (Op.EXISTS, Op.FORALL):
            inner, slots = scope.extend([v.name for v in node.variables()])
            doms = [self.domain(v.type) for v in node.variables()]
            body = self.static_eval(node.arg(0), inner)
            want = k == Op.EXISTS

            def quantified(b: Binding) -> bool:
                for vals in product(*doms):
                    for s, v in zip(slots, vals, strict=True):
                        b[s] = v
                    if bool(body(b)) == want:
                        return want
                return not want

            return quantified
        subs = [self.static_eval(a, scope) for a in node.args]
        return _static_operator(k, subs, node)

    def cond(self, node: FNode, scope: _Scope) -> Cond:
        """Compile a condition into a closure returning a ground :data:`Formula`."""
        if not self.is_dynamic(node):
            ev = self.static_eval(node, scope)
            return lambda b: bool(ev(b))
        k = node.node_type
        if k == Op.FLUENT_EXP:
            name, getters = self._fluent_ref(node, scope)
            fact = self.fact
            return lambda b: 2 * fact((name, tuple(g(b) for g in getters)))
        if k in (Op.AND, Op.OR, Op.NOT, Op.IMPLIES, Op.IFF):
            subs = [self.cond(a, scope) for a in node.args]
            if k == Op.AND:
                return lambda b: _and([s(b) for s in subs])
            if k == Op.OR:
                return lambda b: _or([s(b) for s in subs])
            if k == Op.NOT:
                (s0,) = subs
                return lambda b: _neg(s0(b))
            s0, s1 = subs
            if k == Op.IMPLIES:
                return lambda b: _or([_neg(s0(b)), s1(b)])
            return lambda b: _or([_and([s0(b), s1(b)]), _and([_neg(s0(b)), _neg(s1(b))])])
        if k == Op.EQUALS:
            return self._equals(node, scope)
        if k in (Op.EXISTS, Op.FORALL):
            inner, slots = scope.extend([v.name for v in node.variables()])
            doms = [self.domain(v.type) for v in node.variables()]
            body = self.cond(node.arg(0), inner)
            combine = _or if k == Op.EXISTS else _and

            def quantified(b: Binding) -> Formula:
                parts = []
                for vals in product(*doms):
                    for s, v in zip(slots, vals, strict=True):
                        b[s] = v
                    parts.append(body(b))
                return combine(parts)

            return quantified
        raise UPUnsupportedProblemTypeError(f"unsupported condition {node}")

    def _fluent_ref(self, node: FNode, scope: _Scope) -> tuple[str, list[Eval]]:
        if any(self.is_dynamic(a) for a in node.args):
            raise UPUnsupportedProblemTypeError(f"nested dynamic fluent in {node}")
        return node.fluent().name, [self.static_eval(a, scope) for a in node.args]

    def _equals(self, node: FNode, scope: _Scope) -> Cond:
        lhs, rhs = node.args
        if not self.is_dynamic(lhs):
            lhs, rhs = rhs, lhs
        if not lhs.is_fluent_exp():
            raise UPUnsupportedProblemTypeError(f"unsupported equality {node}")
        name, getters = self._fluent_ref(lhs, scope)
        fact = self.fact
        if not self.is_dynamic(rhs):
            value = self.static_eval(rhs, scope)
            return lambda b: 2 * fact((name, tuple(g(b) for g in getters), value(b)))
        if not rhs.is_fluent_exp():
            raise UPUnsupportedProblemTypeError(f"unsupported equality {node}")
        name2, getters2 = self._fluent_ref(rhs, scope)
        dom = self.domain(lhs.fluent().type)

        def both_dynamic(b: Binding) -> Formula:
            a1 = tuple(g(b) for g in getters)
            a2 = tuple(g(b) for g in getters2)
            return _or([_and([2 * fact((name, a1, v)), 2 * fact((name2, a2, v))]) for v in dom])

        return both_dynamic

    # -- schemas ----------------------------------------------------------------------------

    def _schema_parts(
        self, params: list[Parameter], conditions: list[FNode], scope: _Scope
    ) -> dict[str, Any]:
        static: list[_Conj] = []
        dynamic: list[Cond] = []
        lits: list[tuple[bool, str, ArgsEval, Eval | None]] = []
        atoms: list[tuple[str, tuple[tuple[bool, int], ...]]] = []
        eqs: list[tuple[int, Eval, frozenset[int]]] = []
        for c in _conjuncts(conditions):
            if self.is_dynamic(c):
                lit = self._literal(c, scope)
                if lit is not None:
                    lits.append(lit)
                else:
                    dynamic.append(self.cond(c, scope))
                continue
            deps = frozenset(scope.names[n] for n in _param_names(c, set()))
            ev = self.static_eval(c, scope)
            static.append(_Conj(deps, _truthy(ev)))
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
                        odeps = frozenset(scope.names[n] for n in _param_names(other, set()))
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

    def action_schema(self, action: Action) -> _ActionSchema:
        sch = self._action_schemas.get(action.name)
        if sch is not None:
            return sch
        if not isinstance(action, InstantaneousAction):
            raise UPUnsupportedProblemTypeError(f"{action.name} is not an InstantaneousAction")
        params = list(action.parameters)
        scope = _Scope({p.name: i for i, p in enumerate(params)}, [len(params)])
        sch = _ActionSchema(**self._schema_parts(params, list(action.preconditions), scope))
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

    def method_schema(self, method: Method) -> _MethodSchema:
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
    ) -> _MethodSchema:
        order = network.total_order()
        if order is None:
            raise UPUnsupportedProblemTypeError("only totally ordered task networks are supported")
        # non-temporal network constraints are static by construction (UP asserts it)
        static_constraints = network.non_temporal_constraints()
        scope = _Scope({p.name: i for i, p in enumerate(params)}, [len(params)])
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
                for c in _conjuncts(list(target.preconditions)):
                    if not self.is_dynamic(c):
                        conditions.append(c.substitute(sub))
            subtasks.append((is_action, target, self.args_eval(st.parameters, scope), ident))
        sch = _MethodSchema(**self._schema_parts(params, conditions, scope))
        sch.subtasks = subtasks
        sch.n_slots = scope.counter[0]
        return sch

    # -- binding ----------------------------------------------------------------------------

    def _plan(
        self, sch: _Schema, bound: frozenset[int]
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
                    ((2, 0, len(dom)), _const(dom))
                ]
                for eslot, ev, deps in sch.eqs:
                    if eslot == slot and deps <= done:
                        options.append(((0, 0, 1), _single(ev)))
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

    def bindings(self, sch: _Schema, fixed: dict[int, int]) -> Iterator[Binding]:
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

    # -- grounding ---------------------------------------------------------------------------

    def _dnf(self, sch: _Schema, b: Binding) -> Dnf:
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
        rest = to_dnf(_and([c(b) for c in sch.dynamic]))
        return _minimise([(p | pos, n | neg) for p, n in rest if not ((p | pos) & (n | neg))])

    def _literal(self, c: FNode, scope: _Scope) -> tuple[bool, str, ArgsEval, Eval | None] | None:
        """``(positive, fluent, args, value)`` when ``c`` is a plain (negated) literal."""
        positive = True
        if c.is_not():
            positive, c = False, c.arg(0)
        value: Eval | None = None
        if c.is_equals():
            lhs, rhs = c.args
            if not self.is_dynamic(lhs):
                lhs, rhs = rhs, lhs
            if self.is_dynamic(rhs) or not (rhs.is_parameter_exp() or rhs.is_object_exp()):
                return None
            value = self.static_eval(rhs, scope)
            c = lhs
        if not c.is_fluent_exp() or not all(
            a.is_parameter_exp() or a.is_object_exp() for a in c.args
        ):
            return None
        return positive, c.fluent().name, self.args_eval(c.args, scope), value

    def args_eval(self, nodes: list[FNode], scope: _Scope) -> ArgsEval:
        """Compile a list of static arguments into one closure returning their tuple."""
        if all(a.is_parameter_exp() for a in nodes):
            idx = [scope.names[a.parameter().name] for a in nodes]
            if not idx:
                return lambda b: ()
            if len(idx) == 1:
                (i0,) = idx
                return lambda b: (b[i0],)
            return itemgetter(*idx)
        getters = [self.static_eval(a, scope) for a in nodes]
        return lambda b: tuple(g(b) for g in getters)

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
        self.actions.append(GroundAction(action, args, pre, add, delete & ~add, cost))
        return len(self.actions) - 1

    def task_id(self, task: Task, args: tuple[int, ...]) -> int:
        key = (task.name, args)
        tid = self._task_ids.get(key)
        if tid is None:
            tid = len(self.tasks)
            self._task_ids[key] = tid
            self.tasks.append(GroundTask(task, args))
        return tid

    def _expand(self, tid: int, sch: _MethodSchema, fixed: dict[int, int]) -> None:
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
        goal_scope = _Scope({}, [0])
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


def _const(value: Any) -> Eval:
    return lambda b: value


def _truthy(ev: Eval) -> Eval:
    return lambda b: bool(ev(b))


def _single(ev: Eval) -> Eval:
    return lambda b: (ev(b),)


def _static_operator(k: Op, subs: list[Eval], node: FNode) -> Eval:
    if k == Op.AND:
        return lambda b: all(s(b) for s in subs)
    if k == Op.OR:
        return lambda b: any(s(b) for s in subs)
    if k == Op.NOT:
        (s0,) = subs
        return lambda b: not s0(b)
    if k == Op.PLUS:
        return lambda b: sum(s(b) for s in subs)
    if len(subs) == 2:
        s0, s1 = subs
        binary: dict[Op, Eval] = {
            Op.IMPLIES: lambda b: (not s0(b)) or bool(s1(b)),
            Op.IFF: lambda b: bool(s0(b)) == bool(s1(b)),
            Op.EQUALS: lambda b: s0(b) == s1(b),
            Op.LE: lambda b: s0(b) <= s1(b),
            Op.LT: lambda b: s0(b) < s1(b),
            Op.MINUS: lambda b: s0(b) - s1(b),
            Op.TIMES: lambda b: s0(b) * s1(b),
            Op.DIV: lambda b: Fraction(s0(b)) / s1(b),
        }
        if k in binary:
            return binary[k]
    if k == Op.TIMES:

        def times(b: Binding) -> Any:
            r = 1
            for s in subs:
                r *= s(b)
            return r

        return times
    raise UPUnsupportedProblemTypeError(f"unsupported expression {node}")


def ground(problem: HierarchicalProblem, deadline: float | None = None) -> GroundProblem:
    """Ground ``problem``.

    :raises UPUnsupportedProblemTypeError: on a construct the planner cannot handle.
    :raises GroundingTimeoutError: when ``time.perf_counter()`` passes ``deadline``.
    """
    return Grounder(problem, deadline).run()
