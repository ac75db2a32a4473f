"""The example problems shipped in ``domains/shape_sorter/``.

Tests, benchmarks and notebooks share these: ``reference_*`` are the reference
instances of docs/domain.md, ``EXAMPLES`` the five generated problems of 1, 2, 4, 7 and
10 pieces. ``tamp export --examples -o DIR`` (or ``make domains``) writes their files
(``tamp.encodings.export``); a test fails when they drift.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from tamp.domain.generate import generate
from tamp.domain.instance import Instance, from_dict
from tamp.domain.params import Params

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
