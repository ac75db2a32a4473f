"""The person the robot asks: simulated (they see the piece held before them, so they know its
true shape, and lie with a seeded probability) or a real one behind the ``Asker`` callback.

The simulated user is one of the three allowed readers of the simulator's truth
(``tamp.sim.truth``): a real user knows what they see.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np

from tamp.domain.observations import Outcome
from tamp.sim.truth import GroundTruth


class Asker(Protocol):
    """A person at the terminal: ``blob`` is held before them, ``guess`` the planner's shape,
    ``candidates`` the shapes it may be; returns the shape they name."""

    def __call__(self, blob: str, guess: str, candidates: Sequence[str]) -> str: ...


class SimulatedUser:
    """Names the held piece's true shape; wrong with probability ``wrong_answer_rate``, then
    naming one of the other candidates (seeded)."""

    def __init__(self, truth: GroundTruth, wrong_answer_rate: float, rng: np.random.Generator):
        self._truth = truth
        self._rate = wrong_answer_rate
        self._rng = rng

    def answer(
        self, blob: str, guess: str, candidates: Sequence[str], ask: Asker | None
    ) -> Outcome:
        label = self._truth.held_piece()
        if label is None:
            return Outcome(False, message=f"{blob} is not held before the user")
        true = self._truth.shape_of(label)
        if ask is not None:
            answer = ask(blob, guess, candidates)
            return Outcome(True, answer=answer, wrong_answer=answer != true)
        wrong = sorted(s for s in candidates if s != true)
        lie, pick = self._rng.random(2)
        if wrong and lie < self._rate:
            return Outcome(True, answer=wrong[int(pick * len(wrong))], wrong_answer=True)
        return Outcome(True, answer=true)
