"""The dependency rules of docs/architecture.md hold: the import-linter contracts in
pyproject.toml are all kept, and each of them can fail."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest
from importlinter.cli import EXIT_STATUS_SUCCESS, lint_imports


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
