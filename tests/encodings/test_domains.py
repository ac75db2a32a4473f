"""The committed files of domains/shape_sorter/ match the code and solve straight from PDDL."""

from __future__ import annotations

from pathlib import Path

import pytest
from unified_planning.engines import SequentialPlanValidator
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import OneshotPlanner

from tamp.domain.examples import EXAMPLES, example
from tamp.encodings.costs import COST_SCALE
from tamp.encodings.export import all_example_files
from tamp.planners.runner import setup_environment, solve

DOMAIN_DIR = Path(__file__).resolve().parents[2] / "domains" / "shape_sorter"


def test_committed_files_match_the_code() -> None:
    expected = all_example_files()
    committed = {p.name: p.read_text() for p in DOMAIN_DIR.iterdir() if p.is_file()}
    drifted = [name for name, text in expected.items() if committed.get(name) != text]
    assert not drifted, f"regenerate with `make domains`: {drifted}"


# Read back, the cost functions are real-typed (PDDL has no integer functions), so UP
# cannot tell that FD handles them; they are static, and FD does.
@pytest.mark.filterwarnings("ignore:We cannot establish whether Fast Downward")
@pytest.mark.parametrize("name", list(EXAMPLES))
def test_pddl_files_solve_with_fast_downward_to_the_same_cost(name: str) -> None:
    setup_environment()
    problem = PDDLReader().parse_problem(
        str(DOMAIN_DIR / "domain.pddl"), str(DOMAIN_DIR / f"{name}.pddl")
    )
    with OneshotPlanner(name="fast-downward") as planner:
        result = planner.solve(problem, timeout=60)
    assert result.plan is not None
    check = SequentialPlanValidator().validate(problem, result.plan)
    (scaled,) = check.metric_evaluations.values()
    ours = solve(example(name), "fast-downward")
    assert ours.cost is not None
    # The files carry costs rounded to 1e-6 per action.
    assert float(scaled) / COST_SCALE == pytest.approx(ours.cost, abs=1e-4)


@pytest.mark.parametrize("name", list(EXAMPLES))
def test_hddl_files_parse_back_as_htn(name: str) -> None:
    problem = PDDLReader().parse_problem(
        str(DOMAIN_DIR / f"{name}-domain.hddl"), str(DOMAIN_DIR / f"{name}.hddl")
    )
    assert problem.kind.has_hierarchical()
    names = {t.name for t in problem.tasks}
    assert {"insert_all", "handle", "confident", "look_table", "put"} <= names
    colours = {b.colour for b in example(name).blobs}
    assert {f"insert_one_{c}" for c in colours} <= names
