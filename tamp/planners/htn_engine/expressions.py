"""The HTN engine's view of a problem's data (objects, static fluents, the initial state),
its dynamic facts as bits, and UP expressions compiled once into closures over a binding
list, so the search never sees an FNode.

A dynamic fact is a boolean fluent instance ``f(o1, o2)`` or an object-fluent value
``f(o1) = o2`` (assigning ``f(o1)`` clears its other values); conditions compile to
closures returning a ground ``Formula`` (formulas.py), static expressions to closures
returning their value.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from itertools import product
from operator import itemgetter
from typing import Any

from unified_planning.exceptions import UPUnsupportedProblemTypeError
from unified_planning.model import Fluent, FNode, Object
from unified_planning.model.htn import HierarchicalProblem
from unified_planning.model.metrics import MinimizeActionCosts, MinimizeSequentialPlanLength
from unified_planning.model.operators import OperatorKind as Op
from unified_planning.model.types import Type

from tamp.planners.htn_engine.formulas import Formula, and_, neg, or_

Binding = list[Any]
Eval = Callable[[Binding], Any]
Cond = Callable[[Binding], Formula]
ArgsEval = Callable[[Binding], tuple[Any, ...]]


class Scope:
    """Maps parameter and quantified-variable names to binding slots."""

    def __init__(self, names: dict[str, int], counter: list[int]) -> None:
        self.names = names
        self.counter = counter

    def extend(self, var_names: list[str]) -> tuple[Scope, list[int]]:
        names = dict(self.names)
        slots = []
        for n in var_names:
            names[n] = self.counter[0]
            slots.append(self.counter[0])
            self.counter[0] += 1
        return Scope(names, self.counter), slots


def param_names(node: FNode, out: set[str]) -> set[str]:
    if node.is_parameter_exp():
        out.add(node.parameter().name)
    for a in node.args:
        param_names(a, out)
    return out


def conjuncts(nodes: list[FNode]) -> list[FNode]:
    out: list[FNode] = []
    stack = list(reversed(nodes))
    while stack:
        n = stack.pop()
        if n.is_and():
            stack.extend(reversed(n.args))
        elif not n.is_true():
            out.append(n)
    return out


class ExpressionCompiler:
    """A problem's data and facts, and its expressions compiled against them."""

    def __init__(self, problem: HierarchicalProblem) -> None:
        self.pb = problem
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

    def static_eval(self, node: FNode, scope: Scope) -> Eval:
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
        return static_operator(k, subs, node)

    def cond(self, node: FNode, scope: Scope) -> Cond:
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
                return lambda b: and_([s(b) for s in subs])
            if k == Op.OR:
                return lambda b: or_([s(b) for s in subs])
            if k == Op.NOT:
                (s0,) = subs
                return lambda b: neg(s0(b))
            s0, s1 = subs
            if k == Op.IMPLIES:
                return lambda b: or_([neg(s0(b)), s1(b)])
            return lambda b: or_([and_([s0(b), s1(b)]), and_([neg(s0(b)), neg(s1(b))])])
        if k == Op.EQUALS:
            return self._equals(node, scope)
        if k in (Op.EXISTS, Op.FORALL):
            inner, slots = scope.extend([v.name for v in node.variables()])
            doms = [self.domain(v.type) for v in node.variables()]
            body = self.cond(node.arg(0), inner)
            combine = or_ if k == Op.EXISTS else and_

            def quantified(b: Binding) -> Formula:
                parts = []
                for vals in product(*doms):
                    for s, v in zip(slots, vals, strict=True):
                        b[s] = v
                    parts.append(body(b))
                return combine(parts)

            return quantified
        raise UPUnsupportedProblemTypeError(f"unsupported condition {node}")

    def _fluent_ref(self, node: FNode, scope: Scope) -> tuple[str, list[Eval]]:
        if any(self.is_dynamic(a) for a in node.args):
            raise UPUnsupportedProblemTypeError(f"nested dynamic fluent in {node}")
        return node.fluent().name, [self.static_eval(a, scope) for a in node.args]

    def _equals(self, node: FNode, scope: Scope) -> Cond:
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
            return or_([and_([2 * fact((name, a1, v)), 2 * fact((name2, a2, v))]) for v in dom])

        return both_dynamic

    def _literal(self, c: FNode, scope: Scope) -> tuple[bool, str, ArgsEval, Eval | None] | None:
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

    def args_eval(self, nodes: list[FNode], scope: Scope) -> ArgsEval:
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


def const(value: Any) -> Eval:
    return lambda b: value


def truthy(ev: Eval) -> Eval:
    return lambda b: bool(ev(b))


def single(ev: Eval) -> Eval:
    return lambda b: (ev(b),)


def static_operator(k: Op, subs: list[Eval], node: FNode) -> Eval:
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
