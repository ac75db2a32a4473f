"""Search-ready tables of a ground HTN problem: reachability pruning to a fixpoint, the
static lower bound of every task and method, and the method order.

The static bound of a task is its cheapest decomposition ignoring preconditions, a
Knuth/Dijkstra fixpoint over the method graph (exact under recursion; tasks without a
finite decomposition are dead). Before the search, a reachability fixpoint drops actions
and methods whose preconditions need a fact that no reachable action can add (or delete).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction

from tamp.planners.htn_engine.formulas import Dnf
from tamp.planners.htn_engine.problem import GroundProblem

INF = math.inf


@dataclass
class Tables:
    """Search-ready arrays derived from a :class:`GroundProblem` (costs scaled to ints)."""

    gp: GroundProblem
    scale: int  # ground costs were multiplied by this to make them integers
    cost: list[int]
    action_pre: list[Dnf]  # viable disjuncts only
    goal: Dnf  # viable disjuncts only; empty: unsolvable
    task_lb: list[float]
    method_lb: list[float]
    # per task: (method id, pre, reversed subtasks, lower bound), sorted by *decreasing*
    # bound, the order in which they are pushed on the stack
    options: list[tuple[tuple[int, Dnf, tuple[int, ...], float], ...]]
    live_actions: int
    live_methods: int
    recursive: bool  # some task reachable from the root can occur below itself


def _scale(costs: list[int | Fraction]) -> tuple[int, list[int]]:
    scale = 1
    for c in costs:
        if isinstance(c, Fraction):
            scale = math.lcm(scale, c.denominator)
    return scale, [int(c * scale) for c in costs]


def lower_bounds(
    gp: GroundProblem, cost: list[int], live: list[bool]
) -> tuple[list[float], list[float]]:
    """Cheapest decomposition cost per task and per method, ignoring preconditions.

    Knuth's generalisation of Dijkstra: a method's value is known once all its compound
    subtasks are settled, and tasks are settled in increasing order of value, so recursion
    and zero-cost cycles are handled exactly.  Tasks never settled get ``inf`` (dead).
    """
    task_lb = [INF] * len(gp.tasks)
    method_lb = [INF] * len(gp.methods)
    waiting = [0] * len(gp.methods)
    users: list[list[int]] = [[] for _ in gp.tasks]
    heap: list[tuple[float, int]] = []

    def settle(m: int) -> None:
        total: float = 0
        for s in gp.methods[m].subtasks:
            total += cost[~s] if s < 0 else task_lb[s]
        method_lb[m] = total
        heapq.heappush(heap, (total, gp.methods[m].task))

    for m, gm in enumerate(gp.methods):
        if not live[m]:
            continue
        for s in gm.subtasks:
            if s >= 0:
                users[s].append(m)  # once per occurrence, matching ``waiting``
                waiting[m] += 1
        if waiting[m] == 0:
            settle(m)
    while heap:
        v, t = heapq.heappop(heap)
        if task_lb[t] != INF:
            continue
        task_lb[t] = v
        for m in users[t]:
            waiting[m] -= 1
            if waiting[m] == 0:
                settle(m)
    return task_lb, method_lb


def _viable(pres: list[Dnf], can_true: int, can_false: int) -> list[Dnf]:
    """Drop the disjuncts needing a fact that can never become true (or false)."""
    never_true, never_false = ~can_true, ~can_false
    cache: dict[Dnf, Dnf] = {}
    out = []
    for pre in pres:
        r = cache.get(pre)
        if r is None:
            r = tuple((p, n) for p, n in pre if not (p & never_true or n & never_false))
            cache[pre] = r
        out.append(r)
    return out


def prepare(gp: GroundProblem) -> Tables:
    """Prune by reachability to a fixpoint, then compute bounds and method order.

    Without a metric every action costs 1 here: the bounds then order methods by the size
    of their smallest decomposition, which keeps a depth-first search out of left recursion.
    """
    if gp.has_metric:
        scale, cost = _scale([a.cost for a in gp.actions])
    else:
        scale, cost = 1, [1] * len(gp.actions)
    universe = (1 << len(gp.fact_keys)) - 1
    a_pre = [a.pre for a in gp.actions]
    m_pre = [m.pre for m in gp.methods]
    while True:
        live = [
            bool(m_pre[i]) and all(s >= 0 or a_pre[~s] for s in gm.subtasks)
            for i, gm in enumerate(gp.methods)
        ]
        task_lb, method_lb = lower_bounds(gp, cost, live)
        # the actions used below the root through methods with a finite bound
        used = [False] * len(gp.actions)
        seen = [False] * len(gp.tasks)
        seen[gp.root] = True
        todo = [gp.root]
        while todo:
            t = todo.pop()
            for m in gp.tasks[t].methods:
                if method_lb[m] == INF:
                    continue
                for s in gp.methods[m].subtasks:
                    if s < 0:
                        used[~s] = True
                    elif not seen[s]:
                        seen[s] = True
                        todo.append(s)
        can_true, can_false = gp.init, universe & ~gp.init
        for i, a in enumerate(gp.actions):
            if used[i]:
                can_true |= a.add
                can_false |= a.delete
        new_a = _viable(a_pre, can_true, can_false)
        new_m = _viable(m_pre, can_true, can_false)
        if new_a == a_pre and new_m == m_pre:
            break
        a_pre, m_pre = new_a, new_m
    options = []
    for gt in gp.tasks:
        ms = [m for m in gt.methods if method_lb[m] != INF]
        # stable sort: among equal bounds the domain's method order is kept (popped first)
        ms.sort(key=lambda m: method_lb[m])
        options.append(
            tuple((m, m_pre[m], gp.methods[m].subtasks[::-1], method_lb[m]) for m in reversed(ms))
        )
    return Tables(
        gp=gp,
        scale=scale,
        cost=cost,
        action_pre=a_pre,
        goal=_viable([gp.goal], can_true, can_false)[0],
        task_lb=task_lb,
        method_lb=method_lb,
        options=options,
        live_actions=sum(used),
        live_methods=sum(1 for v in method_lb if v != INF),
        recursive=_has_cycle(gp.root, options),
    )


def _has_cycle(
    root: int, options: list[tuple[tuple[int, Dnf, tuple[int, ...], float], ...]]
) -> bool:
    """Whether the task graph below ``root`` (through live methods) has a cycle."""
    state = [0] * len(options)  # 0 new, 1 on the DFS path, 2 done
    stack: list[tuple[int, Iterator[int]]] = []

    def children(t: int) -> Iterator[int]:
        return (s for _, _, sub, _ in options[t] for s in sub if s >= 0)

    state[root] = 1
    stack.append((root, children(root)))
    while stack:
        t, it = stack[-1]
        for c in it:
            if state[c] == 1:
                return True
            if state[c] == 0:
                state[c] = 1
                stack.append((c, children(c)))
                break
        else:
            state[t] = 2
            stack.pop()
    return False
