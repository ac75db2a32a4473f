"""An instance as RDDL, for IPPC planners (PROST and others) and pyRDDLGym.

The classical encoding with real costs (``tamp.encodings.classical``), grounded by UP's
grounder, written as a grounded RDDL domain: every ground fluent a boolean state fluent
(those no action changes are non-fluents), every ground action a boolean action fluent
with its precondition as an action precondition and at most one action per step, the
effects as one conditional probability function per fluent (an add wins over a delete,
as in PDDL), and the reward minus the cost of the action taken, so a plan's return is
minus its validated cost. One stochastic choice is kept: a pick's grasp fails with
probability ``GRASP_FAILURE_RATE`` (a non-fluent, 0 by default: the determinisation
exactly), in which case only the picker moves, over the table, as the abstract world
does. The identity uncertainty enters as in the classical encoding, through the costs
(eta of the colour block's context); the POMDP of docs/pomdp.md with its observations is
not exported. ``export_rddl`` writes ``domain.rddl`` and ``instance.rddl`` as one set.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from unified_planning.model import FNode, InstantaneousAction, Problem

from tamp.domain.actions import Action
from tamp.domain.instance import Instance
from tamp.encodings.classical import encode_classical
from tamp.encodings.ground import GroundAction, to_domain
from tamp.errors import TampError
from tamp.io import atomic_directory, write_atomic

RDDL_FILES = frozenset({"domain.rddl", "instance.rddl"})
_IDENT = re.compile(r"[^a-z0-9]+")


def ident(text: str) -> str:
    """An RDDL name from a UP name: lower case, letters and digits joined by single
    underscores (pyRDDLGym reserves a double underscore)."""
    return _IDENT.sub("_", text.lower()).strip("_")


@dataclass(frozen=True)
class GroundRddl:
    """The grounded problem: fluent and action names, and what each action does."""

    name: str
    fluents: tuple[str, ...]  # state fluents (some action changes them)
    statics: tuple[str, ...]  # non-fluents
    initial: frozenset[str]  # fluents and statics true at the start
    actions: tuple[str, ...]
    pre: dict[str, tuple[str, ...]]  # conjunctions of fluent names
    adds: dict[str, tuple[str, ...]]
    dels: dict[str, tuple[str, ...]]
    costs: dict[str, float]
    picks: frozenset[str]  # actions whose effects depend on the grasp
    lifted: dict[str, GroundAction]  # action fluent -> the encoded action it grounds
    goal: tuple[str, ...]


def ground(inst: Instance) -> GroundRddl:
    """Ground the real-cost classical encoding of ``inst``: each action's parameters bound
    by joining its static preconditions with the static facts (UP's grounder enumerates
    every combination of objects first, minutes for four pieces)."""
    problem = encode_classical(inst, "real")
    statics = {f.name for f in problem.fluents} - {
        e.fluent.fluent().name for a in problem.actions for e in a.effects
    }
    facts: dict[str, set[tuple[str, ...]]] = {}
    for f, v in problem.explicit_initial_values.items():
        if f.type.is_bool_type() and v.is_true():
            facts.setdefault(f.fluent().name, set()).add(tuple(str(a) for a in f.args))
    parts: dict[str, Any] = {k: {} for k in ("pre", "adds", "dels", "costs", "lifted")}
    names: list[str] = []
    picks = set()
    for action in problem.actions:
        assert isinstance(action, InstantaneousAction)
        for bind in _bindings(problem, action, facts, statics):
            args = tuple(bind[p.name] for p in action.parameters)
            name = "a_" + ident(" ".join([action.name, *args]))
            names.append(name)
            parts["lifted"][name] = GroundAction(action.name, args)
            pres = _conjuncts(action.preconditions)
            parts["pre"][name] = tuple(
                _atom(p, bind) for p in pres if p.fluent().name not in statics
            )
            parts["adds"][name] = tuple(
                _atom(e.fluent, bind) for e in action.effects if e.value.is_true()
            )
            parts["dels"][name] = tuple(
                _atom(e.fluent, bind) for e in action.effects if e.value.is_false()
            )
            parts["costs"][name] = _cost(problem, action, bind)
            if action.name == "pick":
                picks.add(name)
    if len(set(names)) != len(names):
        raise TampError(f"two ground actions of {inst.name} share an RDDL name")
    changed = {f for n in names for f in (*parts["adds"][n], *parts["dels"][n])}
    initial = frozenset(
        _atom(f, {}) for f, v in problem.explicit_initial_values.items()
        if f.type.is_bool_type() and v.is_true() and f.fluent().name not in statics
    )  # fmt: skip
    goal = tuple(_atom(g, {}) for g in _conjuncts(problem.goals))
    return GroundRddl(
        name=ident(inst.name),
        fluents=tuple(sorted(changed | set(goal) | {f for n in names for f in parts["pre"][n]})),
        statics=(),
        initial=initial,
        actions=tuple(names),
        pre=parts["pre"],
        adds=parts["adds"],
        dels=parts["dels"],
        costs=parts["costs"],
        picks=frozenset(picks),
        lifted=parts["lifted"],
        goal=goal,
    )


def _bindings(
    problem: Problem,
    action: InstantaneousAction,
    facts: dict[str, set[tuple[str, ...]]],
    statics: set[str],
) -> Iterator[dict[str, str]]:
    """Every binding of the action's parameters that satisfies its static preconditions."""
    joins = [p for p in _conjuncts(action.preconditions) if p.fluent().name in statics]

    def join(i: int, bind: dict[str, str]) -> Iterator[dict[str, str]]:
        if i == len(joins):
            yield from _complete(problem, action, bind)
            return
        atom = joins[i]
        for fact in facts.get(atom.fluent().name, ()):
            new = _unify(atom, fact, bind)
            if new is not None:
                yield from join(i + 1, new)

    yield from join(0, {})


def _unify(atom: FNode, fact: tuple[str, ...], bind: dict[str, str]) -> dict[str, str] | None:
    new = dict(bind)
    for arg, value in zip(atom.args, fact, strict=True):
        if arg.is_parameter_exp():
            name = arg.parameter().name
            if new.setdefault(name, value) != value:
                return None
        elif str(arg) != value:
            return None
    return new


def _complete(
    problem: Problem, action: InstantaneousAction, bind: dict[str, str]
) -> Iterator[dict[str, str]]:
    free = [p for p in action.parameters if p.name not in bind]
    choices = [[str(o) for o in problem.objects(p.type)] for p in free]
    for values in itertools.product(*choices):
        yield {**bind, **{p.name: v for p, v in zip(free, values, strict=True)}}


def _cost(problem: Problem, action: InstantaneousAction, bind: dict[str, str]) -> float:
    """The action's real cost under the binding: a constant or a static function."""
    env = problem.environment
    cost = problem.quality_metrics[0].costs[action]
    subst = {env.expression_manager.ParameterExp(p): problem.object(bind[p.name])
             for p in action.parameters}  # fmt: skip
    grounded = env.substituter.substitute(cost, subst)
    values = {f: problem.initial_value(f) for f in env.free_vars_extractor.get(grounded)}
    value = env.simplifier.simplify(env.substituter.substitute(grounded, values))
    return float(Fraction(str(value.constant_value())))


def _conjuncts(nodes: Sequence[FNode]) -> list[FNode]:
    out: list[FNode] = []
    for n in nodes:
        out.extend(_conjuncts(n.args) if n.is_and() else [n])
    return out


def _atom(node: FNode, bind: dict[str, str]) -> str:
    if not node.is_fluent_exp():
        raise TampError(f"the RDDL writer takes positive atoms only, got {node}")
    args = [bind[a.parameter().name] if a.is_parameter_exp() else str(a) for a in node.args]
    return "f_" + ident(" ".join([node.fluent().name, *args]))


# ----------------------------------------------------------------------------- writing


def domain_text(g: GroundRddl) -> str:
    """The grounded domain: fluents, action fluents, cpfs, reward, preconditions."""
    lines = [f"domain shape_sorter_{g.name} {{", "    requirements = {reward-deterministic};", ""]
    lines.append("    pvariables {")
    lines.append("        GRASP_FAILURE_RATE : { non-fluent, real, default = 0.0 };")
    lines += [f"        {f} : {{ non-fluent, bool, default = false }};" for f in g.statics]
    lines += [f"        {f} : {{ state-fluent, bool, default = false }};" for f in g.fluents]
    lines += [f"        {a} : {{ action-fluent, bool, default = false }};" for a in g.actions]
    lines.append("        grasp_ok : { interm-fluent, bool };")
    lines += ["    };", "", "    cpfs {"]
    lines.append("        grasp_ok = Bernoulli(1.0 - GRASP_FAILURE_RATE);")
    for f in g.fluents:
        lines.append(f"        {f}' = {_cpf(g, f)};")
    lines += ["    };", ""]
    terms = " + ".join(f"{g.costs[a]!r} * {a}" for a in g.actions)
    lines.append(f"    reward = -({terms});")
    lines += ["", "    action-preconditions {"]
    for a in g.actions:
        body = " ^ ".join(g.pre[a]) or "true"
        lines.append(f"        {a} => ({body});")
    lines += ["    };", "}", ""]
    return "\n".join(lines)


def _cpf(g: GroundRddl, f: str) -> str:
    """f' as if-then-else over the actions that add or delete it; a pick's effects other
    than the picker's move hold only when the grasp holds."""
    moves = ("f_robot_at_picker_",)

    def cond(a: str) -> str:
        return f"({a} ^ grasp_ok)" if a in g.picks and not f.startswith(moves) else a

    add = [cond(a) for a in g.actions if f in g.adds[a]]
    delete = [cond(a) for a in g.actions if f in g.dels[a] and f not in g.adds[a]]
    out = f
    if delete:
        out = f"if ({' | '.join(delete)}) then false else {out}"
    if add:
        out = f"if ({' | '.join(add)}) then true else {out}"
    return out


def instance_text(g: GroundRddl, horizon: int | None = None) -> str:
    """The non-fluents and the instance: the initial state, one action per step."""
    steps = horizon if horizon is not None else 4 * len(g.actions)
    statics = [f"        {f} = true;" for f in g.statics if f in g.initial]
    init = [f"        {f} = true;" for f in g.fluents if f in g.initial]
    return "\n".join(
        [
            f"non-fluents nf_{g.name} {{",
            f"    domain = shape_sorter_{g.name};",
            "    non-fluents {",
            "        GRASP_FAILURE_RATE = 0.0;",
            *statics,
            "    };",
            "}",
            "",
            f"instance {g.name} {{",
            f"    domain = shape_sorter_{g.name};",
            f"    non-fluents = nf_{g.name};",
            "    init-state {",
            *init,
            "    };",
            "    max-nondef-actions = 1;",
            f"    horizon = {steps};",
            "    discount = 1.0;",
            "}",
            "",
        ]
    )


def rddl_texts(inst: Instance) -> dict[str, str]:
    g = ground(inst)
    return {"domain.rddl": domain_text(g), "instance.rddl": instance_text(g)}


def export_rddl(inst: Instance, out_dir: str | Path) -> list[Path]:
    """Write domain.rddl and instance.rddl into ``out_dir``, replacing it as one set."""
    out = Path(out_dir)
    with atomic_directory(out, RDDL_FILES) as tmp:
        texts = rddl_texts(inst)
        for name, text in texts.items():
            write_atomic(tmp / name, text)
    return [out / name for name in texts]


def write_rddl_examples(out_dir: Path) -> list[Path]:
    """Every shipped example as ``NAME-domain.rddl`` and ``NAME.rddl``, as one set."""
    from tamp.domain.examples import EXAMPLES, example

    names = frozenset(f"{n}{suffix}" for n in EXAMPLES for suffix in ("-domain.rddl", ".rddl"))
    out = []
    with atomic_directory(out_dir, names) as tmp:
        for name in EXAMPLES:
            texts = rddl_texts(example(name))
            for suffix, key in (("-domain.rddl", "domain.rddl"), (".rddl", "instance.rddl")):
                write_atomic(tmp / f"{name}{suffix}", texts[key])
                out.append(out_dir / f"{name}{suffix}")
    return out


def plan_actions(g: GroundRddl, plan: Sequence[GroundAction]) -> list[str]:
    """The action fluents of an encoded plan (as the runner's ``encoded_plan``)."""
    by_lifted: dict[GroundAction, str] = {v: k for k, v in g.lifted.items()}
    out = []
    for step in plan:
        if step not in by_lifted:
            raise TampError(f"the plan's action {step} is not in the grounded RDDL")
        out.append(by_lifted[step])
    return out


def domain_actions(g: GroundRddl, names: Sequence[str]) -> list[Action]:
    """The domain actions of RDDL action fluents (for logs and tests)."""
    return [to_domain(g.lifted[n]) for n in names]
