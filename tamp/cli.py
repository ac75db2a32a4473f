"""The ``tamp`` command: generate, belief, plan, export, planners.

Every ``TampError`` becomes a one-line message on stderr and exit code 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from tamp.errors import TampError

EXIT_OK, EXIT_NO_PLAN, EXIT_BAD_INPUT = 0, 1, 2


def _parser() -> argparse.ArgumentParser:
    from tamp.generate import DEFAULT_NOISE
    from tamp.instance import COLOURS
    from tamp.planners.registry import ENCODINGS, PLANNERS

    parser = argparse.ArgumentParser(
        prog="tamp",
        description="Belief-space task planning for a two-arm shape sorter.",
        epilog="Run 'tamp COMMAND --help' for the options of each command.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    g = sub.add_parser(
        "generate",
        help="write a seeded random problem instance (JSON)",
        description="Pick N of the ten shapes, hide them behind blobs d1..dN and draw "
        "similarities from the outline confusion model. Same arguments, same bytes.",
    )
    g.add_argument("--pieces", type=int, required=True, help="number of pieces N (1..10)")
    g.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    g.add_argument(
        "--colours",
        type=lambda s: [c for c in s.split(",") if c],
        default=None,
        help=f"comma-separated colours to draw shapes from (of {','.join(COLOURS)}; default all)",
    )
    g.add_argument(
        "--noise",
        type=float,
        default=DEFAULT_NOISE,
        help=f"std of the perception noise added to each similarity (default {DEFAULT_NOISE})",
    )
    g.add_argument("-o", "--output", type=Path, required=True, help="where to write the JSON")

    b = sub.add_parser(
        "belief",
        help="print the belief quantities of an instance",
        description="Print k_min, m_min, the decision threshold (1+zeta)/2 and, per blob, "
        "the match probabilities P(M) and normalised entropy eta.",
    )
    b.add_argument("instance", type=Path, help="instance JSON file")

    p = sub.add_parser(
        "plan",
        help="solve an instance with a planner and print the validated plan",
        description="Solve with any registered planner (in an isolated process with a hard "
        "time limit), validate the plan on the classical encoding and print it with its "
        "validated cost. Exit code 0: a validated plan; 1: none; 2: bad input.",
    )
    p.add_argument("instance", type=Path, help="instance JSON file")
    p.add_argument(
        "--planner", required=True, choices=list(PLANNERS), metavar="NAME",
        help="planner name: " + ", ".join(PLANNERS),
    )  # fmt: skip
    p.add_argument(
        "--encoding", choices=ENCODINGS, default="classical",
        help="classical PDDL with action costs, or the HTN (default classical)",
    )  # fmt: skip
    p.add_argument("--timeout", type=float, default=60.0, help="seconds (default 60)")
    p.add_argument("--memory", type=int, default=None, help="memory limit in MB (default none)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")

    e = sub.add_parser(
        "export",
        help="write the PDDL and HDDL files of an instance",
        description="Write domain.pddl, problem.pddl (classical, integer costs scaled by "
        "10^6 so every planner reads them) and domain.hddl, problem.hddl (the HTN).",
    )
    e.add_argument("instance", type=Path, help="instance JSON file")
    e.add_argument("-o", "--output", type=Path, required=True, help="output directory")
    e.add_argument(
        "--costs", choices=("integer", "real"), default="integer",
        help="cost constants: integer (scaled by 10^6, default) or real",
    )  # fmt: skip

    sub.add_parser(
        "planners",
        help="list the registered planners and their capabilities",
        description="The planner registry: encodings, costs, optimality, timeouts.",
    )

    from tamp.sim.render import add_render_parser
    from tamp.sim.view import add_view_parser

    add_view_parser(sub)
    add_render_parser(sub)

    from tamp.bench.cli import add_compare_parser
    from tamp.run_cli import add_evaluate_parser, add_run_parser

    add_run_parser(sub)
    add_evaluate_parser(sub)
    add_compare_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return int(_COMMANDS[args.command](args))
    except TampError as e:
        print(f"tamp {args.command}: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _generate(args: argparse.Namespace) -> int:
    from tamp.generate import generate
    from tamp.instance import dump

    inst = generate(args.pieces, args.seed, args.colours, args.noise)
    dump(inst, args.output)
    print(f"wrote {args.output} ({inst.n} pieces, seed {args.seed})")
    return EXIT_OK


def _belief(args: argparse.Namespace) -> int:
    from tamp.belief import (
        decision_threshold,
        k_min,
        m_min,
        match_probabilities,
        normalised_entropy,
        sharpen,
    )
    from tamp.instance import load

    inst = load(args.instance)
    p = inst.params
    committed = [(inst.blob_index(b), inst.shape_index(s)) for b, s in inst.init.committed]
    P = match_probabilities(sharpen(inst.S, p.p), committed)
    threshold = decision_threshold(p)
    print(f"instance {inst.name}: {inst.n} blobs")
    print(
        f"k_min = {k_min(p)}  m_min = {m_min(p)}  decision threshold (1+zeta)/2 = {threshold:.4f}"
    )
    width = max(len(s.id) for s in inst.shapes)
    print(f"{'blob':6}{'colour':8}{'eta':>7}  decision  " + "  ".join(
        f"{s.id:>{width}}" for s in inst.shapes))  # fmt: skip
    for i, blob in enumerate(inst.blobs):
        eta = normalised_entropy(P[i])
        decision = "ask" if eta >= threshold else "insert"
        cells = "  ".join(
            f"{P[i, j]:>{width}.3f}" if P[i, j] > 0 else f"{'.':>{width}}" for j in range(inst.n)
        )
        print(f"{blob.id:6}{blob.colour:8}{eta:7.3f}  {decision:8}  {cells}")
    return EXIT_OK


def _plan(args: argparse.Namespace) -> int:
    from tamp.instance import load
    from tamp.planners.runner import solve

    inst = load(args.instance)
    r = solve(inst, args.planner, args.encoding, args.timeout, args.memory)
    if args.json:
        print(json.dumps(r.to_json(), indent=2))
    else:
        for action in r.plan:
            print(action)
        cost = "-" if r.cost is None else f"{r.cost:.4f}"
        blind = " (cost-blind planner)" if r.cost_blind else ""
        print(
            f"; status {r.status.value}, cost {cost}{blind}, {len(r.plan)} actions, "
            f"planner {r.planner} ({r.encoding}), wall time {r.wall_time_s:.2f} s"
        )
        if r.message and not r.status.has_plan:
            print(f"; {r.message.splitlines()[0][:300]}")
    return EXIT_OK if r.status.has_plan else EXIT_NO_PLAN


def _export(args: argparse.Namespace) -> int:
    from tamp.export import export
    from tamp.instance import load

    files = export(load(args.instance), args.output, args.costs)
    for f in files:
        print(f"wrote {f}")
    return EXIT_OK


def _planners(args: argparse.Namespace) -> int:
    from tamp.planners.registry import PLANNERS

    print(f"{'name':19}{'encodings':18}{'costs':10}{'optimal':9}{'timeout':9}description")
    for s in PLANNERS.values():
        print(
            f"{s.name:19}{','.join(sorted(s.encodings)):18}{s.costs:10}"
            f"{'yes' if s.optimal else 'no':9}{'yes' if s.timeout else 'no':9}{s.description}"
        )
    return EXIT_OK


def _view(args: argparse.Namespace) -> int:
    from tamp.sim.view import run_view

    return run_view(args)


def _render(args: argparse.Namespace) -> int:
    from tamp.sim.render import run_render

    return run_render(args)


def _run(args: argparse.Namespace) -> int:
    from tamp.run_cli import run_run

    return run_run(args)


def _evaluate(args: argparse.Namespace) -> int:
    from tamp.run_cli import run_evaluate

    return run_evaluate(args)


def _compare(args: argparse.Namespace) -> int:
    from tamp.bench.cli import run_compare

    return run_compare(args)


_COMMANDS = {
    "generate": _generate,
    "belief": _belief,
    "plan": _plan,
    "export": _export,
    "planners": _planners,
    "view": _view,
    "render": _render,
    "run": _run,
    "evaluate": _evaluate,
    "compare": _compare,
}
