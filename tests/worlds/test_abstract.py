"""The abstract world: built from its configuration, reset once per episode, seeded streams,
fault rates, and the diagnostics only it can know (it alone holds the truth)."""

from __future__ import annotations

import numpy as np
import pytest

from tamp import belief as bq
from tamp.belief.state import BeliefState
from tamp.domain.actions import Insert, ObserveTable, Pick, ReceiveFeedback, ShowBlob
from tamp.domain.generate import generate
from tamp.domain.observations import TableObservation
from tamp.domain.params import Params
from tamp.domain.shapes import get_shape
from tamp.errors import TampError
from tamp.worlds.abstract import AbstractWorld, FaultConfig


def _started(world: AbstractWorld) -> AbstractWorld:
    world.reset()
    return world


def test_table_noise_has_the_configured_spread() -> None:
    inst = generate(1, 2)
    world = _started(AbstractWorld(inst, 2))
    assert inst.truth is not None
    true = np.array(inst.truth.blobs[0].position)
    errors = np.array([world.observe_table().centroids[0][1] for _ in range(4000)]) - true
    assert errors.std(axis=0) == pytest.approx([inst.params.sigma_obs] * 3, rel=0.05)


def test_reset_starts_the_episode_and_hands_over_no_truth() -> None:
    inst = generate(2, 1)
    world = AbstractWorld(inst, 0)
    with pytest.raises(TampError, match="reset"):
        world.observe_table()
    with pytest.raises(TampError, match="reset"):
        world.execute(Pick("d1"))
    start = world.reset()
    assert start.truth is None and start == inst.replace(truth=None)
    assert world.instance.truth is not None  # the world keeps it
    with pytest.raises(TampError, match="no truth"):
        AbstractWorld(start, 0)


def test_fault_rates_are_validated_and_applied() -> None:
    with pytest.raises(TampError, match="wrong-answer-rate"):
        FaultConfig(wrong_answer_rate=1.5)
    inst = generate(1, 1)
    world = _started(AbstractWorld(inst, 0, FaultConfig(grasp_failure_rate=1.0)))
    assert not world.execute(Pick(inst.blobs[0].id)).success
    lying = AbstractWorld(generate(2, 1, colours=["green"]), 0, FaultConfig(wrong_answer_rate=1))
    lying.reset()
    lying.execute(Pick("d1"))
    truth = lying.instance.truth
    assert truth is not None
    outcome = lying.execute(ReceiveFeedback("d1", "triangle"))
    assert outcome.answer is not None and outcome.answer != truth.shape_of("d1")
    assert outcome.wrong_answer  # the world's own diagnostic
    honest = _started(AbstractWorld(generate(2, 1, colours=["green"]), 0))
    honest.execute(Pick("d1"))
    outcome = honest.execute(ReceiveFeedback("d1", "triangle"))
    assert outcome.answer == truth.shape_of("d1") and not outcome.wrong_answer


def test_a_world_is_reproducible_from_its_seed() -> None:
    inst = generate(2, 5)
    a, b = _started(AbstractWorld(inst, 11)), _started(AbstractWorld(inst, 11))
    assert a.observe_table() == b.observe_table()
    a.reset()
    c = _started(AbstractWorld(inst, 11))
    assert a.observe_table() == c.observe_table()
    assert isinstance(a.observe_table(), TableObservation)


def test_fault_labels_name_every_rate() -> None:
    assert FaultConfig(wrong_answer_rate=0.05).label == "wrong 0.05, grasp 0, poor 0, noise 0.05"
    assert "(x0.3-0.4)" in FaultConfig(poor_grasp_factor=(0.3, 0.4)).label


@pytest.mark.parametrize("seed", range(8))
def test_the_world_reports_a_rotation_miss_exactly_when_the_estimate_is_off(seed: int) -> None:
    # Noisy rotation observations (nu_obs = 8 deg > alpha = 5 deg): some estimates miss.
    inst = generate(1, seed, params=Params(nu_obs_deg=8.0))
    world = AbstractWorld(inst, seed)
    belief = BeliefState.from_instance(world.reset())
    assert inst.truth is not None
    (truth,) = inst.truth.blobs
    for action in (ObserveTable(),) * bq.k_min(inst.params) + (Pick(truth.blob),):
        belief = belief.apply(action, world.execute(action))
    for _ in range(3):
        belief = belief.apply(ShowBlob(truth.blob), world.execute(ShowBlob(truth.blob)))
    estimate = belief.rotation_estimate(truth.shape)  # what the executive holds
    assert estimate is not None
    period = get_shape(truth.shape).period_deg
    error = bq.angular_difference(estimate[0], truth.rotation_deg, period)
    outcome = world.execute(Insert(truth.blob, truth.shape))
    assert outcome.success and outcome.rotation_miss == (abs(error) > inst.params.alpha_deg)


def test_an_insertion_without_shows_reports_no_rotation_miss() -> None:
    inst = generate(1, 0)
    world = _started(AbstractWorld(inst, 0))
    assert inst.truth is not None
    (truth,) = inst.truth.blobs
    world.execute(ObserveTable())
    assert world.execute(Pick(truth.blob)).success
    outcome = world.execute(Insert(truth.blob, truth.shape))
    assert outcome.success and not outcome.rotation_miss
