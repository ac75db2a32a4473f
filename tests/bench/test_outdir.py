"""compare's and evaluate's output folders: never someone else's, never a torn manifest."""

from __future__ import annotations

from pathlib import Path

import pytest

from tamp.cli.main import main

SUITE = Path(__file__).parents[1] / "data" / "hostile" / "suites" / "000-valid.yaml"


def _one_error(capsys: pytest.CaptureFixture[str], *words: str) -> None:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    for w in words:
        assert w in err[0], err[0]


def test_compare_refuses_a_folder_that_is_not_empty(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An evaluate report there is not this experiment: one error, the report untouched."""
    (tmp_path / "report.md").write_text("# Evaluation\n")
    assert main(["compare", str(SUITE), "-o", str(tmp_path), "--no-progress"]) == 2
    _one_error(capsys, "not empty", "--resume", "--force")
    assert (tmp_path / "report.md").read_text() == "# Evaluation\n"


def test_compare_resume_refuses_a_foreign_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "report.md").write_text("# Evaluation\n")
    assert main(["compare", str(SUITE), "-o", str(tmp_path), "--resume", "--no-progress"]) == 2
    _one_error(capsys, "cannot resume", "experiment.json")


@pytest.mark.parametrize("manifest", ['{"suite": "x", "plan', "", "[1, 2]", '{"a": 1}'])
def test_compare_resume_with_a_torn_manifest_is_one_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], manifest: str
) -> None:
    (tmp_path / "experiment.json").write_text(manifest)
    (tmp_path / "runs.jsonl").write_text("")
    assert main(["compare", str(SUITE), "-o", str(tmp_path), "--resume", "--no-progress"]) == 2
    _one_error(capsys, "cannot resume", "experiment.json")


def test_evaluate_refuses_a_folder_that_is_not_empty(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "report.md").write_text("# Comparison\n")
    argv = ["evaluate", "--pieces", "1", "--episodes", "1", "-o", str(tmp_path)]
    assert main(argv) == 2
    _one_error(capsys, "not empty", "--force")
    assert (tmp_path / "report.md").read_text() == "# Comparison\n"


@pytest.mark.parametrize(
    "argv",
    [
        ["plan", "x.json", "--planner", "pyperplan", "--timeout", "nan"],
        ["plan", "x.json", "--planner", "pyperplan", "--timeout", "inf"],
        ["plan", "x.json", "--planner", "pyperplan", "--timeout", "1e300"],
        ["plan", "x.json", "--planner", "pyperplan", "--timeout", "-1"],
        ["plan", "x.json", "--planner", "pyperplan", "--timeout", "0"],
        ["plan", "x.json", "--planner", "pyperplan", "--memory", "-5"],
        ["run", "--pieces", "2", "--max-replans", "-1"],
        ["run", "--pieces", "2", "--noise", "inf"],
        ["run", "--pieces", "2", "--seed", "-1"],
        ["generate", "--pieces", "2", "--seed", "99999999999999999999999", "-o", "x.json"],
        ["evaluate", "--pieces", "1", "--wrong-answer-rate", "0.1,nan", "-o", "out"],
        ["evaluate", "--pieces", "1", "--episodes", "0", "-o", "out"],
        ["compare", str(SUITE), "--timeout", "nan", "-o", "out"],
        ["compare", str(SUITE), "--memory", "-5", "-o", "out"],
        ["compare", str(SUITE), "--jobs", "-1", "-o", "out"],
        ["view", "--port", "0"],
    ],
    ids=lambda a: " ".join(a[:1] + a[-2:]),
)
def test_bad_options_are_one_line_and_exit_2(
    argv: list[str], capsys: pytest.CaptureFixture[str], tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    _one_error(capsys, "error")
    assert not any(tmp_path.iterdir())
