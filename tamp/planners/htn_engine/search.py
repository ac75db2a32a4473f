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
need a fact that no reachable action can add (or delete).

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

import heapq
import math
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from tamp.planners.htn_engine.formulas import Dnf
from tamp.planners.htn_engine.problem import GroundProblem

INF = math.inf
_CLOCK_EVERY = 1024  # work units (expansions, methods tried / 8) between clock reads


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


@dataclass
class Solution:
    cost: int  # scaled; divide by ``Tables.scale``
    trace: list[int]  # ground method ids in the order they were applied (pre-order)


Summary = tuple[int, int, int, int]  # facts maybe added, maybe deleted, surely true, surely false
_FRONTIER = 64  # distinct known-fact states kept per subtask position before merging


class ContextBound:
    """A tighter admissible bound: each task's cheapest decomposition *in context*.

    Known facts are propagated abstractly along the network: a fact known true stays so
    unless something below the tasks in between may delete it, a fact known false unless
    something may add it, and an element *establishes* what it surely leaves true or false
    (an arm's pose after ``put(arm, pose)``, a counter reset by an insertion).  Facts of a
    mutex group (at most one true: object-fluent values, or boolean facts proved so) make
    the others false.  A method or action whose precondition contradicts a known fact is
    unusable, so ``task(x, T, F)`` is the cheapest decomposition of ``x`` given known-true
    ``T`` and known-false ``F``.  Inside a method, compound subtasks branch over their
    methods, each passing on its own sure effects, so one show of a piece cannot feed an
    insertion that needs four.  A run of copies of one task whose every method consumes a
    fact (needs it, surely deletes it, nothing adds it back) is priced by distinct
    consumables.  Everything is memoised on the known facts the element reads.  Acyclic
    task graphs only: the engine keeps the static bound for recursive problems.
    """

    def __init__(self, tables: Tables, window: int = 64, budget: int = 100_000) -> None:
        gp = tables.gp
        self.window = window
        # memo misses allowed; past them the static bound is used (still admissible), so a
        # huge task graph cannot make the bound cost more than it saves
        self.budget = budget
        self.cost = tables.cost
        self.action_pre = tables.action_pre
        others = _group_others(mutex_groups(gp, tables.action_pre))

        def excluded(true: int) -> int:
            out = 0
            for bit in _bits(true):
                out |= others.get(bit, 0)
            return out & ~true

        # per task: (method, pre implying its group exclusions, subtasks in execution order,
        # static bound), by increasing bound
        self.options = [
            tuple(
                (m, tuple((p, n | excluded(p)) for p, n in pre), sub[::-1], lb)
                for m, pre, sub, lb in reversed(o)
            )
            for o in tables.options
        ]
        self.a_read = [_reads(pre) for pre in tables.action_pre]
        self.summary: dict[int, Summary] = {
            ~i: (a.add, a.delete, a.add, a.delete | excluded(a.add))
            for i, a in enumerate(gp.actions)
        }
        self.read = [0] * len(gp.tasks)
        self.method_summary: list[list[Summary]] = [[] for _ in gp.tasks]
        self.method_reads: list[list[list[int]]] = [[] for _ in gp.tasks]
        order = _post_order(gp.root, self.options, len(gp.tasks))
        for t in order:
            self._summarise(t, excluded)
        self.labels = _consumables(self, order)
        self.memo: dict[tuple[int, int, int], float] = {}
        self.method_memo: dict[tuple[int, int, int, int], float] = {}
        self.repeat_memo: dict[tuple[int, int, int, int], float] = {}
        # per network cell of the search (0: the empty network, 1: the root)
        self.cell_summary: list[Summary] = [(0, 0, 0, 0), self.summary[gp.root]]

    def _summarise(self, t: int, excluded: Callable[[int], int]) -> None:
        """Summaries of ``t`` and its methods (its subtasks are already summarised)."""
        add = dele = read = 0
        sure_true: int | None = None
        sure_false: int | None = None
        for _, pre, sub, _ in self.options[t]:
            read |= _reads(pre)
            ma = md = mt = mf = 0
            reads = [0] * (len(sub) + 1)
            for k in range(len(sub) - 1, -1, -1):
                y = sub[k]
                reads[k] = reads[k + 1] | (self.a_read[~y] if y < 0 else self.read[y])
            for y in sub:
                yad, yde, yt, yf = self.summary[y]
                ma, md = ma | yad, md | yde
                mt = (mt & ~yde) | yt
                mf = (mf & ~yad) | yf
            self.method_summary[t].append((ma, md, mt, mf))
            self.method_reads[t].append(reads)
            add, dele, read = add | ma, dele | md, read | reads[0]
            # a method surely leaves its precondition, unless it undoes it
            (pt, pf) = pre[0] if len(pre) == 1 else (0, 0)
            et, ef = (pt & ~md) | mt, (pf & ~ma) | mf
            sure_true = et if sure_true is None else sure_true & et
            sure_false = ef if sure_false is None else sure_false & ef
        st = sure_true or 0
        self.read[t] = read
        self.summary[t] = (add, dele, st, (sure_false or 0) | excluded(st))

    def task(self, x: int, known_true: int, known_false: int) -> float:
        """Cheapest decomposition of ``x`` (task or ``~action``) consistent with the facts."""
        if x < 0:
            a = ~x
            for p, n in self.action_pre[a]:
                if not (p & known_false or n & known_true):
                    return self.cost[a]
            return INF
        r = self.read[x]
        kt = known_true & r
        kf = known_false & r
        key = (x, kt, kf)
        hit = self.memo.get(key)
        if hit is not None:
            return hit
        self.budget -= 1
        best = INF
        for mi, (_, pre, _, lb) in enumerate(self.options[x]):
            if lb >= best:
                break
            start = _start(pre, kt, kf)
            if start is not None:
                best = min(best, self.method(x, mi, start[0], start[1]))
        self.memo[key] = best
        return best

    def method(self, x: int, mi: int, t: int, f: int) -> float:
        """Cheapest run of method ``mi`` of ``x`` from known facts at its start.

        A frontier of known-fact states (restricted to what the remaining subtasks read)
        moves through the subtasks; a compound subtask forks it per usable method.  Past
        ``_FRONTIER`` states they are merged into one, keeping what all agree on: weaker
        but still admissible.
        """
        reads = self.method_reads[x][mi]
        key = (x, mi, t & reads[0], f & reads[0])
        hit = self.method_memo.get(key)
        if hit is not None:
            return hit
        self.budget -= 1
        frontier = {(key[2], key[3]): 0.0}
        for k, y in enumerate(self.options[x][mi][2]):
            r = reads[k + 1]
            nxt: dict[tuple[int, int], float] = {}
            for (kt, kf), c in frontier.items():
                if y < 0:
                    outcomes = [(self.task(y, kt, kf), self.summary[y], kt, kf)]
                else:
                    outcomes = []
                    for mj, (_, pre, _, _) in enumerate(self.options[y]):
                        start = _start(pre, kt, kf)
                        if start is not None:
                            v = self.method(y, mj, start[0], start[1])
                            outcomes.append((v, self.method_summary[y][mj], *start))
                for v, (ad, de, et, ef), st, sf in outcomes:
                    if v == INF:
                        continue
                    end = (((st & ~de) | et) & r, ((sf & ~ad) | ef) & r)
                    if c + v < nxt.get(end, INF):
                        nxt[end] = c + v
            if len(nxt) > _FRONTIER:
                mt, mf = -1, -1
                for et, ef in nxt:
                    mt, mf = mt & et, mf & ef
                nxt = {(mt, mf): min(nxt.values())}
            frontier = nxt
            if not frontier:
                break
        best = min(frontier.values(), default=INF)
        self.method_memo[key] = best
        return best

    def cell(self, y: int) -> None:
        """Record a new network cell headed by ``y`` (cells are numbered in creation order)."""
        self.cell_summary.append(self.summary[y])

    def network(
        self, state: int, net: int, head: list[int], tail: list[int], suffix: list[float]
    ) -> float:
        """Bound of the cons-list network ``net`` in ``state`` (static past the window)."""
        if self.budget <= 0:
            return suffix[net]
        t, f = state, ~state
        total: float = 0
        k = self.window
        summaries, task_memo, read, labels = self.cell_summary, self.memo, self.read, self.labels
        prev: int | None = None
        while net:
            if not k:
                return total + suffix[net]
            x = head[net]
            if x == prev and x in labels:
                # a run of one task: the later copies need distinct consumables
                runs = 0
                while net and head[net] == x:
                    runs += 1
                    net = tail[net]
                total += self.repeats(x, t, f, runs)
                if total == INF:
                    return INF
                ad, de, et, ef = self.summary[x]
                t = (t & ~de) | et  # the same after one or more copies
                f = (f & ~ad) | ef
                k -= 1
                continue
            prev = x
            if x >= 0:
                rx = read[x]
                v = task_memo.get((x, t & rx, f & rx))
                total += self.task(x, t, f) if v is None else v
            else:
                total += self.task(x, t, f)
            if total == INF:
                return INF
            ad, de, et, ef = summaries[net]
            t = (t & ~de) | et
            f = (f & ~ad) | ef
            net = tail[net]
            k -= 1
        return total

    def repeats(self, x: int, t: int, f: int, runs: int) -> float:
        """Bound of ``runs`` more copies of ``x`` (after a first one) from known facts."""
        r = self.read[x]
        key = (x, t & r, f & r, runs)
        hit = self.repeat_memo.get(key)
        if hit is not None:
            return hit
        cheapest: dict[int, float] = {}
        for mi, (_, pre, _, _) in enumerate(self.options[x]):
            start = _start(pre, t & r, f & r)
            if start is None:
                continue
            c = self.method(x, mi, start[0], start[1])
            label = self.labels[x][mi]
            if c < cheapest.get(label, INF):
                cheapest[label] = c
        costs = sorted(cheapest.values())
        value = sum(costs[:runs]) if len(costs) >= runs else INF
        self.repeat_memo[key] = value
        return value


def _group_others(groups: list[int]) -> dict[int, int]:
    """Per fact bit, the other members of its mutex groups."""
    others: dict[int, int] = {}
    for g in groups:
        for bit in _bits(g):
            others[bit] = others.get(bit, 0) | (g & ~(1 << bit))
    return others


def _consumables(bound: ContextBound, order: list[int]) -> dict[int, list[int]]:
    """Tasks whose every method consumes a fact, with that fact (one bit) per method."""
    never_added = -1
    for a, _, _, _ in (bound.summary[y] for y in bound.summary if y < 0):
        never_added &= ~a
    out: dict[int, list[int]] = {}
    for t in order:
        labels = []
        for (_, pre, _, _), (_, _, _, sure_false) in zip(
            bound.options[t], bound.method_summary[t], strict=True
        ):
            used = pre[0][0] & sure_false & never_added if len(pre) == 1 else 0
            if not used:
                break
            labels.append(used & -used)
        else:
            if len(labels) > 1:
                out[t] = labels
    return out


def _post_order(
    root: int, options: list[tuple[tuple[int, Dnf, tuple[int, ...], float], ...]], n: int
) -> list[int]:
    """Tasks below ``root`` (live methods), children first; cycles are cut arbitrarily."""
    state = [0] * n
    out: list[int] = []
    state[root] = 1
    stack: list[tuple[int, Iterator[int]]] = [
        (root, (s for _, _, sub, _ in options[root] for s in sub if s >= 0))
    ]
    while stack:
        t, it = stack[-1]
        for c in it:
            if state[c] == 0:
                state[c] = 1
                stack.append((c, (s for _, _, sub, _ in options[c] for s in sub if s >= 0)))
                break
        else:
            state[t] = 2
            out.append(t)
            stack.pop()
    return out


def _start(pre: Dnf, t: int, f: int) -> tuple[int, int] | None:
    """Known facts at a method's start, or None if its precondition contradicts them."""
    if len(pre) == 1:
        p, n = pre[0]
        return None if p & f or n & t else (t | p, f | n)
    usable = [(p, n) for p, n in pre if not (p & f or n & t)]
    if not usable:
        return None
    if len(usable) == 1:
        return t | usable[0][0], f | usable[0][1]
    return t, f


def _bits(x: int) -> Iterator[int]:
    while x:
        low = x & -x
        yield low.bit_length() - 1
        x ^= low


def mutex_groups(gp: GroundProblem, pres: list[Dnf]) -> list[int]:
    """Groups of facts of which at most one is ever true.

    Object-fluent values come from grounding.  For a boolean fluent, each argument
    position defines candidate groups (the facts equal on the other arguments: ``m_at(*)``,
    ``robot_at(arm, *)``); a candidate is kept if at most one member holds initially and
    every action adding a member needs (in each precondition disjunct) a member that it
    deletes or re-adds, so the count never grows past one.
    """
    candidates: dict[tuple[Any, ...], int] = {}
    for i, key in enumerate(gp.fact_keys):
        if len(key) != 2:
            continue
        name, args = key
        for pos in range(len(args)):
            gk = (name, pos, args[:pos] + args[pos + 1 :])
            candidates[gk] = candidates.get(gk, 0) | 1 << i
    groups = [g for g in candidates.values() if g & (g - 1) and (gp.init & g).bit_count() <= 1]
    of_bit: dict[int, list[int]] = {}
    for gi, g in enumerate(groups):
        for b in _bits(g):
            of_bit.setdefault(b, []).append(gi)
    ok = [True] * len(groups)
    for a, pre in zip(gp.actions, pres, strict=True):
        if not pre:
            continue
        for b in _bits(a.add):
            for gi in of_bit.get(b, ()):
                g = groups[gi]
                if not ok[gi]:
                    continue
                if (a.add & g).bit_count() > 1:
                    ok[gi] = False
                    continue
                for p, _ in pre:
                    need = p & g
                    if not need or need & ~(a.delete | a.add):
                        ok[gi] = False
                        break
    return gp.groups + [g for g, good in zip(groups, ok, strict=True) if good]


def _reads(pre: Dnf) -> int:
    r = 0
    for p, n in pre:
        r |= p | n
    return r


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
        t, st = self.t, self.stats
        gp = t.gp
        options, task_lb, goal = t.options, t.task_lb, t.goal
        # per action: (pos, neg, other disjuncts or None, keep mask, add mask, cost)
        acts = [
            (pre[0][0], pre[0][1], pre if len(pre) > 1 else None, ~a.delete, a.add, c)
            if pre
            else (0, 0, (), 0, 0, 0)
            for a, pre, c in zip(gp.actions, t.action_pre, t.cost, strict=True)
        ]
        root_lb = task_lb[gp.root]
        if root_lb == INF or not goal:
            return
        # Networks are hash-consed cons lists: cell c holds head[c] and the cell of the rest
        # (0 is the empty network), so a network is one int, cheap to hash and to keep in
        # the duplicate table however long it grows.
        head = [0, gp.root]
        tail = [0, 0]
        suffix: list[float] = [0, root_lb]  # static bound of each cell's network
        cells: dict[tuple[int, int], int] = {(gp.root, 0): 1}
        a_cost = t.cost
        context = self.context
        if context is not None:
            root_lb = context.network(gp.init, 1, head, tail, suffix)
            if root_lb == INF:
                return
        deadline, limit, first_only = self.deadline, self.depth_limit, self.first_only
        best: float = INF
        cut: float = INF  # prune at f >= cut: only plans cheaper by more than the tolerance
        tolerance = self.tolerance * t.scale
        ceiling: float = root_lb if self.iterative else INF
        budget = _CLOCK_EVERY
        clock = time.perf_counter
        expanded = duplicates = 0
        try:
            while True:
                st.iterations += 1
                over: float = INF  # smallest f cut by the ceiling in this iteration
                seen: dict[tuple[int, int], int] = {}
                stack: list[tuple[int, int, int, float, Any, int]] = [
                    (gp.init, 1, 0, root_lb, None, 0)
                ]
                while stack:
                    state, net, g, h, trace, depth = stack.pop()
                    if g + h >= cut:
                        continue
                    expanded += 1
                    budget -= 1
                    if budget <= 0:
                        budget = _CLOCK_EVERY
                        if deadline is not None and clock() > deadline:
                            st.timed_out = True
                            return
                    key = (state, net)
                    old = seen.get(key)
                    if old is not None and old <= g:
                        duplicates += 1
                        continue
                    seen[key] = g
                    x = head[net]
                    while net and x < 0:  # apply the primitive prefix of the network inline
                        pos, neg, alt, keep, add, c = acts[~x]
                        if (state & pos != pos or state & neg) and (
                            alt is None or not _holds(state, alt)
                        ):
                            break
                        state = (state & keep) | add
                        g += c
                        h -= c
                        net = tail[net]
                        x = head[net]
                    if not net:
                        if _holds(state, goal) and g < cut:
                            best = g
                            cut = best - tolerance
                            st.solutions += 1
                            steps: list[int] = []
                            node = trace
                            while node is not None:
                                steps.append(node[0])
                                node = node[1]
                            steps.reverse()
                            yield Solution(g, steps)
                            if first_only:
                                return
                        continue
                    if x < 0:  # inapplicable action: dead end
                        continue
                    if depth >= limit:
                        st.depth_cut = True
                        continue
                    rest = tail[net]
                    base = g + suffix[rest]  # static bound of the rest of the network
                    opts = options[x]
                    budget -= len(opts) >> 3
                    for m, pre, sub, lb in opts:
                        f = base + lb  # static bound, refined below when in context
                        if f >= cut:
                            continue
                        pos, neg = pre[0]
                        if (state & pos != pos or state & neg) and (
                            len(pre) == 1 or not _holds(state, pre)
                        ):
                            continue
                        cur = rest
                        for y in sub:  # reversed subtasks: push the last one first
                            cell = cells.get((y, cur))
                            if cell is None:
                                cell = len(head)
                                cells[(y, cur)] = cell
                                head.append(y)
                                tail.append(cur)
                                suffix.append((a_cost[~y] if y < 0 else task_lb[y]) + suffix[cur])
                                if context is not None:
                                    context.cell(y)
                            cur = cell
                        old = seen.get((state, cur))
                        if old is not None and old <= g:
                            # checked here too so that a state-space cycle cut by the
                            # ceiling does not count as unexplored work
                            duplicates += 1
                            continue
                        if context is not None:
                            f = g + context.network(state, cur, head, tail, suffix)
                            if f >= cut:
                                continue
                        if f > ceiling:
                            if f < over:
                                over = f
                            continue
                        stack.append((state, cur, g, f - g, (m, trace), depth + 1))
                if best < INF or over == INF:
                    return  # optimal (everything cut exceeds best), or nothing left to try
                ceiling = max(over, 2 * ceiling)
        finally:  # also when the consumer stops early
            st.expanded += expanded
            st.duplicates += duplicates
