"""The typed configuration of the online POMDP policy (no pomdp-py import here).

A decision's budget is a number of POMCP simulations (reproducible from the seed) or a
wall-clock time (anytime, not reproducible); the model's fault rates are what the policy
assumes about the world, not what the world does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from tamp.domain.params import DEFAULT_NOISE
from tamp.errors import TampError

MAX_SIMULATIONS = 1_000_000
MAX_DECISION_S = 600.0
DEFAULT_SIMULATIONS = 300


@dataclass(frozen=True)
class DecisionBudget:
    """Simulations per decision, or seconds per decision (exactly one of the two)."""

    simulations: int | None = DEFAULT_SIMULATIONS
    seconds: float | None = None

    def __post_init__(self) -> None:
        if (self.simulations is None) == (self.seconds is None):
            raise TampError("a decision budget is simulations or seconds, exactly one of them")
        n = self.simulations
        if n is not None and (
            isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_SIMULATIONS
        ):
            raise TampError(
                f"simulations per decision must be an integer in 1..{MAX_SIMULATIONS}, got {n!r}"
            )
        s = self.seconds
        if s is not None and not (
            isinstance(s, int | float) and math.isfinite(s) and 0 < s <= MAX_DECISION_S
        ):
            raise TampError(f"seconds per decision must lie in (0, {MAX_DECISION_S:g}], got {s!r}")

    @property
    def label(self) -> str:
        return f"{self.simulations} simulations" if self.seconds is None else f"{self.seconds:g} s"


@dataclass(frozen=True)
class ModelFaults:
    """The fault rates the policy's model assumes (docs/pomdp.md); the world's may differ."""

    perception_noise: float = DEFAULT_NOISE
    wrong_answer_rate: float = 0.05
    grasp_failure_rate: float = 0.05
    poor_grasp_rate: float = 0.1
    poor_grasp_factor: tuple[float, float] = (0.5, 0.8)

    def __post_init__(self) -> None:
        for name in (
            "perception_noise",
            "wrong_answer_rate",
            "grasp_failure_rate",
            "poor_grasp_rate",
        ):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise TampError(f"model {name.replace('_', ' ')} must lie in [0, 1], got {value}")


@dataclass(frozen=True)
class PomcpConfig:
    """The online policy: POMCP with a budget per decision, over the macro-action model.

    ``particles``: how many states the root belief is drawn as; ``show_samples``: how many
    simulated similarity rows per (true shape, candidates, grasp) the model draws from, so
    the search tree's show observations stay finite; ``finish_bonus``: the terminal reward
    of a finished kit; ``exploration``: UCB1's constant (in cost units).
    """

    planner: str = "pomcp"
    budget: DecisionBudget = field(default_factory=DecisionBudget)
    seed: int = 0
    faults: ModelFaults = field(default_factory=ModelFaults)
    particles: int = 1000
    show_samples: int = 8
    finish_bonus: float = 100.0
    exploration: float = 10.0

    def __post_init__(self) -> None:
        if not 1 <= self.particles <= 100_000:
            raise TampError(f"particles must lie in 1..100000, got {self.particles}")
        if not 1 <= self.show_samples <= 1000:
            raise TampError(f"show samples must lie in 1..1000, got {self.show_samples}")
        if not (math.isfinite(self.exploration) and self.exploration >= 0):
            raise TampError(f"exploration must be finite and >= 0, got {self.exploration}")


def decision_budget(simulations: int | None, seconds: float | None) -> DecisionBudget | None:
    """The budget of these settings, or None (the policy's default) when both are None."""
    if simulations is None and seconds is None:
        return None
    return DecisionBudget(simulations=simulations, seconds=seconds)
