"""The cost flavours an encoding writes, and the integer scale, without Unified Planning.

``real``: exact floats as Fractions (the validated, reported cost); ``integer``: scaled by
the instance's ``cost_scale`` and rounded, for Fast Downward and SymK, which take only
integer costs; ``constant``: integer, compiled into one constant-cost action per cost
level (split.py), for Aries and for the exported PDDL; ``none``: no metric, for the
cost-blind planners.

Fast Downward keeps costs, g and g + h in 32-bit signed integers. A fixed scale of 10^6
is fine for small instances, but with rho = 3000 a pick at k_min costs about 142, and a
ten-piece plan that picks early costs over 1.6e9 scaled: near the limit, and past it in
g + h. So the scale is chosen per instance: the largest power of ten (at most 10^6) at
which ``HEADROOM`` times a generous bound on any plan's cost (``plan_cost_bound``) still
fits in 2^31 - 1. Each action's cost is then off by at most half a unit of 1/scale.
"""

from __future__ import annotations

import math
from decimal import Decimal
from fractions import Fraction
from typing import Literal

from tamp.belief import levels
from tamp.domain.instance import Instance
from tamp.errors import EncodingError

CostMode = Literal["real", "integer", "constant", "none"]
MAX_COST_SCALE = 10**6
"""The finest scale used: costs to 1e-6, where that fits."""
INT32_MAX = 2**31 - 1
HEADROOM = 32
"""How many times the plan-cost bound must fit in 2^31 - 1 (room for g + h and for plans
dearer than the bound's plan, such as a satisficing planner's detours)."""
MOVES_PER_PIECE = 8
"""assume_pose actions a piece can need: park both arms, show, back, catcher to cavity."""


def plan_cost_bound(inst: Instance) -> float:
    """A generous bound on the cost of a plan without repeated work.

    Every table observation the encoding allows, every pick at the dearest level it may
    happen (k_min or the start level: pick costs fall with k), and per piece every show
    the encoding allows, the dearer of asking then inserting (1 + zeta, then 1) and
    inserting blind (at most 2), and ``MOVES_PER_PIECE`` moves.
    """
    p = inst.params
    k0, m0 = inst.init.table_observations, inst.init.rotation_observations
    picks = inst.n - (inst.init.holding is not None)
    k_top = max(levels.k_max(p, picks), k0)
    m_top = max(levels.m_max(p), m0)
    observe = sum(levels.cost_observe_table(k, p) for k in range(k0, k_top))
    pick = levels.cost_pick(max(levels.k_min(p), k0), p) if picks else 0.0
    show = sum(levels.cost_show_blob(m, p) for m in range(m_top))
    identity = max(levels.cost_receive_feedback(0.0, p) + levels.cost_insert(0.0), 2.0)
    per_piece = show + identity + MOVES_PER_PIECE * levels.COST_ASSUME_POSE
    return observe + picks * pick + inst.n * per_piece


def cost_scale(inst: Instance) -> int:
    """The integer cost scale of ``inst``: see the module docstring."""
    bound = plan_cost_bound(inst)
    room = INT32_MAX / (HEADROOM * bound)
    if room < 1.0:
        raise EncodingError(
            f"{inst.name}: a plan may cost up to {bound:.4g}, too much for integer-cost "
            f"planners (costs must stay below {INT32_MAX / HEADROOM:.3g}); lower params.rho"
        )
    return min(MAX_COST_SCALE, 10 ** math.floor(math.log10(room)))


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
