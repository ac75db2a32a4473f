"""The shape sorter as a POMDP over macro-actions: states, the generative model, rollouts.

A ``SimState`` is one particle: the hidden part (each blob's true shape, whether the
current grasp is poor) and the part the robot knows (table level k, rotation level m, the
arms' poses, the held blob, the similarity rows, committed, confirmed and excluded pairs,
the inserted blobs). ``Context`` is what one decision fixes: the planning instance's blocks,
the costs by level, the fault rates the model assumes, a bank of simulated show rows and
a cache of P(M) per colour block.

Macro-actions (docs/pomdp.md): ``look L`` (observe the table until level L), ``pick d``,
``show d`` (show until m_max), ``ask d`` (receive_feedback with the most likely guess),
``insert d`` (its most likely shape), each with the arm moves it needs; ``done`` once every
piece is in. Rewards are minus the domain's costs (docs/domain.md section 4, taken on the
state before each action, P(M) and eta recomputed per colour block as the belief does),
plus ``finish_bonus`` for the last insertion. Observations: held/missed, the answer,
fitted/not, and for a show the held blob's most likely shape, a bucket of its entropy
and whether S is at or below b_min: coarse, so the tree's branches stay few while the
state keeps the exact row.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from typing import Any

import numpy as np
import pomdp_py

from tamp import belief as bq
from tamp.belief.state import BeliefState
from tamp.domain.actions import NEUTRAL, OVERSPHERE, OVERTABLE, SHOW, Pose
from tamp.domain.shapes import get_shape
from tamp.domain.similarity import noisy_similarity_row
from tamp.planners.pomdp.config import PomcpConfig
from tamp.planners.pomdp.particles import colour_blocks

# Pose codes: the picker's, and the catcher's (NEUTRAL_CODE or a shape index).
PICKER_CODES: dict[Pose, int] = {NEUTRAL: 0, SHOW: 1, OVERTABLE: 2, OVERSPHERE: 3}
NEUTRAL_CODE = -1
ETA_BUCKETS = 4
ILLEGAL_COST = 1000.0  # an action the particle's state does not allow (never chosen)


class Macro(pomdp_py.Action):  # type: ignore[misc]
    """A macro-action: kind in look, pick, show, ask, insert, done; arg a level or a blob."""

    def __init__(self, kind: str, arg: int = -1) -> None:
        self.kind, self.arg = kind, arg
        self._hash = hash((kind, arg))

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Macro) and (self.kind, self.arg) == (other.kind, other.arg)

    def __repr__(self) -> str:
        return f"Macro({self.kind!r}, {self.arg})"


class Obs(pomdp_py.Observation):  # type: ignore[misc]
    def __init__(self, value: tuple[Any, ...]) -> None:
        self.value = value
        self._hash = hash(value)

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Obs) and self.value == other.value


_FIELDS = (
    "truth", "poor", "k", "m", "picker", "catcher", "holding", "rows", "committed",
    "confirmed", "excluded", "inserted",
)  # fmt: skip


_DONE = Obs(("done",))
_DONE_MACRO = Macro("done")


class SimState(pomdp_py.State):  # type: ignore[misc]
    """One particle. ``truth[b]`` is blob b's true shape index; ``rows[b]`` its similarity row
    over its block's shapes; pairs are (blob index, shape index). Immutable by use: ``evolve``
    makes the next state; the views of P(M) and the legal macros are cached on it."""

    __slots__ = (*_FIELDS, "_hash", "_views", "_legal")
    truth: tuple[int, ...]
    poor: bool
    k: int
    m: int
    picker: int
    catcher: int
    holding: int
    rows: tuple[tuple[float, ...], ...]
    committed: frozenset[tuple[int, int]]
    confirmed: frozenset[tuple[int, int]]
    excluded: frozenset[tuple[int, int]]
    inserted: frozenset[int]

    def __init__(self, **values: Any) -> None:
        for name in _FIELDS:
            setattr(self, name, values[name])
        self._reset()

    def _reset(self) -> None:
        self._hash: int | None = None
        self._views: dict[int, dict[int, BlobView]] = {}
        self._legal: list[Macro] | None = None

    def evolve(self, **changes: Any) -> SimState:
        new = SimState.__new__(SimState)
        for name in _FIELDS:
            setattr(new, name, changes[name] if name in changes else getattr(self, name))
        new._reset()
        return new

    def _key(self) -> tuple[Any, ...]:
        return tuple(getattr(self, name) for name in _FIELDS)

    def __copy__(self) -> SimState:
        return self  # immutable by use: pomdp-py's copies may share it

    def __deepcopy__(self, memo: dict[int, Any]) -> SimState:
        return self

    def __hash__(self) -> int:
        if self._hash is None:
            self._hash = hash(self._key())
        return self._hash

    def __eq__(self, other: object) -> bool:
        return isinstance(other, SimState) and self._key() == other._key()

    def __repr__(self) -> str:
        return f"SimState(truth={self.truth}, k={self.k}, holding={self.holding})"

    @property
    def done(self) -> bool:
        return len(self.inserted) == len(self.truth)


def block_probabilities(
    S: tuple[tuple[float, ...], ...], committed: tuple[tuple[int, int], ...], p: float
) -> list[list[float]]:
    """P(M) of one colour block as docs/domain.md section 3 defines it (committed rows unit,
    Sinkhorn on the rest): in closed form up to 2 x 2, by scaling beyond (to 1e-10). The
    model's fast copy of ``tamp.belief.match_probabilities``; a test holds them together."""
    n = len(S)
    P = [[0.0] * n for _ in range(n)]
    for i, j in committed:
        P[i][j] = 1.0
    rows = [i for i in range(n) if all(i != a for a, _ in committed)]
    cols = [j for j in range(n) if all(j != b for _, b in committed)]
    if len(rows) != len(cols):
        raise ValueError("the commitments are not a matching")
    A = [[S[i][j] ** p for j in cols] for i in rows]
    r = len(rows)
    if r == 1:
        A = [[1.0]]
    elif r == 2:
        a, b = math.sqrt(A[0][0] * A[1][1]), math.sqrt(A[0][1] * A[1][0])
        if a + b == 0.0:
            raise ValueError("no perfect matching on the support")
        x = a / (a + b)
        A = [[x, 1.0 - x], [1.0 - x, x]]
    elif r > 2:
        A = _scale(A)
    for a, i in enumerate(rows):
        for b, j in enumerate(cols):
            P[i][j] = A[a][b]
    return P


def _scale(A: list[list[float]], tol: float = 1e-10, rounds: int = 10_000) -> list[list[float]]:
    n = len(A)
    for _ in range(rounds):
        for row in A:
            total = sum(row)
            if total == 0.0:
                raise ValueError("an all-zero row")
            row[:] = [x / total for x in row]
        sums = [sum(A[i][j] for i in range(n)) for j in range(n)]
        if min(sums) == 0.0:
            raise ValueError("an all-zero column")
        A = [[x / sums[j] for j, x in enumerate(row)] for row in A]
        if max(abs(sum(row) - 1.0) for row in A) < tol:
            break
    return A


@dataclass(frozen=True)
class BlobView:
    """What P(M) says of one blob: its entropy and most likely shape (global indices)."""

    eta: float
    ml: int
    s_ml: float


def _eta(row: list[float]) -> float:
    """Normalised entropy of a probability row (4.21), as ``tamp.belief.normalised_entropy``."""
    nz = [x for x in row if x > 0.0]
    if len(nz) <= 1:
        return 0.0
    h = -sum(x * math.log2(x) for x in nz)
    return min(1.0, max(0.0, h / math.log2(len(nz))))


class Context:
    """What one decision fixes: the instance's structure, costs, fault rates and caches."""

    def __init__(self, belief: BeliefState, config: PomcpConfig, seed: int) -> None:
        inst = belief.planning_instance
        p = self.params = inst.params
        self.config = config
        self.blob_ids = tuple(b.id for b in inst.blobs)
        self.shape_ids = tuple(s.id for s in inst.shapes)
        self.blocks = colour_blocks(inst)
        self.block_of = {b: c for c, block in enumerate(self.blocks) for b in block.blobs}
        self.col = {j: block.shapes.index(j) for block in self.blocks for j in block.shapes}
        self.threshold = bq.decision_threshold(p)
        self.k_min, self.m_max = bq.k_min(p), bq.m_max(p)
        top = max(bq.k_max(p, inst.n), belief.k) + 1
        self.look_cost = [bq.cost_observe_table(k, p) for k in range(top + 1)]
        self.pick_cost = [bq.cost_pick(k, p) for k in range(top + 1)]
        self.show_cost = [bq.cost_show_blob(m, p) for m in range(self.m_max + 1)]
        self.pick_ok = [bq.eps_xyz(k, p) <= p.eps_max for k in range(top + 1)]
        self.must_ask = frozenset(inst.blob_index(b) for b in belief.must_ask if b in self.blob_ids)
        self.never_ask = frozenset(
            inst.blob_index(b) for b in belief.never_ask if b in self.blob_ids
        )
        self._k_max: dict[int, int] = {}
        self._views: dict[tuple[Any, ...], dict[int, BlobView]] = {}
        self._bank: dict[tuple[Any, ...], list[tuple[float, ...]]] = {}
        self.np_rng = np.random.default_rng(seed)
        self.rng = random.Random(seed)

    # ------------------------------------------------------------------ derived views

    def k_max(self, picks: int) -> int:
        if picks not in self._k_max:
            self._k_max[picks] = bq.k_max(self.params, max(picks, 1))
        return self._k_max[picks]

    def views(self, s: SimState, c: int) -> dict[int, BlobView]:
        """Entropy and most likely shape of each blob of block c left, by P(M) of the block."""
        found = s._views.get(c)
        if found is not None:
            return found
        block = self.blocks[c]
        gone = {s.truth[b] for b in s.inserted}
        blobs = [b for b in block.blobs if b not in s.inserted]
        shapes = [j for j in block.shapes if j not in gone]
        S = tuple(
            tuple(0.0 if (b, j) in s.excluded else s.rows[b][self.col[j]] for j in shapes)
            for b in blobs
        )
        committed = tuple(
            sorted((blobs.index(b), shapes.index(j)) for b, j in s.committed if b in blobs)
        )
        key = (c, tuple(blobs), S, committed)
        found = self._views.get(key)
        if found is None:
            found = self._views[key] = self._compute(blobs, shapes, S, committed)
        s._views[c] = found
        return found

    def _compute(
        self,
        blobs: list[int],
        shapes: list[int],
        S: tuple[tuple[float, ...], ...],
        committed: tuple[tuple[int, int], ...],
    ) -> dict[int, BlobView]:
        try:
            P = block_probabilities(S, committed, self.params.p)
        except ValueError:  # no perfect matching left (a wrong answer committed): rows alone
            P = [[x / (sum(row) or 1.0) for x in row] for row in S]
        out = {}
        for i, b in enumerate(blobs):
            row = P[i]
            j = max(range(len(row)), key=row.__getitem__)
            out[b] = BlobView(_eta(row), shapes[j], S[i][j])
        return out

    def view(self, s: SimState, b: int) -> BlobView:
        return self.views(s, self.block_of[b])[b]

    def show_row(self, s: SimState, b: int) -> tuple[float, ...]:
        """A simulated show of blob b: one of ``show_samples`` rows drawn for its key."""
        block = self.blocks[self.block_of[b]]
        gone = {s.truth[x] for x in s.inserted}
        candidates = tuple(j for j in block.shapes if j not in gone)
        key = (s.truth[b], candidates, s.poor)
        bank = self._bank.get(key)
        if bank is None:
            bank = self._bank[key] = [
                self._draw_row(s.truth[b], candidates, block.shapes, s.poor)
                for _ in range(self.config.show_samples)
            ]
        return bank[self.rng.randrange(len(bank))]

    def _draw_row(
        self, true: int, candidates: tuple[int, ...], shapes: tuple[int, ...], poor: bool
    ) -> tuple[float, ...]:
        faults = self.config.faults
        row = noisy_similarity_row(
            get_shape(self.shape_ids[true]),
            [get_shape(self.shape_ids[j]) for j in candidates],
            self.np_rng,
            faults.perception_noise,
        )
        if poor:
            lo, hi = faults.poor_grasp_factor
            row = np.clip(row * (lo + (hi - lo) * self.np_rng.random()), 1e-3, 1.0)
        value = dict(zip(candidates, (round(float(v), 6) for v in row), strict=True))
        return tuple(value.get(j, 0.0) for j in shapes)

    # ------------------------------------------------------------------ the action set

    def legal(self, s: SimState) -> list[Macro]:
        """The macro-actions the state allows (docs/pomdp.md)."""
        if s._legal is None:
            s._legal = self._legal(s)
        return s._legal

    def _legal(self, s: SimState) -> list[Macro]:
        if s.done:
            return [Macro("done")]
        if s.holding < 0:
            table = [b for b in range(len(s.truth)) if b not in s.inserted]
            top = max(self.k_max(len(table)), s.k)
            out = [Macro("look", L) for L in range(max(s.k + 1, self.k_min), top + 1)]
            if self.pick_ok[min(s.k, len(self.pick_ok) - 1)]:
                out += [Macro("pick", b) for b in table]
            return out
        d = s.holding
        if s.m < self.m_max:
            return [Macro("show", d)]
        out = []
        v = self.view(s, d)
        committed = any(b == d for b, _ in s.committed)
        if not committed and (d not in self.never_ask or v.s_ml <= self.params.b_min):
            out.append(Macro("ask", d))
        confirmed = (d, v.ml) in s.confirmed
        if confirmed or (v.s_ml > self.params.b_min and d not in self.must_ask):
            out.append(Macro("insert", d))
        return out or [Macro("ask", d)]  # lessons that leave nothing: asking stays open

    def rollout_action(self, s: SimState) -> Macro:
        """The domain's rollout policy: look to k_min; pick the most certain blob; show to
        m_max; ask exactly when eq. 4.22 (or b_min) says so, else insert."""
        if s.done:
            return _DONE_MACRO
        if s.holding < 0:
            if s.k < self.k_min:
                return Macro("look", self.k_min)
            table = [b for b in range(len(s.truth)) if b not in s.inserted]
            return Macro("pick", min(table, key=lambda b: self.view(s, b).eta))
        d = s.holding
        if s.m < self.m_max:
            return Macro("show", d)
        legal = self.legal(s)
        v = self.view(s, d)
        want_ask = v.eta >= self.threshold or v.s_ml <= self.params.b_min
        for m in legal:
            if (m.kind == "ask") == want_ask:
                return m
        return legal[0]

    # ------------------------------------------------------------------ the dynamics

    def step(self, s: SimState, a: Macro) -> tuple[SimState, Obs, float]:
        """(s', o, reward) of a macro-action from state s."""
        if s.done:  # the horizon runs on past the end: nothing happens any more
            return s, _DONE, 0.0
        if a not in self.legal(s):
            return s, Obs(("illegal",)), -ILLEGAL_COST
        match a.kind:
            case "done":
                return s, _DONE, 0.0
            case "look":
                cost = self._moves(s, 0, NEUTRAL_CODE) + sum(self.look_cost[s.k : a.arg])
                return s.evolve(k=a.arg, picker=0, catcher=NEUTRAL_CODE), Obs(("seen",)), -cost
            case "pick":
                return self._pick(s, a.arg)
            case "show":
                cost = self._moves(s, 1, NEUTRAL_CODE) + sum(self.show_cost[s.m : self.m_max])
                row = self.show_row(s, a.arg)
                rows = tuple(row if b == a.arg else r for b, r in enumerate(s.rows))
                after = s.evolve(m=self.m_max, picker=1, catcher=NEUTRAL_CODE, rows=rows)
                v = self.view(after, a.arg)
                bucket = min(int(v.eta * ETA_BUCKETS), ETA_BUCKETS - 1)
                return after, Obs(("shown", v.ml, bucket, v.s_ml <= self.params.b_min)), -cost
            case "ask":
                return self._ask(s, a.arg)
            case _:
                return self._insert(s, a.arg)

    def _moves(self, s: SimState, picker: int, catcher: int) -> float:
        return float(s.picker != picker) + float(s.catcher != catcher)

    def _pick(self, s: SimState, d: int) -> tuple[SimState, Obs, float]:
        faults = self.config.faults
        cost = self._moves(s, 0, NEUTRAL_CODE) + self.pick_cost[min(s.k, len(self.pick_cost) - 1)]
        base = s.evolve(picker=PICKER_CODES[OVERTABLE], catcher=NEUTRAL_CODE)
        if self.rng.random() < faults.grasp_failure_rate:
            return base, Obs(("missed",)), -cost
        poor = self.rng.random() < faults.poor_grasp_rate
        return base.evolve(holding=d, m=0, poor=poor), Obs(("held",)), -cost

    def _ask(self, s: SimState, d: int) -> tuple[SimState, Obs, float]:
        v = self.view(s, d)
        cost = self._moves(s, 1, s.catcher) + bq.cost_receive_feedback(v.eta, self.params)
        true = s.truth[d]
        answer = true
        if self.rng.random() < self.config.faults.wrong_answer_rate:
            block = self.blocks[self.block_of[d]]
            gone = {s.truth[x] for x in s.inserted}
            wrong = [j for j in block.shapes if j != true and j not in gone]
            if wrong:
                answer = wrong[self.rng.randrange(len(wrong))]
        after = s.evolve(picker=1)
        # The executive ignores an answer that failures disproved, or that names a shape
        # committed to another blob (no consistent instance is left: tamp.executive.loop).
        taken = any(j == answer and b != d for b, j in s.committed)
        if (d, answer) not in s.excluded and not taken:
            pair = frozenset({(d, answer)})
            after = after.evolve(committed=s.committed | pair, confirmed=s.confirmed | pair)
        return after, Obs(("answer", answer)), -cost

    def _insert(self, s: SimState, d: int) -> tuple[SimState, Obs, float]:
        v = self.view(s, d)
        cost = self._moves(s, 0, v.ml) + bq.cost_insert(v.eta)
        keep = frozenset(p for p in s.committed if p[0] != d)
        kept = frozenset(p for p in s.confirmed if p[0] != d)
        base = s.evolve(picker=PICKER_CODES[OVERSPHERE], catcher=v.ml, committed=keep,
                       confirmed=kept)  # fmt: skip
        if s.truth[d] != v.ml:
            return base.evolve(excluded=s.excluded | {(d, v.ml)}), Obs(("no-fit",)), -cost
        after = base.evolve(holding=-1, m=0, poor=False, inserted=s.inserted | {d})
        bonus = self.config.finish_bonus if after.done else 0.0
        return after, Obs(("fitted",)), bonus - cost


def root_state(belief: BeliefState, ctx: Context, truth: tuple[int, ...], poor: bool) -> SimState:
    """The particle of the belief with the given hidden part."""
    inst = belief.planning_instance
    rows = []
    for i in range(inst.n):
        shapes = ctx.blocks[ctx.block_of[i]].shapes
        rows.append(tuple(inst.similarity[i][j] for j in shapes))

    def pairs(ps: tuple[tuple[str, str], ...]) -> frozenset[tuple[int, int]]:
        return frozenset(
            (inst.blob_index(b), inst.shape_index(s))
            for b, s in ps
            if b in ctx.blob_ids and s in ctx.shape_ids
        )

    catcher = belief.catcher
    return SimState(
        truth=truth,
        poor=poor,
        k=belief.k,
        m=belief.m if belief.holding else 0,
        picker=PICKER_CODES[belief.picker],
        catcher=NEUTRAL_CODE
        if catcher.cavity is None or catcher.cavity not in ctx.shape_ids
        else inst.shape_index(catcher.cavity),
        holding=-1 if belief.holding is None else inst.blob_index(belief.holding),
        rows=tuple(rows),
        committed=pairs(belief.committed),
        confirmed=pairs(belief.confirmed),
        excluded=pairs(belief.excluded),
        inserted=frozenset(),
    )


class Generative(pomdp_py.BlackboxModel):  # type: ignore[misc]
    """pomdp-py's generative model G(s, a) = (s', o, r, steps): one macro is one step."""

    def __init__(self, ctx: Context) -> None:
        self.ctx = ctx

    def sample(self, state: SimState, action: Macro) -> tuple[SimState, Obs, float, int]:
        s, o, r = self.ctx.step(state, action)
        return s, o, r, 1


class Rollouts(pomdp_py.RolloutPolicy):  # type: ignore[misc]
    """The action set of a state (for the tree) and the domain rollout policy."""

    def __init__(self, ctx: Context) -> None:
        self.ctx = ctx

    def get_all_actions(self, state: SimState | None = None, history: Any = None) -> list[Macro]:
        if state is None:
            raise ValueError("the macro-actions depend on the state")
        return self.ctx.legal(state)

    def rollout(self, state: SimState, history: Any = None) -> Macro:
        return self.ctx.rollout_action(state)

    def sample(self, state: SimState) -> Macro:
        return self.ctx.rollout_action(state)


def max_depth(n: int) -> int:
    """Macro-steps enough to finish n pieces with a few failures (look, pick, show, ask,
    insert per piece and some retries)."""
    return 6 * n + 6


def expected_cost(value: float, ctx: Context) -> float:
    """The expected cost to go of a root value (the bonus taken off); nan when unknown."""
    return ctx.config.finish_bonus - value if math.isfinite(value) else math.nan
