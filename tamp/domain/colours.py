"""The four piece colours: names and RGB (plain data, read by shapes, the CLI and the scene)."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

COLOUR_RGB: Mapping[str, tuple[float, float, float]] = MappingProxyType(
    {
        "yellow": (0.95, 0.80, 0.10),
        "blue": (0.10, 0.25, 0.85),
        "red": (0.85, 0.10, 0.10),
        "green": (0.10, 0.65, 0.20),
    }
)
"""RGB in 0..1 of each piece colour, keyed by colour name."""
COLOURS: tuple[str, ...] = tuple(COLOUR_RGB)
"""The four colour names, in the fixed order of docs/domain.md section 1."""
