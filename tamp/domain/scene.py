"""Scene facts the planning half shares with the Drake scene: the table and its reach.

The one definition of the table top's height and extent; ``tamp.sim.models`` builds the
table from these numbers and ``tamp.domain.generate`` places pieces on it.
"""

from __future__ import annotations

TABLE_X = (0.44, 1.63)
"""World x range (m) of the table top."""
TABLE_Y = (-0.49, 0.80)
"""World y range (m) of the table top."""
TABLE_TOP_Z = 0.72
"""Height (m) of the table top in the world frame; pieces rest on it."""

TABLE_REGION = ((0.55, 0.90), (-0.30, 0.55))
"""The part of the table in front of the camera that the picker reaches with a straight-down
grasp (an IK grid over the Drake model, drake_models/README.md): x, y ranges (m)."""
MIN_SEPARATION = 0.08
"""Least centre distance (m) of two pieces: they are 0.05 across, the gripper needs room."""
