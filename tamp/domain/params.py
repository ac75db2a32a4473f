"""The belief-space parameters of an instance (docs/domain.md section 2)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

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
