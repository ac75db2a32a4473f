"""The native cost-optimal HTN engine ``tamp-htn`` (tamp.planners.htn_engine).

Plans are checked independently of the engine: by replaying the decomposition with UP's
sequential simulator (every method matches its task, its preconditions hold when it starts,
the actions apply in order and the goals hold at the end), and by ``aries-val`` where
Aries agrees with UP's semantics (it rejects an action that deletes and adds the same fact,
which UP and PDDL accept, add after delete).
"""

from __future__ import annotations

import importlib.util
import os
import sys
import time
from collections.abc import Iterator
from fractions import Fraction
from typing import Any

import pytest
import unified_planning as up
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.engines.sequential_simulator import UPSequentialSimulator
from unified_planning.environment import Environment, get_environment
from unified_planning.exceptions import UPUnsupportedProblemTypeError
from unified_planning.io import PDDLReader
from unified_planning.model import Fluent, InstantaneousAction, Object, Problem
from unified_planning.model.htn import HierarchicalProblem, Method
from unified_planning.model.metrics import MinimizeActionCosts, MinimizeSequentialPlanLength
from unified_planning.model.walkers import StateEvaluator
from unified_planning.plans import ActionInstance
from unified_planning.shortcuts import (
    LE,
    And,
    AnytimePlanner,
    BoolType,
    Equals,
    Exists,
    Forall,
    Implies,
    Int,
    IntType,
    Not,
    OneshotPlanner,
    Or,
    PlanValidator,
    RealType,
    UserType,
    Variable,
)
from unified_planning.test.examples.hierarchical import get_example_problems

from tamp.planners.htn_engine import register
from tamp.planners.htn_engine.engine import TampHTN
from tamp.planners.htn_engine.grounding import ground
from tamp.planners.htn_engine.search import BranchAndBound, prepare

HDDL = os.path.join(os.path.dirname(up.__file__), "test", "hddl")
# engines forced by name warn when their declared kind does not cover a problem
pytestmark = pytest.mark.filterwarnings("ignore:We cannot establish whether")


@pytest.fixture(scope="module", autouse=True)
def _engines() -> Iterator[None]:
    env = get_environment()
    env.credits_stream = None
    register()
    if "aries-opt" not in env.factory.engines:
        env.factory.add_engine("aries-opt", "up_aries", "AriesOpt")
    yield


# -- independent plan check ------------------------------------------------------------------


def _flat_copy(pb: HierarchicalProblem) -> Problem:
    p = Problem(f"{pb.name}_flat", pb.environment)
    for f in pb.fluents:
        p.add_fluent(f, default_initial_value=pb.fluents_defaults.get(f))
    p.add_objects(pb.all_objects)
    p.add_actions(pb.actions)
    for k, v in pb.explicit_initial_values.items():
        p.set_initial_value(k, v)
    for g in pb.goals:
        p.add_goal(g)
    return p


def replay(pb: HierarchicalProblem, plan: Any) -> str | None:
    """None if ``plan`` is a valid decomposition of ``pb``, else why not."""
    flat = _flat_copy(pb)
    sim = UPSequentialSimulator(flat, error_on_failed_checks=False)
    se = StateEvaluator(flat)
    state = sim.get_initial_state()
    flat_actions = iter(plan.action_plan.actions)

    def holds(cond: Any, binding: dict[Any, Any]) -> bool:
        return bool(se.evaluate(cond.substitute(binding), state).is_true())

    def visit(target: Any, args: tuple[Any, ...], inst: Any) -> str | None:
        nonlocal state
        if isinstance(inst, ActionInstance):
            if inst.action != target or tuple(inst.actual_parameters) != args:
                return f"{inst} does not match {target.name}{args}"
            if next(flat_actions, None) is not inst:
                return f"{inst} out of order in the flat plan"
            new = sim.apply(state, inst)
            if new is None:
                return f"{inst} is not applicable"
            state = new
            return None
        m = inst.method
        if m.achieved_task.task != target:
            return f"{m.name} does not achieve {target.name}"
        binding = dict(zip(m.parameters, inst.parameters, strict=True))
        if tuple(binding[p] for p in m.achieved_task.parameters) != args:
            return f"{m.name}{inst.parameters} does not match {target.name}{args}"
        for c in list(m.preconditions) + list(m.non_temporal_constraints()):
            if not holds(c, binding):
                return f"precondition {c} of {m.name}{inst.parameters} fails"
        return network(m, binding, inst.decomposition)

    def task_args(inst: Any) -> list[Any]:
        if isinstance(inst, ActionInstance):
            return list(inst.actual_parameters)
        binding = dict(zip(inst.method.parameters, inst.parameters, strict=True))
        return [binding[p] for p in inst.method.achieved_task.parameters]

    def network(tn: Any, binding: dict[Any, Any], dec: Any) -> str | None:
        order = tn.total_order()
        if order is None or set(order) != set(dec.subtasks):
            return f"decomposition keys {sorted(dec.subtasks)} are not {order}"
        for ident in order:
            st = tn.get_subtask(ident)
            inst = dec.subtasks[ident]
            for i, a in enumerate(st.parameters):  # initial-network variables
                if a.is_parameter_exp() and a.parameter() not in binding:
                    binding[a.parameter()] = task_args(inst)[i]
            args = tuple(se.evaluate(a.substitute(binding), state) for a in st.parameters)
            err = visit(st.task, args, inst)
            if err:
                return err
        return None

    binding: dict[Any, Any] = {}
    err = network(pb.task_network, binding, plan.decomposition)
    if err:
        return err
    for c in pb.task_network.non_temporal_constraints():
        if not holds(c, binding):
            return f"network constraint {c} fails"
    if next(flat_actions, None) is not None:
        return "the flat plan has extra actions"
    for g in pb.goals:
        if not holds(g, {}):
            return f"goal {g} fails"
    return None


def plan_cost(pb: HierarchicalProblem, plan: Any) -> Fraction:
    (metric,) = pb.quality_metrics
    total = Fraction(0)
    env = pb.environment
    for ai in plan.action_plan.actions:
        cost = metric.get_action_cost(ai.action)
        binding = dict(zip(ai.action.parameters, ai.actual_parameters, strict=True))
        value = env.simplifier.simplify(cost.substitute(binding))
        if value.is_fluent_exp():  # a static fluent
            value = pb.initial_value(value)
        total += Fraction(value.constant_value())
    return total


def aries_valid(pb: HierarchicalProblem, plan: Any) -> bool:
    with PlanValidator(name="aries-val") as v:
        return bool(v.validate(pb, plan).status.name == "VALID")


def solve(pb: HierarchicalProblem, timeout: float | None = None, **params: Any) -> Any:
    with OneshotPlanner(name="tamp-htn", params=params) as planner:
        return planner.solve(pb, timeout=timeout)


# -- problems ----------------------------------------------------------------------------------


def goto_problem(metric: bool = True) -> HierarchicalProblem:
    """goto(A, B): fly (cost 10) or drive three legs (cost 1 each)."""
    loc = UserType("loc")
    at = Fluent("at", BoolType(), l=loc)
    road = Fluent("road", BoolType(), a=loc, b=loc)
    drive = InstantaneousAction("drive", f=loc, t=loc)
    drive.add_precondition(at(drive.f))
    drive.add_precondition(road(drive.f, drive.t))
    drive.add_effect(at(drive.f), False)
    drive.add_effect(at(drive.t), True)
    fly = InstantaneousAction("fly", f=loc, t=loc)
    fly.add_precondition(at(fly.f))
    fly.add_effect(at(fly.f), False)
    fly.add_effect(at(fly.t), True)
    p = HierarchicalProblem("deliver")
    p.add_fluent(at, default_initial_value=False)
    p.add_fluent(road, default_initial_value=False)
    p.add_actions([drive, fly])
    a, m1, m2, b = (Object(n, loc) for n in ("A", "M1", "M2", "B"))
    p.add_objects([a, m1, m2, b])
    goto = p.add_task("goto", src=loc, dst=loc)
    m = Method("m-fly", src=loc, dst=loc)
    m.set_task(goto)
    m.add_subtask(fly, m.src, m.dst)
    p.add_method(m)
    m = Method("m-drive", src=loc, a=loc, b=loc, dst=loc)
    m.set_task(goto)
    legs = [m.add_subtask(drive, x, y) for x, y in ((m.src, m.a), (m.a, m.b), (m.b, m.dst))]
    m.set_ordered(*legs)
    p.add_method(m)
    p.task_network.add_subtask(goto, a, b)
    for x, y in ((a, m1), (m1, m2), (m2, b)):
        p.set_initial_value(road(x, y), True)
    p.set_initial_value(at(a), True)
    if metric:
        p.add_quality_metric(MinimizeActionCosts({drive: Int(1), fly: Int(10)}))
    return p


def misleading_problem() -> HierarchicalProblem:
    """The bound-first method leads to a cost-101 plan, the other to the optimum, 6.

    t -> m-a: [a1, u] (a1 costs 1 but destroys p) | m-b: [b (cost 5), u];
    u -> u-cheap (cost 1, needs p) | u-dear (cost 100).
    """
    p = HierarchicalProblem("misleading")
    flag = p.add_fluent("p", default_initial_value=True)
    acts = {}
    for name, cost, kills in (("a1", 1, True), ("b", 5, False), ("c", 1, False), ("d", 100, False)):
        act = InstantaneousAction(name)
        if kills:
            act.add_effect(flag, False)
        if name == "c":
            act.add_precondition(flag)
        p.add_action(act)
        acts[name] = (act, cost)
    t, u = p.add_task("t"), p.add_task("u")
    for name, task, subs in (
        ("m-a", t, [acts["a1"][0], u]),
        ("m-b", t, [acts["b"][0], u]),
        ("u-cheap", u, [acts["c"][0]]),
        ("u-dear", u, [acts["d"][0]]),
    ):
        m = Method(name)
        m.set_task(task)
        m.set_ordered(*[m.add_subtask(s) for s in subs])
        p.add_method(m)
    p.task_network.add_subtask(t)
    p.add_quality_metric(MinimizeActionCosts({a: Int(c) for a, c in acts.values()}))
    return p


def htn_go(costs: bool = True, impossible_goal: bool = False) -> HierarchicalProblem:
    """UP's recursive htn-go example (object fluent, network variable), with move cost 1."""
    pb = get_example_problems()["htn-go"].problem.clone()
    if impossible_goal:  # the network ends in l1 or l2
        pb.add_goal(Equals(pb.fluent("loc")(), pb.object("l3")))
    if costs:
        pb.add_quality_metric(MinimizeActionCosts({pb.action("move"): Int(1)}))
    return pb


def choices_problem(n: int) -> HierarchicalProblem:
    """n binary choices, then a check no choice sequence passes: 2^n dead ends, no metric."""
    p = HierarchicalProblem("choices")
    root = p.add_task("root")
    m = Method("m-root")
    m.set_task(root)
    subs = []
    for i in range(n):
        task = p.add_task(f"c{i}")
        for side in ("a", "b"):
            f = p.add_fluent(f"{side}{i}", default_initial_value=False)
            act = InstantaneousAction(f"set_{side}{i}")
            act.add_effect(f, True)
            p.add_action(act)
            cm = Method(f"c{i}-{side}")
            cm.set_task(task)
            cm.add_subtask(act)
            p.add_method(cm)
        subs.append(m.add_subtask(task))
    check = InstantaneousAction("check")
    for i in range(n):
        check.add_precondition(p.fluent(f"a{i}")())
    check.add_precondition(p.fluent("b0")())
    p.add_action(check)
    subs.append(m.add_subtask(check))
    m.set_ordered(*subs)
    p.add_method(m)
    p.task_network.add_subtask(root)
    return p


def boxes_problem() -> HierarchicalProblem:
    """Carry boxes from r1 to r2 (recursive); a heavy box needs ``strong`` or ``helper``.

    Quantifiers, a real disjunction (two ways to carry a heavy box) and static numeric
    fluents in preconditions: b4 is too heavy for the capacity and must stay where it is.
    The optimum calls the helper (3) rather than training (5) and carries b1..b3 (1 each).
    """
    box, room = UserType("box"), UserType("room")
    p = HierarchicalProblem("boxes")
    inside = p.add_fluent("inside", BoolType(), default_initial_value=False, b=box, r=room)
    heavy = p.add_fluent("heavy", BoolType(), default_initial_value=False, b=box)
    weight = p.add_fluent("weight", IntType(), default_initial_value=1, b=box)
    capacity = p.add_fluent("capacity", IntType(), default_initial_value=10)
    strong = p.add_fluent("strong", default_initial_value=False)
    helper = p.add_fluent("helper", default_initial_value=False)
    boxes = [Object(f"b{i}", box) for i in range(1, 6)]
    r1, r2 = Object("r1", room), Object("r2", room)
    p.add_objects([*boxes, r1, r2])
    for b in boxes[:4]:
        p.set_initial_value(inside(b, r1), True)
    p.set_initial_value(inside(boxes[4], r2), True)
    p.set_initial_value(weight(boxes[3]), 20)
    for b in (boxes[1], boxes[2]):
        p.set_initial_value(heavy(b), True)
    p.set_initial_value(weight(boxes[1]), 9)

    carry = InstantaneousAction("carry", b=box, src=room, dst=room)
    carry.add_precondition(inside(carry.b, carry.src))
    carry.add_precondition(Or(strong, helper, Not(heavy(carry.b))))
    carry.add_precondition(LE(weight(carry.b), capacity))
    carry.add_effect(inside(carry.b, carry.src), False)
    carry.add_effect(inside(carry.b, carry.dst), True)
    train, call = InstantaneousAction("train"), InstantaneousAction("call")
    train.add_effect(strong, True)
    call.add_effect(helper, True)
    p.add_actions([carry, train, call])

    move_all, ensure = p.add_task("move_all"), p.add_task("ensure", b=box)
    x = Variable("x", box)
    done = Method("done")
    done.set_task(move_all)
    done.add_precondition(Not(Exists(And(inside(x, r1), LE(weight(x), capacity)), x)))
    p.add_method(done)
    step = Method("step", b=box)
    step.set_task(move_all)
    step.add_precondition(inside(step.b, r1))
    subs = [step.add_subtask(ensure, step.b), step.add_subtask(carry, step.b, r1, r2)]
    subs.append(step.add_subtask(move_all))
    step.set_ordered(*subs)
    p.add_method(step)
    for name, cond, act in (
        ("light", lambda b: Not(heavy(b)), None),
        ("ready", lambda b: Or(strong, helper), None),
        ("by-training", heavy, train),
        ("by-calling", heavy, call),
    ):
        m = Method(f"ensure-{name}", b=box)
        m.set_task(ensure)
        m.add_precondition(cond(m.b))
        if act is not None:
            m.add_subtask(act)
        p.add_method(m)
    p.task_network.add_subtask(move_all)
    p.add_goal(Forall(Implies(LE(weight(x), capacity), inside(x, r2)), x))
    p.add_quality_metric(MinimizeActionCosts({carry: Int(1), train: Int(5), call: Int(3)}))
    return p


def hddl(name: str) -> HierarchicalProblem:
    d = os.path.join(HDDL, f"2020-to-{name}")
    pb = PDDLReader().parse_problem(f"{d}/domain.hddl", f"{d}/instance.1.pb.hddl")
    assert isinstance(pb, HierarchicalProblem)
    return pb


def up_hierarchical_cases() -> dict[str, Any]:
    """The hierarchical cases of up_test_cases (its packages import a top-level ``utils``)."""
    spec = importlib.util.find_spec("up_test_cases")
    assert spec is not None and spec.submodule_search_locations is not None
    root = next(iter(spec.submodule_search_locations))
    if root not in sys.path:
        sys.path.append(root)
    from up_test_cases.builtin.hierarchical import get_test_cases

    cases = dict(get_test_cases())
    cases.update(get_example_problems())  # htn-go, htn-go-temporal
    return {k: v for k, v in cases.items() if "HIERARCHICAL" in v.problem.kind.features}


# -- registration and kind -----------------------------------------------------------------------


def test_register_is_idempotent() -> None:
    env = Environment()
    register(env)
    register(env)
    assert env.factory.engines.count("tamp-htn") == 1
    assert "tamp-htn" in get_environment().factory.engines


def test_declared_guarantees() -> None:
    from unified_planning.engines import OptimalityGuarantee
    from unified_planning.engines.mixins.anytime_planner import AnytimeGuarantee

    assert TampHTN.satisfies(OptimalityGuarantee.SOLVED_OPTIMALLY)
    assert TampHTN.ensures(AnytimeGuarantee.INCREASING_QUALITY)
    kind = TampHTN.supported_kind()
    assert kind.has_task_order_total() and not kind.has_task_order_partial()
    assert not kind.has_conditional_effects() and not kind.has_increase_effects()
    assert TampHTN.get_credits() is None


def test_unsupported_problems_are_refused() -> None:
    pb = goto_problem()
    cond = InstantaneousAction("cond", l=pb.user_type("loc"))
    cond.add_effect(pb.fluent("at")(cond.l), True, condition=pb.fluent("road")(cond.l, cond.l))
    pb.add_action(cond)
    assert not TampHTN.supports(pb.kind)
    with pytest.raises(UPUnsupportedProblemTypeError):
        solve(pb)

    po = goto_problem()
    po.task_network.add_subtask(po.get_task("goto"), po.object("A"), po.object("B"))  # unordered
    assert not TampHTN.supports(po.kind)
    with pytest.raises(UPUnsupportedProblemTypeError):
        solve(po)


# -- solving ---------------------------------------------------------------------------------------


def test_costed_goto_is_solved_optimally() -> None:
    pb = goto_problem()
    r = solve(pb)
    assert r.status == Status.SOLVED_OPTIMALLY
    assert [a.action.name for a in r.plan.action_plan.actions] == ["drive"] * 3
    assert r.metrics["cost"] == "3"
    assert {"engine_internal_time", "grounding_time", "nodes_expanded"} <= set(r.metrics)
    assert replay(pb, r.plan) is None
    assert aries_valid(pb, r.plan)


def test_plan_length_metric() -> None:
    pb = goto_problem(metric=False)
    pb.add_quality_metric(MinimizeSequentialPlanLength())
    r = solve(pb)
    assert r.status == Status.SOLVED_OPTIMALLY
    assert [a.action.name for a in r.plan.action_plan.actions] == ["fly"]


def test_without_metric_any_plan_is_satisficing() -> None:
    pb = goto_problem(metric=False)
    r = solve(pb)
    assert r.status == Status.SOLVED_SATISFICING
    assert replay(pb, r.plan) is None


def test_anytime_yields_improving_plans_ending_optimal() -> None:
    pb = misleading_problem()
    with AnytimePlanner(name="tamp-htn") as planner:
        results = list(planner.get_solutions(pb, timeout=10))
    costs = [Fraction(r.metrics["cost"]) for r in results[:-1]]
    assert all(r.status == Status.INTERMEDIATE for r in results[:-1])
    assert costs == sorted(costs, reverse=True) and len(set(costs)) == len(costs) >= 2
    assert costs[0] == 101
    assert results[-1].status == Status.SOLVED_OPTIMALLY
    assert plan_cost(pb, results[-1].plan) == 6
    assert replay(pb, results[-1].plan) is None


def test_recursive_htn_terminates_with_the_optimum() -> None:
    pb = htn_go()
    r = solve(pb, timeout=20)
    assert r.status == Status.SOLVED_OPTIMALLY
    # l1 -> l4 is three moves, then back to l2 (the nearer allowed final location): two
    assert plan_cost(pb, r.plan) == 5
    assert replay(pb, r.plan) is None
    assert aries_valid(pb, r.plan)


def test_recursive_htn_without_plan_is_proven_unsolvable() -> None:
    r = solve(htn_go(impossible_goal=True), timeout=20)
    assert r.status == Status.UNSOLVABLE_PROVEN
    assert r.plan is None


def test_depth_limit_makes_the_search_incomplete() -> None:
    r = solve(htn_go(), depth_limit=3)
    assert r.status in (Status.UNSOLVABLE_INCOMPLETELY, Status.SOLVED_SATISFICING)
    assert r.metrics["complete"] == "False"


def test_timeout_is_honoured() -> None:
    pb = choices_problem(24)
    start = time.perf_counter()
    r = solve(pb, timeout=1.0)
    assert time.perf_counter() - start < 2.0
    assert r.status == Status.TIMEOUT and r.plan is None


def test_real_costs_from_static_fluents() -> None:
    """Costs as a static real fluent of the action's parameters, evaluated when grounding."""
    pb = goto_problem(metric=False)
    fare = Fluent("fare", RealType(), f=pb.user_type("loc"))
    pb.add_fluent(fare, default_initial_value=Fraction(1, 3))
    pb.set_initial_value(fare(pb.object("M1")), Fraction(7, 2))
    drive, fly = pb.action("drive"), pb.action("fly")
    pb.add_quality_metric(MinimizeActionCosts({drive: fare(drive.f), fly: Int(4)}))
    r = solve(pb)
    assert r.status == Status.SOLVED_OPTIMALLY
    assert [a.action.name for a in r.plan.action_plan.actions] == ["fly"]  # 1/3+7/2+1/3 > 4
    assert Fraction(r.metrics["cost"]) == 4 == plan_cost(pb, r.plan)


def test_quantifiers_disjunctions_and_static_numbers() -> None:
    pb = boxes_problem()
    kind = pb.kind
    for feature in ("DISJUNCTIVE_CONDITIONS", "EXISTENTIAL_CONDITIONS", "INT_FLUENTS"):
        assert feature in kind.features
    assert TampHTN.supports(kind)
    r = solve(pb, timeout=20)
    assert r.status == Status.SOLVED_OPTIMALLY
    assert plan_cost(pb, r.plan) == 6
    assert sorted(a.action.name for a in r.plan.action_plan.actions) == ["call"] + ["carry"] * 3
    assert replay(pb, r.plan) is None


def test_a_numeric_fluent_changed_by_an_effect_is_refused() -> None:
    pb = boxes_problem()
    lighten = InstantaneousAction("lighten", b=pb.user_type("box"))
    lighten.add_effect(pb.fluent("weight")(lighten.b), 1)  # not flagged by the problem kind
    pb.add_action(lighten)
    with pytest.raises(UPUnsupportedProblemTypeError, match="numeric fluent weight"):
        solve(pb)


@pytest.mark.parametrize("name", ["Transport", "Rover-GTOHP", "Depots", "Minecraft-Regular"])
def test_ipc_hddl_problems_get_valid_plans(name: str) -> None:
    pb = hddl(name)
    assert TampHTN.supports(pb.kind)
    r = solve(pb, timeout=20)
    assert r.status == Status.SOLVED_SATISFICING  # no metric
    assert replay(pb, r.plan) is None


@pytest.mark.parametrize("name", ["Depots", "Entertainment", "Rover-GTOHP", "Woodworking"])
def test_context_bound_keeps_the_optimum(name: str) -> None:
    """The state-aware bound prunes more but must find the same optimum as the static one."""
    pb = hddl(name)
    pb.add_quality_metric(
        MinimizeActionCosts({a: Int(1 + i % 3) for i, a in enumerate(pb.actions)})
    )
    tables = prepare(ground(pb))
    assert not tables.recursive
    optima = []
    for context in (False, True):
        search = BranchAndBound(tables, deadline=time.perf_counter() + 20, context=context)
        plans = list(search.solutions())
        assert search.stats.complete
        optima.append(plans[-1].cost)
    assert optima[0] == optima[1]


# -- UP's own hierarchical test cases ------------------------------------------------------------


def test_up_hierarchical_cases() -> None:
    cases = up_hierarchical_cases()
    assert len(cases) >= 9
    refused = []
    for name, case in cases.items():
        pb = case.problem
        if not TampHTN.supports(pb.kind):
            refused.append(name)
            continue
        r = solve(pb, timeout=20)
        if not case.solvable:
            assert r.plan is None, name
            continue
        assert r.status in (Status.SOLVED_OPTIMALLY, Status.SOLVED_SATISFICING), name
        assert replay(pb, r.plan) is None, name
        assert aries_valid(pb, r.plan), name
        for valid in case.valid_plans:
            assert replay(pb, valid) is None, name  # the checker accepts UP's own plans
        if pb.quality_metrics:
            assert r.status == Status.SOLVED_OPTIMALLY, name
            cost = plan_cost(pb, r.plan)
            assert str(cost) == r.metrics["cost"], name
            if case.optimum is not None:
                assert cost == case.optimum, name
            with OneshotPlanner(name="aries-opt") as aries:
                ra = aries.solve(pb, timeout=20)
            if ra.status == Status.SOLVED_OPTIMALLY:
                assert plan_cost(pb, ra.plan) == cost, name
    assert refused == ["htn-go-temporal"]
