"""The example problems shipped in ``domains/shape_sorter/`` and the code that writes them.

Tests, benchmarks and notebooks share these: ``reference_*`` are the spec's
reference instances (belief-domain.md section 4), ``EXAMPLES`` the five generated
problems of 1, 2, 4, 7 and 10 pieces. ``python -m tamp.examples write DIR`` (or
``make domains``) regenerates the files; a test fails when they drift.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType

from tamp.export import pddl_texts
from tamp.generate import generate
from tamp.instance import Instance, dumps, from_dict
from tamp.params import Params

# name -> (pieces, seed) of the generated examples.
EXAMPLES: Mapping[str, tuple[int, int]] = MappingProxyType(
    {"p01": (1, 1), "p02": (2, 3), "p04": (4, 17), "p07": (7, 7), "p10": (10, 1)}
)


def example(name: str) -> Instance:
    pieces, seed = EXAMPLES[name]
    return generate(pieces, seed, name=f"shape-sorter-{name}")


def reference_feedback_forced() -> Instance:
    """One green blob below b_min: feedback is forced; optimal cost 33.6754."""
    return from_dict(
        {
            "name": "ref-feedback-forced",
            "blobs": [{"id": "d1", "colour": "green"}],
            "shapes": [{"id": "triangle", "colour": "green"}],
            "similarity": [[0.45]],
        }
    )


def reference_thesis_pair(params: Params | None = None) -> Instance:
    """The thesis' two blue blobs (4.16) with p = 1: optimal cost 49.2096."""
    inst = from_dict(
        {
            "name": "ref-thesis-pair",
            "blobs": [{"id": "d1", "colour": "blue"}, {"id": "d2", "colour": "blue"}],
            "shapes": [
                {"id": "pentagon", "colour": "blue"},
                {"id": "trapezium", "colour": "blue"},
            ],
            "similarity": [[0.95, 0.65], [0.87, 0.80]],
            "params": {"p": 1},
        }
    )
    return inst if params is None else inst.replace(params=params)


def files(name: str) -> dict[str, str]:
    """The committed files of one example: JSON, classical problem, HTN domain and problem.

    The classical domain is the same for every instance (``domain.pddl``); the HTN
    domain is instance-specific (its methods are unrolled per level and per piece, so
    that it is not recursive), hence one ``NAME-domain.hddl`` per problem.
    """
    inst = example(name)
    texts = pddl_texts(inst)
    return {
        "domain.pddl": texts["domain.pddl"],
        f"{name}.json": dumps(inst),
        f"{name}.pddl": texts["problem.pddl"],
        f"{name}-domain.hddl": texts["domain.hddl"],
        f"{name}.hddl": texts["problem.hddl"],
    }


def all_files() -> dict[str, str]:
    out: dict[str, str] = {}
    for name in EXAMPLES:
        for fname, text in files(name).items():
            if fname in out and out[fname] != text:
                raise AssertionError(f"{fname} differs between examples")
            out[fname] = text
    return out


def write(out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for fname, text in all_files().items():
        path = out_dir / fname
        path.write_text(text)
        paths.append(path)
    return paths


def main(argv: list[str]) -> int:
    if len(argv) != 2 or argv[0] != "write":
        print("usage: python -m tamp.examples write DIR", file=sys.stderr)
        return 2
    for path in write(Path(argv[1])):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
