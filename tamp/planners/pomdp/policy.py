"""One decision of the online policy: POMCP from the project's belief, a macro, its actions.

Every decision starts afresh from the executive's ``BeliefState`` (no tree is carried
over): the root's particles are drawn from it (``particles.identity_belief``: the hidden
assignments agree with P(M); a held piece's grasp is poor with the model's rate), pomdp-py's
POMCP spends the budget, and the chosen macro is expanded into the domain actions the
executive executes, checks and logs. pomdp-py draws from Python's ``random`` module; its
state is seeded for the decision and restored after it, so a decision with a simulation
budget is reproducible from (belief, seed, index).
"""

from __future__ import annotations

import math
import random
import time
from dataclasses import dataclass

import numpy as np
import pomdp_py

from tamp.belief.state import BeliefState
from tamp.domain.actions import (
    NEUTRAL,
    SHOW,
    Action,
    AssumePose,
    Insert,
    ObserveTable,
    Pick,
    Pose,
    ReceiveFeedback,
    Robot,
    ShowBlob,
    cavity,
)
from tamp.errors import TampError
from tamp.planners.pomdp.config import PomcpConfig
from tamp.planners.pomdp.model import (
    Context,
    Generative,
    Macro,
    Rollouts,
    SimState,
    expected_cost,
    max_depth,
    root_state,
)
from tamp.planners.pomdp.particles import identity_belief


@dataclass(frozen=True)
class Decision:
    """What the policy chose: the macro in words, its domain actions, what it expects.

    ``value``: the root's estimate of the chosen macro (the finish bonus minus the expected
    cost to go); ``alternatives``: every root macro with its value and visits."""

    macro: str
    actions: tuple[Action, ...]
    value: float
    expected_cost: float
    simulations: int
    wall_time_s: float
    alternatives: tuple[tuple[str, float, int], ...]

    @property
    def message(self) -> str:
        return (
            f"{self.macro}: value {self.value:.2f} (expected cost to go "
            f"{self.expected_cost:.2f}), {self.simulations} simulations"
        )


def particles(
    belief: BeliefState, ctx: Context, count: int, rng: np.random.Generator
) -> list[SimState]:
    """``count`` root particles: assignments from P(M), a poor grasp at the model's rate."""
    ib = identity_belief(belief)
    n = belief.planning_instance.n
    poor_rate = ctx.config.faults.poor_grasp_rate if belief.holding else 0.0
    poor = rng.random(count) < poor_rate
    base = root_state(belief, ctx, tuple(range(n)), False)
    return [
        base.evolve(truth=truth, poor=bool(p))
        for truth, p in zip(ib.sample_many(rng, n, count), poor, strict=True)
    ]


def decide(belief: BeliefState, config: PomcpConfig, index: int = 0) -> Decision:
    """The next macro-action from ``belief`` (not done), under ``config``'s budget."""
    if belief.done:
        raise TampError("every piece is inserted: there is nothing left to decide")
    start = time.perf_counter()
    seed = np.random.SeedSequence([config.seed, index]).generate_state(1)[0]
    ctx = Context(belief, config, int(seed))
    first = root_state(belief, ctx, identity_belief(belief).sample(ctx.np_rng, ctx_n(ctx)), False)
    legal = ctx.legal(first)  # the known part decides the legal macros
    budget = config.budget
    # POMCP draws one root particle per simulation: more than the simulations is waste.
    count = min(config.particles, budget.simulations or config.particles)
    roots = particles(belief, ctx, count, ctx.np_rng) if len(legal) > 1 else [first]
    saved = random.getstate()
    random.seed(int(seed))
    try:
        agent = pomdp_py.Agent(
            pomdp_py.Particles(roots), Rollouts(ctx), blackbox_model=Generative(ctx)
        )
        planner = pomdp_py.POMCP(
            max_depth=max_depth(belief.planning_instance.n),
            discount_factor=1.0,
            num_sims=-1 if budget.simulations is None else budget.simulations,
            planning_time=-1.0 if budget.seconds is None else budget.seconds,
            exploration_const=config.exploration,
            rollout_policy=agent.policy_model,
        )
        chosen: Macro = planner.plan(agent) if len(legal) > 1 else legal[0]
        sims = planner.last_num_sims if len(legal) > 1 else 0
        tree = agent.tree if len(legal) > 1 else None
    finally:
        random.setstate(saved)
    alternatives = []
    if tree is not None:
        for a in tree.children:
            node = tree[a]
            alternatives.append((describe(a, belief, ctx), float(node.value), int(node.num_visits)))
    value = next(
        (v for name, v, _ in alternatives if name == describe(chosen, belief, ctx)), math.nan
    )
    return Decision(
        macro=describe(chosen, belief, ctx),
        actions=expand(chosen, belief, ctx),
        value=value,
        expected_cost=expected_cost(value, ctx),
        simulations=sims,
        wall_time_s=time.perf_counter() - start,
        alternatives=tuple(sorted(alternatives, key=lambda x: -x[1])),
    )


def ctx_n(ctx: Context) -> int:
    return len(ctx.blob_ids)


def describe(a: Macro, belief: BeliefState, ctx: Context) -> str:
    """A macro in words: ``look until k=9``, ``pick d3``, ``insert d3 as star5``."""
    if a.kind == "look":
        return f"look until k={a.arg}"
    if a.kind == "done":
        return "done"
    blob = ctx.blob_ids[a.arg]
    if a.kind == "show":
        return f"show {blob} until m={ctx.m_max}"
    if a.kind in ("ask", "insert"):
        return f"{a.kind} {blob} as {belief.ml_shape(blob)}"
    return f"{a.kind} {blob}"


def _move(belief_pose: Pose, target: Pose, robot: Robot) -> list[Action]:
    return [] if belief_pose == target else [AssumePose(robot, target)]


def expand(a: Macro, belief: BeliefState, ctx: Context) -> tuple[Action, ...]:
    """The domain actions of a macro from the real belief (docs/pomdp.md)."""
    picker, catcher = belief.picker, belief.catcher
    neutral = _move(catcher, NEUTRAL, Robot.CATCHER) + _move(picker, NEUTRAL, Robot.PICKER)
    match a.kind:
        case "look":
            return (*neutral, *[ObserveTable()] * max(0, a.arg - belief.k))
        case "pick":
            return (*neutral, Pick(ctx.blob_ids[a.arg]))
        case "show":
            blob = ctx.blob_ids[a.arg]
            moves = _move(catcher, NEUTRAL, Robot.CATCHER) + _move(picker, SHOW, Robot.PICKER)
            return (*moves, *[ShowBlob(blob)] * max(0, ctx.m_max - belief.m))
        case "ask":
            blob = ctx.blob_ids[a.arg]
            return (
                *_move(picker, SHOW, Robot.PICKER),
                ReceiveFeedback(blob, belief.ml_shape(blob)),
            )
        case "insert":
            blob = ctx.blob_ids[a.arg]
            shape = belief.ml_shape(blob)
            moves = _move(picker, NEUTRAL, Robot.PICKER) + _move(
                catcher, cavity(shape), Robot.CATCHER
            )
            return (*moves, Insert(blob, shape))
        case _:
            return ()
