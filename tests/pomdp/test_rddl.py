"""The RDDL export: pyRDDLGym parses and simulates it, and a plan's return is minus its cost."""

from __future__ import annotations

from pathlib import Path

import pyRDDLGym
import pytest

from tamp.cli.main import main
from tamp.domain.examples import EXAMPLES, example
from tamp.domain.generate import generate
from tamp.domain.instance import Instance, dump
from tamp.encodings.rddl import RDDL_FILES, domain_actions, ground, plan_actions, rddl_texts
from tamp.planners.runner import solve

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning", "ignore::DeprecationWarning")


def _env(tmp_path: Path, inst: Instance, rate: float = 0.0) -> pyRDDLGym.RDDLEnv:
    texts = rddl_texts(inst)
    (tmp_path / "domain.rddl").write_text(texts["domain.rddl"])
    instance = texts["instance.rddl"].replace(
        "GRASP_FAILURE_RATE = 0.0;", f"GRASP_FAILURE_RATE = {rate!r};"
    )
    (tmp_path / "instance.rddl").write_text(instance)
    return pyRDDLGym.make(
        str(tmp_path / "domain.rddl"), str(tmp_path / "instance.rddl"),
        enforce_action_constraints=True,
    )  # fmt: skip


@pytest.mark.parametrize("name", [*EXAMPLES, "gen-n10-s0"])
def test_a_plan_replayed_in_pyrddlgym_earns_minus_its_validated_cost(
    name: str, tmp_path: Path
) -> None:
    inst = generate(10, 0) if name == "gen-n10-s0" else example(name)
    result = solve(inst, "fast-downward")
    assert result.status.has_plan and result.cost is not None
    g = ground(inst)
    actions = plan_actions(g, result.encoded_plan)
    assert domain_actions(g, actions) == list(result.plan)
    env = _env(tmp_path, inst)
    state, _ = env.reset(seed=0)
    total = 0.0
    for a in actions:  # every precondition is enforced: a violated one raises
        state, reward, _, _, _ = env.step({a: True})
        total += reward
    assert total == pytest.approx(-result.cost, rel=1e-12, abs=1e-9)
    assert all(state[f] for f in g.goal)
    # Doing nothing afterwards costs nothing: the return stays minus the cost.
    _, reward, _, _, _ = env.step({})
    assert reward == 0.0


def test_a_failed_grasp_only_moves_the_picker(tmp_path: Path) -> None:
    inst = example("p02")
    g = ground(inst)
    plan = plan_actions(g, solve(inst, "fast-downward").encoded_plan)
    env = _env(tmp_path, inst, rate=1.0)
    state, _ = env.reset(seed=1)
    for a in plan:
        state, _, _, _, _ = env.step({a: True})
        if a in g.picks:
            break
    blob = g.lifted[a].args[0]
    assert state[f"f_on_table_{blob}"] and not state[f"f_holding_{blob}"]
    assert state["f_robot_at_picker_overtable"] and state["f_hand_empty"]
    show = next(x for x in plan if x.startswith("a_show_blob"))
    with pytest.raises(Exception, match=r"(?i)precondition .* is not satisfied"):
        env.step({"a_assume_pose_picker_overtable_show": True})
        env.step({show: True})  # nothing is held: refused


def test_export_rddl_writes_one_set(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "inst.json"
    dump(generate(2, 4), src)
    out = tmp_path / "out"
    assert main(["export", str(src), "--rddl", "-o", str(out)]) == 0
    assert {p.name for p in out.iterdir()} == RDDL_FILES
    assert "domain shape_sorter_gen_n2_s4" in (out / "domain.rddl").read_text()
    examples = tmp_path / "examples"
    assert main(["export", "--examples", "--rddl", "-o", str(examples)]) == 0
    assert len(list(examples.iterdir())) == 2 * len(EXAMPLES)
