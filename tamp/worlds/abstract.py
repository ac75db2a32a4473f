"""A world that samples the stochastic model of docs/domain.md section 5 from the truth.

Cheap enough for Monte Carlo evaluation of thousands of episodes. Each kind of chance
(table noise, show noise, grasps, the user) draws from its own stream of one seed,
so two executives that act differently on the same seed still face the same table
and the same user as far as possible.

Choices of ours: a failed grasp leaves the piece where it was (the position belief
stays valid) and the picker over the table; a poor grasp is a property of a grasp
(drawn at pick, it lowers every show of that grasp, as in the thesis's figure 6.1); an
insertion of the wrong shape always fails. The world alone holds the truth, so it reports
what only the truth tells as diagnostics in the ``Outcome``: ``wrong_answer`` (the user
lied) and ``rotation_miss`` (a piece went in with the estimate the executive fused from
its shows off by more than alpha; the spec's insert ignores the rotation).

The pose-error model (``FaultConfig.pose_failures``, off by default) makes the right
shape fail too, as the thesis's robot did (6.2: small displacements kept a correctly
aligned piece from falling in). The world keeps the estimates the executive fuses from
what it reported: the grasp is made at the fused table estimate of the piece (an error
e_xyz from its true position, fixed at pick), and the piece is turned by the fused
rotation of the shows since the pick (an error e_rot). Each counts by its ratio to its
tolerance, r = e_xyz / delta and e_rot / alpha, the quantities eps_xyz and eps_rot
bound: P(r > 1) = eps. The insertion misses with probability

    1 - (1 - f(r_xyz)) (1 - f(r_rot)),   f(r) = 1 / (1 + exp(-(r - 1) / softness)),

which grows with either error and is 1/2 at the tolerance, so with a small softness
the miss rate is about 1 - (1 - eps_rot)(1 - eps_xyz) <= 2 eps_max for a plan that
observed enough. A miss reports ``pose_error``: the executive keeps the shape, shows the
piece again and retries; the world re-draws the in-hand offset (the piece shifted on
the rim) from the same table belief.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import assert_never

import numpy as np

from tamp.belief import angular_difference, cyclic_fuse, posterior_variance, wrap
from tamp.belief.state import PRIOR_MEAN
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
from tamp.domain.observations import Outcome, TableObservation
from tamp.domain.params import DEFAULT_NOISE
from tamp.domain.precision import DECIMALS
from tamp.domain.shapes import get_shape
from tamp.domain.similarity import noisy_similarity_row
from tamp.errors import TampError


@dataclass(frozen=True)
class FaultConfig:
    """The rates of the things that go wrong, and the perception noise.

    perception_noise: std of the noise on each similarity (as ``tamp generate --noise``);
    wrong_answer_rate: chance the user names a wrong shape of the blob's colour;
    grasp_failure_rate: chance a pick misses; poor_grasp_rate: chance a pick holds the
    piece precariously, which scales every show similarity of that grasp by a factor
    drawn from ``poor_grasp_factor``.
    """

    perception_noise: float = DEFAULT_NOISE
    wrong_answer_rate: float = 0.0
    grasp_failure_rate: float = 0.0
    poor_grasp_rate: float = 0.0
    poor_grasp_factor: tuple[float, float] = (0.5, 0.8)
    pose_failures: bool = False
    pose_softness: float = 0.1

    def __post_init__(self) -> None:
        if self.perception_noise < 0:
            raise TampError(f"perception noise must be >= 0, got {self.perception_noise}")
        for name in ("wrong_answer_rate", "grasp_failure_rate", "poor_grasp_rate"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise TampError(f"{name.replace('_', '-')} must lie in [0, 1], got {value}")
        lo, hi = self.poor_grasp_factor
        if not 0.0 < lo <= hi <= 1.0:
            raise TampError(f"poor grasp factor must satisfy 0 < lo <= hi <= 1, got {lo}, {hi}")
        if not 0.0 < self.pose_softness <= 10.0:
            raise TampError(f"pose softness must lie in (0, 10], got {self.pose_softness}")

    @property
    def label(self) -> str:
        """A short name for reports, e.g. ``wrong 0.05, grasp 0, poor 0, noise 0.05``."""
        poor = f"poor {self.poor_grasp_rate:g}"
        if self.poor_grasp_factor != (0.5, 0.8):
            poor += " (x{:g}-{:g})".format(*self.poor_grasp_factor)
        pose = f", pose errors (softness {self.pose_softness:g})" if self.pose_failures else ""
        return (
            f"wrong {self.wrong_answer_rate:g}, grasp {self.grasp_failure_rate:g}, "
            f"{poor}, noise {self.perception_noise:g}{pose}"
        )


class AbstractWorld:
    """Samples observations and outcomes from a truth-bearing instance.

    Built from its configuration (the instance with its truth, a seed, the fault rates);
    ``reset`` starts an episode with fresh random streams from ``seed`` and returns what
    the robot knows at the start: the instance without its truth. An episode is
    reproducible from (instance, seed, config). The world alone holds the truth; it
    reports what only the truth tells (a lie, a rotation estimate off by more than alpha)
    as diagnostics in each ``Outcome``.
    """

    def __init__(
        self, instance: Instance, seed: int = 0, config: FaultConfig | None = None
    ) -> None:
        if instance.truth is None:
            raise TampError(f"instance {instance.name} has no truth: the world cannot simulate it")
        self.instance = instance
        self.seed = seed
        self.config = config or FaultConfig()
        self._truth = {t.blob: t for t in instance.truth.blobs}
        self._colour = {b.id: b.colour for b in instance.blobs}
        self._started = False

    def reset(self) -> Instance:
        inst = self.instance
        self._remaining = {s.id for s in inst.shapes}
        self._on_table = {b.id for b in inst.blobs}
        self._holding: str | None = None
        self._grasp_factor = 1.0
        # What the executive has been told, to know the error its estimates carry.
        self._seen: dict[str, list[np.ndarray]] = {b.id: [] for b in inst.blobs}
        self._grasp_error = 0.0  # |fused table estimate - truth| of the held piece, at pick
        self._rotations: list[float] = []  # the shows of the held piece since the pick
        streams = np.random.SeedSequence(self.seed).spawn(5)
        self._rng_table, self._rng_show, self._rng_grasp, self._rng_user, self._rng_pose = (
            np.random.default_rng(s) for s in streams
        )
        self._started = True
        return inst.replace(truth=None)

    def _check_started(self) -> None:
        if not self._started:
            raise TampError("the world has not been reset: call reset() to start an episode")

    def observe_table(self) -> TableObservation:
        self._check_started()
        sigma = self.instance.params.sigma_obs
        out = []
        for b in self.instance.blobs:  # fixed order: one draw of 3 per blob on the table
            if b.id in self._on_table:
                pos = np.asarray(self._truth[b.id].position) + sigma * self._rng_table.normal(
                    size=3
                )
                self._seen[b.id].append(pos)
                out.append((b.id, (float(pos[0]), float(pos[1]), float(pos[2]))))
        return TableObservation(tuple(out))

    def execute(self, action: Action) -> Outcome:
        self._check_started()
        match action:
            case ObserveTable():
                return Outcome(True, table=self.observe_table())
            case AssumePose():
                return Outcome(True)
            case Pick(blob=blob):
                return self._pick(blob)
            case ShowBlob(blob=blob):
                return self._show(blob)
            case ReceiveFeedback(blob=blob):
                return self._feedback(blob)
            case Insert(blob=blob, shape=shape):
                return self._insert(blob, shape)
            case _:
                assert_never(action)

    def _pick(self, blob: str) -> Outcome:
        if self._holding is not None or blob not in self._on_table:
            return Outcome(False, message=f"cannot pick {blob}: not on the table or hand full")
        cfg = self.config
        missed, poor, factor = self._rng_grasp.random(3)  # always three draws per pick
        if missed < cfg.grasp_failure_rate:
            return Outcome(False, message="the grasp missed")
        self._on_table.discard(blob)
        self._holding = blob
        self._grasp_error = self._table_error(blob)
        self._rotations = []
        lo, hi = cfg.poor_grasp_factor
        self._grasp_factor = lo + (hi - lo) * factor if poor < cfg.poor_grasp_rate else 1.0
        poor_note = f"poor grasp (similarity x{self._grasp_factor:.2f})"
        return Outcome(True, message=poor_note if self._grasp_factor < 1.0 else "")

    def _show(self, blob: str) -> Outcome:
        if self._holding != blob:
            return Outcome(False, message=f"cannot show {blob}: not held")
        truth = self._truth[blob]
        true_shape = get_shape(truth.shape)
        nu = self.instance.params.nu_obs_deg
        rotation = wrap(truth.rotation_deg + nu * self._rng_show.normal(), true_shape.period_deg)
        self._rotations.append(rotation)
        candidates = [
            get_shape(s.id)
            for s in self.instance.shapes
            if s.id in self._remaining and s.colour == self._colour[blob]
        ]
        row = noisy_similarity_row(
            true_shape, candidates, self._rng_show, self.config.perception_noise
        )
        row = np.clip(row * self._grasp_factor, 1e-3, 1.0)
        similarity = tuple(
            (c.id, round(float(v), DECIMALS)) for c, v in zip(candidates, row, strict=True)
        )
        return Outcome(True, rotation_deg=rotation, similarity=similarity)

    def _table_error(self, blob: str) -> float:
        """|fused table estimate - truth| of a blob, as the executive fuses it (4.6)."""
        p = self.instance.params
        seen = self._seen[blob]
        if not seen:
            return math.inf
        truth = np.asarray(self._truth[blob].position)
        total = np.sum(seen, axis=0)
        if p.sigma0 is None:  # an infinite prior: the estimate is the mean observation
            return float(np.linalg.norm(total / len(seen) - truth))
        w_prior, w_obs = 1.0 / p.sigma0**2, 1.0 / p.sigma_obs**2
        estimate = (w_prior * np.asarray(PRIOR_MEAN) + w_obs * total) / (
            w_prior + w_obs * len(seen)
        )
        return float(np.linalg.norm(estimate - truth))

    def _pose_miss(self, blob: str, rot_error: float) -> str:
        """Draw whether the insertion misses on pose, given the held piece's rotation error;
        the reason, or "" when it goes in."""
        p, cfg = self.instance.params, self.config
        r_xyz, r_rot = self._grasp_error / p.delta, rot_error / p.alpha_deg

        def f(r: float) -> float:
            z = (r - 1.0) / cfg.pose_softness
            return 1.0 if z > 700 else 1.0 / (1.0 + math.exp(-z))

        miss = 1.0 - (1.0 - f(r_xyz)) * (1.0 - f(r_rot))
        if self._rng_pose.random() >= miss:
            return ""
        why = (
            f"{blob} missed the cavity: position off {1000 * self._grasp_error:.1f} mm "
            f"(r = {r_xyz:.2f}), rotation off {rot_error:.1f} deg (r = {r_rot:.2f})"
        )
        # The piece shifted on the rim: a fresh in-hand offset, as good as the table belief.
        k = len(self._seen[blob])
        sigma_k = math.sqrt(posterior_variance(k, p.sigma_obs, p.sigma0)) if k else math.inf
        self._grasp_error = float(np.linalg.norm(sigma_k * self._rng_pose.normal(size=3)))
        self._rotations = []
        return why

    def _rotation_error(self, blob: str, shape: str) -> float:
        """|estimate - truth| of the held piece's rotation, over ``shape``'s period, with the
        estimate the executive fuses (4.12) from the shows since the pick; inf unshown."""
        if not self._rotations:
            return math.inf
        period = get_shape(shape).period_deg
        mean, var = 0.0, math.inf
        for theta in self._rotations:
            mean, var = cyclic_fuse(mean, var, theta, self.instance.params.nu_obs_deg**2, period)
        return abs(angular_difference(mean, self._truth[blob].rotation_deg, period))

    def _feedback(self, blob: str) -> Outcome:
        true = self._truth[blob].shape
        wrong = sorted(
            s.id
            for s in self.instance.shapes
            if s.id in self._remaining and s.colour == self._colour[blob] and s.id != true
        )
        lie, pick = self._rng_user.random(2)
        if wrong and lie < self.config.wrong_answer_rate:
            return Outcome(True, answer=wrong[int(pick * len(wrong))], wrong_answer=True)
        return Outcome(True, answer=true)

    def _insert(self, blob: str, shape: str) -> Outcome:
        if self._holding != blob:
            return Outcome(False, message=f"cannot insert {blob}: not held")
        if self._truth[blob].shape != shape:
            return Outcome(False, message=f"{blob} does not fit the {shape} cavity")
        rot_error = self._rotation_error(blob, shape)  # inf when the piece was never shown
        if self.config.pose_failures:
            miss = self._pose_miss(blob, rot_error)
            if miss:
                return Outcome(False, message=miss, pose_error=True)
        self._holding = None
        self._remaining.discard(shape)
        # The spec's insert ignores the rotation; eps_rot bounds how often it is off.
        off = math.isfinite(rot_error) and rot_error > self.instance.params.alpha_deg
        return Outcome(True, rotation_miss=off)
