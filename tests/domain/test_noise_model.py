"""The noise-model file: round trip, the strict loader's refusals, and what it sets."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

import pytest

from tamp.belief import k_min, m_min
from tamp.domain import noise_model as nm
from tamp.domain.generate import generate
from tamp.domain.instance import load as load_instance
from tamp.domain.params import Params
from tamp.errors import InputError


def model_dict() -> dict[str, Any]:
    return nm.thesis_model().to_dict()


def test_round_trip(tmp_path: Path) -> None:
    model = nm.thesis_model()
    path = nm.write(model, tmp_path / "m.json")
    again = nm.load(path)
    assert again == model
    assert nm.write(again, tmp_path / "n.json").read_bytes() == path.read_bytes()


def _refusal(tmp_path: Path, d: dict[str, Any]) -> str:
    path = tmp_path / "bad.json"
    text = json.dumps(d)
    path.write_text(text)
    with pytest.raises(InputError) as e:
        nm.load(path)
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith(str(path))
    return msg


def _set(d: dict[str, Any], where: str, value: Any) -> dict[str, Any]:
    d = copy.deepcopy(d)
    *path, last = where.split(".")
    node = d
    for k in path:
        node = node[k]
    if value is KeyError:
        del node[last]
    else:
        node[last] = value
    return d


@pytest.mark.parametrize(
    ("where", "value", "says"),
    [
        ("table.floor_m", KeyError, "field 'table.floor_m': missing"),
        ("table.random_m", -0.001, "field 'table.random_m': must be >= 0, got -0.001"),
        ("show.floor_deg", math.nan, "field 'show.floor_deg': must be finite, got NaN"),
        ("show.colour", 1, "field 'show.colour': unknown field, got 1"),
        ("version", 2, "field 'version': this tamp reads version 1 only, got 2"),
        ("schema", "x", "field 'schema': must be 'tamp-noise-model'"),
        ("tolerances.cross.rotation_deg", 0, "field 'tolerances.cross.rotation_deg': must be"),
        ("tolerances.blob", {}, "field 'tolerances.blob': unknown shape"),
        ("grasp_tolerance_m", math.inf, "field 'grasp_tolerance_m': must be finite, got Infinity"),
        ("similarity.fit.sigma", "0.1", "field 'similarity.fit.sigma': must be a number"),
        ("made_by.seeds", [1, -2], "field 'made_by.seeds[1]': must be a non-negative integer"),
        (
            "similarity.rows.table.cross.pentagon",
            {"mean": 0.5, "std": 0.1, "count": 1},
            "a pentagon template is not yellow",
        ),
    ],
)
def test_strict_loader(tmp_path: Path, where: str, value: Any, says: str) -> None:
    assert says in _refusal(tmp_path, _set(model_dict(), where, value))


def test_cli_exit_2_names_file_field_value(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    from tamp.cli.main import main

    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(_set(model_dict(), "table.floor_m", -1)))
    code = main(["generate", "--pieces", "2", "--noise-model", str(bad), "-o", str(tmp_path / "i")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1
    assert str(bad) in err and "table.floor_m" in err and "-1" in err
    assert not (tmp_path / "i").exists()


def test_thesis_model_keeps_the_levels() -> None:
    base = Params()
    applied = nm.apply(nm.thesis_model(), base, ["cross", "pentagon"])
    assert (k_min(applied), m_min(applied)) == (k_min(base), m_min(base)) == (8, 4)
    assert applied.match_sigma == 0.05  # the exact posterior is the only change


def test_floor_raises_the_levels_and_an_impossible_floor_is_refused() -> None:
    model = nm.thesis_model()
    floored = nm.apply(model, Params(), ["cross"])
    from dataclasses import replace

    assert k_min(replace(floored, sigma_floor=0.001)) > k_min(floored)
    assert m_min(replace(floored, nu_floor_deg=1.0)) > m_min(floored)
    inst = generate(2, 0, noise_model=model)
    with pytest.raises(Exception, match="sigma_floor"):
        inst.replace(params=replace(inst.params, sigma_floor=0.01))


def test_calibrated_instance_round_trips(tmp_path: Path) -> None:
    inst = generate(4, 3, noise_model=nm.thesis_model())
    assert inst.params.match_sigma == 0.05
    path = tmp_path / "i.json"
    from tamp.domain.instance import dump

    dump(inst, path)
    assert load_instance(path) == inst
    plain = generate(4, 3)
    assert [t.position for t in plain.truth.blobs] == [t.position for t in inst.truth.blobs]
    assert "match_sigma" not in json.dumps(plain.to_dict())


def test_belief_and_plan_take_the_model(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    from dataclasses import replace

    from tamp.cli.main import main

    small = replace(
        nm.thesis_model(),
        table=nm.ErrorModel(1e-4, 4e-4, 10),
        show=nm.ErrorModel(0.0, 0.45, 10),
    )
    model = nm.write(small, tmp_path / "m.json")
    inst = tmp_path / "i.json"
    assert main(["generate", "--pieces", "3", "--seed", "1", "-o", str(inst)]) == 0
    capsys.readouterr()
    assert main(["belief", str(inst)]) == 0
    assert "k_min = 8  m_min = 4" in capsys.readouterr().out
    assert main(["belief", str(inst), "--noise-model", str(model)]) == 0
    assert "k_min = 1  m_min = 1" in capsys.readouterr().out
    code = main(["plan", str(inst), "--noise-model", str(model), "--planner", "tamp-htn",
                 "--encoding", "htn"])  # fmt: skip
    out = capsys.readouterr().out
    assert code == 0 and out.count("observe_table") == 1
