"""Cost-optimal total-order HTN search: depth-first branch and bound over ground networks.

A node is ``(state, network, g)``: the state is an int bitset of facts, the network a
hash-consed cons list of ground tasks (one int, so duplicate detection stays cheap however
long it grows).  Primitive tasks at the front are applied inline; a compound task branches
over its applicable ground methods in increasing order of their static bound.  Pruning uses
``g + h >= best``:

* the static bound of a task is its cheapest decomposition ignoring preconditions, a
  Knuth/Dijkstra fixpoint over the method graph (exact under recursion; tasks without a
  finite decomposition are dead), summed over the network;
* for acyclic task graphs :class:`ContextBound` refines it with the facts known along the
  network, which prices method choices coupled through the state (the level a counter was
  set to earlier, the belief level an insertion needs, distinct consumables);
* duplicate detection keeps the best ``g`` per ``(state, network)``;
* recursive problems search under an iteratively doubled cost ceiling, which stops left
  recursion from diving; a depth limit guards zero-cost loops.

Before the search, a reachability fixpoint drops actions and methods whose preconditions
need a fact that no reachable action can add (or delete). The tables, the static bound and
that fixpoint are tables.py's; the context bound is bounds.py's.

Where the time goes (cProfile, loaded 2-core machine).  The 10-piece shape sorter
(``tamp.encodings.htn``, 644 ground actions, 754 methods, 892 nodes) takes ~0.3 s in all:
grounding 0.10 s (mostly compiling UP expressions once per schema and ``_new_action``),
preparation 0.02 s, search 0.15 s of which ~70 % is the context bound (``method`` and
``network``); without it the search expands 50k nodes and takes 0.6 s.  On the largest UP
test cases (IPC-2020 HDDL shipped with UP) grounding dominates: Monroe (99k ground actions,
90k methods) spends ~3 s grounding, ~60 % in ``_new_action``/``_expand``/``_dnf`` evaluating
compiled closures per binding (its preconditions are mostly dynamic, so static pruning bites
little), and ~0.6 s in preparation (reachability and bounds); its search takes < 0.1 s.  The
inner loop costs ~2 µs per primitive step and ~3 µs per method tried.
"""

from __future__ import annotations

import time
from collections.abc import Generator, Iterator
from dataclasses import dataclass
from typing import Any

from tamp.planners.htn_engine.bounds import ContextBound
from tamp.planners.htn_engine.formulas import Dnf
from tamp.planners.htn_engine.tables import INF, Tables, prepare

# prepare: the tables a search runs on, built here by the engine and the tests
__all__ = ["BranchAndBound", "SearchStats", "Solution", "prepare"]

_CLOCK_EVERY = 1024  # work units (expansions, methods tried / 8) between clock reads


@dataclass
class Solution:
    cost: int  # scaled; divide by ``Tables.scale``
    trace: list[int]  # ground method ids in the order they were applied (pre-order)


@dataclass
class SearchStats:
    expanded: int = 0
    duplicates: int = 0
    solutions: int = 0
    iterations: int = 0
    timed_out: bool = False
    depth_cut: bool = False

    @property
    def complete(self) -> bool:
        return not (self.timed_out or self.depth_cut)


def _holds(state: int, pre: Dnf) -> bool:
    for p, n in pre:  # noqa: SIM110 - a loop is faster than any() on this hot path
        if state & p == p and not state & n:
            return True
    return False


class BranchAndBound:
    """Depth-first branch and bound under an iteratively doubled cost ceiling.

    Each iteration is a DFS that prunes nodes with ``f = g + h >= best`` (the incumbent) and
    with ``f > ceiling``.  The first ceiling is the root's lower bound; an iteration that
    finds no plan but pruned by the ceiling restarts with ``max(smallest pruned f,
    2 * ceiling)``.  A plan found in an iteration is optimal once that iteration ends, since
    everything it cut exceeds the ceiling and hence the incumbent.  The ceiling is what stops
    left recursion (``t -> t a``) from diving: every unfolding raises ``f``.  With all costs
    zero it degenerates to plain DFS, guarded by the depth limit.

    :meth:`solutions` yields each strictly cheaper plan; :attr:`stats` says afterwards
    whether the search was complete (optimality proven, or unsolvability when none).
    """

    def __init__(
        self,
        tables: Tables,
        depth_limit: int = 10_000,
        deadline: float | None = None,
        first_only: bool = False,
        iterative: bool | None = None,
        context: bool | None = None,
        tolerance: float = 0.0,
    ) -> None:
        self.t = tables
        self.depth_limit = depth_limit
        self.deadline = deadline
        self.first_only = first_only
        self.tolerance = tolerance
        # a non-recursive HTN has a finite search tree: plain branch and bound finds a first
        # plan sooner than a ceiling at the root's bound would allow
        self.iterative = tables.recursive if iterative is None else iterative
        if context is None:  # pointless when any plan will do
            context = not tables.recursive and not first_only
        if context and tables.recursive:
            raise ValueError("the context bound needs an acyclic task graph")
        self.context = ContextBound(tables) if context else None
        self.stats = SearchStats()

    def solutions(self) -> Iterator[Solution]:
        t = self.t
        gp = t.gp
        root_lb = t.task_lb[gp.root]
        if root_lb == INF or not t.goal:
            return
        nets = _Networks(t, self.context)
        if self.context is not None:
            root_lb = self.context.network(gp.init, 1, nets.head, nets.tail, nets.suffix)
            if root_lb == INF:
                return
        acts = _action_table(t)
        ceiling: float = root_lb if self.iterative else INF
        clock = _Clock(self.deadline)
        while True:
            self.stats.iterations += 1
            best, over = yield from self._iteration(acts, nets, root_lb, ceiling, clock)
            if best < INF or over == INF or self.stats.timed_out:
                return  # optimal (everything cut exceeds best), or nothing left to try
            ceiling = max(over, 2 * ceiling)

    def _iteration(
        self, acts: list[_Act], nets: _Networks, root_lb: float, ceiling: float, clock: _Clock
    ) -> Generator[Solution, None, tuple[float, float]]:
        """One depth-first pass under ``ceiling``: (best cost found, smallest f it cut)."""
        t, st = self.t, self.stats
        options, goal = t.options, t.goal
        head, tail = nets.head, nets.tail
        limit, first_only = self.depth_limit, self.first_only
        best: float = INF
        cut: float = INF  # prune at f >= cut: only plans cheaper by more than the tolerance
        tolerance = self.tolerance * t.scale
        over: float = INF  # smallest f cut by the ceiling in this iteration
        seen: dict[tuple[int, int], int] = {}
        stack: list[_Node] = [(t.gp.init, 1, 0, root_lb, None, 0)]
        expanded = duplicates = 0
        budget = clock.budget
        try:
            while stack:
                state, net, g, h, trace, depth = stack.pop()
                if g + h >= cut:
                    continue
                expanded += 1
                budget -= 1
                if budget <= 0:
                    budget = _CLOCK_EVERY
                    if clock.passed():
                        st.timed_out = True
                        return best, over
                key = (state, net)
                old = seen.get(key)
                if old is not None and old <= g:
                    duplicates += 1
                    continue
                seen[key] = g
                state, net, g, h = _apply_prefix(acts, head, tail, state, net, g, h)
                x = head[net]
                if not net:
                    if _holds(state, goal) and g < cut:
                        best = g
                        cut = best - tolerance
                        st.solutions += 1
                        yield Solution(g, _steps(trace))
                        if first_only:
                            return best, over
                    continue
                if x < 0:  # inapplicable action: dead end
                    continue
                if depth >= limit:
                    st.depth_cut = True
                    continue
                opts = options[x]
                budget -= len(opts) >> 3
                node = (state, tail[net], g, trace, depth)
                over, dups = self._push_methods(node, opts, nets, cut, ceiling, over, seen, stack)
                duplicates += dups
            return best, over
        finally:  # also when the consumer stops early
            st.expanded += expanded
            st.duplicates += duplicates
            clock.budget = budget

    def _push_methods(
        self,
        node: tuple[int, int, int, Any, int],
        opts: tuple[tuple[int, Dnf, tuple[int, ...], float], ...],
        nets: _Networks,
        cut: float,
        ceiling: float,
        over: float,
        seen: dict[tuple[int, int], int],
        stack: list[_Node],
    ) -> tuple[float, int]:
        """Push the applicable methods of the node's first task within the bounds:
        (smallest f the ceiling cut, duplicates met)."""
        state, rest, g, trace, depth = node
        context = self.context
        base = g + nets.suffix[rest]  # static bound of the rest of the network
        duplicates = 0
        for m, pre, sub, lb in opts:
            f = base + lb  # static bound, refined below when in context
            if f >= cut:
                continue
            pos, neg = pre[0]
            if (state & pos != pos or state & neg) and (len(pre) == 1 or not _holds(state, pre)):
                continue
            cur = nets.extend(sub, rest)
            old = seen.get((state, cur))
            if old is not None and old <= g:
                # checked here too so that a state-space cycle cut by the
                # ceiling does not count as unexplored work
                duplicates += 1
                continue
            if context is not None:
                f = g + context.network(state, cur, nets.head, nets.tail, nets.suffix)
                if f >= cut:
                    continue
            if f > ceiling:
                if f < over:
                    over = f
                continue
            stack.append((state, cur, g, f - g, (m, trace), depth + 1))
        return over, duplicates


# per action: (pos, neg, other disjuncts or None, keep mask, add mask, cost)
_Act = tuple[int, int, Dnf | None, int, int, int]
# a search node: (state, network cell, g, h, trace of methods, depth)
_Node = tuple[int, int, int, float, Any, int]


def _action_table(t: Tables) -> list[_Act]:
    return [
        (pre[0][0], pre[0][1], pre if len(pre) > 1 else None, ~a.delete, a.add, c)
        if pre
        else (0, 0, (), 0, 0, 0)
        for a, pre, c in zip(t.gp.actions, t.action_pre, t.cost, strict=True)
    ]


def _apply_prefix(
    acts: list[_Act], head: list[int], tail: list[int], state: int, net: int, g: int, h: float
) -> tuple[int, int, int, float]:
    """Apply the primitive prefix of the network inline, up to its first compound task or
    inapplicable action."""
    x = head[net]
    while net and x < 0:
        pos, neg, alt, keep, add, c = acts[~x]
        if (state & pos != pos or state & neg) and (alt is None or not _holds(state, alt)):
            break
        state = (state & keep) | add
        g += c
        h -= c
        net = tail[net]
        x = head[net]
    return state, net, g, h


def _steps(trace: Any) -> list[int]:
    """The methods of a trace (a cons list, newest first) in the order they were applied."""
    steps: list[int] = []
    while trace is not None:
        steps.append(trace[0])
        trace = trace[1]
    steps.reverse()
    return steps


class _Networks:
    """Networks as hash-consed cons lists: cell c holds head[c] and the cell of the rest
    (0 is the empty network), so a network is one int, cheap to hash and to keep in the
    duplicate table however long it grows."""

    def __init__(self, t: Tables, context: ContextBound | None) -> None:
        root = t.gp.root
        self.head = [0, root]
        self.tail = [0, 0]
        self.suffix: list[float] = [0, t.task_lb[root]]  # static bound of each cell's network
        self.cells: dict[tuple[int, int], int] = {(root, 0): 1}
        self.a_cost, self.task_lb = t.cost, t.task_lb
        self.context = context

    def extend(self, sub: tuple[int, ...], rest: int) -> int:
        """The cell of ``sub`` (reversed subtasks: the last one first) before ``rest``."""
        cells, head, tail, suffix = self.cells, self.head, self.tail, self.suffix
        cur = rest
        for y in sub:
            cell = cells.get((y, cur))
            if cell is None:
                cell = len(head)
                cells[(y, cur)] = cell
                head.append(y)
                tail.append(cur)
                suffix.append((self.a_cost[~y] if y < 0 else self.task_lb[y]) + suffix[cur])
                if self.context is not None:
                    self.context.cell(y)
            cur = cell
        return cur


class _Clock:
    """The deadline, read every ``_CLOCK_EVERY`` work units across iterations."""

    def __init__(self, deadline: float | None) -> None:
        self.deadline = deadline
        self.budget = _CLOCK_EVERY

    def passed(self) -> bool:
        return self.deadline is not None and time.perf_counter() > self.deadline
