"""How precisely the domain's numbers are written down."""

from __future__ import annotations

DECIMALS = 6
"""Decimal places of the numbers an instance or an outcome carries (positions, rotations,
similarities): the generator and the worlds round to it, so a written instance reads back
the same and seeded runs compare exactly."""
