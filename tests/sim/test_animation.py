"""The compacted Meshcat animation plays the poses recorded: between the keys it keeps,
linear interpolation gives every dropped key's value to within the tolerance."""

from __future__ import annotations

import base64

import msgpack
import numpy as np

from tamp.sim.animation import TOLERANCE, compact_page, thin_keys


def _signal(seed: int, n: int = 600) -> list[dict[str, object]]:
    """Holds and moves: a body that stands still (with jitter below the tolerance), then
    moves, then stands still again, several times."""
    rng = np.random.default_rng(seed)
    value, keys = np.zeros(3), []
    moving = False
    for t in range(n):
        if rng.random() < 0.02:
            moving = not moving
        if moving:
            value = value + rng.normal(0, 0.01, 3)
        jitter = rng.uniform(-TOLERANCE / 4, TOLERANCE / 4, 3)
        keys.append({"time": t, "value": [float(v) for v in value + jitter]})
    return keys


def _interpolate(kept: list[dict[str, object]], t: float) -> np.ndarray:
    times = np.array([k["time"] for k in kept], dtype=float)
    values = np.array([k["value"] for k in kept], dtype=float)
    return np.array([np.interp(t, times, values[:, j]) for j in range(values.shape[1])])


def test_thinning_keeps_every_pose_within_the_tolerance() -> None:
    for seed in range(5):
        keys = _signal(seed)
        kept = thin_keys(keys)
        assert len(kept) < len(keys) and kept[0] is keys[0] and kept[-1] is keys[-1]
        for k in keys:
            err = np.abs(_interpolate(kept, k["time"]) - np.array(k["value"])).max()
            assert err <= 2 * TOLERANCE, (seed, k["time"], err)
    still = [{"time": t, "value": [1.0, 2.0, 3.0]} for t in range(100)]
    assert thin_keys(still) == [still[0], still[-1]]  # a body standing still: two keys


def test_a_page_keeps_its_other_commands_and_shrinks_its_animation() -> None:
    keys = _signal(7)
    animation = {
        "type": "set_animation",
        "animations": [
            {"path": "/drake/a", "clip": {"fps": 30.0, "name": "default",
             "tracks": [{"name": ".position", "type": "vector3", "keys": keys}]}}
        ],
        "options": {"play": True},
    }  # fmt: skip
    other = {"type": "set_property", "path": "/Background", "property": "x", "value": 0.1}
    blobs = [base64.b64encode(msgpack.packb(c)).decode() for c in (other, animation)]
    page = "".join(
        f'fetch("data:application/octet-binary;base64,{b}").then(r => r)\n' for b in blobs
    )
    out = compact_page(page)
    assert blobs[0] in out and blobs[1] not in out and len(out) < len(page) / 2
    packed = out.split("base64,")[2].split('"')[0]
    command = msgpack.unpackb(base64.b64decode(packed))
    track = command["animations"][0]["clip"]["tracks"][0]
    assert track["keys"] == [
        {"time": k["time"], "value": [float(np.float32(v)) for v in k["value"]]}
        for k in thin_keys(keys)
    ]
    assert compact_page(out) == out  # compacting twice changes nothing more
