"""A smaller Meshcat animation: the replay's keyframes without the ones that change nothing.

Drake's MeshcatVisualizer records every body at every frame (30 per simulated second), so
a ten-piece episode's animation holds 31 bodies x 2 tracks x 6,000 frames, 18 MB of
MessagePack and 25 MB of base64 in the page, although most bodies stand still most of the
time (the table, the bases, the pieces waiting their turn, one arm while the other works).
``compact_page`` keeps, of every run of keys that stay within ``tolerance`` of the run's
first, only the run's first and last key: three.js interpolates between them to the same
pose, so the animation plays as recorded (to within ``tolerance``: metres for positions,
unit-quaternion components for rotations), and stores the numbers as 32-bit floats (sub-
micrometre at the scene's size). A ten-piece page falls from 27 MB to about 8 MB and opens
three times faster. Pure Python and MessagePack: no Drake needed.
"""

from __future__ import annotations

import base64
import re
from typing import Any

import msgpack

TOLERANCE = 1e-6
"""Largest change a dropped key may hide (m for positions; quaternion components)."""
_COMMAND = re.compile(r"(data:application/octet-binary;base64,)([A-Za-z0-9+/=]+)")
_MARK = b"set_animation"


def thin_keys(keys: list[dict[str, Any]], tolerance: float = TOLERANCE) -> list[dict[str, Any]]:
    """``keys`` ({"time", "value"} in time order) without the inner keys of every run that
    stays within ``tolerance`` (max-norm) of the run's first key."""
    if len(keys) <= 2:
        return list(keys)
    kept = [keys[0]]
    for i in range(1, len(keys)):
        ref = kept[-1]["value"]
        if max(abs(a - b) for a, b in zip(keys[i]["value"], ref, strict=True)) > tolerance:
            if keys[i - 1] is not kept[-1]:
                kept.append(keys[i - 1])  # the end of the hold
            kept.append(keys[i])
    if kept[-1] is not keys[-1]:
        kept.append(keys[-1])
    return kept


def compact_animation(command: dict[str, Any], tolerance: float = TOLERANCE) -> dict[str, Any]:
    """A ``set_animation`` command with every track thinned (``thin_keys``)."""
    animations = []
    for animation in command["animations"]:
        clip = dict(animation["clip"])
        clip["tracks"] = [
            {**track, "keys": thin_keys(track["keys"], tolerance)} for track in clip["tracks"]
        ]
        animations.append({**animation, "clip": clip})
    return {**command, "animations": animations}


def compact_page(html: str, tolerance: float = TOLERANCE) -> str:
    """The Meshcat page ``html`` with its animation compacted (other commands untouched)."""

    def one(match: re.Match[str]) -> str:
        raw = base64.b64decode(match.group(2))
        if _MARK not in raw[:32]:  # the command's type comes first
            return match.group(0)
        command = msgpack.unpackb(raw, strict_map_key=False)
        if command.get("type") != "set_animation":
            return match.group(0)
        packed = msgpack.packb(compact_animation(command, tolerance), use_single_float=True)
        return match.group(1) + base64.b64encode(packed).decode()

    return _COMMAND.sub(one, html)
