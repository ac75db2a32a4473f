"""The cost flavours an encoding writes, without Unified Planning or numerics.

The CLI imports this module to list planners, so it stays light: the scale itself is
computed in scale.py.

``real``: exact floats as Fractions (the validated, reported cost); ``integer``: scaled by
the instance's ``cost_scale`` and rounded, for Fast Downward and SymK, which take only
integer costs; ``constant``: integer, compiled into one constant-cost action per cost
level (split.py), for Aries and for the exported PDDL; ``none``: no metric, for the
cost-blind planners.

Fast Downward keeps costs, g and g + h in 32-bit signed integers. A fixed scale of 10^6
is fine for small instances, but with rho = 3000 a pick at k_min costs about 142, and a
ten-piece plan that picks early costs over 1.6e9 scaled: near the limit, and past it in
g + h. So the scale is chosen per instance (scale.py): the largest power of ten (at most
10^6) at which ``HEADROOM`` times a generous bound on any plan's cost still fits in
2^31 - 1. Each action's cost is then off by at most half a unit of 1/scale.
"""

from __future__ import annotations

from decimal import Decimal
from fractions import Fraction
from typing import Literal

CostMode = Literal["real", "integer", "constant", "none"]
MAX_COST_SCALE = 10**6
"""The finest scale used: costs to 1e-6, where that fits."""
INT32_MAX = 2**31 - 1
HEADROOM = 32
"""How many times the plan-cost bound must fit in 2^31 - 1 (room for g + h and for plans
dearer than the bound's plan, such as a satisficing planner's detours)."""
PDDL_DIGITS = 10
"""Significant digits UP's PDDL writer prints a real constant with (PDDLWriter's
DECIMAL_PRECISION); a Fraction with more warns that it cannot be written exactly."""


class CostWriter:
    """Turns a real cost into the constant a given cost mode writes.

    ``digits``: in real mode, round to that many significant digits (for files written
    as text: a constant with at most PDDL_DIGITS digits prints exactly, without UP's
    precision warning); None keeps the exact float, as validation needs.
    """

    def __init__(
        self, mode: CostMode, scale: int = MAX_COST_SCALE, digits: int | None = None
    ) -> None:
        self.mode = mode
        self.scale = scale
        self.digits = digits

    def __call__(self, value: float) -> Fraction | int:
        if self.mode in ("integer", "constant"):
            return round(value * self.scale)
        if self.digits is not None:
            return Fraction(Decimal(f"{value:.{self.digits}g}"))
        return Fraction(value)
