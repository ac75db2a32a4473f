"""The notebooks in notebooks/: clean in git, lint-free, and each runs top to bottom.

Each notebook is executed in test mode (``TAMP_NOTEBOOK_TEST=1``: fewer seeds, smaller
suites) by nbclient on a kernel of this interpreter, and any cell error fails the test.
The full runs rendered to docs/notebooks/ (``make notebooks-html``) must be there, small,
and rendered from the notebooks as committed.
"""

from __future__ import annotations

import html
import json
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

from tamp.errors import TampError
from tamp.notebook import TEST_MODE_VARIABLE, full_or_test, project_root, running_in_test_mode

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("*.ipynb"))
HTML_DIR = ROOT / "docs" / "notebooks"
HTML_LIMIT_BYTES = 5 * 1024 * 1024
KERNEL = "tamp-notebook-test"
# Per notebook, in test mode; a whole run here takes well under a minute.
RUN_LIMIT_S = 240


def _ids(paths: list[Path]) -> list[str]:
    return [p.stem for p in paths]


def test_the_notebooks_are_there_and_numbered() -> None:
    names = [p.name for p in NOTEBOOKS]
    assert len(names) >= 3, names
    for name in names:
        assert re.fullmatch(r"\d\d-[a-z0-9-]+\.ipynb", name), f"{name}: expected NN-name.ipynb"
    numbers = [name[:2] for name in names]
    assert len(set(numbers)) == len(numbers), f"two notebooks share a number: {names}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids(NOTEBOOKS))
def test_notebook_is_committed_clean(path: Path) -> None:
    nb = nbformat.read(path, as_version=nbformat.NO_CONVERT)
    nbformat.validate(nb)
    first = nb.cells[0]
    assert first.cell_type == "markdown" and first.source.startswith("# "), (
        f"{path.name}: the first cell must be a markdown title ('# ...')"
    )
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        assert not cell.outputs, f"{path.name} cell {i}: clear the outputs before committing"
        assert cell.execution_count is None, f"{path.name} cell {i}: clear the execution count"
    assert "widgets" not in nb.metadata, f"{path.name}: saved widget state; clear it"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids(NOTEBOOKS))
def test_rendered_full_run_is_committed_and_current(path: Path) -> None:
    page = HTML_DIR / f"{path.stem}.html"
    assert page.is_file(), f"{page} is missing: run `make notebooks-html`"
    assert page.stat().st_size < HTML_LIMIT_BYTES, f"{page.name} is over 5 MB"
    text = html.unescape(re.sub(r"<[^>]+>", "", page.read_text()))
    assert "test mode: False" in text, f"{page.name} is not a full run"
    nb = nbformat.read(path, as_version=4)
    stale = [i for i, c in enumerate(nb.cells) if c.cell_type == "code" and c.source not in text]
    assert not stale, (
        f"{page.name} was rendered from an older {path.name} (code cells {stale} differ): "
        "run `make notebooks-html`"
    )


def test_notebook_code_passes_ruff() -> None:
    lint = subprocess.run(
        [sys.executable, "-m", "nbqa", "ruff", str(NOTEBOOK_DIR)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert lint.returncode == 0, lint.stdout + lint.stderr
    fmt = subprocess.run(
        [sys.executable, "-m", "ruff", "format", "--check", str(NOTEBOOK_DIR)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert fmt.returncode == 0, f"run `ruff format notebooks`:\n{fmt.stdout}{fmt.stderr}"


@pytest.fixture
def kernel_of_this_python(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> str:
    """A kernelspec that starts this interpreter, so the notebooks import this tamp.

    The stock ``python3`` spec may point at another Python; this one cannot.
    """
    spec = tmp_path / "jupyter" / "kernels" / KERNEL
    spec.mkdir(parents=True)
    argv = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
    (spec / "kernel.json").write_text(
        json.dumps({"argv": argv, "display_name": "tamp (test)", "language": "python"})
    )
    monkeypatch.setenv("JUPYTER_PATH", str(tmp_path / "jupyter"))
    monkeypatch.setenv(TEST_MODE_VARIABLE, "1")
    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    return KERNEL


@pytest.mark.timeout(RUN_LIMIT_S)
@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids(NOTEBOOKS))
def test_notebook_runs_in_test_mode(
    path: Path, kernel_of_this_python: str, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    from tamp.sim.models import offline_environment  # loads pydrake: only where it runs

    # Offline as every Drake test (tamp.sim.models.offline_environment); a notebook serves
    # Meshcat on localhost and needs nothing else.
    for key, value in offline_environment(tmp_path / "drake-cache", allow="meshcat").items():
        monkeypatch.setenv(key, value)
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(
        nb,
        kernel_name=kernel_of_this_python,
        timeout=RUN_LIMIT_S,
        resources={"metadata": {"path": str(NOTEBOOK_DIR)}},
    )
    client.execute()  # raises CellExecutionError, naming the cell, on any error
    errors = [
        out
        for cell in nb.cells
        if cell.cell_type == "code"
        for out in cell.outputs
        if out.output_type == "error"
    ]
    assert not errors


def test_test_mode_reads_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    for value, expected in (("1", True), ("true", True), ("0", False), ("", False)):
        monkeypatch.setenv(TEST_MODE_VARIABLE, value)
        assert running_in_test_mode() is expected
        assert full_or_test("full", "test") == ("test" if expected else "full")
    monkeypatch.delenv(TEST_MODE_VARIABLE)
    assert not running_in_test_mode()
    monkeypatch.setenv(TEST_MODE_VARIABLE, "maybe")
    with pytest.raises(TampError, match=r"TAMP_NOTEBOOK_TEST.*'maybe'"):
        running_in_test_mode()


def test_project_root_is_found_from_the_notebooks(tmp_path: Path) -> None:
    assert project_root(NOTEBOOK_DIR) == ROOT
    with pytest.raises(TampError, match="no tamp checkout"):
        project_root(tmp_path)
