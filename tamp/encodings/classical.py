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

``build_domain`` declares everything in named steps (fluents, objects, static facts,
the initial state, the actions) and returns the ``Vocabulary`` that the HTN encoding
builds its tasks and methods on. Costs come in the flavours of ``costs.py``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from unified_planning.model import (
    Fluent,
    InstantaneousAction,
    Object,
    Parameter,
    Problem,
)
from unified_planning.model.expression import Expression
from unified_planning.model.metrics import MinimizeActionCosts
from unified_planning.model.types import Type
from unified_planning.shortcuts import BoolType, IntType, RealType, UserType

from tamp.belief import levels
from tamp.domain.actions import PICKER_POSE_NAMES, Pose
from tamp.domain.instance import Instance
from tamp.encodings.contexts import BeliefGraph, belief_graph
from tamp.encodings.costs import CostMode, CostWriter
from tamp.encodings.scale import cost_scale
from tamp.encodings.split import split_costs

PICKER_TARGETS = ("neutral", "show")
TYPES = ("robot", "pose", "blob", "shape", "klevel", "mlevel", "context", "step")


def cavity(shape: str) -> str:
    """The PDDL object of the catcher pose that turns ``shape``'s cavity to the picker."""
    return f"cavity_{shape}"


def pose_object(pose: Pose) -> str:
    """The PDDL object of a pose (``cavity:star5`` is ``cavity_star5``)."""
    return pose.name if pose.cavity is None else cavity(pose.cavity)


@dataclass(frozen=True)
class Levels:
    """How many table (k) and rotation (m) levels the encoding has, and where it starts."""

    k_max: int
    m_max: int
    k0: int
    m0: int


def level_bounds(inst: Instance) -> Levels:
    """The levels an optimal plan can need from the instance's start (levels.k_max)."""
    p = inst.params
    k0, m0 = inst.init.table_observations, inst.init.rotation_observations
    picks = inst.n - (inst.init.holding is not None)
    return Levels(
        k_max=max(levels.k_max(p, picks), k0),
        m_max=max(levels.m_max(p), m0),
        k0=k0,
        m0=m0,
    )


@dataclass(frozen=True)
class Vocabulary:
    """What ``build_domain`` declared: types, fluents, objects and primitive actions by name,
    and the level bounds. The HTN encoding refers to these instead of looking them up."""

    types: Mapping[str, Type]
    fluents: Mapping[str, Fluent]
    objects: Mapping[str, Object]
    actions: Mapping[str, InstantaneousAction]
    levels: Levels


@dataclass(frozen=True)
class _Declared:
    """The parts declared so far, shared by the builders below."""

    problem: Problem
    inst: Instance
    graph: BeliefGraph
    lv: Levels
    cost: CostWriter
    types: Mapping[str, Type]
    f: Mapping[str, Fluent]
    costs: Mapping[str, Fluent]  # the cost tables; empty without a metric
    o: Mapping[str, Object]

    def init(self, fact: Expression, value: object = True) -> None:
        self.problem.set_initial_value(fact, value)  # type: ignore[arg-type]


def build_domain(
    problem: Problem,
    inst: Instance,
    mode: CostMode,
    graph: BeliefGraph | None = None,
    digits: int | None = None,
) -> Vocabulary:
    """Declare the types, fluents, objects, actions, initial state and metric of ``inst``.

    Shared by the classical and the HTN encodings, so both use the same primitives.
    ``graph`` is the instance's belief graph when the caller has it already; ``digits``
    rounds real costs to that many significant digits (for written files).
    """
    graph = graph or belief_graph(inst)
    types = {name: UserType(name) for name in TYPES}
    f, costs = _fluents(problem, types, mode)
    lv = level_bounds(inst)
    o = _objects(problem, inst, types, graph, lv)
    scale = cost_scale(inst) if mode in ("integer", "constant") else 1
    cost = CostWriter(mode, scale, digits)
    d = _Declared(problem, inst, graph, lv, cost, types, f, costs, o)
    _static_facts(d)
    _initial_state(d)
    actions = _actions(d, with_metric=mode != "none")
    return Vocabulary(
        types=MappingProxyType(types),
        fluents=MappingProxyType(dict(f)),
        objects=MappingProxyType(dict(o)),
        actions=MappingProxyType(actions),
        levels=lv,
    )


def _fluents(
    problem: Problem, types: Mapping[str, Type], mode: CostMode
) -> tuple[dict[str, Fluent], dict[str, Fluent]]:
    """The state fluents (all false by default) and the cost tables, by name."""
    robot, pose, blob, shape = (types[t] for t in ("robot", "pose", "blob", "shape"))
    klevel, mlevel, context, step = (types[t] for t in ("klevel", "mlevel", "context", "step"))
    signatures: tuple[tuple[str, dict[str, Type]], ...] = (
        ("robot_at", {"r": robot, "o": pose}),
        ("move", {"r": robot, "src": pose, "dst": pose}),
        ("cavity_of", {"o": pose, "s": shape}),
        ("k_at", {"k": klevel}),
        ("k_next", {"k": klevel, "k2": klevel}),
        ("pick_ok", {"k": klevel}),
        ("m_at", {"m": mlevel}),
        ("m_next", {"m": mlevel, "m2": mlevel}),
        ("rot_ok", {"m": mlevel}),
        ("on_table", {"d": blob}),
        ("holding", {"d": blob}),
        ("inserted", {"d": blob}),
        ("hand_empty", {}),
        ("committed", {"d": blob, "s": shape}),
        ("cleared", {"d": blob, "s": shape}),
        ("ctx", {"c": context}),
        ("step_from", {"t": step, "c": context}),
        ("step_to", {"t": step, "c": context}),
        ("step_blob", {"t": step, "d": blob}),
        ("step_shape", {"t": step, "s": shape}),
        ("can_insert", {"t": step}),
        ("can_ask", {"t": step}),
    )
    f: dict[str, Fluent] = {}
    for name, params in signatures:
        f[name] = Fluent(name, BoolType(), **params)  # type: ignore[arg-type]
        problem.add_fluent(f[name], default_initial_value=False)
    costs: dict[str, Fluent] = {}
    if mode != "none":
        number = IntType() if mode in ("integer", "constant") else RealType()
        zero = CostWriter(mode)(0.0)
        for name, typ in (
            ("observe_cost", klevel),
            ("pick_cost", klevel),
            ("show_cost", mlevel),
            ("ask_cost", step),
            ("insert_cost", step),
        ):
            costs[name] = Fluent(name, number, x=typ)
            problem.add_fluent(costs[name], default_initial_value=zero)
    return f, costs


def _cavity_shapes(inst: Instance) -> list[str]:
    """The shapes with a catcher pose: those still to insert, and the one the catcher
    may be turned to already (a mid-episode start after that piece went in)."""
    shapes = [s.id for s in inst.shapes]
    start = inst.init.catcher.cavity
    if start is not None and start not in shapes:
        shapes.append(start)
    return shapes


def _objects(
    problem: Problem, inst: Instance, types: Mapping[str, Type], graph: BeliefGraph, lv: Levels
) -> dict[str, Object]:
    """Every object, by name: arms, poses, blobs, shapes, levels, contexts and steps."""
    names: tuple[tuple[str, list[str]], ...] = (
        ("robot", ["picker", "catcher"]),
        ("pose", [*PICKER_POSE_NAMES, *(cavity(s) for s in _cavity_shapes(inst))]),
        ("blob", [b.id for b in inst.blobs]),
        ("shape", [s.id for s in inst.shapes]),
        ("klevel", [f"k{i}" for i in range(lv.k_max + 1)]),
        ("mlevel", [f"m{i}" for i in range(lv.m_max + 1)]),
        ("context", [c.name for c in graph.contexts]),
        ("step", [t.name for t in graph.steps]),
    )
    out: dict[str, Object] = {}
    for typ, group in names:
        objs = [Object(n, types[typ]) for n in group]
        problem.add_objects(objs)
        out.update((obj.name, obj) for obj in objs)
    return out


def _static_facts(d: _Declared) -> None:
    """The arms' moves, the cavities, the level ladders with their costs, and the steps."""
    f, o, p, cost = d.f, d.o, d.inst.params, d.cost
    for src in PICKER_POSE_NAMES:  # PDDL objects named as the poses
        for dst in PICKER_TARGETS:
            if src != dst:
                d.init(f["move"](o["picker"], o[src], o[dst]))
    shapes = {s.id for s in d.inst.shapes}
    catcher_poses = ["neutral"] + [cavity(s) for s in _cavity_shapes(d.inst)]
    for src in catcher_poses:
        for dst in catcher_poses:
            if src != dst and (dst == "neutral" or dst.removeprefix("cavity_") in shapes):
                d.init(f["move"](o["catcher"], o[src], o[dst]))
    for s in d.inst.shapes:
        d.init(f["cavity_of"](o[cavity(s.id)], o[s.id]))
    for i in range(d.lv.k_max + 1):
        k = o[f"k{i}"]
        if i < d.lv.k_max:
            d.init(f["k_next"](k, o[f"k{i + 1}"]))
        if levels.eps_xyz(i, p) <= p.eps_max:
            d.init(f["pick_ok"](k))
            if d.costs:
                d.init(d.costs["pick_cost"](k), cost(levels.cost_pick(i, p)))
        if d.costs and i < d.lv.k_max:
            d.init(d.costs["observe_cost"](k), cost(levels.cost_observe_table(i, p)))
    for i in range(d.lv.m_max + 1):
        m = o[f"m{i}"]
        if i < d.lv.m_max:
            d.init(f["m_next"](m, o[f"m{i + 1}"]))
            if d.costs:
                d.init(d.costs["show_cost"](m), cost(levels.cost_show_blob(i, p)))
        if levels.eps_rot(i, p) <= p.eps_max:
            d.init(f["rot_ok"](m))
    for t in d.graph.steps:
        step = o[t.name]
        d.init(f["step_from"](step, o[t.src]))
        d.init(f["step_to"](step, o[t.dst]))
        d.init(f["step_blob"](step, o[t.blob]))
        d.init(f["step_shape"](step, o[t.shape]))
        if t.insertable:
            d.init(f["can_insert"](step))
            if d.costs:
                d.init(d.costs["insert_cost"](step), cost(levels.cost_insert(t.eta)))
        if t.askable and t.blob not in d.inst.init.never_ask:
            d.init(f["can_ask"](step))
            if d.costs:
                d.init(d.costs["ask_cost"](step), cost(levels.cost_receive_feedback(t.eta, p)))


def _initial_state(d: _Declared) -> None:
    """Where the arms, levels, blobs and contexts are now, and the goal."""
    f, o, st = d.f, d.o, d.inst.init
    d.init(f["robot_at"](o["picker"], o[pose_object(st.picker)]))
    d.init(f["robot_at"](o["catcher"], o[pose_object(st.catcher)]))
    d.init(f["k_at"](o[f"k{d.lv.k0}"]))
    d.init(f["m_at"](o[f"m{d.lv.m0}"]))
    for b in d.inst.blobs:
        d.init((f["holding"] if b.id == st.holding else f["on_table"])(o[b.id]))
    if st.holding is None:
        d.init(f["hand_empty"]())
    for name in d.graph.initial:
        d.init(f["ctx"](o[name]))
    for b_id, s_id in st.committed:
        d.init(f["committed"](o[b_id], o[s_id]))
    confirmed = set(st.confirmed)
    S, b_min = d.inst.S, d.inst.params.b_min
    for i, bl in enumerate(d.inst.blobs):
        # A forced failure taught that this blob must be asked about: only a confirmed
        # shape clears it (as when S[d][s] <= b_min).
        trusted = bl.id not in st.must_ask
        for j, sh in enumerate(d.inst.shapes):
            if (trusted and S[i, j] > b_min) or (bl.id, sh.id) in confirmed:
                d.init(f["cleared"](o[bl.id], o[sh.id]))
    for bl in d.inst.blobs:
        d.problem.add_goal(f["inserted"](o[bl.id]))


@dataclass
class _Actions:
    """The primitive actions as they are declared, in order, with their prices."""

    d: _Declared
    out: dict[str, InstantaneousAction] = field(default_factory=dict)
    prices: dict[InstantaneousAction, Expression] = field(default_factory=dict)

    def action(self, name: str, **params: Type) -> InstantaneousAction:
        a = InstantaneousAction(name, **params)  # type: ignore[arg-type]
        self.d.problem.add_action(a)
        self.out[name] = a
        return a

    def price(self, a: InstantaneousAction, table: str, x: Expression) -> None:
        """The cost of ``a``: the cost table ``table`` at ``x``, when there is a metric."""
        if self.d.costs:
            self.prices[a] = self.d.costs[table](x)


def _require(a: InstantaneousAction, *preconditions: Expression) -> None:
    for pre in preconditions:
        a.add_precondition(pre)


def _effects(a: InstantaneousAction, *effects: tuple[Expression, bool]) -> None:
    for eff, value in effects:
        a.add_effect(eff, value)


def _actions(d: _Declared, with_metric: bool) -> dict[str, InstantaneousAction]:
    """The seven primitive actions and, with a metric, their costs."""
    acts = _Actions(d)
    _motion_actions(acts)
    _sensing_actions(acts)
    _insert_actions(acts)
    if with_metric:
        d.problem.add_quality_metric(MinimizeActionCosts(acts.prices))  # type: ignore[arg-type]
    return acts.out


def _motion_actions(acts: _Actions) -> None:
    """``assume_pose``, ``observe_table`` and ``pick``: the arms and the table belief."""
    f, o, t = acts.d.f, acts.d.o, acts.d.types
    picker, catcher, neutral = o["picker"], o["catcher"], o["neutral"]
    a = acts.action("assume_pose", r=t["robot"], src=t["pose"], dst=t["pose"])
    r, src, dst = a.parameters
    _require(a, f["robot_at"](r, src), f["move"](r, src, dst))
    _effects(a, (f["robot_at"](r, src), False), (f["robot_at"](r, dst), True))
    acts.prices[a] = acts.d.cost(levels.COST_ASSUME_POSE)

    a = acts.action("observe_table", k=t["klevel"], k2=t["klevel"])
    k, k2 = a.parameters
    _require(
        a,
        f["robot_at"](picker, neutral),
        f["robot_at"](catcher, neutral),
        f["k_at"](k),
        f["k_next"](k, k2),
    )
    _effects(a, (f["k_at"](k), False), (f["k_at"](k2), True))
    acts.price(a, "observe_cost", k)

    a = acts.action("pick", d=t["blob"], k=t["klevel"])
    b, k = a.parameters
    _require(
        a,
        f["robot_at"](picker, neutral),
        f["robot_at"](catcher, neutral),
        f["k_at"](k),
        f["pick_ok"](k),
        f["on_table"](b),
        f["hand_empty"](),
    )
    _effects(
        a,
        (f["on_table"](b), False),
        (f["holding"](b), True),
        (f["hand_empty"](), False),
        (f["robot_at"](picker, neutral), False),
        (f["robot_at"](picker, o["overtable"]), True),
    )
    acts.price(a, "pick_cost", k)


def _sensing_actions(acts: _Actions) -> None:
    """``show_blob`` and ``receive_feedback``: the rotation belief and the user's answer."""
    f, o, t = acts.d.f, acts.d.o, acts.d.types
    a = acts.action("show_blob", d=t["blob"], m=t["mlevel"], m2=t["mlevel"])
    b, m, m2 = a.parameters
    _require(
        a,
        f["robot_at"](o["picker"], o["show"]),
        f["robot_at"](o["catcher"], o["neutral"]),
        f["holding"](b),
        f["m_at"](m),
        f["m_next"](m, m2),
    )
    _effects(a, (f["m_at"](m), False), (f["m_at"](m2), True))
    acts.price(a, "show_cost", m)

    a = acts.action(
        "receive_feedback",
        d=t["blob"], s=t["shape"], t=t["step"], c=t["context"], c2=t["context"],
    )  # fmt: skip
    b, s, step, c, c2 = a.parameters
    _require(a, f["robot_at"](o["picker"], o["show"]), f["holding"](b), f["ctx"](c))
    _require(a, f["can_ask"](step), *_step_facts(acts.d, step, c, c2, b, s))
    _effects(
        a,
        (f["ctx"](c), False),
        (f["ctx"](c2), True),
        (f["committed"](b, s), True),
        (f["cleared"](b, s), True),
    )
    acts.price(a, "ask_cost", step)


def _step_facts(
    d: _Declared, step: Parameter, c: Parameter, c2: Parameter, b: Parameter, s: Parameter
) -> tuple[Expression, ...]:
    """The static facts that tie a step to its contexts, its blob and its shape."""
    f = d.f
    return (
        f["step_from"](step, c),
        f["step_to"](step, c2),
        f["step_blob"](step, b),
        f["step_shape"](step, s),
    )


def _insert_actions(acts: _Actions) -> None:
    """``insert`` (advancing the context) and ``insert_committed`` (a blob already in M)."""
    f, t = acts.d.f, acts.d.types
    a = acts.action(
        "insert",
        d=t["blob"], s=t["shape"], t=t["step"], c=t["context"], c2=t["context"],
        m=t["mlevel"], o=t["pose"],
    )  # fmt: skip
    b, s, step, c, c2, m, pose = a.parameters
    _insert_preconditions(acts.d, a, b, s, m, pose)
    _require(a, f["ctx"](c), f["can_insert"](step), *_step_facts(acts.d, step, c, c2, b, s))
    _insert_effects(acts.d, a, b, s, m)
    _effects(a, (f["ctx"](c), False), (f["ctx"](c2), True))
    acts.price(a, "insert_cost", step)

    # A blob already in M (the user named it, or an earlier plan committed it): its
    # row of P(M) is a unit vector, so eta = 0 and the context does not change.
    a = acts.action("insert_committed", d=t["blob"], s=t["shape"], m=t["mlevel"], o=t["pose"])
    b, s, m, pose = a.parameters
    _insert_preconditions(acts.d, a, b, s, m, pose)
    a.add_precondition(f["committed"](b, s))
    _insert_effects(acts.d, a, b, s, m)
    acts.prices[a] = acts.d.cost(levels.cost_insert(0.0))


def _insert_preconditions(
    d: _Declared,
    a: InstantaneousAction,
    b: Parameter,
    s: Parameter,
    m: Parameter,
    pose: Parameter,
) -> None:
    f, o = d.f, d.o
    _require(
        a,
        f["robot_at"](o["picker"], o["neutral"]),
        f["robot_at"](o["catcher"], pose),
        f["cavity_of"](pose, s),
        f["holding"](b),
        f["m_at"](m),
        f["rot_ok"](m),
        f["cleared"](b, s),
    )


def _insert_effects(
    d: _Declared, a: InstantaneousAction, b: Parameter, s: Parameter, m: Parameter
) -> None:
    f, o = d.f, d.o
    a.add_effect(f["holding"](b), False)
    # Forget what only mattered until b was in: states that differ only in whether
    # the user was asked about an inserted blob are then one state (duplicate
    # detection in every planner), and nothing later reads these facts.
    a.add_effect(f["committed"](b, s), False)
    a.add_effect(f["cleared"](b, s), False)
    a.add_effect(f["inserted"](b), True)
    a.add_effect(f["hand_empty"](), True)
    a.add_effect(f["robot_at"](o["picker"], o["neutral"]), False)
    a.add_effect(f["robot_at"](o["picker"], o["oversphere"]), True)
    # The rotation belief resets with the hand (the spec resets it at pick; the
    # hand is empty in between, so the two are the same).
    a.add_effect(f["m_at"](m), False)
    a.add_effect(f["m_at"](o["m0"]), True)


def encode_classical(
    inst: Instance,
    mode: CostMode = "real",
    graph: BeliefGraph | None = None,
    digits: int | None = None,
) -> Problem:
    """The classical planning problem of ``inst`` (goal: every blob inserted).

    ``digits``: round real costs to that many significant digits (for written files).
    """
    # One name for every instance, so the files of every instance name one domain.
    problem = Problem("shape_sorter")
    build_domain(problem, inst, mode, graph, digits)
    if mode == "constant":
        split_costs(problem)
    return problem
