"""Every option of every benchmark script explains itself in ``--help`` (the tamp CLI's
options are checked through its parser in tests/cli). The scripts build their parsers
inside ``main``, so this reads their source: each ``add_argument`` call names a help."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest


def options_without_help(source: str) -> list[str]:
    """The first argument of each ``add_argument(...)`` call that has no ``help=``."""
    missing = []
    for node in ast.walk(ast.parse(source)):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr == "add_argument"
            and not any(k.arg == "help" for k in node.keywords)
        ):
            first = node.args[0] if node.args else None
            missing.append(first.value if isinstance(first, ast.Constant) else ast.unparse(node))
    return missing


ROOT = Path(__file__).resolve().parents[2]
# the scripts, and the options they share (tamp.cli.bench_options)
SCRIPTS = [*sorted((ROOT / "bench").glob("*.py")), ROOT / "tamp" / "cli" / "bench_options.py"]


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_every_option_has_a_help(script: Path) -> None:
    assert options_without_help(script.read_text()) == []


def test_an_option_without_help_is_found() -> None:
    source = (
        "import argparse\np = argparse.ArgumentParser()\n"
        'p.add_argument("--seed", type=int)\np.add_argument("--out", help="where")\n'
    )
    assert options_without_help(source) == ["--seed"]
