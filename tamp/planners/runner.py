"""Run any registered planner on an instance, isolated, and validate what it returns.

Each solve runs in a child process that leads its own process group, so a planner
that crashes, hangs or ignores its timeout (tamer, pyperplan) is killed with all its
subprocesses and never takes the caller down. The child inherits the instance and its
belief graph (a fork: nothing is serialised; the graph, with its Sinkhorn runs, is computed
once per solve, here, for the encoding and the validation alike) and sends back plain
action names; the parent re-binds them to
the real-cost classical problem and replays them with UP's ``SequentialPlanValidator``:
the status and cost reported are the validated ones, a plan that fails validation is
``invalid-plan``, and the plan comes back as typed domain actions.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import resource
import shutil
import tempfile
import time
import warnings
from dataclasses import dataclass, replace
from multiprocessing.connection import Connection
from typing import Any

from unified_planning.engines import SequentialPlanValidator, ValidationResultStatus
from unified_planning.model import Problem
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import OneshotPlanner, get_environment

from tamp.domain.actions import Action
from tamp.domain.instance import Instance
from tamp.encodings.classical import encode_classical
from tamp.encodings.contexts import BeliefGraph, belief_graph
from tamp.encodings.costs import CostMode
from tamp.encodings.ground import GroundAction, to_domain
from tamp.encodings.htn import encode_htn
from tamp.encodings.split import original_name
from tamp.errors import UnsupportedError
from tamp.planners.registry import PlannerSpec, get_planner
from tamp.planners.results import PlanResult, Status
from tamp.processes import guard_group, kill_tree, watch_pipe

# Extra seconds a planner gets beyond its timeout before its process group is killed.
GRACE_S = 5.0
SERVER_GONE = "UNAVAILABLE:"
"""gRPC's status in the error of an engine whose server process died or closed its socket."""


def setup_environment(engine: str | None = None) -> None:
    """Register the engines UP's defaults miss (idempotent) and silence the banners."""
    env = get_environment()
    env.credits_stream = None
    with warnings.catch_warnings():
        # up_lpg imports pkg_resources, deprecated but pinned on purpose (pyproject.toml).
        warnings.filterwarnings("ignore", message="pkg_resources is deprecated")
        names = set(env.factory.engines)
    if "aries-opt" not in names:
        env.factory.add_engine("aries-opt", "up_aries", "AriesOpt")
    if "lpg" not in names:
        env.factory.add_engine("lpg", "up_lpg.lpg_planner", "LPGEngine")
    if engine == "tamp-htn" and engine not in names:
        from tamp.planners.htn_engine import register

        register(env)


def encode(
    inst: Instance, encoding: str, mode: CostMode, graph: BeliefGraph | None = None
) -> Problem:
    if encoding == "htn":
        return encode_htn(inst, mode, graph)
    return encode_classical(inst, mode, graph)


@dataclass(frozen=True)
class _ChildResult:
    engine_status: str
    actions: tuple[GroundAction, ...] | None
    engine_time_s: float | None
    message: str


def _solve_here(
    inst: Instance, graph: BeliefGraph, spec: PlannerSpec, encoding: str, timeout: float
) -> _ChildResult:
    setup_environment(spec.engine)
    problem = encode(inst, encoding, spec.costs, graph)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # kind warnings: we checked the kind ourselves
        with OneshotPlanner(name=spec.engine) as planner:
            if not planner.supports(problem.kind):
                return _ChildResult(
                    "UNSUPPORTED_PROBLEM", None, None, f"{spec.engine} does not support this kind"
                )
            result = planner.solve(problem, timeout=timeout)
    plan = result.plan
    if plan is not None and hasattr(plan, "action_plan"):
        plan = plan.action_plan  # a HierarchicalPlan: keep its primitive actions
    actions = None
    if plan is not None:
        actions = tuple(
            GroundAction(original_name(a.action.name), tuple(str(p) for p in a.actual_parameters))
            for a in plan.actions
        )
    t = result.metrics.get("engine_internal_time") if result.metrics else None
    log = " | ".join(str(m.message)[-300:] for m in (result.log_messages or [])[-2:])
    return _ChildResult(result.status.name, actions, float(t) if t else None, log)


def _child(conn: Connection, inst: Instance, graph: BeliefGraph, planner: str, encoding: str,
           timeout: float, memory_mb: int | None, workdir: str,
           watch: tuple[int, int]) -> None:  # fmt: skip
    os.setsid()  # lead a new process group, so the parent can kill our planner subprocesses
    guard_group(*watch, workdir)  # and die, group and all, with the parent however it ends
    # Some engines leave files in the working directory (Fast Downward's output.sas);
    # the parent removes this directory once the whole group is gone.
    os.chdir(workdir)
    os.environ["TMPDIR"] = workdir  # engines' own temporary files go with it
    tempfile.tempdir = workdir
    if memory_mb:
        limit = memory_mb * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        out: Any = _solve_here(inst, graph, get_planner(planner), encoding, timeout)
    except MemoryError:
        out = _ChildResult("MEMOUT", None, None, "out of memory")
    except BaseException as e:  # anything an engine throws is a crash of that run
        out = _ChildResult("INTERNAL_ERROR", None, None, f"{type(e).__name__}: {e}"[:2000])
    conn.send(out)
    conn.close()


_STATUS = {
    "SOLVED_OPTIMALLY": Status.OPTIMAL,
    "SOLVED_SATISFICING": Status.SOLVED,
    "UNSOLVABLE_PROVEN": Status.UNSOLVABLE,
    "UNSOLVABLE_INCOMPLETELY": Status.UNSOLVABLE,
    "TIMEOUT": Status.TIMEOUT,
    "MEMOUT": Status.MEMOUT,
    "INTERNAL_ERROR": Status.CRASH,
    "UNSUPPORTED_PROBLEM": Status.UNSUPPORTED,
    "INTERMEDIATE": Status.SOLVED,
}


def solve(
    inst: Instance,
    planner: str,
    encoding: str = "classical",
    timeout: float = 60.0,
    memory_mb: int | None = None,
) -> PlanResult:
    """Solve ``inst`` with a registered planner and return the validated result.

    An engine whose server went away mid-call (``SERVER_GONE`` in its error: aries-opt's
    gRPC server, about once in a few hundred calls here) is tried once more within what is
    left of ``timeout``: that is a transport failure, not the planner's answer."""
    spec = get_planner(planner)
    spec.check(encoding)
    if spec.kind == "policy":
        raise UnsupportedError(f"{planner} is an online policy: run it with tamp run or evaluate")
    start = time.perf_counter()
    graph = belief_graph(inst)  # once: the child encodes with it, the validation reuses it
    result = _attempt(inst, graph, spec, encoding, timeout, memory_mb, start)
    left = timeout - (time.perf_counter() - start)
    if result.status is Status.CRASH and SERVER_GONE in result.message and left > 1.0:
        again = _attempt(inst, graph, spec, encoding, left, memory_mb, time.perf_counter())
        note = "retried once: the engine's server went away on the first call"
        result = replace(
            again,
            wall_time_s=time.perf_counter() - start,
            message=f"{again.message} ({note})" if again.message else note,
        )
    return result


def _attempt(
    inst: Instance,
    graph: BeliefGraph,
    spec: PlannerSpec,
    encoding: str,
    timeout: float,
    memory_mb: int | None,
    start: float,
) -> PlanResult:
    """One call of the planner in its own process group (see ``solve``); its wall time
    counts from ``start``."""
    planner = spec.name
    ctx = mp.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    workdir = tempfile.mkdtemp(prefix="tamp-plan-")
    watch = watch_pipe()
    proc = ctx.Process(
        target=_child,
        args=(send, inst, graph, planner, encoding, timeout, memory_mb, workdir, watch),
    )
    child: _ChildResult | None = None
    try:  # every way out (an answer, the hard limit, Ctrl-C, SIGTERM) kills the group
        proc.start()
        os.close(watch[0])
        send.close()
        if recv.poll(timeout + GRACE_S):
            try:
                child = recv.recv()
            except EOFError:  # the child died before it could answer
                child = None
    finally:
        _kill_group(proc)
        os.close(watch[1])  # the watchdog ends too
        recv.close()
        shutil.rmtree(workdir, ignore_errors=True)
    wall = time.perf_counter() - start
    if child is None:
        timed_out = wall >= timeout + GRACE_S - 0.5
        code = proc.exitcode
        child = _ChildResult(
            "TIMEOUT" if timed_out else "INTERNAL_ERROR",
            None,
            None,
            "killed at the hard time limit" if timed_out else f"planner process died (exit {code})",
        )
    return _result(inst, graph, spec, encoding, child, wall)


def _kill_group(proc: mp.process.BaseProcess) -> None:
    """The child, its group and every descendant (UP runs engines in sessions of their own)."""
    if proc.pid is not None:
        kill_tree(proc.pid)
    proc.join(5)


def _result(inst: Instance, graph: BeliefGraph, spec: PlannerSpec, encoding: str,
            child: _ChildResult, wall: float) -> PlanResult:  # fmt: skip
    status = _STATUS.get(child.engine_status, Status.CRASH)
    if status is Status.OPTIMAL and not spec.optimal:
        status = Status.SOLVED  # e.g. pyperplan-style "optimal" for plan length only
    plan: tuple[Action, ...] = ()
    encoded: tuple[GroundAction, ...] = ()
    cost = None
    message = child.message
    if child.actions is not None:
        encoded = child.actions
        ok, cost, reason = validate(inst, child.actions, graph)
        if ok:
            plan = tuple(to_domain(a) for a in child.actions)
        else:
            status, cost, message = Status.INVALID_PLAN, None, reason
    elif status.has_plan:
        status, message = Status.CRASH, "the engine reported success without a plan"
    return PlanResult(
        status=status,
        planner=spec.name,
        encoding=encoding,
        plan=plan,
        encoded_plan=encoded,
        cost=cost,
        wall_time_s=wall,
        engine_time_s=child.engine_time_s,
        engine_status=child.engine_status,
        cost_blind=spec.cost_blind,
        message=message,
    )


def validate(
    inst: Instance, actions: tuple[GroundAction, ...], graph: BeliefGraph | None = None
) -> tuple[bool, float | None, str]:
    """Replay ``actions`` on the real-cost classical encoding: (valid, cost, reason).

    ``graph``: the instance's belief graph, when the caller has it already."""
    problem = encode_classical(inst, "real", graph)
    try:
        plan = SequentialPlan(
            [
                ActionInstance(problem.action(a.name), [problem.object(o) for o in a.args])
                for a in actions
            ]
        )
    except Exception as e:  # a name the encoding does not have
        return False, None, f"plan does not bind to the encoding: {e}"
    result = SequentialPlanValidator().validate(problem, plan)
    if result.status != ValidationResultStatus.VALID:
        bad = result.inapplicable_action
        return False, None, f"invalid plan ({result.reason}): {bad}"
    (value,) = result.metric_evaluations.values()
    return True, float(value), ""
