"""``tamp perceive`` (the perception pipeline's stages on a rendered frame) and ``tamp motion``
(a planned move of one arm, shown in Meshcat).

pydrake and OpenCV are imported only when a command runs.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from tamp.cli.common import EXIT_OK, SubParsers, duration, finite, int_in, output_path, port, seed
from tamp.errors import TampError

PERCEIVE_VIEWS = ("table", "show", "cavity")  # tamp.perception.perceive.VIEWS, without cv2
PERCEIVE_FILES = frozenset(
    {f"{stage}.png" for stage in ("1-camera", "2-filtered", "3-depth", "4-masks", "4-region",
                                  "5-markers", "6-contours", "7-templates")}
    | {"observation.json"}
)  # fmt: skip
"""What ``tamp perceive`` writes: a folder holding only these is replaced whole."""


def _distance(text: str) -> float:
    value = finite(text)
    if not 0.3 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be a distance in 0.3..1.0 m, got {text!r}")
    return value


def add_parsers(sub: SubParsers) -> None:
    p = sub.add_parser(
        "perceive",
        help="render the camera, run the perception pipeline and write every stage as images",
        description="Render the Kinect's view of a scenario (YAML, or an instance JSON whose "
        "truth places the pieces; default: the ten-piece scenario) with simulated sensor "
        "noise, run the OpenCV pipeline (temporal + Gaussian filtering, HSV/watershed "
        "segmentation, 3-D centroids, template matching) and write each stage as a PNG "
        "(frame, filtered, depth, masks, markers, labelled contours, matched templates) plus "
        "the observation as observation.json.",
    )
    p.add_argument("scenario", nargs="?", type=Path, default=None, help="scenario YAML or JSON")
    p.add_argument(
        "-o", "--output", type=output_path, required=True,
        help="folder to write (new, empty, or holding only an earlier perceive's files: it is "
        "replaced whole, or left as it was if anything fails)",
    )  # fmt: skip
    p.add_argument(
        "--view", choices=PERCEIVE_VIEWS, default="table",
        help="table (default: every piece on the table), show (one piece held face on before "
        "the camera) or cavity (the catcher presents one cavity to the camera)",
    )  # fmt: skip
    p.add_argument(
        "--frames", type=int_in(1, 100), default=5,
        help="noisy frames averaged by the temporal filter (default 5)",
    )  # fmt: skip
    p.add_argument("--seed", type=seed, default=0, help="seed of the sensor noise (default 0)")
    p.add_argument(
        "--shape", default=None, metavar="SHAPE",
        help="with --view show: the piece to hold (default: the scenario's first piece)",
    )  # fmt: skip
    p.add_argument(
        "--distance", type=_distance, default=0.6,
        help="with --view show: metres from the camera to the held piece (default 0.6)",
    )  # fmt: skip
    p.add_argument(
        "--yaw", type=finite, default=0.0,
        help="with --view show: the held piece's rotation in degrees (default 0)",
    )  # fmt: skip
    p.add_argument(
        "--cavity", default="trapezoid", metavar="SHAPE",
        help="with --view cavity: the cavity the catcher presents (default trapezoid)",
    )  # fmt: skip
    p.set_defaults(run=run_perceive)

    m = sub.add_parser(
        "motion",
        help="plan one piece's grasp-and-insert motions and show them in Meshcat",
        description="Plan the eleven arm motions that take one piece of a scenario (YAML, or "
        "an instance JSON whose truth places the pieces; default: the ten-piece scenario) "
        "from the table into a cavity (IK, collision-free paths, time-optimal retiming), "
        "print each with how it was found, and animate them in Meshcat on localhost.",
    )
    m.add_argument("scenario", nargs="?", type=Path, default=None, help="scenario YAML or JSON")
    m.add_argument(
        "--piece", default=None, metavar="LABEL",
        help="the piece to move (default: the scenario's first)",
    )  # fmt: skip
    m.add_argument(
        "--cavity", default=None, metavar="SHAPE",
        help="the cavity to insert it into (default: the piece's own shape)",
    )  # fmt: skip
    m.add_argument(
        "--html", type=output_path, default=None,
        help="also write the animation as a self-contained HTML file",
    )  # fmt: skip
    m.add_argument(
        "--port", type=port, default=None, help="port, 1024..65535 (default: first free from 7000)"
    )
    m.add_argument(
        "--duration", type=duration, default=None,
        help="keep serving S seconds after planning, at most a week (default: until Ctrl-C)",
    )  # fmt: skip
    m.set_defaults(run=run_motion)


def run_perceive(args: argparse.Namespace) -> int:
    from tamp.domain.shapes import SHAPE_IDS
    from tamp.io import atomic_directory, check_replaceable

    check_replaceable(args.output, PERCEIVE_FILES)  # before pydrake loads and anything renders
    # Shape ids are checked here: the shapes module needs NumPy, which --help must not load.
    for option, value in (("--shape", args.shape), ("--cavity", args.cavity)):
        if value is not None and value not in SHAPE_IDS:
            raise TampError(f"{option}: unknown shape {value!r} (one of {', '.join(SHAPE_IDS)})")

    from tamp.perception.perceive import run_perceive as perceive
    from tamp.sim.scenario import scenario_from_path

    scenario = scenario_from_path(args.scenario)
    # The stages are written into a fresh folder that replaces the output in one rename, so
    # a failed run leaves the previous set whole, never a mix of old and new images.
    with atomic_directory(args.output, PERCEIVE_FILES) as tmp:
        report = perceive(
            scenario,
            tmp,
            view=args.view,
            frames=args.frames,
            seed=args.seed,
            show_shape=args.shape,
            show_distance=args.distance,
            show_yaw_deg=args.yaw,
            cavity=args.cavity,
        )
    for path in report.files:
        print(args.output / path.name)
    total = sum(report.timings.values())
    print(f"wrote {len(report.files)} files to {args.output} ({total * 1000:.0f} ms of pipeline)")
    return EXIT_OK


def run_motion(args: argparse.Namespace) -> int:
    from tamp.domain.shapes import SHAPE_IDS
    from tamp.io import check_writable

    if args.html is not None:
        check_writable(args.html)  # before pydrake loads and the motions are planned

    from tamp.motion.cycle import grasp_and_insert
    from tamp.motion.planner import MotionPlanner
    from tamp.motion.show import show_motion
    from tamp.sim.scenario import scenario_from_path

    scenario = scenario_from_path(args.scenario)
    labels = [p.label for p in scenario.pieces]
    if not labels:
        raise TampError("the scenario has no piece to move")
    label = args.piece if args.piece is not None else labels[0]
    if label not in labels:
        raise TampError(f"--piece: no piece {label!r} in the scenario (one of {', '.join(labels)})")
    if args.cavity is not None and args.cavity not in SHAPE_IDS:
        raise TampError(f"--cavity: unknown shape {args.cavity!r} (one of {', '.join(SHAPE_IDS)})")
    planner = MotionPlanner(scenario)
    state = planner.initial_state()
    cycle = grasp_and_insert(planner, state, label, args.cavity)
    for i, mo in enumerate(cycle.motions, 1):
        print(
            f"{i:2d} {mo.arm.value:7s} {mo.target.kind.value:12s} {mo.method.value:10s} "
            f"{mo.duration:5.2f} s (time-optimal {mo.optimal_duration:5.2f} s), "
            f"{1000 * (mo.ik_time + mo.plan_time):6.1f} ms to plan"
        )
    serve = None if args.duration is None else args.duration  # Ctrl-C ends only the wait
    shown = show_motion(cycle.motions, state, scenario, port=args.port, html=args.html,
                        serve_s=serve)  # fmt: skip
    print(f"{len(cycle.motions)} motions, {cycle.duration:.2f} s of motion, shown at {shown.url}")
    if shown.html is not None:
        print(f"wrote {shown.html}")
    return EXIT_OK
