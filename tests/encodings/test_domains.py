"""The committed and exported PDDL files match the code and satisfy Fast Downward and `pddl`."""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys
import warnings
from pathlib import Path

import pddl
import pytest
import up_fast_downward
from pddl.requirements import Requirements
from unified_planning.io import PDDLReader

from tamp.domain.examples import EXAMPLES, example
from tamp.domain.generate import generate
from tamp.domain.instance import Instance
from tamp.encodings.export import all_example_files, export
from tamp.encodings.ground import GroundAction
from tamp.encodings.scale import cost_scale
from tamp.encodings.split import original_name
from tamp.planners.runner import solve, validate

DOMAIN_DIR = Path(__file__).resolve().parents[2] / "domains" / "shape_sorter"


def test_committed_files_match_the_code() -> None:
    expected = all_example_files()
    committed = {p.name: p.read_text() for p in DOMAIN_DIR.iterdir() if p.is_file()}
    drifted = [name for name, text in expected.items() if committed.get(name) != text]
    assert not drifted, f"regenerate with `make domains`: {drifted}"


FAST_DOWNWARD = Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"


def fast_downward_on_files(
    domain: Path, problem: Path, workdir: Path, search: str
) -> tuple[int, tuple[GroundAction, ...]]:
    """Run Fast Downward's own driver on the files: (scaled plan cost, the plan)."""
    run = subprocess.run(
        [sys.executable, str(FAST_DOWNWARD), str(domain), str(problem), "--search", search],
        cwd=workdir, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert "Solution found" in run.stdout, run.stdout[-2000:] + run.stderr[-2000:]
    (cost,) = re.findall(r"Plan cost: (\d+)", run.stdout)
    lines = (workdir / "sas_plan").read_text().splitlines()
    plan = tuple(
        GroundAction(original_name(name), tuple(args))
        for name, *args in (ln.strip("()").split() for ln in lines if ln.startswith("("))
    )
    return int(cost), plan


def check_both_readers(domain: Path, problem: Path, inst: Instance, tmp: Path) -> float:
    """The strict PyPI parser reads the files, and Fast Downward solves them to a valid plan
    whose cost, scaled back, is the validated real cost; returns that cost."""
    parsed = pddl.parse_domain(domain)
    assert parsed.requirements <= {
        Requirements.STRIPS, Requirements.TYPING, Requirements.EQUALITY,
        Requirements.ACTION_COSTS,
    }  # fmt: skip
    pddl.parse_problem(problem)
    scaled, plan = fast_downward_on_files(domain, problem, tmp, "astar(lmcut())")
    ok, cost, why = validate(inst, plan)
    assert ok and cost is not None, why
    assert scaled / cost_scale(inst) == pytest.approx(cost, abs=1e-5 * len(plan))
    return cost


@pytest.mark.parametrize("name", ["p01", "p02", "p04"])
def test_committed_pddl_files_pass_both_readers_at_the_optimum(name: str, tmp_path: Path) -> None:
    inst = example(name)
    cost = check_both_readers(
        DOMAIN_DIR / f"{name}-domain.pddl", DOMAIN_DIR / f"{name}.pddl", inst, tmp_path
    )
    ours = solve(inst, "fast-downward-opt")
    assert ours.cost == pytest.approx(cost, abs=1e-4)


@pytest.mark.parametrize("name", ["p07", "p10"])
def test_larger_committed_pddl_files_pass_both_readers(name: str, tmp_path: Path) -> None:
    pddl.parse_domain(DOMAIN_DIR / f"{name}-domain.pddl")
    pddl.parse_problem(DOMAIN_DIR / f"{name}.pddl")
    _, plan = fast_downward_on_files(
        DOMAIN_DIR / f"{name}-domain.pddl", DOMAIN_DIR / f"{name}.pddl", tmp_path,
        "lazy_greedy([ff()], preferred=[ff()])",
    )  # fmt: skip
    ok, _, why = validate(example(name), plan)
    assert ok, why


@pytest.mark.parametrize(("pieces", "seed", "rho"), [(1, 5, 1.0), (3, 2, 3000.0)])
def test_exported_files_pass_both_readers(
    pieces: int, seed: int, rho: float, tmp_path: Path
) -> None:
    inst = generate(pieces, seed, ["blue"])
    inst = inst.replace(params=dataclasses.replace(inst.params, rho=rho))
    files = export(inst, tmp_path / "out")
    assert sorted(f.name for f in files) == [
        "domain.hddl", "domain.pddl", "problem.hddl", "problem.pddl",
    ]  # fmt: skip
    check_both_readers(tmp_path / "out" / "domain.pddl", tmp_path / "out" / "problem.pddl",
                       inst, tmp_path)  # fmt: skip
    assert "(total-cost) - number" in (tmp_path / "out" / "domain.pddl").read_text()


def test_real_costs_export_without_precision_warnings(tmp_path: Path) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        export(example("p04"), tmp_path, costs="real")
    assert "(= (observe_cost k1) 1.221579828)" in (tmp_path / "problem.pddl").read_text()


@pytest.mark.parametrize(
    "name",
    [n if n in ("p01", "p02") else pytest.param(n, marks=pytest.mark.slow) for n in EXAMPLES],
)
def test_hddl_files_parse_back_as_htn(name: str) -> None:
    problem = PDDLReader().parse_problem(
        str(DOMAIN_DIR / f"{name}-domain.hddl"), str(DOMAIN_DIR / f"{name}.hddl")
    )
    assert problem.kind.has_hierarchical()
    names = {t.name for t in problem.tasks}
    assert {"insert_all", "handle", "confident", "look_table", "put"} <= names
    colours = {b.colour for b in example(name).blobs}
    assert {f"insert_one_{c}" for c in colours} <= names
