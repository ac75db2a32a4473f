"""Write the hostile scenario corpus: scenario YAML a careless user or an attacker might hand
to the Drake-side commands (render, perceive, motion, view), each with its verdict.

    python tests/data/hostile/make_scenarios.py   # rewrites scenarios/, scenarios.json

``scenarios.json`` maps each file to ``reject`` (one error line, exit 2, before Drake builds
anything) or ``accept`` (the command does its work). The classes: camera, time-step, piece
and Meshcat fields out of range or of the wrong type, integers past 64 bits, YAML that is
not YAML, alias bombs, unsafe tags, deep nesting, text that is not UTF-8. FIFOs, devices,
directories and files past the size bound are made at test time (tests/cli/test_hostile_drake.py).
"""

from __future__ import annotations

import json
from pathlib import Path

HERE = Path(__file__).resolve().parent
PIECE = "{shape: cross, x: 0.70, y: -0.20, yaw_deg: 10.0}"
VALID = f"time_step: 0.004\npieces:\n  - {PIECE}\ncamera: {{width: 64, height: 48}}\n"


def _camera(field: str, value: str) -> str:
    return f"pieces: [{PIECE}]\ncamera: {{width: 64, height: 48, {field}: {value}}}\n"


def _piece(fields: str) -> str:
    return f"camera: {{width: 64, height: 48}}\npieces:\n  - {{{fields}}}\n"


def _top(text: str) -> str:
    return f"camera: {{width: 64, height: 48}}\n{text}\n"


def _bomb(levels: int, fan: int) -> str:
    lines = ["a0: &a0 [" + ", ".join(["x"] * fan) + "]"]
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * fan) + "]")
    return "\n".join(lines) + f"\npieces: *a{levels - 1}\n"


BIG = str(2**64)
HUGE = "1" + "0" * 40

CASES: dict[str, tuple[str | bytes, str]] = {
    # accepted: the edges of every range, and plain variations
    "valid": (VALID, "accept"),
    "valid-empty-file": ("", "accept"),
    "valid-comment-only": ("# nothing here\n", "accept"),
    "valid-crlf": (VALID.replace("\n", "\r\n"), "accept"),
    "valid-utf8-bom": ("\ufeff" + VALID, "accept"),
    "valid-camera-smallest": (
        _camera("fov", "0.1").replace("64, height: 48", "16, height: 16"),
        "accept",
    ),
    "valid-time-step-edges": (f"time_step: 0.0001\npieces: [{PIECE}]\n", "accept"),
    "valid-yaw-negative": (_piece("shape: star5, x: 0.8, y: 0.1, yaw_deg: -360"), "accept"),
    "valid-named-piece": (_piece("shape: star5, x: 0.8, y: 0.1, name: d7"), "accept"),
    "valid-no-pieces": (_top("pieces: []"), "accept"),
    "valid-depth-range": (_camera("depth_max", "20.0"), "accept"),
    "valid-anchor": ("pieces: &p []\n", "accept"),
}

_REJECT: dict[str, str | bytes] = {
    # camera
    "camera-1x1": "camera: {width: 1, height: 1}\n",
    "camera-zero-width": "camera: {width: 0, height: 48}\n",
    "camera-negative": "camera: {width: -640, height: 48}\n",
    "camera-30000": "camera: {width: 30000, height: 30000}\n",
    "camera-2049": "camera: {width: 2049, height: 48}\n",
    "camera-64-bit": f"camera: {{width: {BIG}, height: 48}}\n",
    "camera-huge-int": f"camera: {{width: {HUGE}, height: 48}}\n",
    "camera-float-width": "camera: {width: 64.5, height: 48}\n",
    "camera-string-width": "camera: {width: '640', height: 48}\n",
    "camera-bool-width": "camera: {width: true, height: 48}\n",
    "camera-null-width": "camera: {width: null, height: 48}\n",
    "camera-list-width": "camera: {width: [640], height: 48}\n",
    "camera-fov-zero": _camera("fov", "0"),
    "camera-fov-pi": _camera("fov", "3.1416"),
    "camera-fov-negative": _camera("fov", "-1.0"),
    "camera-fov-inf": _camera("fov", ".inf"),
    "camera-fov-nan": _camera("fov", ".nan"),
    "camera-fov-max-float": _camera("fov", "1.7976931348623157e308"),
    "camera-fov-text": _camera("fov", "wide"),
    "camera-far-max-float": _camera("depth_max", "1.7976931348623157e308"),
    "camera-far-inf": _camera("depth_max", ".inf"),
    "camera-far-25": _camera("depth_max", "25"),
    "camera-far-below-near": _camera("depth_max", "0.04"),
    "camera-near-zero": _camera("depth_min", "0"),
    "camera-near-negative": _camera("depth_min", "-0.5"),
    "camera-near-equals-far": "camera: {width: 64, height: 48, depth_min: 1.0, depth_max: 1.0}\n",
    "camera-near-64-bit": _camera("depth_min", BIG),
    "camera-enabled-text": _camera("enabled", "maybe"),
    "camera-unknown-key": _camera("colour", "true"),
    "camera-not-mapping": "camera: [640, 480]\n",
    "camera-scalar": "camera: kinect\n",
    # time step
    "time-step-zero": "time_step: 0\n",
    "time-step-negative": "time_step: -0.004\n",
    "time-step-tiny": "time_step: 1e-9\n",
    "time-step-one-second": "time_step: 1.0\n",
    "time-step-max-float": "time_step: 1.7976931348623157e308\n",
    "time-step-inf": "time_step: .inf\n",
    "time-step-nan": "time_step: .nan\n",
    "time-step-text": "time_step: fast\n",
    "time-step-list": "time_step: [0.004]\n",
    "time-step-mapping": "time_step: {value: 0.004}\n",
    "time-step-bool": "time_step: true\n",
    "time-step-64-bit": f"time_step: {BIG}\n",
    "time-step-huge-int": f"time_step: {HUGE}\n",
    "time-step-4300-digits": "time_step: " + "9" * 5000 + "\n",
    # pieces
    "piece-unknown-shape": _piece("shape: cube, x: 0.8, y: 0.1"),
    "piece-shape-int": _piece("shape: 7, x: 0.8, y: 0.1"),
    "piece-shape-null": _piece("shape: null, x: 0.8, y: 0.1"),
    "piece-shape-control": _piece('shape: "cro\\u0007ss", x: 0.8, y: 0.1'),
    "piece-shape-long": _piece("shape: " + "s" * 5000 + ", x: 0.8, y: 0.1"),
    "piece-named-other-shape": _piece("shape: cross, x: 0.8, y: 0.1, name: star5"),
    "piece-name-spaces": _piece("shape: cross, x: 0.8, y: 0.1, name: 'a b'"),
    "piece-name-long": _piece("shape: cross, x: 0.8, y: 0.1, name: " + "d" * 100),
    "piece-name-digit": _piece("shape: cross, x: 0.8, y: 0.1, name: 7up"),
    "piece-name-slash": _piece("shape: cross, x: 0.8, y: 0.1, name: '../x'"),
    "piece-name-int": _piece("shape: cross, x: 0.8, y: 0.1, name: 3"),
    "piece-names-twice": "pieces:\n  - {shape: cross, x: 0.7, y: -0.2, name: d1}\n"
    "  - {shape: star5, x: 0.85, y: 0.2, name: d1}\n",
    "piece-name-clash-label": "pieces:\n  - {shape: cross, x: 0.7, y: -0.2}\n"
    "  - {shape: star5, x: 0.85, y: 0.2, name: cross}\n",
    "piece-shape-twice": "pieces:\n  - {shape: cross, x: 0.7, y: -0.2}\n"
    "  - {shape: cross, x: 0.85, y: 0.2}\n",
    "piece-overlap": "pieces:\n  - {shape: cross, x: 1.0, y: 0}\n  - {shape: star5, x: 1.03, y: 0}\n",
    "piece-off-table-x": _piece("shape: cross, x: 1.62, y: 0.1"),
    "piece-off-table-y": _piece("shape: cross, x: 0.8, y: -0.6"),
    "piece-x-max-float": _piece("shape: cross, x: 1.7976931348623157e308, y: 0.1"),
    "piece-x-inf": _piece("shape: cross, x: .inf, y: 0.1"),
    "piece-y-nan": _piece("shape: cross, x: 0.8, y: .nan"),
    "piece-x-64-bit": _piece(f"shape: cross, x: {BIG}, y: 0.1"),
    "piece-x-huge-int": _piece(f"shape: cross, x: {HUGE}, y: 0.1"),
    "piece-x-text": _piece("shape: cross, x: left, y: 0.1"),
    "piece-x-missing": _piece("shape: cross, y: 0.1"),
    "piece-shape-missing": _piece("x: 0.8, y: 0.1"),
    "piece-yaw-huge": _piece("shape: cross, x: 0.8, y: 0.1, yaw_deg: 1e9"),
    "piece-yaw-inf": _piece("shape: cross, x: 0.8, y: 0.1, yaw_deg: .inf"),
    "piece-yaw-text": _piece("shape: cross, x: 0.8, y: 0.1, yaw_deg: north"),
    "piece-unknown-key": _piece("shape: cross, x: 0.8, y: 0.1, z: 0.72"),
    "pieces-not-list": "pieces: {shape: cross, x: 0.8, y: 0.1}\n",
    "pieces-scalar": "pieces: 10\n",
    "piece-not-mapping": "pieces: [cross]\n",
    "piece-null": "pieces: [null]\n",
    "pieces-eleven": "pieces:\n"
    + "".join(
        f"  - {{shape: cross, x: {0.5 + 0.1 * (i % 10):.2f}, y: {-0.4 + 0.1 * i:.2f}}}\n"
        for i in range(11)
    ),
    # Meshcat
    "meshcat-port-zero": "meshcat: {port: 0}\n",
    "meshcat-port-one": "meshcat: {port: 1}\n",
    "meshcat-port-80": "meshcat: {port: 80}\n",
    "meshcat-port-1023": "meshcat: {port: 1023}\n",
    "meshcat-port-65536": "meshcat: {port: 65536}\n",
    "meshcat-port-negative": "meshcat: {port: -7000}\n",
    "meshcat-port-text": "meshcat: {port: '7000'}\n",
    "meshcat-port-64-bit": f"meshcat: {{port: {BIG}}}\n",
    "meshcat-host-empty": "meshcat: {host: ''}\n",
    "meshcat-host-space": "meshcat: {host: 'local host'}\n",
    "meshcat-host-newline": 'meshcat: {host: "localhost\\nEvil: 1"}\n',
    "meshcat-host-long": "meshcat: {host: " + "h" * 300 + "}\n",
    "meshcat-host-null": "meshcat: {host: null}\n",
    "meshcat-host-int": "meshcat: {host: 7}\n",
    "meshcat-unknown-key": "meshcat: {password: x}\n",
    "visualise-text": "visualise: sometimes\n",
    # the top level
    "top-list": "- time_step: 0.004\n",
    "top-scalar": "just words\n",
    "top-int": "42\n",
    "top-unknown-key": "colour: red\n",
    "top-instance-and-pieces": f"instance: x.json\npieces: [{PIECE}]\n",
    "top-instance-missing": "instance: does-not-exist.json\n",
    "top-instance-dev-zero": "instance: /dev/zero\n",
    "top-instance-directory": "instance: /\n",
    "top-instance-int": "instance: 5\n",
    "top-instance-is-yaml": "instance: ../scenarios/valid.yaml\n",
    "top-keys-twice": "time_step: 0.004\ntime_step: 0.002\n",
    # YAML that is not YAML, or is hostile
    "yaml-unclosed": "pieces: [{shape: cross\n",
    "yaml-tab-indent": "camera:\n\twidth: 64\n",
    "yaml-bad-indent": "camera:\n  width: 64\n height: 48\n",
    "yaml-python-tag": "time_step: !!python/object/apply:os.system ['echo hacked']\n",
    "yaml-python-name": "time_step: !!python/name:os.system\n",
    "yaml-binary-tag": "time_step: !!binary AAAA\n",
    "yaml-set-tag": "pieces: !!set {a, b}\n",
    "yaml-unknown-tag": "time_step: !custom 0.004\n",
    "yaml-alias-bomb": _bomb(9, 9),
    "yaml-alias-bomb-wide": _bomb(5, 60),
    "yaml-recursive-alias": "pieces: &p [*p]\n",
    "yaml-undefined-alias": "pieces: *nothing\n",
    "yaml-deep-flow": "pieces: " + "[" * 200 + "]" * 200 + "\n",
    "yaml-deep-block": "pieces:\n" + "- " * 3000 + "x\n",
    "yaml-two-documents": "time_step: 0.004\n---\ntime_step: 0.002\n",
    "yaml-merge-key": "base: &b {width: 64}\ncamera: {<<: *b, height: 48}\n",
    "yaml-unhashable-key": "? [a, b]\n: 1\n",
    "yaml-nul-char": "time_step: 0.004\x00\n",
    "yaml-control-chars": "time_step: \x07\x08\n",
    # text that is not UTF-8
    "text-utf16-le": VALID.encode("utf-16-le"),
    "text-utf16-bom": VALID.encode("utf-16"),
    "text-latin1": "camera: {width: 64, height: 48}\n# caf\xe9\n".encode("latin-1"),
    "text-binary": bytes(range(256)) * 4,
    "text-lone-surrogate-escape": 'visualise: "\\ud800"\n',
    "text-png": b"\x89PNG\r\n\x1a\n" + b"\x00" * 64,
}
CASES.update({name: (text, "reject") for name, text in _REJECT.items()})


def main() -> None:
    out = HERE / "scenarios"
    out.mkdir(exist_ok=True)
    for old in out.glob("*.yaml"):
        old.unlink()
    expected = {}
    for i, (name, (text, verdict)) in enumerate(CASES.items()):
        path = out / f"{i:03d}-{name}.yaml"
        path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
        expected[f"scenarios/{path.name}"] = verdict
    (HERE / "scenarios.json").write_text(json.dumps(expected, indent=1, sort_keys=True) + "\n")
    print(f"{len(expected)} scenarios")


if __name__ == "__main__":
    main()
