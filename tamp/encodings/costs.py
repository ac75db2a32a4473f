"""The cost flavours an encoding writes, without importing Unified Planning.

``real``: exact floats as Fractions (the validated, reported cost); ``integer``: scaled by
``COST_SCALE`` and rounded, for Fast Downward and SymK, which take only integer costs;
``constant``: integer, compiled into one constant-cost action per cost level, for Aries
(split.py); ``none``: no metric, for the cost-blind planners.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Literal

CostMode = Literal["real", "integer", "constant", "none"]
COST_SCALE = 10**6


class CostWriter:
    """Turns a real cost into the constant a given cost mode writes."""

    def __init__(self, mode: CostMode) -> None:
        self.mode = mode

    def __call__(self, value: float) -> Fraction | int:
        if self.mode in ("integer", "constant"):
            return round(value * COST_SCALE)
        return Fraction(value)
