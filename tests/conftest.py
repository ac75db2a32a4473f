"""Shared by the whole suite. The folders mirror the package: tests/domain tests
tamp/domain, and so on; tests never import one another (pytest runs with
``--import-mode=importlib``), so what they share is here or in a folder's conftest.py."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo() -> Path:
    """The repository's root folder."""
    return REPO
