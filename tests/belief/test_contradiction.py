"""A failed insertion that would leave its colour no consistent assignment is taken for a
pose miss (docs/domain-rules.md): the Drake world's physical insertions can jam a piece of the
right shape, and ruling that shape out must not leave a belief no instance can hold."""

from __future__ import annotations

from dataclasses import replace

from tamp.belief.state import BeliefState
from tamp.domain.actions import SHOW, Insert
from tamp.domain.generate import generate
from tamp.domain.observations import Outcome


def test_the_last_shape_a_blob_can_be_is_kept_after_a_jam() -> None:
    inst = generate(3, 2, colours=["blue"])
    shapes = [s.id for s in inst.shapes]
    belief = replace(BeliefState.from_instance(inst), holding="d1", picker=SHOW)
    # Two jams rule out two of its three shapes, as the thesis's domain does.
    for shape in shapes[:2]:
        belief = belief.apply(Insert("d1", shape), Outcome(False))
        assert belief.s_value("d1", shape) == 0.0
    # The third would leave d1 nothing: the shape stands, the rotation belief goes.
    belief = replace(belief, m=3, rotation_obs=((10.0, 25.0),))
    after = belief.apply(Insert("d1", shapes[2]), Outcome(False))
    assert after.s_value("d1", shapes[2]) > 0.0
    assert after.m == 0 and after.rotation_obs == () and after.holding == "d1"
    assert after.planning_instance.n == 3
