"""Instance -> Unified Planning classical Problem with action costs.

The determinised belief domain of docs/domain.md section 4, written so that every
UP engine can take it:

- belief levels k and m are ordered level objects (``k0 .. kK``, ``m0 .. mM``) linked
  by static successor facts, and every level-dependent cost is a static numeric
  function of the level, so the exported PDDL carries the costs (``:action-costs``);
- the identity belief is one current *context* per colour block (see contexts.py),
  advanced by *step* objects that carry the blob, the shape and the price;
- no negative preconditions, disjunctions or quantifiers (pyperplan is STRIPS only),
  and every fluent is false by default, so only true facts are written out.

Costs come in four flavours: ``real`` (exact floats as Fractions; the validated,
reported cost), ``integer`` (scaled by ``COST_SCALE`` and rounded, for Fast Downward
and SymK, which take only integer costs), ``constant`` (integer, and compiled into
one constant-cost action per cost level, for Aries: see split.py) and ``none`` (no
metric, for the cost-blind planners).
"""

from __future__ import annotations

from dataclasses import dataclass

from unified_planning.model import (
    Fluent,
    InstantaneousAction,
    Object,
    Parameter,
    Problem,
)
from unified_planning.model.expression import Expression
from unified_planning.model.metrics import MinimizeActionCosts
from unified_planning.shortcuts import BoolType, IntType, RealType, UserType

from tamp.belief import levels
from tamp.domain.instance import Instance
from tamp.encodings.contexts import belief_graph
from tamp.encodings.costs import CostMode, CostWriter
from tamp.encodings.split import split_costs

PICKER_TARGETS = ("neutral", "show")


def cavity(shape: str) -> str:
    return f"cavity_{shape}"


@dataclass(frozen=True)
class Levels:
    """How many table (k) and rotation (m) levels the encoding has, and where it starts."""

    k_max: int
    m_max: int
    k0: int
    m0: int


def level_bounds(inst: Instance) -> Levels:
    p = inst.params
    k0, m0 = inst.init.table_observations, inst.init.rotation_observations
    return Levels(
        k_max=max(levels.k_max(p), k0),
        m_max=max(levels.m_max(p), m0),
        k0=k0,
        m0=m0,
    )


def build_domain(problem: Problem, inst: Instance, mode: CostMode) -> dict[str, Fluent]:
    """Add the types, fluents, objects, actions, initial state and metric of ``inst``.

    Shared by the classical and the HTN encodings, so both use the same primitives.
    Returns the fluents by name (the HTN encoding refers to some of them).
    """
    graph = belief_graph(inst)
    lv = level_bounds(inst)
    p = inst.params
    cost = CostWriter(mode)
    number = IntType() if mode in ("integer", "constant") else RealType()

    robot, pose, blob, shape = (UserType(t) for t in ("robot", "pose", "blob", "shape"))
    klevel, mlevel = UserType("klevel"), UserType("mlevel")
    context, step = UserType("context"), UserType("step")

    def fluent(name: str, **params: object) -> Fluent:
        f = Fluent(name, BoolType(), **params)  # type: ignore[arg-type]
        problem.add_fluent(f, default_initial_value=False)
        return f

    robot_at = fluent("robot_at", r=robot, o=pose)
    move = fluent("move", r=robot, src=pose, dst=pose)
    cavity_of = fluent("cavity_of", o=pose, s=shape)
    k_at, k_next, pick_ok = (
        fluent("k_at", k=klevel),
        fluent("k_next", k=klevel, k2=klevel),
        fluent("pick_ok", k=klevel),
    )
    m_at, m_next, rot_ok = (
        fluent("m_at", m=mlevel),
        fluent("m_next", m=mlevel, m2=mlevel),
        fluent("rot_ok", m=mlevel),
    )
    on_table, holding, inserted = (fluent(n, d=blob) for n in ("on_table", "holding", "inserted"))
    hand_empty = fluent("hand_empty")
    committed, cleared = fluent("committed", d=blob, s=shape), fluent("cleared", d=blob, s=shape)
    ctx = fluent("ctx", c=context)
    step_from, step_to = (
        fluent("step_from", t=step, c=context),
        fluent("step_to", t=step, c=context),
    )
    step_blob, step_shape = (
        fluent("step_blob", t=step, d=blob),
        fluent("step_shape", t=step, s=shape),
    )
    can_insert, can_ask = fluent("can_insert", t=step), fluent("can_ask", t=step)

    costs: dict[str, Fluent] = {}
    if mode != "none":
        for name, typ in (
            ("observe_cost", klevel),
            ("pick_cost", klevel),
            ("show_cost", mlevel),
            ("ask_cost", step),
            ("insert_cost", step),
        ):
            costs[name] = Fluent(name, number, x=typ)
            problem.add_fluent(costs[name], default_initial_value=cost(0.0))

    # Objects.
    def objects(names: list[str], typ: object) -> dict[str, Object]:
        out = {n: Object(n, typ) for n in names}  # type: ignore[arg-type]
        problem.add_objects(out.values())
        return out

    robots = objects(["picker", "catcher"], robot)
    cavity_shapes = [s.id for s in inst.shapes]
    if inst.init.catcher.startswith("cavity:") and inst.init.catcher[7:] not in cavity_shapes:
        cavity_shapes.append(inst.init.catcher[7:])
    picker_poses = ["neutral", "show", "overtable", "oversphere"]
    poses = objects(picker_poses + [cavity(s) for s in cavity_shapes], pose)
    blobs = objects([b.id for b in inst.blobs], blob)
    shapes = objects([s.id for s in inst.shapes], shape)
    ks = objects([f"k{i}" for i in range(lv.k_max + 1)], klevel)
    ms = objects([f"m{i}" for i in range(lv.m_max + 1)], mlevel)
    ctxs = objects([c.name for c in graph.contexts], context)
    steps = objects([t.name for t in graph.steps], step)

    # Static facts and cost tables.
    init = problem.set_initial_value
    for src in picker_poses:
        for dst in PICKER_TARGETS:
            if src != dst:
                init(move(robots["picker"], poses[src], poses[dst]), True)
    catcher_poses = ["neutral"] + [cavity(s) for s in cavity_shapes]
    for src in catcher_poses:
        for dst in catcher_poses:
            if src != dst and (dst == "neutral" or dst[7:] in shapes):
                init(move(robots["catcher"], poses[src], poses[dst]), True)
    for s in shapes:
        init(cavity_of(poses[cavity(s)], shapes[s]), True)
    for i in range(lv.k_max + 1):
        k = ks[f"k{i}"]
        if i < lv.k_max:
            init(k_next(k, ks[f"k{i + 1}"]), True)
        eps = levels.eps_xyz(i, p)
        if eps <= p.eps_max:
            init(pick_ok(k), True)
            if costs:
                init(costs["pick_cost"](k), cost(levels.cost_pick(i, p)))
        if costs and i < lv.k_max:
            init(costs["observe_cost"](k), cost(levels.cost_observe_table(i, p)))
    for i in range(lv.m_max + 1):
        m = ms[f"m{i}"]
        if i < lv.m_max:
            init(m_next(m, ms[f"m{i + 1}"]), True)
            if costs:
                init(costs["show_cost"](m), cost(levels.cost_show_blob(i, p)))
        if levels.eps_rot(i, p) <= p.eps_max:
            init(rot_ok(m), True)
    for t in graph.steps:
        obj = steps[t.name]
        init(step_from(obj, ctxs[t.src]), True)
        init(step_to(obj, ctxs[t.dst]), True)
        init(step_blob(obj, blobs[t.blob]), True)
        init(step_shape(obj, shapes[t.shape]), True)
        if t.insertable:
            init(can_insert(obj), True)
            if costs:
                init(costs["insert_cost"](obj), cost(levels.cost_insert(t.eta)))
        if t.askable:
            init(can_ask(obj), True)
            if costs:
                init(costs["ask_cost"](obj), cost(levels.cost_receive_feedback(t.eta, p)))

    # The dynamic initial state.
    st = inst.init
    init(robot_at(robots["picker"], poses[st.picker]), True)
    catcher_pose = "neutral" if st.catcher == "neutral" else cavity(st.catcher[7:])
    init(robot_at(robots["catcher"], poses[catcher_pose]), True)
    init(k_at(ks[f"k{lv.k0}"]), True)
    init(m_at(ms[f"m{lv.m0}"]), True)
    for b in inst.blobs:
        init((holding if b.id == st.holding else on_table)(blobs[b.id]), True)
    if st.holding is None:
        init(hand_empty(), True)
    for name in graph.initial:
        init(ctx(ctxs[name]), True)
    for b_id, s_id in st.committed:
        init(committed(blobs[b_id], shapes[s_id]), True)
    confirmed = set(st.confirmed)
    S = inst.S
    for i, bl in enumerate(inst.blobs):
        for j, sh in enumerate(inst.shapes):
            if S[i, j] > p.b_min or (bl.id, sh.id) in confirmed:
                init(cleared(blobs[bl.id], shapes[sh.id]), True)
    for bl in inst.blobs:
        problem.add_goal(inserted(blobs[bl.id]))

    # Actions.
    picker, catcher = robots["picker"], robots["catcher"]
    neutral = poses["neutral"]
    action_costs: dict[InstantaneousAction, Expression] = {}

    def action(name: str, **params: object) -> InstantaneousAction:
        a = InstantaneousAction(name, **params)  # type: ignore[arg-type]
        problem.add_action(a)
        return a

    a = action("assume_pose", r=robot, src=pose, dst=pose)
    r, src, dst = a.parameters
    a.add_precondition(robot_at(r, src))
    a.add_precondition(move(r, src, dst))
    a.add_effect(robot_at(r, src), False)
    a.add_effect(robot_at(r, dst), True)
    action_costs[a] = cost(levels.COST_ASSUME_POSE)

    a = action("observe_table", k=klevel, k2=klevel)
    k, k2 = a.parameters
    for pre in (robot_at(picker, neutral), robot_at(catcher, neutral), k_at(k), k_next(k, k2)):
        a.add_precondition(pre)
    a.add_effect(k_at(k), False)
    a.add_effect(k_at(k2), True)
    if costs:
        action_costs[a] = costs["observe_cost"](k)

    a = action("pick", d=blob, k=klevel)
    d, k = a.parameters
    for pre in (
        robot_at(picker, neutral),
        robot_at(catcher, neutral),
        k_at(k),
        pick_ok(k),
        on_table(d),
        hand_empty(),
    ):
        a.add_precondition(pre)
    for eff, value in (
        (on_table(d), False),
        (holding(d), True),
        (hand_empty(), False),
        (robot_at(picker, neutral), False),
        (robot_at(picker, poses["overtable"]), True),
    ):
        a.add_effect(eff, value)
    if costs:
        action_costs[a] = costs["pick_cost"](k)

    a = action("show_blob", d=blob, m=mlevel, m2=mlevel)
    d, m, m2 = a.parameters
    for pre in (
        robot_at(picker, poses["show"]),
        robot_at(catcher, neutral),
        holding(d),
        m_at(m),
        m_next(m, m2),
    ):
        a.add_precondition(pre)
    a.add_effect(m_at(m), False)
    a.add_effect(m_at(m2), True)
    if costs:
        action_costs[a] = costs["show_cost"](m)

    a = action("receive_feedback", d=blob, s=shape, t=step, c=context, c2=context)
    d, s, t, c, c2 = a.parameters
    for pre in (
        robot_at(picker, poses["show"]),
        holding(d),
        ctx(c),
        can_ask(t),
        step_from(t, c),
        step_to(t, c2),
        step_blob(t, d),
        step_shape(t, s),
    ):
        a.add_precondition(pre)
    for eff, value in (
        (ctx(c), False),
        (ctx(c2), True),
        (committed(d, s), True),
        (cleared(d, s), True),
    ):
        a.add_effect(eff, value)
    if costs:
        action_costs[a] = costs["ask_cost"](t)

    def insert_effects(a: InstantaneousAction, d: Parameter, s: Parameter, m: Parameter) -> None:
        a.add_effect(holding(d), False)
        # Forget what only mattered until d was in: states that differ only in whether
        # the user was asked about an inserted blob are then one state (duplicate
        # detection in every planner), and nothing later reads these facts.
        a.add_effect(committed(d, s), False)
        a.add_effect(cleared(d, s), False)
        a.add_effect(inserted(d), True)
        a.add_effect(hand_empty(), True)
        a.add_effect(robot_at(picker, neutral), False)
        a.add_effect(robot_at(picker, poses["oversphere"]), True)
        # The rotation belief resets with the hand (the spec resets it at pick; the
        # hand is empty in between, so the two are the same).
        a.add_effect(m_at(m), False)
        a.add_effect(m_at(ms["m0"]), True)

    def insert_preconditions(
        a: InstantaneousAction, d: Parameter, s: Parameter, m: Parameter, o: Parameter
    ) -> None:
        for pre in (
            robot_at(picker, neutral),
            robot_at(catcher, o),
            cavity_of(o, s),
            holding(d),
            m_at(m),
            rot_ok(m),
            cleared(d, s),
        ):
            a.add_precondition(pre)

    a = action("insert", d=blob, s=shape, t=step, c=context, c2=context, m=mlevel, o=pose)
    d, s, t, c, c2, m, o = a.parameters
    insert_preconditions(a, d, s, m, o)
    for pre in (
        ctx(c),
        can_insert(t),
        step_from(t, c),
        step_to(t, c2),
        step_blob(t, d),
        step_shape(t, s),
    ):
        a.add_precondition(pre)
    insert_effects(a, d, s, m)
    a.add_effect(ctx(c), False)
    a.add_effect(ctx(c2), True)
    if costs:
        action_costs[a] = costs["insert_cost"](t)

    # A blob already in M (the user named it, or an earlier plan committed it): its
    # row of P(M) is a unit vector, so eta = 0 and the context does not change.
    a = action("insert_committed", d=blob, s=shape, m=mlevel, o=pose)
    d, s, m, o = a.parameters
    insert_preconditions(a, d, s, m, o)
    a.add_precondition(committed(d, s))
    insert_effects(a, d, s, m)
    action_costs[a] = cost(levels.cost_insert(0.0))

    if mode != "none":
        problem.add_quality_metric(MinimizeActionCosts(action_costs))  # type: ignore[arg-type]
    return {f.name: f for f in problem.fluents}


def encode_classical(inst: Instance, mode: CostMode = "real") -> Problem:
    """The classical planning problem of ``inst`` (goal: every blob inserted)."""
    # One name for every instance, so all instances share one domain.pddl.
    problem = Problem("shape_sorter")
    build_domain(problem, inst, mode)
    if mode == "constant":
        split_costs(problem)
    return problem
