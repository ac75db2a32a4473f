"""``tamp calibrate``: measure a world's noise and write its noise model.

Both worlds are measured the same way, on seeded scenes apart from the held-out ones the
calibration report uses (``CALIBRATION_SEED``):

* table looks: each scene's pieces observed ``looks`` times; the error of each look
  against the truth, split into a random part and a systematic floor
  (``tamp.domain.noise_fit.split_errors``);
* close-up looks: a held piece shown ``looks`` times; the rotation error, likewise;
* similarity rows per true shape, in the table and the close-up view;
* the held piece's place in the hand (the Drake world: the close-up look's centroid
  error; the abstract world grasps at the fused table estimate, so the table's);
* insertions at drawn pose errors per shape, judged by an ``InsertionJudge``: the abstract
  world's own pose model, or for the Drake world the geometric judgement
  ``tamp.sim.insertion.judge`` (labelled as such; the physical insertion can replace it
  by passing another judge).

The Drake world's measurement is ``tamp.perception.calibrate.measure_rendered``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tamp import __version__
from tamp.belief import angular_difference
from tamp.bench.reliability import Verdict, verdict
from tamp.domain.actions import Insert, ObserveTable, Pick, ShowBlob
from tamp.domain.generate import generate
from tamp.domain.instance import BlobTruth
from tamp.domain.noise_fit import (
    HeldOutScene,
    InsertionJudge,
    Progress,
    Samples,
    fit,
    insertion_trials,
)
from tamp.domain.noise_model import NoiseModel, Provenance, Tolerance
from tamp.domain.noise_model import load as load_model
from tamp.domain.params import Params
from tamp.domain.shapes import SHAPE_IDS, get_shape
from tamp.worlds.abstract import AbstractWorld, FaultConfig

CALIBRATION_SEED = 70_000
"""Calibration scenes use seeds from here; the report's held-out scenes lie below it."""
HELDOUT_SEED = 60_000
"""The calibration report's held-out scenes use seeds from here."""
MODELS = Path(__file__).resolve().parents[1] / "data" / "noise-models"
"""The committed noise models, one per target: abstract, drake-default, drake-hard."""
TARGETS = ("abstract", "drake-default", "drake-hard")

# ----------------------------------------------------------------------------- abstract


def measure_abstract(
    scenes: int,
    looks: int,
    seed: int = CALIBRATION_SEED,
    config: FaultConfig | None = None,
    params: Params | None = None,
    progress: Progress | None = None,
) -> Samples:
    """Measure the abstract world on ``scenes`` generated scenes (seeds seed, seed+1, ...)."""
    samples = Samples()
    for k in range(scenes):
        inst = generate(1 + k % 10, seed + k, params=params)
        assert inst.truth is not None
        truth = {t.blob: t for t in inst.truth.blobs}
        world = AbstractWorld(inst, seed + k, config or FaultConfig())
        world.reset()
        errors: dict[str, list[np.ndarray]] = {b.id: [] for b in inst.blobs}
        for _ in range(looks):
            obs = world.execute(ObserveTable()).table
            assert obs is not None
            for blob, point in obs.centroids:
                errors[blob].append(np.subtract(point, truth[blob].position))
        samples.table.extend(np.array(e) for e in errors.values())
        for i, b in enumerate(inst.blobs):
            row = {
                s.id: inst.similarity[i][j]
                for j, s in enumerate(inst.shapes)
                if s.colour == b.colour
            }
            samples.rows["table"].append((truth[b.id].shape, row))
        for b in inst.blobs[:3]:  # up to three grasps a scene, each shown ``looks`` times
            _abstract_show(world, b.id, truth[b.id], looks, samples)
        if progress:
            progress(k + 1, scenes)
    return samples


def _abstract_show(
    world: AbstractWorld, blob: str, truth: BlobTruth, looks: int, s: Samples
) -> None:
    shape = truth.shape
    period = get_shape(shape).period_deg
    world.execute(Pick(blob))
    rotation = []
    for _ in range(looks):
        out = world.execute(ShowBlob(blob))
        assert out.rotation_deg is not None
        rotation.append(angular_difference(out.rotation_deg, truth.rotation_deg, period))
        s.rows["show"].append((shape, dict(out.similarity)))
    s.show.append(np.array(rotation))
    world.execute(Insert(blob, shape))  # frees the hand for the next grasp


def abstract_judge(params: Params, seed: int) -> InsertionJudge:
    """The abstract world's pose model as a judge: one insertion with the pose errors
    given (its miss chance grows with each error's ratio to its tolerance)."""
    rng = np.random.default_rng(seed)
    softness = FaultConfig().pose_softness

    def f(r: float) -> float:
        z = (r - 1.0) / softness
        return 1.0 if z > 700 else 1.0 / (1.0 + math.exp(-z))

    def judge(shape: str, dx: float, dy: float, angle: float) -> bool:
        miss = 1.0 - (1.0 - f(math.hypot(dx, dy) / params.delta)) * (
            1.0 - f(abs(angle) / params.alpha_deg)
        )
        return bool(rng.random() >= miss)

    return judge


def calibrate_abstract(
    scenes: int, looks: int, trials: int, command: str, progress: Progress | None = None
) -> NoiseModel:
    """The abstract world's noise model (with the thesis's parameters as its truth)."""
    params = Params()
    samples = measure_abstract(scenes, looks, progress=progress)
    tolerances = {s: Tolerance(params.delta, params.alpha_deg) for s in SHAPE_IDS}
    rng = np.random.default_rng(CALIBRATION_SEED)
    insertion_trials(abstract_judge(params, CALIBRATION_SEED), tolerances, trials, rng, samples)
    made_by = Provenance(command, (CALIBRATION_SEED,), __version__, "abstract", "default")
    return fit(samples, made_by, tolerances, params.delta)


def calibrate_drake(
    scenes: int,
    looks: int,
    trials: int,
    command: str,
    profile: str = "default",
    progress: Progress | None = None,
) -> NoiseModel:
    """The rendered world's noise model: the station's Kinect and the pipeline, the
    cavities' clearances, insertions by the geometric judgement."""
    from tamp.perception.calibrate import geometric_judge, measure_rendered, shape_tolerances

    samples = measure_rendered(scenes, looks, CALIBRATION_SEED, profile, progress)
    tolerances = shape_tolerances()
    rng = np.random.default_rng(CALIBRATION_SEED)
    insertion_trials(geometric_judge, tolerances, trials, rng, samples)
    made_by = Provenance(command, (CALIBRATION_SEED,), __version__, "drake", profile)
    return fit(samples, made_by, tolerances, Params().delta)


def heldout_abstract(scenes: int, looks: int, seed: int) -> list[HeldOutScene]:
    """Held-out scenes of the abstract world (seeds seed, seed+1, ...), as
    ``tamp.perception.calibrate.heldout_rendered`` measures the rendered one; the held
    piece's place in the hand is its fused table error (the world grasps there)."""
    out = []
    for k in range(scenes):
        inst = generate(2 + k % 9, seed + k)
        assert inst.truth is not None
        truth = {t.blob: t for t in inst.truth.blobs}
        world = AbstractWorld(inst, seed + k, FaultConfig())
        world.reset()
        errors: dict[str, list[np.ndarray]] = {b.id: [] for b in inst.blobs}
        for _ in range(looks):
            obs = world.execute(ObserveTable()).table
            assert obs is not None
            for blob, point in obs.centroids:
                errors[blob].append(np.subtract(point, truth[blob].position))
        rows = tuple(
            {s.id: inst.similarity[i][j] for j, s in enumerate(inst.shapes) if s.colour == b.colour}
            for i, b in enumerate(inst.blobs)
        )
        j = k % inst.n
        blob = inst.blobs[j].id
        shape = truth[blob].shape
        world.execute(Pick(blob))
        shows = [world.execute(ShowBlob(blob)) for _ in range(looks)]
        period = get_shape(shape).period_deg
        rot = [
            angular_difference(o.rotation_deg or 0.0, truth[blob].rotation_deg, period)
            for o in shows
        ]
        hand = np.cumsum(errors[blob], axis=0) / np.arange(1, looks + 1)[:, None]
        out.append(
            HeldOutScene(
                tuple(truth[b.id].shape for b in inst.blobs),
                rows,
                tuple(np.array(errors[b.id]) for b in inst.blobs),
                j,
                tuple(dict(o.similarity) for o in shows),
                np.array(rot),
                np.repeat(hand[-1:], looks, axis=0),
            )
        )
    return out


def heldout_verdicts(
    target: str, scenes: int, looks: int, seed: int = HELDOUT_SEED
) -> dict[str, Verdict]:
    """Held-out scenes of a target's world (abstract, or drake-PROFILE: the rendered world
    needs Drake's offline environment set) and both beliefs' figures on them: the thesis's
    parameters and the target's committed noise model. Both beliefs meet the same
    outcomes: each gets a judge of its own from the same seed."""
    if target not in TARGETS:
        raise ValueError(f"target: expected one of {', '.join(TARGETS)}, got {target!r}")
    model = load_model(MODELS / f"{target}.json")
    if target == "abstract":
        held = heldout_abstract(scenes, looks, seed)
        judges = [abstract_judge(Params(), seed) for _ in range(2)]
        world = "abstract"
    else:
        from tamp.perception.calibrate import geometric_judge, heldout_rendered

        held = heldout_rendered(scenes, looks, seed, target.split("-")[1])
        judges, world = [geometric_judge, geometric_judge], "drake"
    return {
        "thesis": verdict(held, None, judges[0], world),
        "calibrated": verdict(held, model, judges[1], world),
    }
