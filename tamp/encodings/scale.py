"""The integer cost scale of an instance (the reasoning is in costs.py)."""

from __future__ import annotations

import math

from tamp.belief import levels
from tamp.domain.instance import Instance
from tamp.encodings.costs import HEADROOM, INT32_MAX, MAX_COST_SCALE
from tamp.errors import EncodingError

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
