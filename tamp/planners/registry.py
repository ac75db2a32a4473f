"""The planner registry: one table from our names to UP engines and what they can do.

The CLI's ``--planner`` choices, the benchmarks and the parametrised tests all read
this table, so adding a planner is one entry. Capabilities are the ones we measured
(bench/results/planners.md), not the engines' own claims (which are sometimes wrong).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

from tamp.encodings.costs import CostMode
from tamp.errors import PlannerError, UnsupportedError

Encoding = Literal["classical", "htn", "pomdp"]
ENCODINGS: tuple[Encoding, ...] = ("classical", "htn")  # what plan-and-replan planners take
POLICY_ENCODING: Encoding = "pomdp"  # an online policy's model (docs/pomdp.md)
PlannerKind = Literal["plan", "policy"]


@dataclass(frozen=True)
class PlannerSpec:
    """One planner: the UP engine behind it and its capabilities.

    ``costs`` is the cost flavour it is given ("none": the planner ignores costs, so it
    gets the problem without its metric and its result is marked cost-blind).
    ``optimal``: proves optimal cost. ``timeout``: honours UP's timeout by itself (the
    runner enforces a hard limit on every planner anyway). ``kind``: "plan" (a planner
    the executive plans and replans with) or "policy" (an online, anytime policy the
    executive asks at every step, with ``budget``: what bounds one decision).
    """

    name: str
    engine: str
    encodings: frozenset[Encoding]
    costs: CostMode
    optimal: bool
    numeric: bool
    timeout: bool
    description: str
    kind: PlannerKind = "plan"
    budget: str = ""

    @property
    def cost_blind(self) -> bool:
        return self.costs == "none"

    def check(self, encoding: str) -> None:
        """Refuse, with the reason, an encoding this planner cannot solve."""
        if encoding not in (*ENCODINGS, POLICY_ENCODING):
            raise PlannerError(
                f"unknown encoding {encoding!r} (choose from {', '.join(ENCODINGS)})"
            )
        if encoding not in self.encodings:
            kinds = ", ".join(sorted(self.encodings))
            raise UnsupportedError(
                f"planner {self.name} cannot solve the {encoding} encoding (it takes: {kinds})"
            )


def _spec(
    name: str,
    engine: str,
    encodings: tuple[Encoding, ...],
    costs: CostMode,
    optimal: bool,
    numeric: bool,
    timeout: bool,
    description: str,
) -> PlannerSpec:
    return PlannerSpec(
        name, engine, frozenset(encodings), costs, optimal, numeric, timeout, description
    )


PLANNERS: Mapping[str, PlannerSpec] = MappingProxyType(
    {
        s.name: s
        for s in (
            _spec("fast-downward", "fast-downward", ("classical",), "integer", False, False, True,
                  "Fast Downward, lama-first (satisficing)"),
            _spec("fast-downward-opt", "fast-downward-opt", ("classical",), "integer", True,
                  False, True, "Fast Downward, A* with LM-cut (optimal)"),
            _spec("symk", "symk", ("classical",), "integer", True, False, True,
                  "SymK, bidirectional symbolic search (optimal)"),
            _spec("symk-opt", "symk-opt", ("classical",), "integer", True, False, True,
                  "SymK, optimal configuration"),
            _spec("enhsp", "enhsp", ("classical",), "real", False, True, True,
                  "ENHSP, greedy best-first with h_add (satisficing, real costs)"),
            _spec("enhsp-opt", "enhsp-opt", ("classical",), "real", True, True, True,
                  "ENHSP, A* with h_max (optimal, real costs)"),
            _spec("tamer", "tamer", ("classical",), "none", False, True, False,
                  "Tamer (cost-blind; ignores UP timeouts)"),
            _spec("aries", "aries", ("htn",), "constant", False, True, True,
                  "Aries, oneshot (satisficing, HTN only: flat problems are not its focus, plaans/aries#36)"),
            _spec("aries-opt", "aries-opt", ("htn",), "constant", True, True, True,
                  "Aries, optimal (HTN only; registered by hand)"),
            _spec("pyperplan", "pyperplan", ("classical",), "none", False, False, False,
                  "pyperplan, STRIPS only (cost-blind; ignores UP timeouts)"),
            _spec("lpg", "lpg", ("classical",), "none", False, True, True,
                  "LPG (cost-blind; needs the pkg_resources fix)"),
            _spec("tamp-htn", "tamp-htn", ("htn",), "real", True, False, True,
                  "tamp's own branch-and-bound HTN planner (optimal)"),
            PlannerSpec("pomcp", "pomdp-py", frozenset({"pomdp"}), "real", False, False, True,
                        "online POMCP (pomdp-py) over the POMDP of docs/pomdp.md",
                        kind="policy", budget="simulations or seconds per decision"),
        )
    }
)  # fmt: skip


def get_planner(name: str) -> PlannerSpec:
    try:
        return PLANNERS[name]
    except KeyError:
        raise PlannerError(
            f"unknown planner {name!r} (choose from {', '.join(PLANNERS)})"
        ) from None
