"""The dependency rules of docs/architecture.md hold: the import-linter contracts in
pyproject.toml are all kept, and each of them can fail; no import circle anywhere in
tamp; no module or function in tamp over the size the style allows."""

from __future__ import annotations

import ast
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


# ----------------------------------------------------------------------------- unit sizes

MAX_MODULE_LINES = 600
MAX_FUNCTION_LINES = 80
# What is still over the limits, each with its owner and its size when listed: an entry may
# not grow, and goes (this list only shrinks) once its unit is split; nothing else may be
# over. Keep it in step with the code: a unit split is a line deleted here.
OVERSIZED: dict[str, tuple[str, int]] = {}


def unit_sizes(root: Path, package: str = "tamp") -> dict[str, int]:
    """Lines of every module (``path``) and of every function and method (``path:name``)
    over the limits in ``root/package``, from its ``def`` to its last line."""
    out: dict[str, int] = {}
    for path in sorted((root / package).rglob("*.py")):
        text = path.read_text()
        name = path.relative_to(root).as_posix()
        if len(text.splitlines()) > MAX_MODULE_LINES:
            out[name] = len(text.splitlines())
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                length = (node.end_lineno or node.lineno) - node.lineno + 1
                if length > MAX_FUNCTION_LINES:
                    out[f"{name}:{node.name}"] = max(length, out.get(f"{name}:{node.name}", 0))
    return out


def test_no_module_or_function_is_over_the_limits_but_the_listed_ones() -> None:
    sizes = unit_sizes(REPO)
    unlisted = {unit: n for unit, n in sizes.items() if unit not in OVERSIZED}
    assert unlisted == {}, (
        f"over {MAX_MODULE_LINES} lines a module, {MAX_FUNCTION_LINES} a function"
    )
    grown = {u: (n, OVERSIZED[u][1]) for u, n in sizes.items() if n > OVERSIZED.get(u, ("", n))[1]}
    assert grown == {}, "listed units may not grow: (now, listed)"


def test_the_list_of_oversized_units_only_shrinks() -> None:
    # A unit split or within the limits leaves the list: its line goes.
    sizes = unit_sizes(REPO)
    stale = sorted(u for u in OVERSIZED if u not in sizes)
    assert stale == [], "within the limits now: delete these entries from OVERSIZED"


def test_an_oversized_unit_is_found(tmp_path: Path) -> None:
    pkg = tmp_path / "tamp"
    pkg.mkdir()
    body = "".join(f"    x{i} = {i}\n" for i in range(MAX_FUNCTION_LINES))
    (pkg / "big.py").write_text("def long():\n" + body + "\n" * MAX_MODULE_LINES)
    (pkg / "small.py").write_text("def short():\n    return 1\n")
    assert unit_sizes(tmp_path) == {
        "tamp/big.py": 1 + MAX_FUNCTION_LINES + MAX_MODULE_LINES,
        "tamp/big.py:long": MAX_FUNCTION_LINES + 1,
    }
