"""The live belief: closed forms after observations, S updates, instances for replanning."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tamp import belief as bq
from tamp.belief.state import BeliefState, without_pieces
from tamp.domain.actions import (
    NEUTRAL,
    OVERSPHERE,
    SHOW,
    AssumePose,
    Insert,
    ObserveTable,
    Pick,
    Pose,
    ReceiveFeedback,
    Robot,
    ShowBlob,
    cavity,
    parse_action,
)
from tamp.domain.generate import generate
from tamp.domain.observations import Outcome
from tamp.domain.params import Params
from tamp.domain.shapes import get_shape
from tamp.errors import TampError
from tamp.worlds.abstract import AbstractWorld

OBSERVE = ObserveTable()


def test_parse_action_reads_every_planned_form() -> None:
    assert parse_action("observe_table") == ObserveTable()
    assert parse_action("pick(d1)") == Pick("d1")
    assert parse_action("assume_pose(catcher, cavity:star5)") == AssumePose(
        Robot.CATCHER, cavity("star5")
    )
    assert parse_action("assume_pose(picker, show)") == AssumePose(Robot.PICKER, SHOW)
    assert parse_action("receive_feedback(d2, star5)") == ReceiveFeedback("d2", "star5")
    assert parse_action("receive_feedback(d2, star5)").args == ("d2", "star5")
    for text in ("insert(d1, star5)", "show_blob(d3)", "assume_pose(picker, show)"):
        assert str(parse_action(text)) == text
    bad_forms = (
        "pick", "pick(d1, d2)", "fly(d1)", "pick(d1", "assume_pose(arm, show)",
        "assume_pose(picker, flying)", "assume_pose(catcher, cavity:)",
    )  # fmt: skip
    for bad in bad_forms:
        with pytest.raises(TampError):
            parse_action(bad)


def test_poses_are_values_that_print_and_parse_back() -> None:
    assert Pose.parse("cavity:star5") == cavity("star5") and cavity("star5").cavity == "star5"
    assert Pose.parse("neutral") == NEUTRAL != SHOW
    for pose in (NEUTRAL, SHOW, OVERSPHERE, cavity("cross")):
        assert Pose.parse(str(pose)) == pose
    with pytest.raises(TampError):
        Pose("cavity")
    with pytest.raises(TampError):
        Pose("upside-down")


def _started(world: AbstractWorld) -> AbstractWorld:
    world.reset()
    return world


def _observe(belief: BeliefState, world: AbstractWorld, k: int) -> tuple[BeliefState, list]:
    seen = []
    for _ in range(k):
        obs = world.observe_table()
        seen.append(obs)
        belief = belief.apply(OBSERVE, Outcome(True, table=obs))
    return belief, seen


@pytest.mark.parametrize("k", [1, 2, 5, 8, 10])
def test_k_table_observations_give_the_closed_form(k: int) -> None:
    inst = generate(3, 4)
    belief, seen = _observe(BeliefState.from_instance(inst), _started(AbstractWorld(inst, 4)), k)
    p = inst.params
    assert belief.k == k
    assert belief.position_var == pytest.approx(p.sigma_obs**2 / k, rel=1e-12)
    assert belief.position_var == pytest.approx(bq.posterior_variance(k, p.sigma_obs, None))
    assert belief.eps_xyz == bq.eps_xyz(k, p)
    # Equal variances and an infinite prior: the fused centroid is the plain mean.
    for blob in inst.blobs:
        points = [dict(o.centroids)[blob.id] for o in seen]
        assert belief.centroid(blob.id) == pytest.approx(tuple(np.mean(points, axis=0)))


def test_a_finite_prior_follows_the_closed_form_too() -> None:
    inst = generate(2, 1, params=Params(sigma0=0.01))
    belief, _ = _observe(BeliefState.from_instance(inst), _started(AbstractWorld(inst, 1)), 4)
    assert belief.position_var == pytest.approx(bq.posterior_variance(4, 0.005, 0.01))


def _holding(inst_seed: int = 3, pieces: int = 1) -> tuple[BeliefState, AbstractWorld, str]:
    """A belief and world after k_min observations and a successful pick, picker at show."""
    inst = generate(pieces, inst_seed)
    world = _started(AbstractWorld(inst, inst_seed))
    belief, _ = _observe(BeliefState.from_instance(inst), world, bq.k_min(inst.params))
    blob = inst.blobs[0].id
    for text in (f"pick({blob})", "assume_pose(picker, show)"):
        action = parse_action(text)
        belief = belief.apply(action, world.execute(action))
    return belief, world, blob


def test_the_fused_rotation_is_the_cyclic_fusion_over_the_shape_period() -> None:
    belief, world, blob = _holding()
    show = ShowBlob(blob)
    observed = []
    for _ in range(5):
        outcome = world.execute(show)
        observed.append(outcome.rotation_deg)
        belief = belief.apply(show, outcome)
    shape = belief.ml_shape(blob)
    period = get_shape(shape).period_deg
    mean, var = 0.0, math.inf
    for theta in observed:
        mean, var = bq.cyclic_fuse(mean, var, theta, 25.0, period)
    estimate = belief.rotation_estimate()
    assert estimate == (mean, var)
    assert var == pytest.approx(belief.base.params.nu_obs_deg**2 / 5)
    assert belief.m == 5 and belief.eps_rot == bq.eps_rot(5, belief.base.params)


def test_rotation_fusion_wraps_at_the_symmetry_period() -> None:
    belief, _, blob = _holding()
    period = get_shape(belief.ml_shape(blob)).period_deg
    for theta in (period - 1.0, 1.0):  # either side of the wrap: the mean is at 0
        belief = belief.apply(ShowBlob(blob), Outcome(True, rotation_deg=theta))
    mean, _ = belief.rotation_estimate() or (math.nan, 0)
    assert min(mean, period - mean) == pytest.approx(0.0, abs=1e-9)


def test_a_show_replaces_the_row_and_a_failed_insertion_zeroes_its_pair() -> None:
    inst = generate(3, 2, colours=["blue"])
    belief = BeliefState.from_instance(inst)
    blob, (a, b, _) = "d1", (s.id for s in inst.shapes)
    belief = replace(belief, holding=blob, picker=SHOW)
    row = ((a, 0.9), (b, 0.3))
    belief = belief.apply(ShowBlob(blob), Outcome(True, similarity=row))
    assert belief.s_value(blob, a) == 0.9 and belief.s_value(blob, b) == 0.3
    belief = belief.apply(Insert(blob, a), Outcome(False))
    assert belief.s_value(blob, a) == 0.0 and belief.holding == blob
    assert belief.to_instance().S[0, inst.shape_index(a)] == 0.0
    # Zero stays zero whatever a later show says.
    belief = belief.apply(ShowBlob(blob), Outcome(True, similarity=row))
    assert belief.s_value(blob, a) == 0.0
    assert not belief.is_ml(blob, a)


def test_a_dropped_piece_empties_the_hand_whatever_the_action() -> None:
    inst = generate(3, 2, colours=["blue"])
    held = replace(BeliefState.from_instance(inst), holding="d1", picker=SHOW, m=2)
    for action in (ShowBlob("d1"), Insert("d1", inst.shapes[0].id)):
        after = held.apply(action, Outcome(False, dropped=True))
        assert after.holding is None and after.picker == after.catcher == NEUTRAL and after.m == 0
        assert after.on_table("d1") and after.excluded == ()  # nothing learnt of its shape
        assert "hand holds" in str(replace(held, picker=NEUTRAL).check(Pick("d1")))
        assert "hand holds" not in str(after.check(Pick("d1")))  # the next plan picks it again


def test_asking_is_forced_only_by_the_shapes_still_open_to_the_blob() -> None:
    inst = generate(2, 2, colours=["blue"])
    a = inst.shapes[0].id
    belief = BeliefState.from_instance(inst)
    b_min = inst.params.b_min
    rows = ((b_min + 0.3, b_min - 0.1), (b_min + 0.3, b_min - 0.1))
    belief = replace(belief, similarity=rows)
    assert not belief.feedback_forced("d2")  # a is open and above b_min
    # d1 fills a's cavity: d2 can only be b, and b is at most b_min, so it must ask.
    belief = replace(belief, inserted=(("d1", a),))
    assert belief.feedback_forced("d2")


def test_the_real_answer_sets_m_and_u_and_a_failed_insertion_drops_them() -> None:
    inst = generate(3, 2, colours=["blue"])
    belief = replace(BeliefState.from_instance(inst), holding="d1", picker=SHOW)
    wrong = inst.shapes[0].id
    belief = belief.apply(ReceiveFeedback("d1", inst.shapes[1].id), Outcome(True, answer=wrong))
    assert belief.committed == (("d1", wrong),) and belief.confirmed == (("d1", wrong),)
    assert belief.eta("d1") == 0.0 and belief.is_ml("d1", wrong)
    assert belief.to_instance().init.confirmed == (("d1", wrong),)
    belief = belief.apply(Insert("d1", wrong), Outcome(False))
    assert belief.committed == () and belief.confirmed == ()


def test_to_instance_leaves_inserted_pieces_out_and_starts_from_now() -> None:
    belief, world, blob = _holding(pieces=3, inst_seed=6)
    assert belief.base.truth is None and world.instance.truth is not None  # truth-free
    shape = world.instance.truth.shape_of(blob)
    belief = replace(belief, picker=NEUTRAL, catcher=cavity(shape), m=4)
    inst = belief.to_instance()
    assert inst.init.holding == blob and inst.init.rotation_observations == 4
    assert inst.init.table_observations == bq.k_min(inst.params)
    belief = belief.apply(Insert(blob, shape), Outcome(True))
    inst = belief.to_instance()
    assert inst.n == 2 and blob not in {b.id for b in inst.blobs}
    assert shape not in {s.id for s in inst.shapes}
    assert inst.truth is None
    assert inst.init.picker == OVERSPHERE and inst.init.holding is None
    assert inst.init.catcher == cavity(shape)


def test_without_pieces_matches_a_smaller_instance() -> None:
    inst = generate(4, 9)
    assert inst.truth is not None
    t = inst.truth.blobs[0]
    smaller = without_pieces(inst, [(t.blob, t.shape)])
    assert smaller.n == 3 and smaller.truth is not None
    i, j = inst.blob_index(t.blob), inst.shape_index(t.shape)
    assert smaller.S.tolist() == np.delete(np.delete(inst.S, i, 0), j, 1).tolist()


def test_preconditions_are_checked_on_the_live_belief() -> None:
    inst = generate(1, 1)
    belief = BeliefState.from_instance(inst)
    blob, shape = inst.blobs[0].id, inst.shapes[0].id
    assert "eps_xyz" in (belief.check(Pick(blob)) or "")
    assert belief.check(OBSERVE) is None
    assert belief.check(AssumePose(Robot.PICKER, NEUTRAL))
    held = replace(belief, holding=blob, m=4, catcher=cavity(shape))
    insert = Insert(blob, shape)
    assert held.check(insert) is None
    low = held.apply(ShowBlob(blob), Outcome(True, similarity=((shape, 0.3),)))
    assert "b_min" in (replace(low, m=4).check(insert) or "")
    confirmed = replace(low, m=4, committed=((blob, shape),), confirmed=((blob, shape),))
    assert confirmed.check(insert) is None
    assert "eps_rot" in (replace(held, m=1).check(insert) or "")


def test_costs_follow_the_spec_formulas() -> None:
    inst = generate(3, 2, colours=["blue"])
    b = replace(BeliefState.from_instance(inst), k=3, m=2, holding="d1")
    p = inst.params
    assert b.cost(OBSERVE) == bq.cost_observe_table(3, p)
    assert b.cost(Pick("d2")) == bq.cost_pick(3, p)
    assert b.cost(ShowBlob("d1")) == bq.cost_show_blob(2, p)
    eta = b.eta("d1")
    assert 0 < eta < 1
    s = inst.shapes[0].id
    assert b.cost(Insert("d1", s)) == 1 + eta
    assert b.cost(ReceiveFeedback("d1", s)) == 1 + p.zeta - eta
