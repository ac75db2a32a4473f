"""Benchmark suites: the committed files parse, and every bad suite is one clear SuiteError."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from tamp.bench.suite import SuiteError, load_suite, parse_suite
from tamp.cli import main
from tamp.cli.common import EXIT_BAD_INPUT

REPO = Path(__file__).resolve().parents[2]
SMOKE = REPO / "bench/suites/smoke.yaml"
STANDARD = REPO / "bench/suites/standard.yaml"
GOOD = {"grid": {"pieces": [1], "seeds": [1]}, "planners": ["fast-downward"]}


def _write(tmp_path: Path, data: object, name: str = "suite.yaml") -> Path:
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return path


def test_smoke_suite() -> None:
    s = load_suite(SMOKE)
    assert s.name == "smoke"
    assert [p.problem for p in s.points] == [
        "n01-all-s1",
        "n01-all-s2",
        "n02-all-s1",
        "n02-all-s2",
    ]
    assert s.planners == ("fast-downward", "pyperplan")
    assert s.timeout > 0


def test_standard_suite_is_ten_sizes_of_five_seeds() -> None:
    s = load_suite(STANDARD)
    assert len(s.points) == 50
    assert {p.pieces for p in s.points} == set(range(1, 11))
    assert {p.seed for p in s.points} == set(range(1, 6))
    assert s.timeout == 60
    assert "tamp-htn" in s.planners


def test_axes_take_scalars_ranges_and_lists() -> None:
    s = parse_suite(
        {
            "grid": {
                "pieces": "2..3",
                "colours": ["all", "blue", ["red", "blue"], "green,yellow"],
                "zeta": 0.25,
                "feedback_guess": ["ml", "any"],
                "seeds": 7,
            }
        }
    )
    assert len(s.points) == 2 * 4 * 2
    names = {p.problem for p in s.points}
    assert "n02-blue-red-zeta0.25-fb-any-s7" in names
    assert "n03-all-zeta0.25-s7" in names
    p = s.points[0]
    inst = p.instance()
    assert inst.n == 2 and inst.params.zeta == 0.25 and inst.name == p.problem


BAD = [
    ({**GOOD, "planners": ["fast-downward", "nope"]}, "planners", "'nope'"),
    ({**GOOD, "grdi": 1}, "grdi", "unknown key"),
    ({**GOOD, "grid": {"pieces": [1], "seeds": [1], "colour": ["red"]}}, "grid.colour", "unknown"),
    ({**GOOD, "grid": {"pieces": [0], "seeds": [1]}}, "grid.pieces", "got 0"),
    ({**GOOD, "grid": {"pieces": [11], "seeds": [1]}}, "grid.pieces", "got 11"),
    ({**GOOD, "grid": {"pieces": ["two"], "seeds": [1]}}, "grid.pieces", "'two'"),
    ({**GOOD, "grid": {"pieces": [1], "seeds": [1], "zeta": [1.5]}}, "grid.zeta", "1.5"),
    ({**GOOD, "grid": {"pieces": [1], "seeds": [1], "noise": -0.1}}, "grid.noise", "-0.1"),
    ({**GOOD, "grid": {"pieces": [1], "seeds": [1], "colours": ["purple"]}}, "grid.colours",
     "'purple'"),
    ({**GOOD, "grid": {"pieces": [1], "seeds": [1], "feedback_guess": "maybe"}},
     "grid.feedback_guess", "'maybe'"),
    ({**GOOD, "grid": {"pieces": [3], "seeds": [1], "colours": ["green"]}}, "grid.pieces",
     "green"),
    ({**GOOD, "grid": {"pieces": [1], "seeds": [-1]}}, "grid.seeds", "got -1"),
    ({**GOOD, "grid": {"pieces": [1, 1], "seeds": [1]}}, "grid.pieces", "twice"),
    ({**GOOD, "grid": {"seeds": [1]}}, "grid.pieces", "required"),
    ({**GOOD, "encodings": ["pddl"]}, "encodings", "'pddl'"),
    ({**GOOD, "timeout": -1}, "timeout", "-1"),
    ({**GOOD, "memory_mb": 10}, "memory_mb", "10"),
    ("grid: [unclosed", "<file>", "invalid YAML"),
    ("- just\n- a list\n", "<file>", "mapping"),
]  # fmt: skip


@pytest.mark.parametrize(("data", "key", "value"), BAD)
def test_bad_suite_names_file_key_and_value(
    tmp_path: Path, data: object, key: str, value: str
) -> None:
    path = _write(tmp_path, data)
    with pytest.raises(SuiteError) as err:
        load_suite(path)
    text = str(err.value)
    assert str(path) in text and f"'{key}'" in text and value in text, text
    assert err.value.key == key


def test_missing_suite_file(tmp_path: Path) -> None:
    with pytest.raises(SuiteError, match="cannot read"):
        load_suite(tmp_path / "absent.yaml")


def _cli(tmp_path: Path, suite: Path, *extra: str) -> tuple[int, Path]:
    out = tmp_path / "out"
    code = main(["compare", str(suite), "-o", str(out), "--no-progress", *extra])
    return code, out


@pytest.mark.parametrize(
    ("extra", "key", "value"),
    [
        (("--planners", "fast-downward,nope"), "--planners", "'nope'"),
        (("--encodings", "classical,pddl"), "--encodings", "'pddl'"),
        (("--timeout", "0"), "--timeout", "0"),
        (("--memory", "1"), "--memory", "1"),
        (("--jobs", "0"), "--jobs", "0"),
        (("--scheduler", "localhost"), "--scheduler", "'localhost'"),
        (("--scatter", "fast-downward,symk"), "--scatter", "'symk'"),
    ],
)
def test_bad_options_fail_before_anything_runs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: tuple[str, ...], key: str, value: str
) -> None:
    code, out = _cli(tmp_path, SMOKE, *extra)
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT
    assert str(SMOKE) in err and f"'{key}'" in err and value in err, err
    assert len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_bad_suite_through_the_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, {**GOOD, "grid": {"pieces": [1], "seeds": [1], "rho": [-2]}})
    code, out = _cli(tmp_path, path)
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT and "grid.rho" in err and "-2" in err and str(path) in err
    assert not out.exists()


def test_unwritable_output_dir(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    out = blocker / "out"
    code = main(["compare", str(SMOKE), "-o", str(out), "--no-progress"])
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT
    assert str(out) in err and "'--output'" in err and "not writable" in err, err


def test_existing_results_need_resume(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "runs.jsonl").write_text('{"run_id": "x"}\n')
    code = main(["compare", str(SMOKE), "-o", str(out), "--no-progress"])
    assert code == EXIT_BAD_INPUT
    assert "--resume" in capsys.readouterr().err
    assert (out / "runs.jsonl").read_text() == '{"run_id": "x"}\n'  # untouched
