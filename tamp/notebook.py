"""What the notebooks in ``notebooks/`` share: the test-mode switch and the project root.

The notebooks run in full when a person opens them and in a short *test mode* when the
test suite executes them (``TAMP_NOTEBOOK_TEST=1``): fewer seeds, smaller suites,
shorter simulations, the same code path. This is the manipulation course's
``running_as_notebook`` idiom, keyed on an environment variable so that the tests set
it for the kernel they start.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TypeVar

from tamp.errors import TampError

TEST_MODE_VARIABLE = "TAMP_NOTEBOOK_TEST"

_TRUE = frozenset({"1", "true", "yes", "on"})
_FALSE = frozenset({"", "0", "false", "no", "off"})

T = TypeVar("T")


def running_in_test_mode() -> bool:
    """True when ``TAMP_NOTEBOOK_TEST`` asks for the short run (1/true/yes/on)."""
    raw = os.environ.get(TEST_MODE_VARIABLE, "")
    value = raw.strip().lower()
    if value in _TRUE:
        return True
    if value in _FALSE:
        return False
    raise TampError(
        f"environment variable {TEST_MODE_VARIABLE}: expected 1 or 0 (true/false), got {raw!r}"
    )


def full_or_test(full: T, test: T) -> T:
    """``full`` in a normal run, ``test`` in test mode: ``seeds = full_or_test(20, 2)``."""
    return test if running_in_test_mode() else full


def project_root(start: str | Path | None = None) -> Path:
    """The checkout holding ``pyproject.toml``, ``tamp/`` and ``bench/``, found upwards.

    Notebooks run with their own folder as the working directory, so this finds the
    committed suites and benchmark results from there (or from ``start``).
    """
    here = Path.cwd() if start is None else Path(start)
    here = here.resolve()
    for folder in (here, *here.parents):
        if all((folder / part).exists() for part in ("pyproject.toml", "tamp", "bench")):
            return folder
    raise TampError(f"no tamp checkout (pyproject.toml, tamp/, bench/) at or above {here}")
