"""Interleaved planning and execution (thesis Algorithms 2 and 3) with an event log.

Plan from the live belief; then, per action: check its precondition on the live
belief, execute it in the world, update the belief, and compare the outcome with what
the plan assumed (the grasp held, the user confirmed the guessed shape, the piece
fitted). Any failed precondition or surprise ends the plan and the executive replans
from the belief it now has, until every piece is inserted or the replanning budget
is spent, or the world reports a piece lost (``Outcome.lost``: no replan can finish the kit).

Beyond the domain's preconditions, forced failures (end of thesis 4.3.4; the rule is
in docs/domain-rules.md), chosen by ``ExecutiveConfig.forced_failures``:

- ``thesis`` (default): on the live belief, an insertion without asking fails whenever
  eta(d) >= (1 + zeta)/2, and receive_feedback fails whenever eta(d) < (1 + zeta)/2
  unless b_min forces the question. Each forced failure becomes knowledge for the
  replan (``init.must_ask`` / ``init.never_ask``: the encodings then allow only the
  other way), so every planner, cost-blind ones included, ends up doing what eq. 4.22
  says instead of looping to the replanning budget.
- ``rise``: only an insertion without asking fails, and only when the blob's entropy
  rose to the threshold since the plan was made (the replanner has seen the new
  entropy, so a planner that still inserts directly is obeyed).
- ``off``: no forced failures.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal, assert_never

from tamp import belief as bq
from tamp.belief.state import BeliefState
from tamp.domain.actions import (
    Action,
    AssumePose,
    Insert,
    ObserveTable,
    Pick,
    ReceiveFeedback,
    ShowBlob,
)
from tamp.domain.instance import Instance
from tamp.domain.observations import Outcome
from tamp.errors import InstanceError
from tamp.executive.events import (
    ActionEvent,
    EndEvent,
    Episode,
    EpisodeSummary,
    Event,
    ObservationEvent,
    OutcomeEvent,
    PlanEvent,
    ReplanEvent,
    ReplanReason,
    belief_event,
)
from tamp.planners.pomdp.config import DecisionBudget, PomcpConfig
from tamp.planners.registry import get_planner
from tamp.planners.results import PlanResult, Status
from tamp.planners.runner import solve
from tamp.worlds.base import World

ForcedFailures = Literal["thesis", "rise", "off"]
FORCED_FAILURES: tuple[ForcedFailures, ...] = ("thesis", "rise", "off")


@dataclass(frozen=True)
class Replanning:
    """A plan-and-replan planner from the registry: which, on which encoding, with what
    limits (the runner kills it at ``timeout_s`` plus a grace)."""

    planner: str = "fast-downward"
    encoding: str = "classical"
    timeout_s: float = 60.0
    memory_mb: int | None = None


PlannerConfig = Replanning | PomcpConfig
"""How the executive decides: plan and replan, or ask an online policy at every step."""

SolveFn = Callable[[Instance, Replanning], PlanResult]
"""What plans for a plan-and-replan executive (by default ``solve_with``: the runner)."""


def solve_with(problem: Instance, planning: Replanning) -> PlanResult:
    """Solve with the runner: isolated, validated (``tamp.planners.runner.solve``)."""
    return solve(
        problem, planning.planner, planning.encoding, planning.timeout_s, planning.memory_mb
    )


@dataclass(frozen=True)
class ExecutiveConfig:
    """Which planner decides, with what limits.

    ``planner`` names a registry entry: a plan-and-replan planner gets ``encoding``,
    ``timeout_s`` and ``memory_mb``; an online policy (``pomcp``) gets ``budget`` per
    decision (default: the policy's) and ``seed``. ``planning`` is the typed configuration
    the executive runs. ``max_replans`` bounds replans (for a policy: surprises).
    """

    planner: str = "fast-downward"
    encoding: str = "classical"
    timeout_s: float = 60.0
    memory_mb: int | None = None
    max_replans: int = 20
    forced_failures: ForcedFailures = "thesis"
    budget: DecisionBudget | None = None
    seed: int = 0

    @property
    def planning(self) -> PlannerConfig:
        if get_planner(self.planner).kind == "policy":
            return PomcpConfig(self.planner, self.budget or DecisionBudget(), self.seed)
        return Replanning(self.planner, self.encoding, self.timeout_s, self.memory_mb)


@dataclass
class _Tally:
    """Mutable counters of one run (local to run_episode)."""

    events: list[Event] = field(default_factory=list)
    cost: float = 0.0
    steps: int = 0
    questions: int = 0
    table: int = 0
    shows: int = 0
    grasp_failures: int = 0
    insert_failures: int = 0
    wrong_answers: int = 0
    rotation_misses: int = 0
    forced: int = 0
    pose_failures: int = 0
    decisions: int = 0
    as_predicted: int = 0
    pose_risk: float = 0.0
    insert_attempts: int = 0
    planning_s: float = 0.0
    plans: int = 0
    replans: int = 0
    first_cost: float | None = None
    lost: str = ""
    """Why the episode cannot go on: a piece the world could not find again."""


def run_episode(
    world: World,
    config: ExecutiveConfig | None = None,
    solve_fn: SolveFn | None = None,
) -> Episode:
    """Run one episode in ``world`` (reset here, once) until success or failure.

    The executive starts from what ``reset`` returns and plans from its belief: neither
    ever holds the truth, which stays in the world. ``solve_fn`` replaces the runner for a
    plan-and-replan planner; an online policy is asked at every step instead.
    """
    cfg = config or ExecutiveConfig()
    planning = cfg.planning
    start = time.perf_counter()
    instance = world.reset()
    belief = BeliefState.from_instance(instance)
    t = _Tally()
    if isinstance(planning, PomcpConfig):
        belief, failure = _act_online(belief, world, planning, cfg, t)
    else:
        belief, failure = _plan_and_replan(belief, world, planning, cfg, solve_fn or solve_with, t)
    success = belief.done and not failure
    reasons = Counter(e.reason.value for e in t.events if isinstance(e, ReplanEvent))
    t.events.append(EndEvent(success, failure or "every piece inserted"))
    summary = EpisodeSummary(
        instance=instance.name,
        pieces=instance.n,
        planner=cfg.planner,
        encoding=ONLINE_ENCODING if isinstance(planning, PomcpConfig) else cfg.encoding,
        success=success,
        failure=failure,
        executed_cost=t.cost,
        first_plan_cost=t.first_cost,
        plans=t.plans,
        replans=t.replans,
        questions=t.questions,
        actions=t.steps,
        table_observations=t.table,
        shows=t.shows,
        grasp_failures=t.grasp_failures,
        insert_failures=t.insert_failures,
        wrong_answers=t.wrong_answers,
        rotation_misses=t.rotation_misses,
        planning_time_s=t.planning_s,
        wall_time_s=time.perf_counter() - start,
        replan_reasons=tuple(sorted(reasons.items())),
        forced_failures=t.forced,
        pose_failures=t.pose_failures,
        decisions=t.decisions,
        decisions_as_predicted=t.as_predicted,
        pose_risk=t.pose_risk,
        insert_attempts=t.insert_attempts,
    )
    return Episode(summary, tuple(t.events))


def _plan_and_replan(
    belief: BeliefState,
    world: World,
    planning: Replanning,
    cfg: ExecutiveConfig,
    plan_with: SolveFn,
    t: _Tally,
) -> tuple[BeliefState, str]:
    """Algorithms 2 and 3: plan, execute until a surprise, replan; the failure, or ""."""
    while not belief.done:
        if t.lost:
            return belief, t.lost
        if t.plans > cfg.max_replans:
            return belief, f"replanning budget of {cfg.max_replans} spent"
        problem = belief.to_instance()
        result = plan_with(problem, planning)
        t.plans += 1
        t.replans = max(0, t.plans - 1)
        t.planning_s += result.wall_time_s
        # A planner that ran out of time may still hand over its best validated plan.
        usable = result.status.has_plan or (result.status is Status.TIMEOUT and bool(result.plan))
        t.events.append(_plan_event(t.plans, result, None if usable else problem))
        if not usable:
            return belief, f"planning failed ({result.status.value}): {result.message[:200]}"
        if t.first_cost is None:
            t.first_cost = result.cost
        belief, replan = _execute_plan(belief, result.plan, world, t, cfg.forced_failures)
        if replan is not None:
            t.events.append(replan)
    return belief, ""


ONLINE_ENCODING = "pomdp"


def max_decisions(pieces: int) -> int:
    """A policy's decisions per episode before the executive gives up (a loop guard)."""
    return 20 * pieces + 20


def _act_online(
    belief: BeliefState, world: World, policy: PomcpConfig, cfg: ExecutiveConfig, t: _Tally
) -> tuple[BeliefState, str]:
    """Ask the policy for a macro at every step, execute it, and ask again; a surprise that
    cuts a macro short counts as a replan. The failure, or ""."""
    from tamp.planners.pomdp.policy import decide  # pomdp-py loads only for a policy

    limit = max_decisions(belief.base.n)
    while not belief.done:
        if t.lost:
            return belief, t.lost
        if t.replans > cfg.max_replans:
            return belief, f"replanning budget of {cfg.max_replans} spent"
        if t.plans >= limit:
            return belief, f"decision limit of {limit} reached"
        d = decide(belief, policy, t.plans)
        t.plans += 1
        t.planning_s += d.wall_time_s
        expected = d.expected_cost if math.isfinite(d.expected_cost) else None
        t.events.append(
            PlanEvent(t.plans, policy.planner, ONLINE_ENCODING, "solved", expected, d.actions,
                      d.wall_time_s, None, d.message)
        )  # fmt: skip
        if t.first_cost is None:
            t.first_cost = expected
        if not d.actions:
            return belief, f"the policy chose {d.macro}, which has no action"
        belief, replan = _execute_plan(belief, d.actions, world, t, cfg.forced_failures)
        if replan is not None and replan.reason is not ReplanReason.PLAN_EXHAUSTED:
            t.events.append(replan)
            t.replans += 1
    return belief, ""


def _plan_event(index: int, r: PlanResult, instance: Instance | None) -> PlanEvent:
    """``instance`` is given exactly when the result brought no usable plan."""
    note = r.message[:500] if instance is not None else ""
    if instance is None and not r.status.has_plan:
        note = "(best plan so far)"
    return PlanEvent(
        index=index,
        planner=r.planner,
        encoding=r.encoding,
        status=r.status.value,
        cost=r.cost,
        actions=r.plan,
        wall_time_s=r.wall_time_s,
        engine_time_s=r.engine_time_s,
        message=note,
        instance=instance,
    )


def _execute_plan(
    belief: BeliefState,
    plan: tuple[Action, ...],
    world: World,
    t: _Tally,
    forced: ForcedFailures = "thesis",
) -> tuple[BeliefState, ReplanEvent | None]:
    """Execute a plan until it ends or something calls for a replan."""
    planned = belief  # the belief the plan was made from
    t.events.append(belief_event(t.steps, belief, world, t.events))
    for action in plan:
        why = belief.check(action)
        if why is None and forced == "rise":
            why = _entropy_rose(action, belief, planned)
        if why:
            return belief, ReplanEvent(t.steps, ReplanReason.PRECONDITION, f"{action}: {why}")
        if forced == "thesis":
            lesson = _forced_failure(action, belief)
            if lesson is not None:
                t.forced += 1
                detail, belief = lesson
                return belief, ReplanEvent(
                    t.steps, ReplanReason.FORCED_FAILURE, f"{action}: {detail}"
                )
        _decision(action, belief, t)
        t.steps += 1
        cost = belief.cost(action)
        t.cost += cost
        t.events.append(ActionEvent(t.steps, action, cost))
        outcome = world.execute(action)
        after = belief.apply(action, outcome)
        _count(action, outcome, belief, t)
        _observe(action, outcome, after, t)
        replan = _compare(action, outcome, t)
        if isinstance(action, ReceiveFeedback):
            why = _inconsistent(belief, after, action.blob, outcome.answer)
            if why is not None:  # contradicts what failed insertions proved
                return belief, ReplanEvent(
                    t.steps, ReplanReason.INCONSISTENT_ANSWER, f"answer ignored: {why}"
                )
        t.events.append(belief_event(t.steps, after, world, t.events))  # for the replay
        belief = after
        if outcome.lost:  # no replan can finish the kit without the piece
            t.lost = f"{action}: {outcome.message}"
            return belief, replan
        if replan is not None:
            return belief, replan
    if belief.done:
        return belief, None
    return belief, ReplanEvent(t.steps, ReplanReason.PLAN_EXHAUSTED, "pieces remain")


def _inconsistent(
    before: BeliefState, after: BeliefState, blob: str, answer: str | None
) -> str | None:
    """Why the user's answer cannot be taken: it names a shape whose cavity the blob already
    failed to enter, or it leaves no consistent instance; None when it can."""
    if (blob, answer) in before.excluded:
        return f"{blob} already failed to go into the {answer} cavity"
    try:
        after.planning_instance  # noqa: B018 - validates the new commitment
    except InstanceError as e:
        return str(e)
    return None


def _direct(action: Action, belief: BeliefState) -> bool:
    """An insertion the user was not asked about (its pair is not committed)."""
    return isinstance(action, Insert) and (action.blob, action.shape) not in belief.committed


def _forced_failure(action: Action, belief: BeliefState) -> tuple[str, BeliefState] | None:
    """The thesis's forced failure of ``action`` on the live belief: (why, the lesson)."""
    if not isinstance(action, Insert | ReceiveFeedback):
        return None
    blob = action.blob
    threshold = bq.decision_threshold(belief.base.params)
    eta = belief.eta(blob)
    if _direct(action, belief) and eta >= threshold:
        why = f"eta({blob}) = {eta:.3f} >= {threshold:.3f}: ask before inserting"
        return why, belief.learn(must_ask=blob)
    if isinstance(action, ReceiveFeedback) and eta < threshold and not belief.feedback_forced(blob):
        why = f"eta({blob}) = {eta:.3f} < {threshold:.3f}: asking is pointless, insert"
        return why, belief.learn(never_ask=blob)
    return None


def _decision(action: Action, belief: BeliefState, t: _Tally) -> None:
    """Count an identity decision and whether eq. 4.22 on the live belief agrees with it."""
    match action:
        case ReceiveFeedback(blob=blob):
            asked = True
        case Insert(blob=blob) if _direct(action, belief):
            asked = False
        case _:  # a move, a look, or an insertion the user confirmed: no decision
            return
    eta = belief.eta(blob)
    ask = eta >= bq.decision_threshold(belief.base.params) or belief.feedback_forced(blob)
    t.decisions += 1
    t.as_predicted += ask == asked


def _entropy_rose(action: Action, now: BeliefState, planned: BeliefState) -> str | None:
    if not isinstance(action, Insert):
        return None
    blob, shape = action.blob, action.shape
    if (blob, shape) in now.committed:
        return None
    threshold = bq.decision_threshold(now.base.params)
    eta_now, eta_then = now.eta(blob), planned.eta(blob)
    if eta_now >= threshold > eta_then:
        return f"eta({blob}) rose from {eta_then:.3f} to {eta_now:.3f} >= {threshold:.3f}: ask"
    return None


def _count(action: Action, outcome: Outcome, before: BeliefState, t: _Tally) -> None:
    """Tally what happened; the world's diagnostics (a lie, a rotation miss) are counted,
    never acted on."""
    if outcome.dropped:  # the piece fell before the action did its part: nothing to count
        return
    match action:
        case ObserveTable():
            t.table += 1
        case ShowBlob():
            t.shows += 1
        case Pick():
            t.grasp_failures += not outcome.success
        case ReceiveFeedback():
            t.questions += 1
            t.wrong_answers += outcome.wrong_answer
        case Insert():
            t.insert_attempts += 1
            t.pose_risk += 1.0 - (1.0 - before.eps_rot) * (1.0 - before.eps_xyz)
            if not outcome.success:
                t.insert_failures += 1
                t.pose_failures += outcome.pose_error
            else:
                t.rotation_misses += outcome.rotation_miss
        case AssumePose():
            pass
        case _:
            assert_never(action)


def _observe(action: Action, outcome: Outcome, after: BeliefState, t: _Tally) -> None:
    if isinstance(action, ObserveTable) and outcome.table is not None:
        values: dict[str, Any] = {
            "k": after.k,
            "sigma": math.sqrt(after.position_var),
            "eps_xyz": after.eps_xyz,
            "centroids": {b: list(c) for b, c in after.centroids},
        }
        t.events.append(ObservationEvent(t.steps, "table", values))
    elif isinstance(action, ShowBlob):
        blob = action.blob
        estimate = after.rotation_estimate()
        values = {
            "blob": blob,
            "m": after.m,
            "eps_rot": after.eps_rot,
            "rotation_deg": outcome.rotation_deg,
            "estimate_deg": None if estimate is None else estimate[0],
            "similarity": dict(outcome.similarity),
            "ml_shape": after.ml_shape(blob),
            "eta": after.eta(blob),
        }
        t.events.append(ObservationEvent(t.steps, "show", values))


def _compare(action: Action, outcome: Outcome, t: _Tally) -> ReplanEvent | None:
    """The outcome event, and the replan it calls for when it is not what the plan assumed."""
    expected, actual, reason = "done", "done", None
    match action:
        case Pick():
            expected, actual = "grasp holds", "held" if outcome.success else "missed"
            reason = None if outcome.success else ReplanReason.GRASP_FAILED
        case ReceiveFeedback(shape=guess):
            expected, actual = guess, str(outcome.answer)
            reason = None if outcome.answer == guess else ReplanReason.WRONG_GUESS
        case Insert():
            expected, actual = "fits", "fitted" if outcome.success else "does not fit"
            if outcome.pose_error:
                actual = "missed the cavity (pose)"
            reason = None if outcome.success else ReplanReason.INSERT_FAILED
            if outcome.pose_error:
                reason = ReplanReason.POSE_MISS
        case AssumePose() | ObserveTable() | ShowBlob():
            if not outcome.success:
                actual = outcome.message or "failed"
                reason = ReplanReason.PRECONDITION
        case _:
            assert_never(action)
    if outcome.dropped:  # the hand lost its piece, whatever the action was doing
        actual, reason = "dropped", ReplanReason.DROPPED
    if outcome.message and (outcome.dropped or not isinstance(action, Insert)):
        actual = f"{actual} ({outcome.message})"
    t.events.append(
        OutcomeEvent(t.steps, action, outcome.success, expected, actual, reason is not None)
    )
    if reason is None:
        return None
    return ReplanEvent(t.steps, reason, f"{action}: expected {expected}, got {actual}")
