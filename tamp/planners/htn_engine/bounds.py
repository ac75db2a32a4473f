"""The context bound of the HTN search: each task's cheapest decomposition given the facts
known along the network, which prices method choices coupled through the state (the level
a counter was set to earlier, the belief level an insertion needs, distinct consumables).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

from tamp.planners.htn_engine.formulas import Dnf
from tamp.planners.htn_engine.problem import GroundProblem
from tamp.planners.htn_engine.tables import INF, Tables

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
