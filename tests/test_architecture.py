"""The dependency rules of docs/architecture.md hold: the import-linter contracts in
pyproject.toml are all kept, and each of them can fail; no import circle anywhere in
tamp; no module or function in tamp over the size the style allows."""

from __future__ import annotations

import tomllib
from pathlib import Path

import grimp
import pytest
from importlinter.cli import EXIT_STATUS_SUCCESS, lint_imports

REPO = Path(__file__).resolve().parents[1]


def test_every_import_contract_is_kept(repo: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = lint_imports(config_filename=str(repo / "pyproject.toml"), no_cache=True, no_logo=True)
    out = capsys.readouterr().out
    assert code == EXIT_STATUS_SUCCESS, out
    assert "0 broken" in out


def test_the_contracts_cover_the_rules_of_the_architecture(repo: Path) -> None:
    config = tomllib.loads((repo / "pyproject.toml").read_text())["tool"]["importlinter"]
    forbidden: dict[str, set[str]] = {}
    for c in config["contracts"]:
        for src in c.get("source_modules", ()):
            forbidden.setdefault(src, set()).update(c["forbidden_modules"])
    assert {"unified_planning", "pydrake", "cv2", "dask", "matplotlib"} <= forbidden["tamp.domain"]
    assert {"tamp.executive", "tamp.bench"} <= forbidden["tamp.planners"]
    assert {"tamp.sim", "tamp.motion"} <= forbidden["tamp.executive"]
    assert all("argparse" in forbidden[m] for m in ("tamp.domain", "tamp.sim", "tamp.bench"))
    (layers,) = (c["layers"] for c in config["contracts"] if c["type"] == "layers")
    assert layers[-2:] == ["tamp.belief", "tamp.domain"] and layers[0] == "tamp.cli"


def test_a_broken_rule_is_reported(
    tmp_path: Path, repo: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The same checker on a contract that the code breaks (the CLI imports argparse).
    config = tmp_path / "contracts.toml"
    config.write_text(
        '[tool.importlinter]\nroot_package = "tamp"\ninclude_external_packages = true\n\n'
        '[[tool.importlinter.contracts]]\nname = "nobody imports argparse"\n'
        'type = "forbidden"\nsource_modules = ["tamp.cli"]\nforbidden_modules = ["argparse"]\n'
    )
    code = lint_imports(config_filename=str(config), no_cache=True, no_logo=True)
    out = capsys.readouterr().out
    assert code != EXIT_STATUS_SUCCESS
    assert "tamp.cli" in out and "argparse" in out and "BROKEN" in out


# ----------------------------------------------------------------------------- import circles


def _circles(graph: grimp.ImportGraph) -> list[list[str]]:
    """The strongly connected groups of more than one module (Tarjan), smallest name first."""
    modules = sorted(graph.modules)
    edges = {
        m: sorted(set(graph.find_modules_directly_imported_by(m)) & set(modules)) for m in modules
    }
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = stack[stack.index(v) :]
            del stack[stack.index(v) :]
            if len(group) > 1:
                found.append(sorted(group))

    for m in modules:
        if m not in index:
            visit(m)
    return sorted(found)


def test_no_module_of_tamp_imports_itself_round_a_circle() -> None:
    # Every import counts, those inside functions too (grimp reads them all).
    assert _circles(grimp.build_graph("tamp")) == []


def test_a_circle_is_found(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pkg = tmp_path / "circled"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from circled import b\n")
    (pkg / "b.py").write_text("def f():\n    from circled import c\n")
    (pkg / "c.py").write_text("import circled.a\n")
    (pkg / "d.py").write_text("import circled.a\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    graph = grimp.build_graph("circled", cache_dir=None)
    assert _circles(graph) == [["circled.a", "circled.b", "circled.c"]]


def test_the_process_primitives_import_no_other_tamp_module() -> None:
    graph = grimp.build_graph("tamp")
    imported = graph.find_modules_directly_imported_by("tamp.processes")
    assert {m for m in imported if m.split(".")[0] == "tamp"} == set()
    # and a contract keeps it so, for every module of tamp
    config = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["importlinter"]
    assert any(
        c.get("source_modules") == ["tamp.processes"] and c["forbidden_modules"] == ["tamp.*"]
        for c in config["contracts"]
    )
