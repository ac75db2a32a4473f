"""The instance JSON contract of docs/domain.md section 2: every bad input is refused
with one InstanceError naming the field, and nothing is half-loaded."""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from tamp.domain.actions import NEUTRAL, SHOW, cavity
from tamp.domain.instance import Init, Instance, dump, dumps, from_dict, load, loads
from tamp.domain.params import Params
from tamp.errors import InstanceError, TampError

Mutator = Callable[[dict[str, Any]], None]


def base() -> dict[str, Any]:
    """A valid instance: two blue blobs and one green, so both a colour block of two and
    cross-colour zeros exist. A fresh dict on every call."""
    return {
        "name": "base",
        "blobs": [
            {"id": "d1", "colour": "blue"},
            {"id": "d2", "colour": "blue"},
            {"id": "d3", "colour": "green"},
        ],
        "shapes": [
            {"id": "pentagon", "colour": "blue"},
            {"id": "trapezium", "colour": "blue"},
            {"id": "triangle", "colour": "green"},
        ],
        "similarity": [
            [0.9, 0.6, 0.0],
            [0.7, 0.8, 0.0],
            [0.0, 0.0, 0.45],
        ],
        "params": {"p": 4, "zeta": 0.5},
        "init": {"table_observations": 0, "committed": [], "confirmed": []},
    }


def thesis() -> dict[str, Any]:
    """The thesis example (4.17): two blue blobs, pentagon and trapezium, p = 1."""
    return {
        "name": "thesis",
        "blobs": [{"id": "d1", "colour": "blue"}, {"id": "d2", "colour": "blue"}],
        "shapes": [{"id": "pentagon", "colour": "blue"}, {"id": "trapezium", "colour": "blue"}],
        "similarity": [[0.95, 0.65], [0.87, 0.80]],
        "params": {"p": 1},
    }


# ------------------------------------------------------------------ mutators of base()


def _set(path: str, value: Any) -> Mutator:
    """Set a dotted path (list indices as integers) of the instance to ``value``."""
    keys: list[str | int] = [int(k) if k.isdigit() else k for k in path.split(".")]

    def mutate(d: dict[str, Any]) -> None:
        obj: Any = d
        for k in keys[:-1]:
            obj = obj[k]
        obj[keys[-1]] = value

    return mutate


def _sim(i: int, j: int, value: Any) -> Mutator:
    def mutate(d: dict[str, Any]) -> None:
        d["similarity"][i][j] = value

    return mutate


def _param(name: str, value: Any) -> Mutator:
    return _set(f"params.{name}", value)


def _init(**values: Any) -> Mutator:
    def mutate(d: dict[str, Any]) -> None:
        d["init"].update(values)

    return mutate


def _drop_shape(d: dict[str, Any]) -> None:
    d["shapes"].pop()
    for row in d["similarity"]:
        row.pop()


def _drop_blob(d: dict[str, Any]) -> None:
    d["blobs"].pop()
    d["similarity"].pop()


def _no_matching(d: dict[str, Any]) -> None:
    # The blue block [[0.9, 0.0], [0.8, 0.0]]: no blue blob can be the trapezium.
    d["similarity"][0][:2] = [0.9, 0.0]
    d["similarity"][1][:2] = [0.8, 0.0]


def _duplicate_blob(d: dict[str, Any]) -> None:
    d["blobs"][1]["id"] = "d1"


def _duplicate_shape(d: dict[str, Any]) -> None:
    d["shapes"][1]["id"] = "pentagon"


# (case id, mutation, the field the error must name, a fragment of its message)
BAD: list[Any] = [
    ("unknown-top-level", _set("colour_map", {}), "colour_map", "unknown field"),
    ("unknown-in-params", _param("gamma", 1.0), "params.gamma", "unknown field"),
    ("unknown-in-init", _init(arm="left"), "init.arm", "unknown field"),
    ("unknown-in-blob", _set("blobs.0.size", 3), "blobs[0].size", "unknown field"),
    ("similarity-above-1", _sim(0, 0, 1.5), "similarity[0][0]", "[0, 1]"),
    ("similarity-below-0", _sim(1, 1, -0.1), "similarity[1][1]", "[0, 1]"),
    ("similarity-across-colours", _sim(0, 2, 0.3), "similarity[0][2]", "across colours"),
    ("similarity-across-colours-2", _sim(2, 1, 0.1), "similarity[2][1]", "across colours"),
    ("fewer-shapes", _drop_shape, "shapes", "blobs"),
    ("fewer-blobs", _drop_blob, "shapes", "blobs"),
    ("no-perfect-matching", _no_matching, "similarity", "perfect matching"),
    ("duplicate-blob-id", _duplicate_blob, "blobs[1].id", "duplicate"),
    ("duplicate-shape-id", _duplicate_shape, "shapes[1].id", "duplicate"),
    ("zeta-above-1", _param("zeta", 1.5), "params.zeta", "[0, 1]"),
    ("zeta-below-0", _param("zeta", -0.1), "params.zeta", "[0, 1]"),
    ("b_min-above-1", _param("b_min", 1.01), "params.b_min", "[0, 1]"),
    ("b_min-below-0", _param("b_min", -0.5), "params.b_min", "[0, 1]"),
    ("eps_max-0", _param("eps_max", 0), "params.eps_max", "(0, 1)"),
    ("eps_max-1", _param("eps_max", 1), "params.eps_max", "(0, 1)"),
    ("eps_max-above-1", _param("eps_max", 1.5), "params.eps_max", "(0, 1)"),
    ("delta-0", _param("delta", 0), "params.delta", "positive"),
    ("delta-negative", _param("delta", -0.005), "params.delta", "positive"),
    ("alpha_deg-0", _param("alpha_deg", 0), "params.alpha_deg", "positive"),
    ("alpha_deg-negative", _param("alpha_deg", -5), "params.alpha_deg", "positive"),
    ("sigma_obs-0", _param("sigma_obs", 0), "params.sigma_obs", "positive"),
    ("sigma_obs-negative", _param("sigma_obs", -0.005), "params.sigma_obs", "positive"),
    ("nu_obs_deg-0", _param("nu_obs_deg", 0), "params.nu_obs_deg", "positive"),
    ("nu_obs_deg-negative", _param("nu_obs_deg", -5), "params.nu_obs_deg", "positive"),
    ("p-below-1", _param("p", 0.5), "params.p", "at least 1"),
    ("p-0", _param("p", 0), "params.p", "at least 1"),
    ("rho-negative", _param("rho", -0.1), "params.rho", "non-negative"),
    ("unknown-shape-id", _set("shapes.0.id", "square"), "shapes[0].id", "unknown shape"),
    ("wrong-shape-colour", _set("shapes.2.colour", "red"), "shapes[2].colour", "green"),
    ("unknown-blob-colour", _set("blobs.0.colour", "purple"), "blobs[0].colour", "purple"),
    ("unknown-shape-colour", _set("shapes.0.colour", "purple"), "shapes[0].colour", "purple"),
    ("holding-unknown-blob", _init(holding="d9"), "init.holding", "d9"),
    pytest.param(
        "committed-differing-colours",
        _init(committed=[["d1", "triangle"]]),
        "init.committed[0]",
        "colour",
        id="committed-differing-colours",
    ),
    pytest.param(
        "committed-unknown-blob",
        _init(committed=[["d9", "pentagon"]]),
        "init.committed[0]",
        "d9",
        id="committed-unknown-blob",
    ),
    pytest.param(
        "committed-unknown-shape",
        _init(committed=[["d3", "hexagon"]]),
        "init.committed[0]",
        "hexagon",
        id="committed-unknown-shape",
    ),
    pytest.param(
        "committed-shape-twice",
        _init(committed=[["d1", "pentagon"], ["d2", "pentagon"]]),
        "init.committed[1]",
        "twice",
        id="committed-shape-twice",
    ),
    (
        "confirmed-not-committed",
        _init(committed=[["d1", "pentagon"]], confirmed=[["d2", "trapezium"]]),
        "init.confirmed",
        "committed",
    ),
    ("confirmed-unknown-blob", _init(confirmed=[["d9", "pentagon"]]), "init.confirmed[0]", "d9"),
    ("string-similarity", _sim(0, 0, "0.9"), "similarity[0][0]", "number"),
    ("string-param", _param("delta", "0.005"), "params.delta", "number"),
    ("bool-similarity", _sim(0, 0, True), "similarity[0][0]", "number"),
    ("bool-param", _param("p", True), "params.p", "number"),
    ("bool-init-int", _init(table_observations=True), "init.table_observations", "integer"),
    ("float-init-int", _init(table_observations=1.0), "init.table_observations", "integer"),
    ("nan-similarity", _sim(0, 0, float("nan")), "similarity[0][0]", "finite"),
    ("string-name", _set("name", 3), "name", "string"),
    ("number-blob-id", _set("blobs.0.id", 1), "blobs[0].id", "string"),
]


@pytest.mark.parametrize(
    ("case", "mutate", "field", "fragment"),
    [c if hasattr(c, "marks") else pytest.param(*c, id=c[0]) for c in BAD],
)
def test_bad_input_names_the_field(case: str, mutate: Mutator, field: str, fragment: str) -> None:
    d = base()
    mutate(d)
    result: Instance | None = None
    with pytest.raises(InstanceError) as info:
        result = from_dict(d)
    # Nothing is half-loaded: no Instance came back.
    assert result is None
    err = info.value
    assert err.field == field, f"{case}: {err}"
    assert f"field '{field}'" in str(err)
    assert fragment in str(err)
    assert "\n" not in str(err)


def test_base_instances_are_valid() -> None:
    inst = from_dict(base())
    assert inst.n == 3
    assert [c for c, _, _ in inst.blocks()] == ["blue", "green"]
    assert inst.S[0, 2] == 0.0 and inst.S[2, 0] == 0.0
    from_dict(thesis())


def test_base_is_fresh_per_call() -> None:
    d = base()
    d["blobs"].clear()
    assert len(base()["blobs"]) == 3


def test_instance_error_is_a_tamp_error() -> None:
    assert issubclass(InstanceError, TampError)


def test_not_an_object() -> None:
    with pytest.raises(InstanceError) as info:
        from_dict([1, 2])
    assert info.value.field == "<root>"


@pytest.mark.parametrize("key", ["name", "blobs", "shapes", "similarity"])
def test_required_fields(key: str) -> None:
    d = base()
    del d[key]
    with pytest.raises(InstanceError) as info:
        from_dict(d)
    assert info.value.field == key
    assert "required" in str(info.value)


def test_defaults_applied_when_omitted() -> None:
    d = base()
    del d["params"]
    del d["init"]
    inst = from_dict(d)
    assert inst.params == Params()
    assert inst.init == Init()
    # The spec's defaults (docs/domain.md section 2).
    p = inst.params
    assert (p.delta, p.alpha_deg, p.eps_max, p.sigma_obs, p.nu_obs_deg) == (
        0.005,
        5,
        0.05,
        0.005,
        5,
    )
    assert p.sigma0 is None
    assert (p.b_min, p.zeta, p.rho, p.p, p.extra_levels, p.feedback_guess) == (
        0.5,
        0.5,
        1.0,
        4,
        None,  # the levels are derived (belief.levels.k_max); a number caps them
        "ml",
    )
    i = inst.init
    assert (i.table_observations, i.rotation_observations) == (0, 0)
    assert (i.picker, i.catcher, i.holding) == (NEUTRAL, NEUTRAL, None)
    assert i.committed == () and i.confirmed == ()
    assert inst.truth is None


def test_partial_params_and_init_keep_other_defaults() -> None:
    d = base()
    d["params"] = {"rho": 2.5}
    d["init"] = {"table_observations": 3}
    inst = from_dict(d)
    assert inst.params == Params(rho=2.5)
    assert inst.init == Init(table_observations=3)


def test_thesis_example_loads() -> None:
    inst = from_dict(thesis())
    assert inst.n == 2
    assert inst.params.p == 1
    assert inst.similarity == ((0.95, 0.65), (0.87, 0.80))
    assert inst.S.tolist() == [[0.95, 0.65], [0.87, 0.80]]
    assert inst.blocks() == [("blue", [0, 1], [0, 1])]


def test_mid_episode_init_loads() -> None:
    d = base()
    d["init"] = {
        "table_observations": 8,
        "rotation_observations": 2,
        "picker": "show",
        "catcher": "cavity:pentagon",
        "holding": "d1",
        "committed": [["d1", "pentagon"]],
        "confirmed": [["d1", "pentagon"]],
    }
    inst = from_dict(d)
    assert inst.init.committed == (("d1", "pentagon"),)
    assert inst.init.confirmed == (("d1", "pentagon"),)
    assert (inst.init.picker, inst.init.catcher) == (SHOW, cavity("pentagon"))
    assert inst.to_dict()["init"]["catcher"] == "cavity:pentagon"
    assert loads(dumps(inst)) == inst


@pytest.mark.parametrize("make", [base, thesis])
def test_round_trip(make: Callable[[], dict[str, Any]]) -> None:
    inst = from_dict(make())
    text = dumps(inst)
    again = loads(text)
    assert again == inst
    assert dumps(again) == text  # canonical: the same instance is the same bytes


def test_round_trip_with_truth() -> None:
    d = base()
    d["truth"] = {
        "blobs": [
            {"id": "d1", "shape": "trapezium", "position": [0.7, 0.1, 0.72], "rotation_deg": 12.5},
            {"id": "d2", "shape": "pentagon", "position": [0.9, 0.0, 0.72], "rotation_deg": 3.0},
            {"id": "d3", "shape": "triangle", "position": [1.0, 0.3, 0.72], "rotation_deg": 0.0},
        ]
    }
    inst = from_dict(d)
    assert inst.truth is not None
    assert inst.truth.shape_of("d1") == "trapezium"
    assert loads(dumps(inst)) == inst


def test_dump_and_load(tmp_path: Path) -> None:
    inst = from_dict(base())
    path = tmp_path / "sub" / "inst.json"
    dump(inst, path)
    assert load(path) == inst
    assert path.read_text() == dumps(inst)
    assert sorted(p.name for p in path.parent.iterdir()) == ["inst.json"]  # no .tmp left


def test_dump_overwrites_atomically(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "inst.json"
    old = from_dict(base())
    dump(old, path)
    new = from_dict(thesis())
    dump(new, path)
    assert load(path) == new
    assert [p.name for p in tmp_path.iterdir()] == ["inst.json"]

    # A crash before the rename (after the temporary is written) leaves the previous
    # file intact and no temporary behind.
    import tamp.io

    def crash(src: object, dst: object) -> None:
        raise OSError(28, "disk full")

    monkeypatch.setattr(tamp.io.os, "replace", crash)
    with pytest.raises(tamp.io.OutputError, match="disk full"):
        dump(old, path)
    monkeypatch.undo()
    assert load(path) == new
    assert [p.name for p in tmp_path.iterdir()] == ["inst.json"]


def test_load_bad_file_names_path_and_field(tmp_path: Path) -> None:
    d = base()
    d["params"]["zeta"] = 2.0
    path = tmp_path / "bad-zeta.json"
    path.write_text(json.dumps(d))
    result: Instance | None = None
    with pytest.raises(InstanceError) as info:
        result = load(path)
    assert result is None
    message = str(info.value)
    assert str(path) in message
    assert "params.zeta" in message
    assert info.value.field == "params.zeta"
    assert "[0, 1]" in message
    assert "\n" not in message


def test_load_invalid_json_names_file(tmp_path: Path) -> None:
    path = tmp_path / "broken.json"
    path.write_text('{"name": "x", "blobs": [')
    with pytest.raises(InstanceError) as info:
        load(path)
    assert str(path) in str(info.value)
    assert "JSON" in str(info.value)


def test_load_missing_file_names_file(tmp_path: Path) -> None:
    path = tmp_path / "nowhere.json"
    with pytest.raises(InstanceError) as info:
        load(path)
    assert str(path) in str(info.value)


def test_instance_is_frozen() -> None:
    inst = from_dict(base())
    with pytest.raises(AttributeError):
        inst.name = "other"  # type: ignore[misc]


def test_replace_revalidates() -> None:
    inst = from_dict(base())
    with pytest.raises(InstanceError) as info:
        inst.replace(params=Params(zeta=3.0))
    assert info.value.field == "params.zeta"


def test_from_dict_does_not_modify_input() -> None:
    d = base()
    before = copy.deepcopy(d)
    from_dict(d)
    assert d == before
