"""Write an instance's encodings as PDDL (classical) and HDDL (HTN) files."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from unified_planning.io import PDDLWriter

from tamp.encodings.classical import encode_classical
from tamp.encodings.htn import encode_htn
from tamp.instance import Instance


def export(
    inst: Instance, out_dir: str | Path, costs: Literal["integer", "real"] = "integer"
) -> list[Path]:
    """Write domain.pddl, problem.pddl, domain.hddl and problem.hddl into ``out_dir``.

    Integer costs (scaled by 10^6) by default: Fast Downward and SymK read only those.
    Files are written to temporary names and renamed, so a failure leaves none half-done.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    texts = pddl_texts(inst, costs)
    paths = []
    for name, text in texts.items():
        tmp = out / f".{name}.tmp"
        tmp.write_text(text)
        paths.append((tmp, out / name))
    for tmp, final in paths:
        tmp.replace(final)
    return [final for _, final in paths]


def pddl_texts(inst: Instance, costs: Literal["integer", "real"] = "integer") -> dict[str, str]:
    """The four files' contents by file name."""
    classical = PDDLWriter(encode_classical(inst, costs))
    htn = PDDLWriter(encode_htn(inst, costs))
    return {
        "domain.pddl": _sorted_constants(classical.get_domain()),
        "problem.pddl": classical.get_problem(),
        "domain.hddl": _sorted_constants(htn.get_domain()),
        "problem.hddl": htn.get_problem(),
    }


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
