"""Write the hostile-input corpus: instance files and suite files a careless user or an
attacker might hand to ``tamp``, each with the verdict the CLI must reach.

    python tests/data/hostile/make_corpus.py    # rewrites instances/, suites/, expected.json

``expected.json`` maps each file to ``reject`` (one error line, exit 2) or ``accept`` (the
command does its work: exit 0, or 1 where a planner finds no plan). FIFOs and devices are
not files to commit: the test makes them at run time. Every file is small; the large
inputs are made of repetition and stay under 300 kB.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent

BASE: dict[str, Any] = {
    "name": "hostile-base",
    "blobs": [{"id": "d1", "colour": "blue"}, {"id": "d2", "colour": "red"}],
    "shapes": [{"id": "trapezoid", "colour": "blue"}, {"id": "star5", "colour": "red"}],
    "similarity": [[1.0, 0.0], [0.0, 0.934842]],
    "params": {
        "delta": 0.005,
        "alpha_deg": 5.0,
        "eps_max": 0.05,
        "sigma_obs": 0.005,
        "nu_obs_deg": 5.0,
        "sigma0": None,
        "b_min": 0.5,
        "zeta": 0.5,
        "rho": 1.0,
        "p": 4.0,
        "feedback_guess": "ml",
    },
    "init": {"table_observations": 0, "rotation_observations": 0, "picker": "neutral"},
    "truth": {
        "blobs": [
            {"id": "d1", "shape": "trapezoid", "position": [0.66, 0.06, 0.72], "rotation_deg": 19},
            {"id": "d2", "shape": "star5", "position": [0.84, 0.05, 0.72], "rotation_deg": 2},
        ]
    },
}


def _with(path: str, value: Any) -> dict[str, Any]:
    """BASE with the field at dotted ``path`` set to ``value`` (``...=DELETE`` removes it)."""
    d = copy.deepcopy(BASE)
    *parents, last = path.split(".")
    node: Any = d
    for key in parents:
        node = node[int(key)] if isinstance(node, list) else node[key]
    if value is DELETE:
        del node[last]
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return d


DELETE = object()


def instance_cases() -> dict[str, tuple[str | bytes, str]]:
    """name -> (file contents, verdict)."""
    out: dict[str, tuple[str | bytes, str]] = {}

    def add(name: str, data: Any, verdict: str = "reject") -> None:
        text = data if isinstance(data, str | bytes) else json.dumps(data)
        out[name] = (text, verdict)

    add("valid", BASE, "accept")
    add("valid-no-truth", _with("truth", DELETE), "accept")
    add("valid-unicode-name", _with("name", "kit \u00e9\u4e2d\U0001f600"), "accept")
    add("valid-observed", _with("init.table_observations", 3), "accept")
    add("valid-many-observations", _with("init.table_observations", 30), "accept")
    add("valid-p-large", _with("params.p", 20.0), "accept")
    add("valid-sigma-small", _with("params.sigma_obs", 1e-6), "accept")
    add("valid-nu-large", _with("params.nu_obs_deg", 10.0), "accept")
    add("nu-needs-5000-shows", _with("params.nu_obs_deg", 180.0))
    add("sigma-needs-780-looks", _with("params.sigma_obs", 0.05))
    add("valid-rho-zero", _with("params.rho", 0.0), "accept")
    add("valid-zeta-one", _with("params.zeta", 1.0), "accept")

    # Parameters the maths cannot take, at both ends.
    for key, values in {
        "p": [1e6, 1e300, 0.5, 1000.0, -1.0, 21.0],
        "sigma_obs": [1e-300, 1e-12, 0.0, -1.0, 1e300, 100.0],
        "nu_obs_deg": [1e300, 1e-300, 0.0, 1e6, 360.5],
        "delta": [1e300, 1e-300, 0.0],
        "alpha_deg": [1e300, 1e-300, 400.0],
        "eps_max": [1e-300, 1.0, 0.0, 1e-20],
        "sigma0": [1e-300, 1e300, 0.0],
        "rho": [1e300, -1.0, 1e9],
        "zeta": [1.5, -0.1],
        "b_min": [2.0],
        "extra_levels": [51, -1, 10**6, 2.5],
    }.items():
        for v in values:
            add(f"param-{key}-{v:g}", _with(f"params.{key}", v))
    # Counts the contract must bound.
    for key in ("table_observations", "rotation_observations"):
        for v in (10**6, 5000, 101, -1, 10**30):
            add(f"init-{key}-{v}", _with(f"init.{key}", v))
    add(
        "init-held-rotations-huge", _with("init", {"holding": "d1", "rotation_observations": 10**6})
    )
    add("init-observations-float", _with("init.table_observations", 3.5))
    add("init-observations-bool", _with("init.table_observations", True))
    add("init-observations-string", _with("init.table_observations", "3"))

    # Numbers and literals that are not JSON numbers, or not sane ones.
    text = json.dumps(BASE)
    add("nan-literal", text.replace('"rho": 1.0', '"rho": NaN'))
    add("infinity-literal", text.replace('"rho": 1.0', '"rho": Infinity'))
    add("neg-infinity-literal", text.replace('"rho": 1.0', '"rho": -Infinity'))
    add(
        "int-5000-digits",
        text.replace('"table_observations": 0', '"table_observations": ' + "9" * 5000),
    )
    add("int-5000-digits-sim", text.replace("0.934842", "1" + "0" * 5000))
    add("float-huge-exponent", text.replace("0.934842", "1e99999"))
    add("float-tiny-exponent", text.replace("0.934842", "1e-99999"))
    add("float-5000-digits", text.replace("0.934842", "0." + "3" * 5000), "accept")
    add("similarity-subnormal", _with("similarity.1.1", 5e-324))
    add("similarity-least", _with("similarity.1.1", 1e-6), "accept")
    add("similarity-negative-zero", text.replace("[1.0, 0.0]", "[1.0, -0.0]"), "accept")

    # Structure: nesting, size, encodings.
    add("nested-100000", "[" * 100000 + "]" * 100000)
    add("nested-1000-in-name", text.replace('"hostile-base"', "[" * 1000 + "]" * 1000))
    add("nested-objects-5000", '{"a":' * 5000 + "1" + "}" * 5000)
    add("nested-unclosed", "[" * 50000)
    add("empty", "")
    add("whitespace", "   \n\t  ")
    add("null", "null")
    add("list-root", "[]")
    add("string-root", '"instance"')
    add("number-root", "42")
    add("truncated", text[: len(text) // 2])
    add("trailing-garbage", text + "}")
    add("two-documents", text + "\n" + text)
    add("comment", "// an instance\n" + text)
    add("single-quotes", text.replace('"', "'"))
    add("bom", "\ufeff" + text)
    add("latin1", text.replace("hostile-base", "caf\u00e9").encode("latin-1"))
    add("utf16", text.encode("utf-16"))
    add("invalid-utf8", text.encode("utf-8").replace(b"hostile", b"host\xff\xfeile"))
    add("lone-surrogate-escape", text.replace("hostile-base", "\\ud800"), "accept")
    add("nul-bytes", text.replace("hostile-base", "host\\u0000ile"), "accept")
    add("raw-nul-byte", text.encode("utf-8").replace(b"hostile", b"host\x00ile"))
    add("binary-zeros", b"\x00" * 4096)
    add("binary-random", bytes((i * 7919 + 13) % 256 for i in range(4096)))
    add("png-header", b"\x89PNG\r\n\x1a\n" + b"\x00" * 100)
    add("yaml-not-json", "name: x\nblobs: []\n")
    add("long-name-200k", _with("name", "x" * 200_000), "accept")
    add("duplicate-keys", text.replace('"name": "hostile-base"', '"name": "a", "name": "b"'))

    # Types and shapes of the fields.
    for path, v in [
        ("name", 5), ("name", ""), ("name", None), ("name", ["a"]),
        ("blobs", {}), ("blobs", []), ("blobs", None), ("blobs", "d1"),
        ("blobs.0", "d1"), ("blobs.0", None), ("blobs.0.id", 1), ("blobs.0.id", "D1"),
        ("blobs.0.id", "picker"), ("blobs.0.id", "d2"), ("blobs.0.id", "x" * 10000),
        ("blobs.0.id", "d1; rm -rf /"), ("blobs.0.id", "d1\n(:goal)"), ("blobs.0.colour", "purple"),
        ("blobs.0.extra", 1), ("shapes.0.id", "circle"), ("shapes.0.colour", "red"),
        ("shapes", [{"id": "trapezoid", "colour": "blue"}]), ("similarity", None),
        ("similarity", [[1.0, 0.0]]), ("similarity", [[1.0], [0.0, 1.0]]),
        ("similarity.0.0", "1"), ("similarity.0.0", None), ("similarity.0.0", True),
        ("similarity.0.0", 1.5), ("similarity.0.0", -0.5), ("similarity.0.1", 0.5),
        ("similarity.0.0", 0.0), ("params", []), ("params", None), ("params.unknown", 1),
        ("params.feedback_guess", "maybe"), ("params.rho", "1"), ("params.rho", None),
        ("init", "neutral"), ("init.picker", "flying"), ("init.catcher", "cavity:circle"),
        ("init.holding", "d9"), ("init.committed", [["d1"]]), ("init.committed", [["d1", "star5"]]),
        ("init.committed", [["d1", "trapezoid"], ["d1", "trapezoid"]]),
        ("init.confirmed", [["d1", "trapezoid"]]), ("init.committed", "d1"),
        ("truth.blobs.0.position", [0, 0]), ("truth.blobs.0.position.0", 1e400),
        ("truth.blobs.0.shape", "star5"), ("truth.blobs", [])
    ]:  # fmt: skip
        add(f"field-{path}-{json.dumps(v)[:24]}", _with(path, v))
    add("eleven-blobs", {
        **BASE,
        "blobs": [{"id": f"d{i}", "colour": "blue"} for i in range(11)],
    })  # fmt: skip
    add("thousand-blobs", {
        **BASE,
        "blobs": [{"id": f"d{i}", "colour": "blue"} for i in range(1000)],
        "shapes": [{"id": "trapezoid", "colour": "blue"}] * 1000,
    })  # fmt: skip
    add("similarity-wide", _with("similarity", [[1.0] * 20000, [0.0, 1.0]]))
    return out


SUITE = """name: hostile
grid:
  pieces: [1]
  seeds: [1]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
"""


def suite_cases() -> dict[str, tuple[str | bytes, str]]:
    out: dict[str, tuple[str | bytes, str]] = {}

    def add(name: str, text: str | bytes, verdict: str = "reject") -> None:
        out[name] = (text, verdict)

    def sub(old: str, new: str) -> str:
        assert old in SUITE
        return SUITE.replace(old, new)

    add("valid", SUITE, "accept")
    add("valid-range", sub("seeds: [1]", "seeds: 1..2"), "accept")
    for v in (".nan", ".inf", "-.inf", "1e300", "-1", "0", "'10'", "true", "null", "[10]",
              "1000000000", "0.0000001"):  # fmt: skip
        add(f"timeout-{v}", sub("timeout: 10", f"timeout: {v}"))
    for v in ("-5", "0", "63", "1.5", ".nan", "'2048'", "99999999999999999999", "true"):
        add(f"memory-{v}", SUITE + f"memory_mb: {v}\n")
    for v in ("0..100000000", "0..1000000000000000000000", "-1..2", "-5", "[-1]", "[1, 1]",
              "[.nan]", "[1.5]", "'1..'", "[]", "null", "5..1", "[99999999999999999999999]",
              "[true]"):  # fmt: skip
        add(f"seeds-{v}", sub("seeds: [1]", f"seeds: {v}"))
    for v in ("0", "11", "1..1000000", "[1, 1]", "[.inf]", "'ten'", "[]", "-1..3"):
        add(f"pieces-{v}", sub("pieces: [1]", f"pieces: {v}"))
    for key, v in (("noise", ".nan"), ("noise", ".inf"), ("noise", "-1"), ("zeta", ".nan"),
                   ("zeta", "2"), ("b_min", ".inf"), ("rho", ".nan"), ("rho", "1e300"),
                   ("rho", "-1"), ("feedback_guess", "maybe"), ("colours", "[purple]"),
                   ("colours", "[[[]]]"), ("unknown", "1")):  # fmt: skip
        add(f"grid-{key}-{v}", sub("  seeds: [1]", f"  seeds: [1]\n  {key}: {v}"))
    grid = "\n".join(f"  {k}: [{', '.join(str(x) for x in range(1, 11))}]"
                     for k in ("pieces",))  # fmt: skip
    add("grid-product-huge", SUITE.replace("  pieces: [1]", grid).replace(
        "seeds: [1]", "seeds: 0..1000000") + "")  # fmt: skip
    add("planners-unknown", sub("[tamp-htn]", "[nope]"))
    add("planners-type", sub("[tamp-htn]", "{a: 1}"))
    add("encodings-unknown", sub("[htn]", "[pddl3]"))
    add("encodings-none", sub("[htn]", "[classical]"))
    add("yaml-python-tag", SUITE + "description: !!python/object/apply:os.system ['true']\n")
    add("yaml-bad-tag", SUITE + "description: !!binary 'AAAA'\n")
    bomb = "a: &a ['x','x','x','x','x','x','x','x','x']\n" + "".join(
        f"{c}: &{c} [*{p},*{p},*{p},*{p},*{p},*{p},*{p},*{p},*{p}]\n"
        for p, c in zip("abcdefgh", "bcdefghi", strict=True)
    )
    add("yaml-billion-laughs", bomb + "grid: {pieces: [1], seeds: [1]}\n")
    add("yaml-deep-nesting", "grid: " + "[" * 50000 + "]" * 50000 + "\n")
    add("yaml-deep-mapping", "grid: " + "{a: " * 5000 + "1" + "}" * 5000 + "\n")
    add("yaml-invalid", "grid: [unclosed\n")
    add("yaml-tabs", "grid:\n\tpieces: [1]\n")
    add("yaml-empty", "")
    add("yaml-list-root", "- 1\n- 2\n")
    add("yaml-scalar-root", "hello\n")
    add("yaml-duplicate-key", SUITE + "timeout: 20\n")
    add("yaml-invalid-utf8", SUITE.encode() + b"description: caf\xe9\n")
    add("yaml-utf16", SUITE.encode("utf-16"))
    add("yaml-binary", bytes((i * 31 + 7) % 256 for i in range(2048)))
    add("yaml-huge-int", SUITE.replace("timeout: 10", "timeout: " + "9" * 5000))
    add("yaml-long-name", SUITE.replace("name: hostile", "name: " + "x" * 100_000), "accept")
    add("yaml-name-type", SUITE.replace("name: hostile", "name: [1, 2]"))
    add("yaml-multi-doc", SUITE + "---\n" + SUITE)
    return out


def _safe(name: str) -> str:
    keep = "".join(c if c.isalnum() or c in "-._" else "_" for c in name)
    return keep[:80]


def write(cases: dict[str, tuple[str | bytes, str]], folder: str, ext: str) -> dict[str, str]:
    target = HERE / folder
    target.mkdir(exist_ok=True)
    for old in target.iterdir():
        old.unlink()
    verdicts: dict[str, str] = {}
    for i, (name, (data, verdict)) in enumerate(cases.items()):
        filename = f"{i:03d}-{_safe(name)}.{ext}"
        raw = data.encode("utf-8", "surrogatepass") if isinstance(data, str) else data
        (target / filename).write_bytes(raw)
        verdicts[f"{folder}/{filename}"] = verdict
    return verdicts


def main() -> None:
    verdicts = {
        **write(instance_cases(), "instances", "json"),
        **write(suite_cases(), "suites", "yaml"),
    }
    (HERE / "expected.json").write_text(json.dumps(verdicts, indent=1, sort_keys=True) + "\n")
    print(f"wrote {len(verdicts)} hostile inputs under {HERE}")


if __name__ == "__main__":
    main()
