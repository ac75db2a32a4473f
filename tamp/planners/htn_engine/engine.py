"""``TampHTN``: the UP engine wrapping grounding and branch-and-bound search.

Results: a ``HierarchicalPlan`` (flat ``SequentialPlan`` plus the decomposition, keyed by
the subtask identifiers, so ``aries-val`` can check it).  Status ``SOLVED_OPTIMALLY`` when
the search finished with a metric, ``SOLVED_SATISFICING`` without a metric (the first plan
is returned) or when the depth limit cut the search, ``TIMEOUT`` (with the best plan so far,
if any) when ``timeout`` passed, ``UNSOLVABLE_PROVEN`` / ``UNSOLVABLE_INCOMPLETELY`` without
a plan.  Metrics (strings): ``engine_internal_time``, ``grounding_time``, ``prepare_time``,
ground and live action/method counts, ``nodes_expanded``, ``duplicates``, ``complete`` and
``cost`` (exact, as a fraction when real).

Claimed beyond the brief's minimum, because they are handled exactly: disjunctions and
quantifiers (DNF over finite types), object fluents, network constraints (static in UP) and
initial-network variables.  Numeric fluents are accepted as static data only; one changed by
an effect (a constant assignment, which the kind does not flag) is refused when grounding.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Iterator
from fractions import Fraction
from typing import IO, Any

import unified_planning as up
from unified_planning.engines import (
    Credits,
    Engine,
    OptimalityGuarantee,
    PlanGenerationResult,
    PlanGenerationResultStatus,
)
from unified_planning.engines.mixins import AnytimePlannerMixin, OneshotPlannerMixin
from unified_planning.engines.mixins.anytime_planner import AnytimeGuarantee
from unified_planning.exceptions import UPUnsupportedProblemTypeError
from unified_planning.model import ProblemKind
from unified_planning.model.htn import HierarchicalProblem
from unified_planning.plans import ActionInstance, HierarchicalPlan, SequentialPlan
from unified_planning.plans.hierarchical_plan import Decomposition, MethodInstance

from tamp.planners.htn_engine.grounding import ground
from tamp.planners.htn_engine.problem import GroundingTimeoutError, GroundProblem
from tamp.planners.htn_engine.search import BranchAndBound, Solution
from tamp.planners.htn_engine.tables import Tables, prepare

Status = PlanGenerationResultStatus

_FEATURES = {
    "PROBLEM_CLASS": ["HIERARCHICAL"],
    "HIERARCHICAL": [
        "TASK_ORDER_TOTAL",
        "METHOD_PRECONDITIONS",
        # non-temporal network constraints are static by construction and are evaluated
        # during grounding; initial-network variables are bound by enumeration
        "TASK_NETWORK_CONSTRAINTS",
        "INITIAL_TASK_NETWORK_VARIABLES",
    ],
    "TYPING": ["FLAT_TYPING", "HIERARCHICAL_TYPING"],
    "CONDITIONS_KIND": [
        "NEGATIVE_CONDITIONS",
        "DISJUNCTIVE_CONDITIONS",
        "EQUALITIES",
        "EXISTENTIAL_CONDITIONS",
        "UNIVERSAL_CONDITIONS",
    ],
    "EFFECTS_KIND": [
        "STATIC_FLUENTS_IN_BOOLEAN_ASSIGNMENTS",
        "STATIC_FLUENTS_IN_OBJECT_ASSIGNMENTS",
    ],
    # numeric fluents only as static data (preconditions, costs); an effect on one is refused
    # when grounding, since the kind cannot express "never assigned"
    "FLUENTS_TYPE": ["OBJECT_FLUENTS", "INT_FLUENTS", "REAL_FLUENTS"],
    "NUMBERS": ["BOUNDED_TYPES"],
    "PROBLEM_TYPE": ["SIMPLE_NUMERIC_PLANNING"],
    "QUALITY_METRICS": ["ACTIONS_COST", "PLAN_LENGTH"],
    "ACTIONS_COST_KIND": [
        "STATIC_FLUENTS_IN_ACTIONS_COST",
        "INT_NUMBERS_IN_ACTIONS_COST",
        "REAL_NUMBERS_IN_ACTIONS_COST",
    ],
}


def _supported_kind() -> ProblemKind:
    kind = ProblemKind(version=2)
    for group, features in _FEATURES.items():
        for f in features:
            getattr(kind, f"set_{group.lower()}")(f)
    return kind


_KIND = _supported_kind()


class TampHTN(Engine, OneshotPlannerMixin, AnytimePlannerMixin):
    """Cost-optimal SHOP-style planner for total-order hierarchical problems.

    :param depth_limit: maximal number of method applications on one search path; a search
        cut by it is reported as incomplete (no optimality claim).
    :param context_bound: use the state-aware lower bound (:class:`~.search.ContextBound`)
        when the task graph is acyclic and there is a metric; off, only the static bound.
    """

    def __init__(
        self, depth_limit: int = 10_000, context_bound: bool = True, **kwargs: Any
    ) -> None:
        Engine.__init__(self)
        OneshotPlannerMixin.__init__(self)
        AnytimePlannerMixin.__init__(self)
        if depth_limit < 1:
            raise ValueError("depth_limit must be positive")
        if kwargs:
            raise ValueError(f"unknown tamp-htn parameters: {sorted(kwargs)}")
        self._depth_limit = depth_limit
        self._context_bound = context_bound

    @property
    def name(self) -> str:
        return "tamp-htn"

    @staticmethod
    def supported_kind() -> ProblemKind:
        return _KIND.clone()

    @staticmethod
    def supports(problem_kind: ProblemKind) -> bool:
        return problem_kind <= _KIND

    @staticmethod
    def satisfies(optimality_guarantee: OptimalityGuarantee) -> bool:
        return optimality_guarantee in (
            OptimalityGuarantee.SOLVED_OPTIMALLY,
            OptimalityGuarantee.SATISFICING,
        )

    @staticmethod
    def ensures(anytime_guarantee: AnytimeGuarantee) -> bool:
        return anytime_guarantee == AnytimeGuarantee.INCREASING_QUALITY

    @staticmethod
    def get_credits(**kwargs: Any) -> Credits | None:
        return None

    def _solve(
        self,
        problem: up.model.AbstractProblem,
        heuristic: Callable[[up.model.state.State], float | None] | None = None,
        timeout: float | None = None,
        output_stream: IO[str] | None = None,
    ) -> PlanGenerationResult:
        if heuristic is not None:
            warnings.warn("tamp-htn ignores the heuristic argument", stacklevel=2)
        # without ``anytime`` the run yields exactly one, final, result
        return list(self._run(problem, timeout, output_stream))[-1]

    def _get_solutions(
        self,
        problem: up.model.AbstractProblem,
        timeout: float | None = None,
        output_stream: IO[str] | None = None,
    ) -> Iterator[PlanGenerationResult]:
        return self._run(problem, timeout, output_stream, anytime=True)

    # ---------------------------------------------------------------------------------

    def _run(
        self,
        problem: up.model.AbstractProblem,
        timeout: float | None,
        output_stream: IO[str] | None,
        anytime: bool = False,
    ) -> Iterator[PlanGenerationResult]:
        start = time.perf_counter()
        deadline = None if timeout is None else start + timeout
        if not isinstance(problem, HierarchicalProblem):
            raise UPUnsupportedProblemTypeError("tamp-htn solves HierarchicalProblem only")
        if not self.skip_checks and not self.supports(problem.kind):
            raise UPUnsupportedProblemTypeError(f"{self.name} cannot solve {problem.name}")
        metrics: dict[str, str] = {}
        try:
            gp = ground(problem, deadline)
        except GroundingTimeoutError:
            metrics["engine_internal_time"] = f"{time.perf_counter() - start:.6f}"
            yield PlanGenerationResult(Status.TIMEOUT, None, self.name, metrics=metrics)
            return
        t0 = time.perf_counter()
        tables = prepare(gp)
        metrics.update(
            grounding_time=f"{gp.grounding_time:.6f}",
            prepare_time=f"{time.perf_counter() - t0:.6f}",
            ground_actions=str(len(gp.actions)),
            ground_methods=str(len(gp.methods)),
            ground_tasks=str(len(gp.tasks)),
            live_actions=str(tables.live_actions),
            live_methods=str(tables.live_methods),
            facts=str(len(gp.fact_keys)),
        )
        # without a metric any plan is as good as another: stop at the first
        first_only = not gp.has_metric
        search = BranchAndBound(
            tables,
            self._depth_limit,
            deadline,
            first_only=first_only,
            context=self._context_bound and not tables.recursive and not first_only,
        )
        best: Solution | None = None
        plan: HierarchicalPlan | None = None  # built for ``best`` only when it is reported
        for best in search.solutions():
            plan = None
            if output_stream is not None:
                output_stream.write(f"tamp-htn: plan of cost {_cost(gp, tables, best)}\n")
            if anytime:
                plan = _plan(problem, gp, best.trace)
                info = dict(metrics, cost=_cost(gp, tables, best))
                yield PlanGenerationResult(Status.INTERMEDIATE, plan, self.name, metrics=info)
        stats = search.stats
        metrics.update(
            engine_internal_time=f"{time.perf_counter() - start:.6f}",
            nodes_expanded=str(stats.expanded),
            duplicates=str(stats.duplicates),
            complete=str(stats.complete),
        )
        if best is not None:
            metrics["cost"] = _cost(gp, tables, best)
            if plan is None:
                plan = _plan(problem, gp, best.trace)
            if stats.timed_out:
                status = Status.TIMEOUT
            elif gp.has_metric and stats.complete:
                status = Status.SOLVED_OPTIMALLY
            else:
                status = Status.SOLVED_SATISFICING
            yield PlanGenerationResult(status, plan, self.name, metrics=metrics)
        else:
            if stats.timed_out:
                status = Status.TIMEOUT
            elif stats.complete:
                status = Status.UNSOLVABLE_PROVEN
            else:
                status = Status.UNSOLVABLE_INCOMPLETELY
            yield PlanGenerationResult(status, None, self.name, metrics=metrics)


def _cost(gp: GroundProblem, tables: Tables, sol: Solution) -> str:
    return str(Fraction(sol.cost, tables.scale)) if gp.has_metric else "0"


def _plan(problem: HierarchicalProblem, gp: GroundProblem, trace: list[int]) -> HierarchicalPlan:
    """Rebuild the decomposition tree from the pre-order list of applied ground methods."""
    em = problem.environment.expression_manager
    objs = [em.ObjectExp(o) for o in gp.objects]
    actions: list[ActionInstance] = []
    steps = iter(trace)
    root: list[Any] = [next(steps), 0, {}]  # frame: ground method, next subtask, decomposition
    stack = [root]
    while stack:
        frame = stack[-1]
        gm = gp.methods[frame[0]]
        if frame[1] == len(gm.subtasks):
            stack.pop()
            if stack:
                parent = stack[-1]
                assert gm.method is not None
                params = tuple(objs[i] for i in gm.args)
                instance = MethodInstance(gm.method, params, Decomposition(frame[2]))
                parent[2][gp.methods[parent[0]].idents[parent[1]]] = instance
                parent[1] += 1
            continue
        sub = gm.subtasks[frame[1]]
        if sub < 0:
            ga = gp.actions[~sub]
            ai = ActionInstance(ga.action, tuple(objs[i] for i in ga.args))
            actions.append(ai)
            frame[2][gm.idents[frame[1]]] = ai
            frame[1] += 1
        else:
            stack.append([next(steps), 0, {}])
    return HierarchicalPlan(SequentialPlan(actions, problem.environment), Decomposition(root[2]))
