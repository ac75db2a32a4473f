"""The belief-space parameters of an instance (docs/domain.md section 2)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import Any, Literal

FeedbackGuess = Literal["ml", "any"]

DEFAULT_NOISE = 0.05
"""Std of the simulated perception noise on each similarity (generation and every show)."""


@dataclass(frozen=True)
class Params:
    """Tolerances, noise levels and cost knobs, with the spec's defaults.

    delta: position tolerance of a grasp (m); alpha_deg: rotation tolerance (deg);
    eps_max: largest acceptable probability of being outside the tolerance;
    sigma_obs: std of one table observation per axis (m); nu_obs_deg: std of one
    rotation observation (deg); sigma0: prior std of positions (None: infinite prior);
    b_min: least similarity for inserting without asking; zeta: feedback cost knob;
    rho: weight of the grasp risk in the pick cost; p: similarity sharpening exponent;
    extra_levels: None (the default) lets the planner reach every belief level an
    optimal plan can need (levels.k_max and m_max derive them per instance); a number
    caps the levels at k_min + extra_levels and m_min + extra_levels instead;
    feedback_guess: which answer the determinised receive_feedback assumes.

    Calibrated noise (docs/noise-model.md; all off by default, which is the thesis):
    sigma_floor (m) and nu_floor_deg: the systematic floor of a table look's and of a
    close-up look's error, which more looks do not average away (docs/domain-rules.md);
    match_sigma: None for the thesis's Sinkhorn-scaled P(M), else the std of a similarity
    about its mean, and P(M) is the exact posterior over assignments within a colour: a
    blob scores its own template match_true on average, another template match_true -
    match_gap - match_slope * (1 - their outline similarity).
    """

    delta: float = 0.005
    alpha_deg: float = 5.0
    eps_max: float = 0.05
    sigma_obs: float = 0.005
    nu_obs_deg: float = 5.0
    sigma0: float | None = None
    b_min: float = 0.5
    zeta: float = 0.5
    rho: float = 1.0
    p: float = 4.0
    extra_levels: int | None = None
    feedback_guess: FeedbackGuess = "ml"
    sigma_floor: float = 0.0
    nu_floor_deg: float = 0.0
    match_sigma: float | None = None
    match_true: float = 1.0
    match_slope: float = 1.0
    match_gap: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """The JSON of the parameters: the calibration fields only where they differ from
        the defaults, so an uncalibrated instance writes the bytes it always did."""
        out = asdict(self)
        for f in fields(self):
            if f.name in CALIBRATION_FIELDS and out[f.name] == f.default:
                del out[f.name]
        return out


CALIBRATION_FIELDS = (
    "sigma_floor", "nu_floor_deg", "match_sigma", "match_true", "match_slope", "match_gap",
)  # fmt: skip
