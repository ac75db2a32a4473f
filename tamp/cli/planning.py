"""``tamp generate``, ``belief``, ``plan``, ``export`` and ``planners``: one instance at a time."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from tamp.cli.calibrate import add_noise_model_option, noise_model, with_model
from tamp.cli.common import (
    EXIT_FAILED,
    EXIT_OK,
    SubParsers,
    add_colours,
    add_noise,
    add_planner,
    add_timeout,
    int_in,
    megabytes,
    seed,
)
from tamp.errors import TampError
from tamp.io import check_writable


def add_parsers(sub: SubParsers) -> None:
    _add_instance_parsers(sub)
    _add_plan(sub)
    _add_export(sub)
    n = sub.add_parser(
        "planners",
        help="list the registered planners and their capabilities",
        description="The planner registry: encodings, costs, optimality, timeouts.",
    )
    n.set_defaults(run=run_planners)


def _add_instance_parsers(sub: SubParsers) -> None:
    """generate and belief."""
    g = sub.add_parser(
        "generate",
        help="write a seeded random problem instance (JSON)",
        description="Pick N of the ten shapes, hide them behind blobs d1..dN and draw "
        "similarities from the outline confusion model. Same arguments, same bytes.",
    )
    g.add_argument("--pieces", type=int_in(1, 10), required=True, help="number of pieces N (1..10)")
    g.add_argument("--seed", type=seed, default=0, help="random seed (default 0)")
    add_colours(g)
    add_noise(g, "std of the perception noise added to each similarity (synthetic model only)")
    add_noise_model_option(g, names=True)
    g.add_argument("-o", "--output", type=Path, required=True, help="where to write the JSON")
    g.set_defaults(run=run_generate)

    b = sub.add_parser(
        "belief",
        help="print the belief quantities of an instance",
        description="Print k_min, m_min, the derived k_max and m_max (the levels the "
        "encodings contain), the decision threshold (1+zeta)/2 and, per blob, the match "
        "probabilities P(M) and normalised entropy eta.",
    )
    b.add_argument("instance", type=Path, help="instance JSON file")
    add_noise_model_option(b)
    b.set_defaults(run=run_belief)


def _add_plan(sub: SubParsers) -> None:
    from tamp.planners.registry import ENCODINGS

    p = sub.add_parser(
        "plan",
        help="solve an instance with a planner and print the validated plan",
        description="Solve with any registered planner (in an isolated process with a hard "
        "time limit), validate the plan on the classical encoding and print it with its "
        "validated cost. Exit code 0: a validated plan; 1: none; 2: bad input.",
    )
    p.add_argument("instance", type=Path, help="instance JSON file")
    add_noise_model_option(p)
    add_planner(p, default=None)
    p.add_argument(
        "--encoding", choices=ENCODINGS, default="classical",
        help="classical PDDL with action costs, or the HTN (default classical)",
    )  # fmt: skip
    add_timeout(p)
    p.add_argument(
        "--memory", type=megabytes, default=None, help="memory limit in MB (default none)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.set_defaults(run=run_plan)


def _add_export(sub: SubParsers) -> None:
    e = sub.add_parser(
        "export",
        help="write the PDDL and HDDL files of an instance",
        description="Write domain.pddl, problem.pddl (classical) and domain.hddl, "
        "problem.hddl (the HTN); with --examples, the files of the shipped examples "
        "(domains/shape_sorter/). The default cost flavour, constant, is what Fast Downward "
        "and strict PDDL parsers both accept.",
    )
    e.add_argument("instance", type=Path, nargs="?", default=None, help="instance JSON file")
    e.add_argument("-o", "--output", type=Path, required=True, help="output directory")
    e.add_argument(
        "--costs", choices=("constant", "integer", "real"), default="constant",
        help="constant: one constant integer cost per action (default); integer: static "
        "cost functions, scaled per instance; real: real costs to 10 significant digits",
    )  # fmt: skip
    e.add_argument(
        "--examples", action="store_true",
        help="write the five example problems instead of one instance (make domains)",
    )  # fmt: skip
    e.add_argument(
        "--rddl", action="store_true",
        help="write domain.rddl and instance.rddl instead (the real-cost classical encoding, "
        "grounded, with Bernoulli grasp failures; for pyRDDLGym and IPPC planners)",
    )  # fmt: skip
    e.set_defaults(run=run_export)


def run_generate(args: argparse.Namespace) -> int:
    from tamp.domain.generate import generate
    from tamp.domain.instance import dump

    model = noise_model(args.noise_model)  # a bad file is refused before anything is written
    check_writable(args.output)
    inst = generate(
        args.pieces, args.seed, args.colours, args.noise, noise_model=model or args.noise_model
    )
    dump(inst, args.output)
    print(f"wrote {args.output} ({inst.n} pieces, seed {args.seed})")
    return EXIT_OK


def run_belief(args: argparse.Namespace) -> int:
    from tamp.belief import (
        decision_threshold,
        instance_probabilities,
        k_min,
        m_min,
        normalised_entropy,
    )
    from tamp.domain.instance import load
    from tamp.encodings.classical import level_bounds

    inst = with_model(load(args.instance), args.noise_model)
    p = inst.params
    lv = level_bounds(inst)
    how = "derived" if p.extra_levels is None else f"capped by extra_levels = {p.extra_levels}"
    committed = [(inst.blob_index(b), inst.shape_index(s)) for b, s in inst.init.committed]
    P = instance_probabilities(inst, committed)
    threshold = decision_threshold(p)
    print(f"instance {inst.name}: {inst.n} blobs")
    print(
        f"k_min = {k_min(p)}  m_min = {m_min(p)}  decision threshold (1+zeta)/2 = {threshold:.4f}"
    )
    print(f"k_max = {lv.k_max}  m_max = {lv.m_max}  ({how}, rho = {p.rho:g})")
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


def run_plan(args: argparse.Namespace) -> int:
    from tamp.cli.status import live_status, verdict
    from tamp.domain.instance import load
    from tamp.planners.runner import solve

    inst = with_model(load(args.instance), args.noise_model)
    what = f"{args.planner} on {args.encoding}, {inst.n} pieces, limit {args.timeout:g} s"
    with live_status(what):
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
        said = [ln.strip() for ln in r.message.splitlines() if ln.strip(" |")]
        if said and not r.status.has_plan:
            print(f"; {said[0][:300]}")
        print(f"; {verdict(r, args.timeout)}")
    return EXIT_OK if r.status.has_plan else EXIT_FAILED


def run_export(args: argparse.Namespace) -> int:
    from tamp.domain.instance import load
    from tamp.encodings.export import export, write_examples

    if args.examples == (args.instance is not None):
        raise TampError("give exactly one of INSTANCE and --examples")
    if args.rddl:
        from tamp.encodings.rddl import export_rddl, write_rddl_examples

        files = write_rddl_examples(args.output) if args.examples else export_rddl(
            load(args.instance), args.output
        )  # fmt: skip
    else:
        files = write_examples(args.output) if args.examples else export(
            load(args.instance), args.output, args.costs
        )  # fmt: skip
    for f in files:
        print(f"wrote {f}")
    return EXIT_OK


def run_planners(args: argparse.Namespace) -> int:
    from tamp.planners.registry import PLANNERS

    print(f"{'name':19}{'encodings':18}{'costs':10}{'optimal':9}{'timeout':9}description")
    for s in PLANNERS.values():
        online = f" [online, anytime; budget: {s.budget}]" if s.kind == "policy" else ""
        print(
            f"{s.name:19}{','.join(sorted(s.encodings)):18}{s.costs:10}"
            f"{'yes' if s.optimal else 'no':9}{'yes' if s.timeout else 'no':9}{s.description}"
            + online
        )
    return EXIT_OK
