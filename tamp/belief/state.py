"""The live belief of an episode: what the executive knows and plans from.

Positions: one fused centroid per blob (4.6) and the table level k, whose variance
follows the closed form of docs/domain.md section 3 (all blobs on the table are
observed together, so they share it). Rotation of the held piece: the show
observations since the pick and the level m; the estimate is their cyclic fusion
(4.12) over the symmetry period of the blob's most likely shape (the shape itself is
uncertain, so we fuse with the period the belief holds most likely, or the committed
shape's; keeping the raw observations lets that period change without losing them).
Identity: the live similarity matrix S (a show replaces the held blob's row), the
committed set M and the confirmed set U, and the pairs a failed insertion ruled out,
which stay 0 whatever later shows say. ``to_instance`` turns it into the instance of
the next planning call. The belief never holds the truth: ``from_instance`` drops it, so
no planning instance (and no log of one) carries it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, replace
from functools import cached_property, lru_cache
from typing import assert_never

import numpy as np

from tamp import belief as bq
from tamp.domain.actions import (
    NEUTRAL,
    OVERSPHERE,
    OVERTABLE,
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
from tamp.domain.instance import Init, Instance, Pair, Truth
from tamp.domain.observations import Outcome, Point, TableObservation
from tamp.domain.params import Params
from tamp.domain.scene import TABLE_REGION, TABLE_TOP_Z
from tamp.domain.shapes import get_shape
from tamp.errors import InstanceError, TampError

# The prior mean of a finite position prior (sigma0): the middle of the reachable table.
PRIOR_MEAN = (
    (TABLE_REGION[0][0] + TABLE_REGION[0][1]) / 2,
    (TABLE_REGION[1][0] + TABLE_REGION[1][1]) / 2,
    TABLE_TOP_Z,
)


@lru_cache(maxsize=256)
def _match(
    S: tuple[tuple[float, ...], ...],
    committed: tuple[tuple[int, int], ...],
    params: Params,
    shapes: tuple[str, ...],
) -> np.ndarray:
    """P(M), memoised: Sinkhorn can take its full 10^5 rounds (a zero that no perfect
    matching avoids, as after a failed insertion), and most actions leave S and M alone."""
    W = bq.match_weights(np.array(S, dtype=float), shapes, params)
    P = bq.probabilities_from_weights(W, committed, params)
    P.setflags(write=False)
    return P


def without_pieces(inst: Instance, pairs: Iterable[Pair]) -> Instance:
    """``inst`` with the given (blob, shape) pieces left out: their rows, columns and truth."""
    pairs = list(pairs)
    gone_b = {b for b, _ in pairs}
    gone_s = {s for _, s in pairs}
    rows = [i for i, b in enumerate(inst.blobs) if b.id not in gone_b]
    cols = [j for j, s in enumerate(inst.shapes) if s.id not in gone_s]
    init = inst.init
    truth = inst.truth
    return inst.replace(
        blobs=tuple(inst.blobs[i] for i in rows),
        shapes=tuple(inst.shapes[j] for j in cols),
        similarity=tuple(tuple(inst.similarity[i][j] for j in cols) for i in rows),
        init=replace(
            init,
            committed=tuple(p for p in init.committed if p[0] not in gone_b),
            confirmed=tuple(p for p in init.confirmed if p[0] not in gone_b),
            must_ask=tuple(b for b in init.must_ask if b not in gone_b),
            never_ask=tuple(b for b in init.never_ask if b not in gone_b),
        ),
        truth=None
        if truth is None
        else Truth(tuple(t for t in truth.blobs if t.blob not in gone_b)),
    )


@dataclass(frozen=True)
class BeliefState:
    """An immutable belief; ``apply`` returns the belief after an action's outcome."""

    base: Instance
    similarity: tuple[tuple[float, ...], ...]
    k: int
    position_var: float
    centroids: tuple[tuple[str, Point], ...]
    m: int
    rotation_obs: tuple[float, ...]
    picker: Pose
    catcher: Pose
    holding: str | None
    committed: tuple[Pair, ...]
    confirmed: tuple[Pair, ...]
    excluded: tuple[Pair, ...]
    inserted: tuple[Pair, ...]
    # What forced failures taught (executive/loop.py): blobs to ask about before
    # inserting, and blobs not to ask about.
    must_ask: tuple[str, ...] = ()
    never_ask: tuple[str, ...] = ()

    @classmethod
    def from_instance(cls, inst: Instance) -> BeliefState:
        """The belief an instance describes (its truth, if any, left out)."""
        init, p = inst.init, inst.params
        return cls(
            base=inst if inst.truth is None else inst.replace(truth=None),
            similarity=inst.similarity,
            k=init.table_observations,
            position_var=bq.posterior_variance(init.table_observations, p.sigma_obs, p.sigma0),
            centroids=(),
            m=init.rotation_observations,
            rotation_obs=(),
            picker=init.picker,
            catcher=init.catcher,
            holding=init.holding,
            committed=init.committed,
            confirmed=init.confirmed,
            excluded=(),
            inserted=(),
            must_ask=init.must_ask,
            never_ask=init.never_ask,
        )

    # ------------------------------------------------------------------ derived views

    @property
    def done(self) -> bool:
        return len(self.inserted) == self.base.n

    @property
    def eps_xyz(self) -> float:
        return bq.eps_xyz(self.k, self.base.params)

    @property
    def eps_rot(self) -> float:
        return bq.eps_rot(self.m, self.base.params)

    def on_table(self, blob: str) -> bool:
        return blob != self.holding and blob not in {b for b, _ in self.inserted}

    def centroid(self, blob: str) -> Point | None:
        return dict(self.centroids).get(blob)

    def s_value(self, blob: str, shape: str) -> float:
        """Live S[blob][shape] (0 for a pair a failed insertion ruled out)."""
        if (blob, shape) in self.excluded:
            return 0.0
        return self.similarity[self.base.blob_index(blob)][self.base.shape_index(shape)]

    def to_instance(self) -> Instance:
        """The instance of the next planning call: inserted pieces left out, init = now."""
        if self.done:
            raise TampError("every piece is inserted: there is nothing left to plan")
        S = [list(row) for row in self.similarity]
        for b, s in self.excluded:
            S[self.base.blob_index(b)][self.base.shape_index(s)] = 0.0
        now = self.base.replace(
            similarity=tuple(tuple(row) for row in S),
            init=Init(
                table_observations=self.k,
                rotation_observations=self.m if self.holding else 0,
                picker=self.picker,
                catcher=self.catcher,
                holding=self.holding,
                committed=self.committed,
                confirmed=self.confirmed,
                must_ask=self.must_ask,
                # Knowledge that would leave no plan is dropped: b_min now forces asking.
                never_ask=tuple(b for b in self.never_ask if not self.feedback_forced(b)),
            ),
        )
        return without_pieces(now, self.inserted)

    def feedback_forced(self, blob: str) -> bool:
        """No shape still open to the blob (of its colour, its cavity free, not ruled out for
        it) may be inserted without asking (S <= b_min). Filled cavities do not count: their
        S may stay above b_min while the blob can no longer go there."""
        colour = self.base.blobs[self.base.blob_index(blob)].colour
        b_min = self.base.params.b_min
        filled = {shape for _, shape in self.inserted}
        return all(
            self.s_value(blob, s.id) <= b_min
            for s in self.base.shapes
            if s.colour == colour
            and (blob, s.id) not in self.confirmed
            and s.id not in filled
            and (blob, s.id) not in self.excluded
        )

    def learn(self, must_ask: str | None = None, never_ask: str | None = None) -> BeliefState:
        """The belief with a forced failure's lesson: the latest lesson about a blob wins."""
        ask, skip = list(self.must_ask), list(self.never_ask)
        if must_ask is not None:
            ask, skip = [*ask, must_ask], [b for b in skip if b != must_ask]
        if never_ask is not None:
            ask, skip = [b for b in ask if b != never_ask], [*skip, never_ask]
        return replace(
            self, must_ask=tuple(dict.fromkeys(ask)), never_ask=tuple(dict.fromkeys(skip))
        )

    @cached_property
    def planning_instance(self) -> Instance:
        return self.to_instance()

    @cached_property
    def P(self) -> np.ndarray:
        """P(M) over the planning instance's blobs and shapes."""
        inst = self.planning_instance
        pairs = tuple((inst.blob_index(b), inst.shape_index(s)) for b, s in self.committed)
        shapes = tuple(s.id for s in inst.shapes)
        return _match(inst.similarity, pairs, inst.params, shapes)

    def probability(self, blob: str, shape: str) -> float:
        inst = self.planning_instance
        return float(self.P[inst.blob_index(blob), inst.shape_index(shape)])

    def eta(self, blob: str) -> float:
        """Normalised entropy of the blob's row of P(M) (4.21)."""
        return bq.normalised_entropy(self.P[self.planning_instance.blob_index(blob)])

    def is_ml(self, blob: str, shape: str) -> bool:
        inst = self.planning_instance
        return bq.is_most_likely(self.P, inst.blob_index(blob), inst.shape_index(shape))

    def ml_shape(self, blob: str) -> str:
        """The committed shape of the blob, else its most likely one (first of ties)."""
        for b, s in self.committed:
            if b == blob:
                return s
        inst = self.planning_instance
        return inst.shapes[int(np.argmax(self.P[inst.blob_index(blob)]))].id

    def rotation_estimate(self, shape: str | None = None) -> tuple[float, float] | None:
        """(mean, variance) in degrees of the held piece's rotation, fused by 4.12.

        The period is that of ``shape``, by default the held blob's most likely shape.
        None when nothing is held or it has not been shown since the pick.
        """
        if self.holding is None or not self.rotation_obs:
            return None
        period = get_shape(shape or self.ml_shape(self.holding)).period_deg
        obs_var = self.base.params.nu_obs_deg**2
        mean, var = 0.0, math.inf
        for theta in self.rotation_obs:
            mean, var = bq.cyclic_fuse(mean, var, theta, obs_var, period)
        return mean, var

    # ------------------------------------------------------------------ preconditions

    def check(self, action: Action) -> str | None:
        """Why the action's precondition (docs/domain.md section 4) fails now, or None."""
        p = self.base.params
        arms_neutral = self.picker == NEUTRAL and self.catcher == NEUTRAL
        match action:
            case AssumePose(robot=robot, pose=pose):
                now = self.picker if robot is Robot.PICKER else self.catcher
                return f"{robot} is already at {pose}" if now == pose else None
            case ObserveTable():
                if not arms_neutral:
                    return "observe_table needs both arms neutral"
                picks = sum(self.on_table(b.id) for b in self.base.blobs)
                top = bq.k_max(p, picks)
                return "the table level is at its maximum" if self.k >= top else None
            case Pick(blob=blob):
                if not arms_neutral:
                    return "pick needs both arms neutral"
                if self.holding is not None:
                    return f"the hand holds {self.holding}"
                if not self.on_table(blob):
                    return f"{blob} is not on the table"
                if self.eps_xyz > p.eps_max:
                    return f"eps_xyz = {self.eps_xyz:.3g} > eps_max after {self.k} observations"
                return None
            case ShowBlob(blob=blob):
                if self.picker != SHOW or self.catcher != NEUTRAL:
                    return "show_blob needs the picker at show and the catcher neutral"
                if self.holding != blob:
                    return f"{blob} is not held"
                return "the rotation level is at its maximum" if self.m >= bq.m_max(p) else None
            case ReceiveFeedback(blob=blob, shape=shape):
                return self._check_feedback(blob, shape)
            case Insert(blob=blob, shape=shape):
                return self._check_insert(blob, shape)
            case _:
                assert_never(action)

    def _check_feedback(self, blob: str, shape: str) -> str | None:
        p = self.base.params
        if self.picker != SHOW or self.holding != blob:
            return f"receive_feedback needs {blob} held at show"
        if any(b == blob for b, _ in self.committed):
            return f"{blob} is already committed"
        if blob in self.never_ask and not self.feedback_forced(blob):
            return f"asking about {blob} is pointless (a forced failure said so)"
        any_guess = p.feedback_guess == "any"
        ok = self.probability(blob, shape) > 0.0 if any_guess else self.is_ml(blob, shape)
        return None if ok else f"{shape} is no longer a possible guess for {blob}"

    def _check_insert(self, blob: str, shape: str) -> str | None:
        p = self.base.params
        if self.picker != NEUTRAL or self.catcher != cavity(shape):
            return f"insert needs the picker neutral and the catcher at {cavity(shape)}"
        if self.holding != blob:
            return f"{blob} is not held"
        if self.eps_rot > p.eps_max:
            return f"eps_rot = {self.eps_rot:.3g} > eps_max after {self.m} shows"
        if not self.is_ml(blob, shape):
            return f"{shape} is no longer the most likely shape of {blob} ({self.ml_shape(blob)})"
        if blob in self.must_ask and (blob, shape) not in self.confirmed:
            return f"{blob} must be asked about first (a forced failure said so)"
        if self.s_value(blob, shape) <= p.b_min and (blob, shape) not in self.confirmed:
            return f"S[{blob}][{shape}] = {self.s_value(blob, shape):.3f} <= b_min, unconfirmed"
        return None

    def cost(self, action: Action) -> float:
        """The action's cost by the spec's formulas, in the belief before its effect."""
        p = self.base.params
        match action:
            case AssumePose():
                return bq.COST_ASSUME_POSE
            case ObserveTable():
                return bq.cost_observe_table(self.k, p)
            case Pick():
                return bq.cost_pick(self.k, p)
            case ShowBlob():
                return bq.cost_show_blob(self.m, p)
            case ReceiveFeedback(blob=blob):
                return bq.cost_receive_feedback(self.eta(blob), p)
            case Insert(blob=blob):
                return bq.cost_insert(self.eta(blob))
            case _:
                assert_never(action)

    # ------------------------------------------------------------------ updates

    def apply(self, action: Action, outcome: Outcome) -> BeliefState:
        """The belief after ``action`` had ``outcome``."""
        if outcome.dropped:  # whatever the action, the hand is empty and both arms neutral
            return replace(
                self, holding=None, picker=NEUTRAL, catcher=NEUTRAL, m=0, rotation_obs=()
            )
        match action:
            case AssumePose(robot=Robot.PICKER, pose=pose):
                return replace(self, picker=pose)
            case AssumePose(pose=pose):
                return replace(self, catcher=pose)
            case ObserveTable():
                if outcome.table is None:
                    raise TampError("observe_table came back without an observation")
                return self.with_table_observation(outcome.table)
            case Pick(blob=blob):
                if not outcome.success:  # the piece stays where it was; the picker moved over it
                    return replace(self, picker=OVERTABLE)
                return replace(self, picker=OVERTABLE, holding=blob, m=0, rotation_obs=())
            case ShowBlob(blob=blob):
                return self.with_show(blob, outcome)
            case ReceiveFeedback(blob=blob):
                if outcome.answer is None:
                    raise TampError("receive_feedback came back without an answer")
                pair = (blob, outcome.answer)  # the user's real answer is what counts
                return replace(
                    self, committed=(*self.committed, pair), confirmed=(*self.confirmed, pair)
                )
            case Insert(blob=blob, shape=shape):
                if not outcome.success and outcome.pose_error:
                    return self.with_pose_miss()
                return self.with_insert(blob, shape, outcome.success)
            case _:
                assert_never(action)

    def with_table_observation(self, obs: TableObservation) -> BeliefState:
        p = self.base.params
        obs_var = p.sigma_obs**2
        prior = None if p.sigma0 is None else PRIOR_MEAN
        means = dict(self.centroids)
        new_var = self.position_var
        for blob, point in obs.centroids:
            old = means.get(blob, prior)
            if old is None:  # an infinite prior: the first observation is the estimate
                means[blob] = point
                continue
            mean, _ = bq.fuse(np.asarray(old), self.position_var, np.asarray(point), obs_var)
            means[blob] = (float(mean[0]), float(mean[1]), float(mean[2]))
        _, new_var = bq.fuse(0.0, self.position_var, 0.0, obs_var)
        ordered = tuple((b.id, means[b.id]) for b in self.base.blobs if b.id in means)
        return replace(self, k=self.k + 1, position_var=new_var, centroids=ordered)

    def with_show(self, blob: str, outcome: Outcome) -> BeliefState:
        i = self.base.blob_index(blob)
        row = list(self.similarity[i])
        for shape, value in outcome.similarity:
            row[self.base.shape_index(shape)] = value
        S = tuple(tuple(row) if r == i else old for r, old in enumerate(self.similarity))
        rotation = () if outcome.rotation_deg is None else (outcome.rotation_deg,)
        return replace(
            self, m=self.m + 1, rotation_obs=(*self.rotation_obs, *rotation), similarity=S
        )

    def with_pose_miss(self) -> BeliefState:
        """The piece met its cavity off pose: the shape stands, the rotation belief does not
        (the piece shifted in the hand), so the held piece must be shown again."""
        return replace(self, picker=OVERSPHERE, m=0, rotation_obs=())

    def with_insert(self, blob: str, shape: str, fitted: bool) -> BeliefState:
        committed = tuple(pair for pair in self.committed if pair[0] != blob)
        confirmed = tuple(pair for pair in self.confirmed if pair[0] != blob)
        if fitted:
            return replace(
                self,
                inserted=(*self.inserted, (blob, shape)),
                holding=None,
                picker=OVERSPHERE,
                m=0,
                rotation_obs=(),
                committed=committed,
                confirmed=confirmed,
            )
        # It does not fit: that shape is ruled out for the blob (S[d][s] = 0, section 5)
        # and any commitment to it was wrong. The picker stays over the sphere, holding it.
        out = replace(
            self,
            excluded=(*self.excluded, (blob, shape)),
            picker=OVERSPHERE,
            committed=committed,
            confirmed=confirmed,
        )
        if not out.done:
            try:
                out.planning_instance  # noqa: B018 (built to check it is consistent)
            except InstanceError:
                # Ruling the shape out leaves its colour no consistent assignment: the
                # belief's own evidence says the shape is right, so the pose was not
                # (a physical insertion can jam for either reason; docs/domain-rules.md).
                return self.with_pose_miss()
        return out
