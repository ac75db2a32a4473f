"""Cost-optimal total-order HTN search: depth-first branch and bound over ground networks.

A search node is ``(state, network, g)``: the state is an int bitset of facts and the network
is a tuple of ground task ids with the next task *last* (so both popping and pushing a
method's subtasks are one slice plus one concatenation).  Primitive tasks at the front of the
network are applied inline; a compound task branches over its applicable ground methods, in
increasing order of their lower bound.  A node is pruned when ``g + h >= best`` where ``h`` is
the sum over the network of an admissible lower bound per task: the cheapest decomposition
ignoring preconditions, computed by a Knuth/Dijkstra fixpoint over the method graph (exact
for recursive HTNs; tasks with no finite decomposition are dead and removed).  Duplicate
detection keeps the best ``g`` per ``(state, network)`` and prunes revisits with ``g >= best
g``, which also cuts loops that add nothing.  Before searching, a reachability fixpoint drops
actions and methods whose preconditions need a fact no reachable action can add (or delete).

Where the time goes (cProfile, this machine; see also the engine's metrics): on the largest UP
test cases the cost is dominated by grounding, not search.  IPC-2020 Monroe (99k ground
actions, 90k methods) spends ~3 s grounding: ~60 % evaluating compiled precondition closures
for candidate bindings (the domain is mostly dynamic, so static pruning bites little) and
~20 % building DNFs and ground records; preparation (reachability + bounds) ~0.4 s; the search
itself ~0.05 s.  On Childsnack (1.1k actions, 11k methods) grounding is 0.5 s and search
0.02 s.  The inner search loop costs about 2 µs per primitive step and 3 µs per method tried
(bit tests and a tuple concatenation); the duplicate table is the main memory cost.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from tamp.planners.htn_engine.grounding import Dnf, GroundProblem

INF = math.inf


@dataclass
class Tables:
    """Search-ready arrays derived from a :class:`GroundProblem` (costs scaled to ints)."""

    gp: GroundProblem
    scale: int  # ground costs were multiplied by this to make them integers
    cost: list[int]
    action_pre: list[Dnf]  # viable disjuncts only
    task_lb: list[float]
    method_lb: list[float]
    # per task: (method id, pre, reversed subtasks, lower bound), sorted by *decreasing*
    # bound, the order in which they are pushed on the stack
    options: list[tuple[tuple[int, Dnf, tuple[int, ...], float], ...]]
    live_actions: int
    live_methods: int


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


def _viable(pre: Dnf, can_true: int, can_false: int) -> Dnf:
    return tuple((p, n) for p, n in pre if not (p & ~can_true) and not (n & ~can_false))


def prepare(gp: GroundProblem) -> Tables:
    """Prune by reachability to a fixpoint, then compute bounds and method order."""
    scale, cost = _scale([a.cost for a in gp.actions])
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
        new_a = [_viable(p, can_true, can_false) for p in a_pre]
        new_m = [_viable(p, can_true, can_false) for p in m_pre]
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
        task_lb=task_lb,
        method_lb=method_lb,
        options=options,
        live_actions=sum(used),
        live_methods=sum(1 for v in method_lb if v != INF),
    )


@dataclass
class Solution:
    cost: int  # scaled; divide by ``Tables.scale``
    trace: list[int]  # ground method ids in the order they were applied (pre-order)


@dataclass
class SearchStats:
    expanded: int = 0
    duplicates: int = 0
    solutions: int = 0
    timed_out: bool = False
    depth_cut: bool = False

    @property
    def complete(self) -> bool:
        return not (self.timed_out or self.depth_cut)


def _holds(state: int, pre: Dnf) -> bool:
    for p, n in pre:
        if state & p == p and not state & n:
            return True
    return False


class BranchAndBound:
    """Depth-first branch and bound; :meth:`solutions` yields each strictly cheaper plan."""

    def __init__(
        self,
        tables: Tables,
        depth_limit: int = 10_000,
        deadline: float | None = None,
        first_only: bool = False,
    ) -> None:
        self.t = tables
        self.depth_limit = depth_limit
        self.deadline = deadline
        self.first_only = first_only
        self.stats = SearchStats()

    def solutions(self) -> Iterator[Solution]:
        t, st = self.t, self.stats
        gp = t.gp
        options, task_lb, goal = t.options, t.task_lb, gp.goal
        # per action: (pos, neg, other disjuncts or None, keep mask, add mask, cost)
        acts = [
            (pre[0][0], pre[0][1], pre if len(pre) > 1 else None, ~a.delete, a.add, c)
            if pre
            else (0, 0, (), 0, 0, 0)
            for a, pre, c in zip(gp.actions, t.action_pre, t.cost, strict=True)
        ]
        if task_lb[gp.root] == INF:
            return
        deadline, limit, first_only = self.deadline, self.depth_limit, self.first_only
        best: float = INF
        seen: dict[tuple[int, tuple[int, ...]], int] = {}
        stack: list[tuple[int, tuple[int, ...], int, float, Any, int]] = [
            (gp.init, (gp.root,), 0, task_lb[gp.root], None, 0)
        ]
        expanded = duplicates = 0
        clock = time.perf_counter
        try:
            while stack:
                state, net, g, h, trace, depth = stack.pop()
                if g + h >= best:
                    continue
                expanded += 1
                if not expanded & 1023 and deadline is not None and clock() > deadline:
                    st.timed_out = True
                    break
                key = (state, net)
                old = seen.get(key)
                if old is not None and old <= g:
                    duplicates += 1
                    continue
                seen[key] = g
                i = len(net) - 1
                while i >= 0:  # apply the primitive prefix of the network inline
                    x = net[i]
                    if x >= 0:
                        break
                    pos, neg, alt, keep, add, c = acts[~x]
                    if (state & pos != pos or state & neg) and (
                        alt is None or not _holds(state, alt)
                    ):
                        break
                    state = (state & keep) | add
                    g += c
                    h -= c
                    i -= 1
                else:
                    if _holds(state, goal) and g < best:
                        best = g
                        st.solutions += 1
                        steps: list[int] = []
                        node = trace
                        while node is not None:
                            steps.append(node[0])
                            node = node[1]
                        steps.reverse()
                        yield Solution(g, steps)
                        if first_only:
                            break
                    continue
                task = net[i]
                if task < 0:  # inapplicable action: dead end
                    continue
                if depth >= limit:
                    st.depth_cut = True
                    continue
                rest = net[:i]
                h_rest = h - task_lb[task]
                bound = best - g
                for m, pre, sub, lb in options[task]:
                    if h_rest + lb >= bound:
                        continue
                    pos, neg = pre[0]
                    if (state & pos != pos or state & neg) and (
                        len(pre) == 1 or not _holds(state, pre)
                    ):
                        continue
                    stack.append((state, rest + sub, g, h_rest + lb, (m, trace), depth + 1))
        finally:  # also when the consumer stops early
            st.expanded += expanded
            st.duplicates += duplicates
