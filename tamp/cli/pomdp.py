"""The online policy's options of ``tamp run`` and ``tamp evaluate``: the decision budget."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from tamp.cli.common import finite, int_in

if TYPE_CHECKING:
    from tamp.planners.pomdp.config import DecisionBudget

# As tamp.planners.pomdp.config (not imported here: the parser stays light).
MAX_SIMULATIONS = 1_000_000
MAX_DECISION_S = 600.0


def _decision_seconds(text: str) -> float:
    """Seconds per decision: finite, in (0, 600]."""
    x = finite(text)
    if not 0 < x <= MAX_DECISION_S:
        raise argparse.ArgumentTypeError(
            f"expected seconds in (0, {MAX_DECISION_S:g}], got {text!r}"
        )
    return x


def add_budget(p: argparse.ArgumentParser) -> None:
    """``--simulations N`` or ``--decision-seconds S``: what bounds one decision of an
    online policy (``--planner pomcp``); plan-and-replan planners ignore them."""
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--simulations", type=int_in(1, MAX_SIMULATIONS), default=None,
        help="online policies (pomcp): POMCP simulations per decision, reproducible "
        f"(1..{MAX_SIMULATIONS}; default 300)",
    )  # fmt: skip
    g.add_argument(
        "--decision-seconds", type=_decision_seconds, default=None,
        help="online policies (pomcp): seconds per decision instead, anytime but not "
        f"reproducible (0..{MAX_DECISION_S:g})",
    )  # fmt: skip


def decision_budget(args: argparse.Namespace) -> DecisionBudget | None:
    """The ``DecisionBudget`` the options give, or None for the policy's default."""
    from tamp.planners.pomdp.config import DecisionBudget

    sims, secs = getattr(args, "simulations", None), getattr(args, "decision_seconds", None)
    if sims is None and secs is None:
        return None
    return DecisionBudget(simulations=sims, seconds=secs)
