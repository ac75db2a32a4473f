"""Write an instance's encodings as PDDL (classical) and HDDL (HTN) files.

The default flavour, ``constant``, is the one outside tools accept: every action has a
constant integer cost (one copy per cost level, split.py), and the only function is
``(total-cost) - number``, so the files are plain STRIPS with ``:action-costs`` and
``:equality``. Fast Downward takes that and so does the strict PyPI ``pddl`` parser,
which counts any other function (``observe_cost ?k``) as a numeric fluent. The domain
then names the instance's level and step objects as constants, so it is written per
instance. ``integer`` keeps the static cost functions (Fast Downward reads them, strict
parsers do not); ``real`` writes the real costs to 10 significant digits, exactly as
UP's writer prints them.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Literal

from unified_planning.io import PDDLWriter

from tamp.domain.examples import EXAMPLES, example
from tamp.domain.instance import Instance, dumps
from tamp.encodings.classical import encode_classical
from tamp.encodings.costs import PDDL_DIGITS
from tamp.encodings.htn import encode_htn
from tamp.errors import TampError
from tamp.io import atomic_directory, write_atomic

ExportCosts = Literal["constant", "integer", "real"]
EXPORT_COSTS: tuple[ExportCosts, ...] = ("constant", "integer", "real")
EXPORT_FILES = frozenset({"domain.pddl", "problem.pddl", "domain.hddl", "problem.hddl"})


def export(inst: Instance, out_dir: str | Path, costs: ExportCosts = "constant") -> list[Path]:
    """Write domain.pddl, problem.pddl, domain.hddl and problem.hddl into ``out_dir``.

    Integer costs are scaled by the instance's ``cost_scale`` (costs.py).
    The four are one set: written into a temporary directory that then replaces
    ``out_dir`` whole (``tamp.io.atomic_directory``), so a crash leaves the old four or
    the new four, never a mix; a folder holding other files is refused before any work.
    """
    out = Path(out_dir)
    with atomic_directory(out, EXPORT_FILES) as tmp:
        texts = pddl_texts(inst, costs)
        for name, text in texts.items():
            write_atomic(tmp / name, text)
    return [out / name for name in texts]


def pddl_texts(inst: Instance, costs: ExportCosts = "constant") -> dict[str, str]:
    """The four files' contents by file name."""
    digits = PDDL_DIGITS if costs == "real" else None
    classical = PDDLWriter(encode_classical(inst, costs, digits=digits))
    htn = PDDLWriter(encode_htn(inst, costs, digits=digits))
    return {
        "domain.pddl": _typed_total_cost(_sorted_constants(classical.get_domain())),
        "problem.pddl": classical.get_problem(),
        "domain.hddl": _typed_total_cost(_sorted_constants(htn.get_domain())),
        "problem.hddl": htn.get_problem(),
    }


def _typed_total_cost(domain: str) -> str:
    """Declare ``(total-cost) - number``, as PDDL 3.1 writes it (UP leaves it untyped)."""
    return re.sub(r"^(\s*)\(total-cost\)$", r"\1(total-cost) - number", domain, flags=re.M)


def _sorted_constants(domain: str) -> str:
    """Sort the names on each line of ``(:constants ...)``.

    UP's PDDLWriter collects constants in a set, so their order changes with Python's
    string hashing from one process to the next; sorted, the files are reproducible.
    """
    lines = domain.split("\n")
    inside = False
    for i, line in enumerate(lines):
        if line.strip() == "(:constants":
            inside = True
        elif inside and line.strip() == ")":
            inside = False
        elif inside and " - " in line:
            names, typ = line.strip().rsplit(" - ", 1)
            indent = line[: len(line) - len(line.lstrip())]
            lines[i] = f"{indent}{' '.join(sorted(names.split()))} - {typ}"
    return "\n".join(lines)


def example_files(name: str) -> dict[str, str]:
    """The committed files of one example: JSON, classical and HTN domain and problem.

    Both domains are instance-specific (constant costs name the instance's levels and
    steps; the HTN's methods are unrolled per level and per piece, so that it is not
    recursive), hence one ``NAME-domain.pddl`` and ``NAME-domain.hddl`` per problem.
    """
    inst = example(name)
    texts = pddl_texts(inst)
    return {
        f"{name}-domain.pddl": texts["domain.pddl"],
        f"{name}.json": dumps(inst),
        f"{name}.pddl": texts["problem.pddl"],
        f"{name}-domain.hddl": texts["domain.hddl"],
        f"{name}.hddl": texts["problem.hddl"],
    }


def all_example_files() -> dict[str, str]:
    out: dict[str, str] = {}
    for name in EXAMPLES:
        for fname, text in example_files(name).items():
            if fname in out and out[fname] != text:
                raise TampError(f"{fname} differs between examples")
            out[fname] = text
    return out


def write_examples(out_dir: Path) -> list[Path]:
    """Write every example's files into ``out_dir``, replacing it whole (one set)."""
    names = frozenset(
        f"{name}{suffix}"
        for name in EXAMPLES
        for suffix in ("-domain.pddl", ".json", ".pddl", "-domain.hddl", ".hddl")
    )
    with atomic_directory(out_dir, names) as tmp:
        files = all_example_files()
        for fname, text in files.items():
            write_atomic(tmp / fname, text)
    return [out_dir / fname for fname in files]
