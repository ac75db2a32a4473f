"""The ``tamp`` command line: called in-process through ``main`` and once as ``python -m tamp``."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from tamp.cli.common import EXIT_BAD_INPUT, EXIT_OK
from tamp.cli.main import build_parser, main
from tamp.domain.instance import load, loads
from tamp.planners.registry import PLANNERS

REPO = Path(__file__).resolve().parents[2]
THESIS: dict[str, Any] = {
    "name": "thesis",
    "blobs": [{"id": "d1", "colour": "blue"}, {"id": "d2", "colour": "blue"}],
    "shapes": [{"id": "pentagon", "colour": "blue"}, {"id": "trapezium", "colour": "blue"}],
    "similarity": [[0.95, 0.65], [0.87, 0.80]],
    "params": {"p": 1},
}


@pytest.fixture
def thesis_file(tmp_path: Path) -> Path:
    path = tmp_path / "thesis.json"
    path.write_text(json.dumps(THESIS))
    return path


@pytest.fixture
def bad_file(tmp_path: Path) -> Path:
    d = json.loads(json.dumps(THESIS))
    d["params"]["zeta"] = 1.5
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(d))
    return path


def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    actions = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert len(actions) == 1
    return dict(actions[0].choices)


def test_python_m_tamp_bad_instance(bad_file: Path) -> None:
    r = subprocess.run(
        [sys.executable, "-m", "tamp", "belief", str(bad_file)],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )
    assert r.returncode == EXIT_BAD_INPUT
    assert r.stdout == ""
    lines = r.stderr.splitlines()
    assert len(lines) == 1, r.stderr
    assert "Traceback" not in r.stderr
    assert lines[0].startswith("tamp belief: error:")
    assert str(bad_file) in lines[0] and "params.zeta" in lines[0]


def test_bad_instance_in_process(bad_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["belief", str(bad_file)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "params.zeta" in err


def test_missing_instance_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "missing.json"
    assert main(["belief", str(missing)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and str(missing) in err


def test_generate_is_byte_identical(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a, b, c = tmp_path / "a.json", tmp_path / "b" / "b.json", tmp_path / "c.json"
    assert main(["generate", "--pieces", "5", "--seed", "11", "-o", str(a)]) == EXIT_OK
    assert main(["generate", "--pieces", "5", "--seed", "11", "--output", str(b)]) == EXIT_OK
    assert main(["generate", "--pieces", "5", "--seed", "12", "-o", str(c)]) == EXIT_OK
    assert a.read_bytes() == b.read_bytes()
    assert a.read_bytes() != c.read_bytes()
    inst = load(a)
    assert inst.n == 5 and inst.name == "gen-n5-s11"
    assert loads(a.read_text()) == inst
    assert str(a) in capsys.readouterr().out
    assert not list(tmp_path.glob("**/*.tmp"))


def test_generate_colours_and_noise(tmp_path: Path) -> None:
    out = tmp_path / "g.json"
    args = ["generate", "--pieces", "4", "--colours", "red,green", "--noise", "0", "-o", str(out)]
    assert main(args) == EXIT_OK
    assert {s.colour for s in load(out).shapes} <= {"red", "green"}


@pytest.mark.parametrize(
    "extra", [["--pieces", "0"], ["--pieces", "11"], ["--pieces", "2", "--colours", "purple"]]
)
def test_generate_bad_arguments(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str]
) -> None:
    out = tmp_path / "g.json"
    assert main(["generate", *extra, "-o", str(out)]) == EXIT_BAD_INPUT
    assert len(capsys.readouterr().err.splitlines()) == 1
    assert not out.exists()


def test_belief(thesis_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["belief", str(thesis_file)]) == EXIT_OK
    out = capsys.readouterr().out
    assert "k_min = 8" in out
    assert "m_min = 4" in out
    assert "0.7500" in out
    lines = out.splitlines()
    for blob in ("d1", "d2"):
        rows = [ln for ln in lines if ln.split()[:1] == [blob]]
        assert len(rows) == 1, out
    # P = [[0.537, 0.463], [0.463, 0.537]] (4.17)
    assert "0.537" in out and "0.463" in out


def test_main_help_mentions_commands(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    parser = build_parser()
    for action in parser._actions:
        for opt in action.option_strings:
            assert opt in out
    for name in _subparsers():
        assert name in out


@pytest.mark.parametrize("command", sorted(_subparsers()))
def test_subcommand_help(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    sub = _subparsers()[command]
    with pytest.raises(SystemExit) as info:
        main([command, "--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert out == sub.format_help()
    for action in sub._actions:
        for opt in action.option_strings:
            assert opt in out, (command, opt)
        if not action.option_strings:
            assert (action.metavar or action.dest) in out


def test_planners_lists_the_registry(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["planners"]) == EXIT_OK
    out = capsys.readouterr().out
    names = {ln.split()[0] for ln in out.splitlines()[1:] if ln.strip()}
    assert names == set(PLANNERS)


@pytest.mark.filterwarnings("ignore:pkg_resources is deprecated")
def test_plan_optimal_json(thesis_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["plan", str(thesis_file), "--planner", "fast-downward-opt", "--json"])
    out = capsys.readouterr().out
    assert code == EXIT_OK, out
    result = json.loads(out)
    assert {"status", "cost", "plan", "planner", "encoding", "wall_time_s"} <= set(result)
    assert result["status"] == "optimal"
    assert result["cost"] == pytest.approx(49.2096, abs=1e-3)
    assert result["planner"] == "fast-downward-opt"
    assert result["encoding"] == "classical"
    assert isinstance(result["plan"], list) and result["plan"]
    assert sum(a.startswith("insert(") for a in result["plan"]) == 2
    assert result["wall_time_s"] >= 0


def test_plan_unknown_planner(thesis_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", str(thesis_file), "--planner", "no-such-planner"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no-such-planner" in err[0]  # one line, not usage and error


def test_export(thesis_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out_dir = tmp_path / "out"
    assert main(["export", str(thesis_file), "-o", str(out_dir)]) == EXIT_OK
    names = ["domain.pddl", "problem.pddl", "domain.hddl", "problem.hddl"]
    assert sorted(p.name for p in out_dir.iterdir()) == sorted(names)
    for name in names:
        text = (out_dir / name).read_text()
        assert "(define" in text, name
    printed = capsys.readouterr().out
    assert all(name in printed for name in names)


@pytest.mark.parametrize("argv", [["--help"], ["planners"], ["plan", "--help"]])
def test_help_and_planners_load_no_planner_and_no_drake(argv: list[str]) -> None:
    # What makes them slow is what they import; the time itself is measured by hand
    # (docs/architecture.md), never asserted.
    code = (
        "import sys\nfrom tamp.cli import main\ntry:\n    main(sys.argv[1:])\n"
        "except SystemExit:\n    pass\nheavy = {'unified_planning', 'pydrake', 'cv2', 'numpy',"
        " 'scipy', 'matplotlib', 'dask', 'yaml'}\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in heavy))"
    )
    r = subprocess.run(
        [sys.executable, "-c", code, *argv], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[-1] == "[]"


@pytest.mark.parametrize(
    ("extra", "planner", "encoding"),
    [([], "fast-downward", "classical"), (["--planner", "tamp-htn"], "tamp-htn", "htn")],
)
def test_run_plans_with_the_planner_asked_for_or_the_worlds_default(
    tmp_path: Path, extra: list[str], planner: str, encoding: str
) -> None:
    log = tmp_path / "log.json"
    argv = ["run", "--pieces", "1", "--seed", "3", "--quiet", "--log", str(log), *extra]
    assert main(argv) == EXIT_OK
    plans = [e for e in json.loads(log.read_text())["events"] if e["kind"] == "plan"]
    assert plans and {(e["planner"], e["encoding"]) for e in plans} == {(planner, encoding)}
