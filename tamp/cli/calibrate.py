"""``tamp calibrate``, and the ``--noise-model FILE`` option of the planning commands.

``tamp calibrate`` measures a world (seeded scenes: table and close-up looks, similarity
rows, in-hand offsets, insertions at drawn pose errors) and writes its noise model
(docs/noise-model.md). ``--noise-model FILE`` on generate, belief, plan, run and evaluate
makes the belief use it: its noise, tolerances and similarity likelihood.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from tamp.cli.common import EXIT_OK, SubParsers, int_in
from tamp.io import check_writable

if TYPE_CHECKING:
    from tamp.domain.instance import Instance
    from tamp.domain.noise_model import NoiseModel
    from tamp.domain.params import Params

NAMED_MODELS = ("synthetic", "measured")
"""``tamp generate --noise-model`` also takes these names (the generator's row models)."""


def add_noise_model_option(p: argparse.ArgumentParser, names: bool = False) -> None:
    """``--noise-model FILE``: a calibrated noise model for the belief."""
    extra = (
        " or a generator model: synthetic (default; exact outlines plus --noise) or measured "
        "(what the perception pipeline measured on rendered scenes, tamp/data/"
        "similarity_model.json)"
        if names
        else ""
    )
    p.add_argument(
        "--noise-model", default="synthetic" if names else None, metavar="FILE",
        help="a noise-model file written by 'tamp calibrate': the belief takes its noise, "
        f"tolerances and similarity likelihood (docs/noise-model.md){extra}",
    )  # fmt: skip


def noise_model(value: str | None) -> NoiseModel | None:
    """The model a ``--noise-model`` value names (None for none or a generator model)."""
    if value is None or value in NAMED_MODELS:
        return None
    from tamp.domain.noise_model import load

    return load(value)


def with_model(inst: Instance, value: str | None) -> Instance:
    """``inst`` with the parameters of the model ``--noise-model`` names (if one)."""
    model = noise_model(value)
    if model is None:
        return inst
    from tamp.domain.noise_model import apply

    return inst.replace(params=apply(model, inst.params, [s.id for s in inst.shapes]))


def model_params(value: str | None, base: Params) -> Params:
    """``base`` with the model's parameters for instances of any of the ten shapes."""
    model = noise_model(value)
    if model is None:
        return base
    from tamp.domain.noise_model import apply
    from tamp.domain.shapes import SHAPE_IDS

    return apply(model, base, SHAPE_IDS)


def add_parsers(sub: SubParsers) -> None:
    c = sub.add_parser(
        "calibrate",
        help="measure a world's noise and write its noise model (JSON)",
        description="Observe seeded scenes in a world: table looks (the random part and the "
        "systematic floor of the position error), close-up looks (the rotation error), the "
        "similarity rows per true shape, the in-hand offset, and insertions at drawn pose "
        "errors per shape (the Drake world: the geometric judgement of tamp.sim.insertion). "
        "Writes the noise model that --noise-model FILE gives to generate, belief, plan, "
        "run and evaluate (docs/noise-model.md).",
    )
    c.add_argument(
        "--world", choices=("abstract", "drake"), default="drake",
        help="drake: the station's rendered Kinect through the perception pipeline; "
        "abstract: the stochastic model of the abstract world (default drake)",
    )  # fmt: skip
    c.add_argument(
        "--profile", choices=("default", "hard"), default="default",
        help="the Drake world's sensor: default, or hard (light and shade per scene, blur, 1/6 "
        "resolution, depth holes at edges) (default default)",
    )  # fmt: skip
    c.add_argument(
        "--scenes", type=int_in(2, 10_000), default=40,
        help="scenes measured: table layouts and held pieces (default 40)",
    )  # fmt: skip
    c.add_argument(
        "--looks", type=int_in(2, 100), default=4,
        help="looks per scene, to split the random part from the floor (default 4)",
    )  # fmt: skip
    c.add_argument(
        "--trials", type=int_in(1, 100_000), default=200,
        help="insertions judged per shape at drawn pose errors (default 200)",
    )  # fmt: skip
    c.add_argument("--no-progress", action="store_true", help="no progress bar")
    c.add_argument("-o", "--output", type=Path, required=True, help="where to write the JSON")
    c.set_defaults(run=run_calibrate)


def run_calibrate(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from tamp.bench.calibration import calibrate_abstract, calibrate_drake
    from tamp.domain.noise_model import write

    if args.world == "abstract" and args.profile != "default":
        from tamp.errors import TampError

        raise TampError("--profile: the abstract world has one sensor, 'default'")
    check_writable(args.output)
    command = "tamp " + " ".join(shlex.quote(a) for a in _argv(args))
    bar = tqdm(
        total=args.scenes, desc=f"calibrate {args.world}", unit="scene",
        disable=args.no_progress, file=sys.stderr, dynamic_ncols=True,
    )  # fmt: skip

    def progress(done: int, total: int) -> None:
        bar.update(done - bar.n)

    with bar:
        if args.world == "abstract":
            model = calibrate_abstract(args.scenes, args.looks, args.trials, command, progress)
        else:
            model = calibrate_drake(
                args.scenes, args.looks, args.trials, command, args.profile, progress
            )
    write(model, args.output)
    t, s = model.table, model.show
    print(
        f"table: random {1000 * t.random:.3f} mm, floor {1000 * t.floor:.3f} mm per axis; "
        f"close-up: random {s.random:.3f} deg, floor {s.floor:.3f} deg; similarity std "
        f"{model.fit.sigma:.3f}"
    )
    print(f"wrote {args.output}")
    return EXIT_OK


def _argv(args: argparse.Namespace) -> list[str]:
    """The command line that makes this model (every option spelled out)."""
    return [
        "calibrate", "--world", args.world, "--profile", args.profile,
        "--scenes", str(args.scenes), "--looks", str(args.looks), "--trials", str(args.trials),
        "-o", str(args.output),
    ]  # fmt: skip
