"""The integer cost scale keeps every plan's scaled cost far inside 32 bits."""

from __future__ import annotations

import dataclasses

import pytest

from tamp.domain.generate import generate
from tamp.domain.instance import Instance
from tamp.encodings.classical import encode_classical
from tamp.encodings.costs import HEADROOM, INT32_MAX, MAX_COST_SCALE
from tamp.encodings.scale import cost_scale, plan_cost_bound
from tamp.errors import InstanceError
from tamp.planners.runner import solve


def ten_pieces(rho: float) -> Instance:
    inst = generate(10, 1)
    return inst.replace(params=dataclasses.replace(inst.params, rho=rho), truth=None)


def test_small_instances_keep_micro_precision() -> None:
    assert cost_scale(generate(2, 1)) == MAX_COST_SCALE


def test_ten_pieces_at_rho_3000_stay_far_inside_32_bits() -> None:
    inst = ten_pieces(3000.0)
    scale = cost_scale(inst)
    assert scale == 10**4  # costs to 1e-4: at most 5e-5 off per action
    assert HEADROOM * plan_cost_bound(inst) * scale <= INT32_MAX
    problem = encode_classical(inst, "integer")
    biggest = max(
        int(v.constant_value()) for f, v in problem.explicit_initial_values.items()
        if v.is_int_constant()
    )  # fmt: skip
    assert biggest * inst.n < INT32_MAX / HEADROOM  # ten of the dearest action fit
    # A satisficing planner that picks early, the case that used to near the limit:
    r = solve(inst, "fast-downward", timeout=120)
    assert r.status.has_plan, r.message
    assert r.cost is not None and r.cost * scale < INT32_MAX / HEADROOM


def test_the_contract_keeps_every_rho_it_allows_encodable() -> None:
    # The contract stops rho at 1e6, where ten pieces still keep two decimals; past it the
    # instance is refused before any encoding (cost_scale's EncodingError is a second guard).
    assert cost_scale(ten_pieces(1e6)) >= 100
    with pytest.raises(InstanceError, match="rho"):
        ten_pieces(1e9)
