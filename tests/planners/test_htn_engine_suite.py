"""tamp-htn against fast-downward-opt on a seeded suite of shape-sorter instances."""

from __future__ import annotations

import pytest

from tamp.domain.generate import generate
from tamp.planners.results import Status
from tamp.planners.runner import solve

SUITE = [(1 + i % 4, 2000 + i) for i in range(40)]


@pytest.mark.parametrize(("pieces", "seed"), SUITE)
def test_tamp_htn_finds_fast_downward_opts_optimum(pieces: int, seed: int) -> None:
    inst = generate(pieces, seed)
    ours = solve(inst, "tamp-htn", "htn", timeout=60)
    reference = solve(inst, "fast-downward-opt", timeout=120)
    # Both plans were replayed by the validator; the costs are the validated ones.
    assert ours.status is Status.OPTIMAL, ours.message
    assert reference.status is Status.OPTIMAL, reference.message
    assert ours.cost == pytest.approx(reference.cost, abs=1e-6)
