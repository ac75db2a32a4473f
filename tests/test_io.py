"""tamp.io and its users: bounded reading, atomic writes with a crash injected between
writes, and unwritable outputs found before any work (read-only, pseudo, full)."""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import stat
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tamp import io as tio
from tamp.bench.suite import SuiteError, parse_suite
from tamp.cli.main import main
from tamp.domain.examples import example
from tamp.domain.instance import dumps, from_dict, load
from tamp.errors import InstanceError, TampError

# ----------------------------------------------------------------------------- reading


def test_read_text_refuses_what_is_not_a_regular_file(tmp_path: Path) -> None:
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    for path, why in ((fifo, "FIFO"), (Path("/dev/zero"), "character device"), (tmp_path, "dir")):
        with pytest.raises(tio.InputError, match=why):
            tio.read_text(path)


def test_read_text_bounds_size_and_decodes_strictly(tmp_path: Path) -> None:
    big = tmp_path / "big"
    big.write_bytes(b"x" * 101)
    with pytest.raises(tio.InputError, match="more than 100"):
        tio.read_text(big, limit=100)
    bad = tmp_path / "bad"
    bad.write_bytes(b"caf\xe9")
    with pytest.raises(tio.InputError, match="not UTF-8"):
        tio.read_text(bad)


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ("[" * 65 + "]" * 65, "nested"),
        ('{"a": ' + "9" * 31 + "}", "digits"),
        ('{"a": NaN}', "not a JSON number"),
        ('{"a": 1, "a": 2}', "twice"),
        ('{"a": "[[[[' + "[" * 100 + '"}', None),  # brackets inside a string are text
    ],
)
def test_parse_json_bounds(text: str, why: str | None) -> None:
    if why is None:
        assert tio.parse_json(text, "t")["a"].startswith("[[")
    else:
        with pytest.raises(tio.InputError, match=why):
            tio.parse_json(text, "t")


# ----------------------------------------------------------------------------- fuzzing

_json = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=20,
)
_VALID = json.loads(dumps(example("p01")))
_fields = st.sampled_from(sorted(_VALID)) | st.text(max_size=6)


@st.composite
def _mutated_instance(draw: st.DrawFn) -> object:
    """The valid example with a few fields (top level or one level down) replaced."""
    data = json.loads(json.dumps(_VALID))
    for _ in range(draw(st.integers(1, 3))):
        key = draw(_fields)
        if key in data and isinstance(data[key], dict) and draw(st.booleans()):
            sub = draw(st.sampled_from(sorted(data[key])) if data[key] else st.just("x"))
            data[key][sub] = draw(_json)
        else:
            data[key] = draw(_json)
    return data


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_mutated_instance() | _json)
def test_instance_loader_fuzz(data: object) -> None:
    """Whatever the JSON, the loader builds an instance or raises one InstanceError."""
    try:
        from_dict(data)
    except InstanceError as e:
        assert "\n" not in str(e)


_SUITE = {"grid": {"pieces": [1], "seeds": [1]}, "planners": ["tamp-htn"], "timeout": 10}


@st.composite
def _mutated_suite(draw: st.DrawFn) -> object:
    data = json.loads(json.dumps(_SUITE))
    keys = st.sampled_from(["grid", "planners", "encodings", "timeout", "memory_mb", "name"])
    grid_keys = st.sampled_from(["pieces", "seeds", "noise", "zeta", "rho", "colours", "b_min"])
    ranges = st.builds(lambda a, b: f"{a}..{b}", st.integers(-10, 10**12), st.integers(-10, 10**12))
    for _ in range(draw(st.integers(1, 3))):
        if draw(st.booleans()) and isinstance(data["grid"], dict):
            data["grid"][draw(grid_keys)] = draw(_json | ranges)
        else:
            data[draw(keys)] = draw(_json)
    return data


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_mutated_suite() | _json)
def test_suite_loader_fuzz(data: object) -> None:
    """Whatever the YAML data, the suite parses (bounded) or raises one SuiteError."""
    try:
        suite = parse_suite(data, "fuzz.yaml")
    except SuiteError as e:
        assert "\n" not in str(e)
    else:
        assert len(suite.points) <= 100_000


# ----------------------------------------------------------------------------- writing


def test_write_atomic_crash_before_rename_keeps_the_old_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "out.json"
    target.write_text("old")

    def crash(src: object, dst: object) -> None:
        raise OSError(5, "injected crash")

    monkeypatch.setattr(tio.os, "replace", crash)
    with pytest.raises(tio.OutputError, match="injected"):
        tio.write_atomic(target, "new")
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]  # no temporary left


def test_write_atomic_never_follows_a_planted_symlink(tmp_path: Path) -> None:
    victim = tmp_path / "victim"
    victim.write_text("precious")
    # The old predictable names, planted as symlinks to the victim.
    for name in ("out.json.tmp", ".out.json.tmp", "out.tmp"):
        (tmp_path / name).symlink_to(victim)
    (tmp_path / "out.json").symlink_to(victim)
    tio.write_atomic(tmp_path / "out.json", "new")
    assert victim.read_text() == "precious"
    assert not (tmp_path / "out.json").is_symlink()
    assert (tmp_path / "out.json").read_text() == "new"


@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_atomic_outputs_get_the_mode_open_and_mkdir_would_give(tmp_path: Path, umask: int) -> None:
    # mkstemp and mkdtemp make private files; an output must not stay unreadable to others.
    old = os.umask(umask)
    try:
        written = tio.write_atomic(tmp_path / "out.json", "{}")
        with tio.atomic_directory(tmp_path / "set") as d:
            (d / "a.txt").write_text("a")
    finally:
        os.umask(old)
    assert written.stat().st_mode & 0o777 == 0o666 & ~umask
    assert (tmp_path / "set").stat().st_mode & 0o777 == 0o777 & ~umask


def test_export_crash_between_writes_leaves_the_old_set(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Four files from one instance or the other, never two, and nothing hidden left."""
    from tamp.encodings import export as ex

    out = tmp_path / "out"
    ex.export(example("p01"), out)
    before = {p.name: p.read_text() for p in out.iterdir()}
    written: list[Path] = []

    def crash_on_third(path: Path, data: str | bytes) -> Path:
        if len(written) == 2:
            raise OSError(28, "injected: no space left")
        written.append(path)
        return tio.write_atomic(path, data)

    monkeypatch.setattr(ex, "write_atomic", crash_on_third)
    with pytest.raises(tio.OutputError, match="injected"):
        ex.export(example("p02"), out)
    assert {p.name: p.read_text() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
    monkeypatch.undo()
    ex.export(example("p02"), out)
    after = {p.name: p.read_text() for p in out.iterdir()}
    assert after.keys() == before.keys() and after != before


def test_export_refuses_a_folder_with_other_files(tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(tio.OutputError, match="other files"):
        tio.check_replaceable(tmp_path, frozenset({"domain.pddl"}))
    assert (tmp_path / "notes.txt").read_text() == "mine"


def test_generate_leaves_no_temporary(tmp_path: Path) -> None:
    assert main(["generate", "--pieces", "2", "-o", str(tmp_path / "i.json")]) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["i.json"]
    assert load(tmp_path / "i.json").n == 2


# ----------------------------------------------------------------------------- unwritable


@contextlib.contextmanager
def _tmpfs(where: Path, options: str) -> Iterator[Path]:
    where.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(where)], check=False,
                       capture_output=True)  # fmt: skip
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.decode().strip()}")
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], check=False)


@pytest.fixture(params=["read-only", "full", "proc"])
def unwritable(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[Path]:
    if request.param == "proc":
        yield Path("/proc/self")
        return
    options = "size=16k,ro" if request.param == "read-only" else "size=16k"
    with _tmpfs(tmp_path / request.param, options) as mnt:
        if request.param == "full":
            with contextlib.suppress(OSError):
                (mnt / "filler").write_bytes(b"\0" * 64 * 1024)
        yield mnt


@pytest.mark.parametrize(
    "argv",
    [
        ["generate", "--pieces", "2", "-o", "{out}/i.json"],
        ["export", "{inst}", "-o", "{out}/export"],
        ["run", "--instance", "{inst}", "--planner", "tamp-htn", "--log", "{out}/log.json"],
        ["evaluate", "--pieces", "1", "--episodes", "1", "-o", "{out}/eval"],
        ["compare", "{suite}", "-o", "{out}/cmp", "--no-progress"],
        ["render", "-o", "{out}/scene.png"],
        ["perceive", "-o", "{out}/perceive"],
        ["motion", "--duration", "0", "--html", "{out}/motion.html"],
        ["run", "--world", "drake", "--pieces", "1", "--log", "{out}/log.json"],
        ["run", "--world", "drake", "--pieces", "1", "--record", "{out}/episode.html"],
    ],
    ids=lambda a: "-".join(x for x in a[:4] if not x.startswith("{"))[:30],
)
def test_unwritable_output_is_one_error_before_any_work(
    argv: list[str], unwritable: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    inst = tmp_path / "inst.json"
    shutil.copy(Path(__file__).parent / "data" / "hostile" / "instances" / "000-valid.json", inst)
    suite = Path(__file__).parent / "data" / "hostile" / "suites" / "000-valid.yaml"
    args = [a.format(out=unwritable, inst=inst, suite=suite) for a in argv]
    code = main(args)
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert code == 2, err
    assert len(err) == 1 and "error" in err[0] and str(unwritable) in err[0]
    assert captured.out == ""  # no episode, run or encoding happened first


def test_errors_share_one_root() -> None:
    assert issubclass(tio.InputError, TampError) and issubclass(tio.OutputError, TampError)


# ----------------------------------------------------------------------------- YAML


def _bomb(levels: int, fan: int) -> str:
    lines = ["a0: &a0 [" + ", ".join(["x"] * fan) + "]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * fan) + "]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    ("text", "why"),
    [
        (_bomb(9, 9), "more than 100000 YAML nodes"),  # 9**9 nodes once expanded
        ("a: &a [*a]\n", "more than 100000 YAML nodes"),  # recursive: infinite
        ("a: 1\na: 2\n", "key 'a' appears twice at line 2"),
        ("x: !!python/object/apply:os.system [echo]\n", "could not determine a constructor"),
        ("x: \x07\n", "special characters are not allowed"),
        ("x: " + "[" * 100 + "]" * 100, "nested more than 64 levels"),
        ("- " * 5000 + "y\n", "nested too deep"),
        ("x: [unclosed\n", "invalid YAML"),
        ("x: " + "9" * 5000 + "\n", "invalid YAML"),  # past Python's int-from-text limit
    ],
    ids=["alias-bomb", "recursive-alias", "key-twice", "python-tag", "control", "deep-flow",
         "deep-block", "unclosed", "5000-digits"],
)  # fmt: skip
def test_parse_yaml_refuses_hostile_text_in_one_line(text: str, why: str) -> None:
    with pytest.raises(tio.InputError) as e:
        tio.parse_yaml(text, "f.yaml")
    assert why in str(e.value) and str(e.value).startswith("f.yaml: ")
    assert "\n" not in str(e.value) and e.value.field is None and e.value.source == "f.yaml"


def test_parse_yaml_keeps_small_aliases_and_safe_values() -> None:
    assert tio.parse_yaml("a: &a [1, 2]\nb: *a\n", "f") == {"a": [1, 2], "b": [1, 2]}
    assert tio.parse_yaml("", "f") is None
    assert tio.parse_yaml("\ufeffx: 1\n", "f") == {"x": 1}


def test_one_input_error_type_and_argument_order() -> None:
    from tamp.errors import InputError, InstanceError, ScenarioError, SuiteError

    for kind, noun in ((InputError, "field"), (InstanceError, "field"),
                       (ScenarioError, "scenario key"), (SuiteError, "key")):  # fmt: skip
        e = kind("a.b", "bad value 3")
        assert str(e) == f"{noun} 'a.b': bad value 3" and e.source is None
        located = e.at("x.yaml")
        assert type(located) is kind and str(located) == f"x.yaml: {noun} 'a.b': bad value 3"
        assert (located.field, located.detail, located.source) == ("a.b", "bad value 3", "x.yaml")
        assert located.at("other") is located  # the first source named stays
    assert tio.InputError is InputError
    assert str(InputError(None, "is a directory", "d")) == "d: is a directory"


# ----------------------------------------------------------------------------- not replaced


@pytest.fixture
def device(tmp_path: Path) -> Path:
    """A private character device (like /dev/null), so no test risks the system's."""
    if os.geteuid() != 0:
        pytest.skip("making a device node needs root")
    path = tmp_path / "device"
    os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 3))
    return path


def test_no_output_replaces_a_device_or_a_fifo(device: Path, tmp_path: Path) -> None:
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    for target in (device, fifo):
        with pytest.raises(tio.OutputError, match="not a regular file"):
            tio.check_writable(target)
        with pytest.raises(tio.OutputError, match="not a regular file"):
            tio.write_atomic(target, "x")
    assert stat.S_ISCHR(os.lstat(device).st_mode) and stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["device", "fifo"]  # no temporary left


def test_outputs_under_dev_proc_sys_are_refused() -> None:
    for path in ("/dev/tamp-test.png", "/proc/tamp-test", "/sys/tamp-test"):
        with pytest.raises(tio.OutputError, match="pseudo filesystem"):
            tio.check_writable(path)


def test_docs_list_every_scenario_range(repo: Path) -> None:
    from tamp.sim.scenario import RANGES

    text = (repo / "docs" / "inputs.md").read_text()
    for key, (lo, hi, _unit) in RANGES.items():
        row = next((ln for ln in text.splitlines() if ln.startswith("|") and f"{key}`" in ln), "")
        assert f"{lo:g} .. {hi:g}" in row, (key, row)
