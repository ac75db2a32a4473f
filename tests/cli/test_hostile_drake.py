"""The hostile-input corpus against the Drake-side commands (render, perceive, motion, view,
run --world drake, evaluate --world drake): no traceback, no hang, the right exit code and
one error line, every output checked before any work and no device or FIFO replaced.

The inputs: the scenario corpus (tests/data/hostile/scenarios/, written by
make_scenarios.py), the instance corpus read as scenarios, files that are not regular files
or are too big (made at test time), hostile output paths and hostile flags. Each case runs
the CLI entry in this process under an alarm that turns a hang into a failure. By default
every rejected input meets one command; the accepted ones (which build stations, plan and
render) and the whole cross product run with the slow tests. Run as a script to count the
outcomes over every case:

    .venv/bin/python tests/cli/test_hostile_drake.py
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
import stat
import traceback
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from types import FrameType

import pytest

DATA = Path(__file__).resolve().parents[1] / "data" / "hostile"
SCENARIOS: dict[str, str] = json.loads((DATA / "scenarios.json").read_text())
INSTANCES: dict[str, str] = {
    k: v for k, v in json.loads((DATA / "expected.json").read_text()).items()
    if k.startswith("instances/")
}  # fmt: skip
COMMANDS = ("render", "perceive", "motion", "view")
HANG_S = 120


class Hang(BaseException):
    """Raised by the alarm: the command did not finish in time."""


@dataclass(frozen=True)
class Outcome:
    code: int | None  # None: a traceback escaped or the command hung
    stderr: str
    traceback: str = ""
    hung: bool = False


def _on_alarm(signum: int, frame: FrameType | None) -> None:
    raise Hang()


@contextlib.contextmanager
def _alarm(seconds: int) -> Iterator[None]:
    previous = signal.signal(signal.SIGALRM, _on_alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def run_cli(argv: list[str], hang_s: int = HANG_S) -> Outcome:
    """``tamp ARGV`` through ``tamp.cli.main.main`` in this process: its exit code, stderr
    and any traceback."""
    from tamp.cli.main import main

    err = io.StringIO()
    try:
        with (
            _alarm(hang_s),
            contextlib.redirect_stderr(err),
            contextlib.redirect_stdout(io.StringIO()),
        ):
            code = main(argv)
    except SystemExit as e:  # argparse's own exits (--help)
        code = e.code if isinstance(e.code, int) else 2
    except Hang:
        return Outcome(None, err.getvalue(), hung=True)
    except BaseException:
        return Outcome(None, err.getvalue(), traceback.format_exc())
    if "Traceback (most recent call last)" in err.getvalue():
        return Outcome(None, err.getvalue(), err.getvalue())
    return Outcome(code, err.getvalue())


def judge(outcome: Outcome, verdict: str, names: str | None = None) -> str:
    """'ok', or what went wrong. ``verdict``: reject (exit 2 and one error line, naming
    ``names`` when given), accept (exit 0), or either (a one-line exit 2 is fine too)."""
    if outcome.hung:
        return "hang"
    if outcome.code is None:
        return "traceback"
    lines = [ln for ln in outcome.stderr.splitlines() if ln.strip() and "INFO:drake" not in ln]
    if outcome.code == 2 and verdict in ("reject", "either"):
        if len(lines) != 1 or "error" not in lines[0]:
            return f"not one error line: {lines[:3]}"
        if names is not None and names not in lines[0]:
            return f"does not name {names}: {lines[0]}"
        return "ok"
    if outcome.code == 0 and verdict in ("accept", "either"):
        return "ok"
    return f"wrong-exit {outcome.code}"


def argv_for(command: str, scenario: Path, out: Path) -> list[str]:
    return {
        "render": ["render", str(scenario), "-o", str(out / "scene.png")],
        "perceive": ["perceive", str(scenario), "-o", str(out / "perceive")],
        "motion": ["motion", str(scenario), "--duration", "0", "--html", str(out / "m.html")],
        "view": ["view", str(scenario), "--duration", "0.1"],
    }[command]


# ----------------------------------------------------------------------------- the corpus


def corpus_cases() -> list[tuple[str, str, str]]:
    """(command, corpus file, verdict) for every scenario and instance file and command."""
    out = []
    for name, verdict in sorted(SCENARIOS.items()):
        out.extend((c, name, verdict) for c in COMMANDS)
    for name, verdict in sorted(INSTANCES.items()):
        # An accepted instance may still place no scenario (no truth, a piece off the table).
        out.extend((c, name, "either" if verdict == "accept" else "reject") for c in COMMANDS)
    return out


def _slow(command: str, name: str, verdict: str) -> bool:
    if verdict != "reject":
        return True  # the command does its work: a station built, a scene rendered
    index = int(Path(name).name[:3])
    return command != COMMANDS[index % len(COMMANDS)]


def _corpus_params() -> list[object]:
    return [
        pytest.param(c, n, v, marks=pytest.mark.slow) if _slow(c, n, v) else pytest.param(c, n, v)
        for c, n, v in corpus_cases()
    ]


def check_corpus(command: str, name: str, verdict: str, tmp: Path) -> tuple[str, Outcome]:
    path = DATA / name
    if command == "motion" and verdict == "accept":
        verdict = "either"  # a scenario of no pieces has nothing to move: one line, exit 2
    outcome = run_cli(argv_for(command, path, tmp))
    result = judge(outcome, verdict, names=str(path) if verdict == "reject" else None)
    if outcome.code == 2 and any(tmp.iterdir()):
        result = f"rejected but wrote {sorted(p.name for p in tmp.iterdir())}"
    return result, outcome


@pytest.mark.parametrize(("command", "name", "verdict"), _corpus_params())
def test_hostile_scenario(command: str, name: str, verdict: str, tmp_path: Path) -> None:
    result, outcome = check_corpus(command, name, verdict, tmp_path)
    assert result == "ok", f"{command} {name}: {result}\n{outcome.stderr}\n{outcome.traceback}"


def test_the_scenario_corpus_is_large_and_small() -> None:
    """Over 300 inputs on the Drake-side commands here, each a small file."""
    assert len(SCENARIOS) >= 120 and len(corpus_cases()) >= 4 * 250
    for name in SCENARIOS:
        assert (DATA / name).stat().st_size < 20_000


# ----------------------------------------------------------------------------- not files


def _fifo(tmp: Path) -> Path:
    path = tmp / "pipe.yaml"
    os.mkfifo(path)
    return path


def _big(tmp: Path) -> Path:
    path = tmp / "big.yaml"
    with path.open("wb") as f:
        f.truncate(64 * 1024 * 1024)  # sparse: refused by its size, never read
    return path


def _symlink_to_zero(tmp: Path) -> Path:
    path = tmp / "zero.yaml"
    path.symlink_to("/dev/zero")
    return path


def _big_comment(tmp: Path) -> Path:
    path = tmp / "long.yaml"
    path.write_text("# " + "x" * (2 * 1024 * 1024) + "\n")
    return path


NOT_FILES: dict[str, Callable[[Path], Path]] = {
    "fifo": _fifo,
    "dev-zero": lambda tmp: Path("/dev/zero"),
    "dev-null": lambda tmp: Path("/dev/null"),
    "dev-urandom": lambda tmp: Path("/dev/urandom"),
    "directory": lambda tmp: tmp,
    "missing": lambda tmp: tmp / "absent.yaml",
    "symlink-to-zero": _symlink_to_zero,
    "sparse-64MB": _big,
    "line-2MB": _big_comment,
    "fifo-json": lambda tmp: (os.mkfifo(tmp / "pipe.json"), tmp / "pipe.json")[1],
    "proc-file": lambda tmp: Path("/proc/self/status"),
}


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("kind", list(NOT_FILES))
def test_scenarios_that_are_not_regular_files(command: str, kind: str, tmp_path: Path) -> None:
    """A FIFO would block for ever, /dev/zero never ends: refused unread, one line."""
    src = tmp_path / "src"
    src.mkdir()
    out = tmp_path / "out"
    out.mkdir()
    path = NOT_FILES[kind](src)
    outcome = run_cli(argv_for(command, path, out), hang_s=60)
    assert judge(outcome, "reject", names=str(path)) == "ok", outcome
    assert not any(out.iterdir())


# ----------------------------------------------------------------------------- outputs

OUTPUT_FLAGS = {
    "render -o": lambda o: ["render", "-o", o],
    "perceive -o": lambda o: ["perceive", "-o", o],
    "motion --html": lambda o: ["motion", "--duration", "0", "--html", o],
    "run --log": lambda o: ["run", "--world", "drake", "--pieces", "1", "--log", o],
    "run --record": lambda o: ["run", "--world", "drake", "--pieces", "1", "--record", o],
}


def _device(tmp: Path) -> Path:
    """A private character device like /dev/null, so no test ever risks the system's."""
    path = tmp / "null-device"
    os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 3))
    return path


def _file_parent(tmp: Path) -> str:
    (tmp / "a-file").write_text("x")
    return str(tmp / "a-file" / "out.png")


def _fifo_out(tmp: Path) -> str:
    os.mkfifo(tmp / "out-fifo")
    return str(tmp / "out-fifo")


def _symlink_device(tmp: Path) -> str:
    (tmp / "link").symlink_to(_device(tmp))
    return str(tmp / "link")


BAD_OUTPUTS: dict[str, Callable[[Path], str]] = {
    "empty": lambda tmp: "",
    "blank": lambda tmp: "   ",
    "device": lambda tmp: str(_device(tmp)),
    "symlink-to-device": _symlink_device,
    "fifo": _fifo_out,
    "proc": lambda tmp: "/proc/tamp-out",
    "proc-self": lambda tmp: "/proc/self/tamp-out/x",
    "sys": lambda tmp: "/sys/tamp-out",
    "dev-dir": lambda tmp: "/dev/tamp-out.png",
    "file-as-parent": _file_parent,
    "too-long": lambda tmp: str(tmp / ("x" * 5000)),
    "name-too-long": lambda tmp: str(tmp / ("x" * 300)),
}
FILE_ONLY = {"directory": lambda tmp: str(tmp)}


def _output_cases() -> list[tuple[str, str]]:
    out = [(flag, kind) for flag in OUTPUT_FLAGS for kind in BAD_OUTPUTS]
    out += [(flag, "directory") for flag in OUTPUT_FLAGS if flag != "perceive -o"]
    out += [("perceive -o", "foreign-files")]
    return out


@pytest.mark.parametrize(("flag", "kind"), _output_cases())
def test_bad_outputs_are_refused_before_any_work(flag: str, kind: str, tmp_path: Path) -> None:
    if kind in ("device", "symlink-to-device") and os.geteuid() != 0:
        pytest.skip("making a device node needs root")
    if kind == "foreign-files":
        (tmp_path / "notes.txt").write_text("mine")
        target = str(tmp_path)
    else:
        target = {**BAD_OUTPUTS, **FILE_ONLY}[kind](tmp_path)
    before = {p.name: os.lstat(p).st_mode for p in tmp_path.iterdir()}
    outcome = run_cli(OUTPUT_FLAGS[flag](target), hang_s=60)
    assert judge(outcome, "reject") == "ok", outcome
    after = {p.name: os.lstat(p).st_mode for p in tmp_path.iterdir()}
    assert after == before  # nothing replaced, nothing new (no temporary file left)


# ----------------------------------------------------------------------------- flags

BAD_FLAGS: dict[str, list[str]] = {
    "view-port-0": ["view", "--port", "0"],
    "view-port-1": ["view", "--port", "1"],
    "view-port-80": ["view", "--port", "80"],
    "view-port-1023": ["view", "--port", "1023"],
    "view-port-65536": ["view", "--port", "65536"],
    "view-port-text": ["view", "--port", "http"],
    "view-port-64-bit": ["view", "--port", str(2**64)],
    "view-duration-0": ["view", "--duration", "0"],
    "view-duration-1e300": ["view", "--duration", "1e300"],
    "view-duration-nan": ["view", "--duration", "nan"],
    "view-host-remote": ["view", "--host", "0.0.0.0"],
    "motion-port-1": ["motion", "--port", "1"],
    "motion-duration-1e300": ["motion", "--duration", "1e300"],
    "motion-duration-negative": ["motion", "--duration", "-1"],
    "motion-duration-inf": ["motion", "--duration", "inf"],
    "motion-piece-unknown": ["motion", "--piece", "nope", "--duration", "0"],
    "motion-cavity-unknown": ["motion", "--cavity", "cube", "--duration", "0"],
    "render-camera": ["render", "-o", "x.png", "--camera", "fisheye"],
    "render-pose": ["render", "-o", "x.png", "--pose", "yoga"],
    "render-no-output": ["render"],
    "perceive-frames-0": ["perceive", "-o", "p", "--frames", "0"],
    "perceive-frames-101": ["perceive", "-o", "p", "--frames", "101"],
    "perceive-shape": ["perceive", "-o", "p", "--view", "show", "--shape", "cube"],
    "perceive-cavity": ["perceive", "-o", "p", "--view", "cavity", "--cavity", "cube"],
    "perceive-distance": ["perceive", "-o", "p", "--distance", "5"],
    "perceive-yaw-nan": ["perceive", "-o", "p", "--yaw", "nan"],
    "perceive-seed": ["perceive", "-o", "p", "--seed", "-1"],
    "run-drake-instance": ["run", "--world", "drake", "--instance", "x.json"],
    "run-drake-pieces-0": ["run", "--world", "drake", "--pieces", "0"],
    "run-drake-pieces-11": ["run", "--world", "drake", "--pieces", "11"],
    "run-drake-grasp-rate": ["run", "--world", "drake", "--grasp-failure-rate", "0.5"],
    "run-drake-poor-grasp": ["run", "--world", "drake", "--poor-grasp-rate", "0.5"],
    "run-drake-pose-errors": ["run", "--world", "drake", "--pose-errors"],
    "run-drake-noise": ["run", "--world", "drake", "--noise", "0.2"],
    "run-drake-colours": ["run", "--world", "drake", "--colours", "red"],
    "run-drake-wrong-rate-2": ["run", "--world", "drake", "--wrong-answer-rate", "2"],
    "run-drake-timeout-0": ["run", "--world", "drake", "--timeout", "0"],
    "run-drake-planner": ["run", "--world", "drake", "--planner", "nope"],
    "evaluate-planners-empty": [
        "evaluate",
        "--world",
        "drake",
        "--pieces",
        "1",
        "--planners",
        "",
        "-o",
        "ev",
    ],
    "evaluate-planners-commas": ["evaluate", "--pieces", "1", "--planners", " , ", "-o", "ev"],
    "evaluate-guess-empty": ["evaluate", "--pieces", "1", "--feedback-guess", "", "-o", "ev"],
    "evaluate-drake-grasp": [
        "evaluate",
        "--world",
        "drake",
        "--pieces",
        "1",
        "--grasp-failure-rate",
        "0.5",
        "-o",
        "ev",
    ],
    "evaluate-drake-colours": [
        "evaluate",
        "--world",
        "drake",
        "--pieces",
        "1",
        "--colours",
        "red",
        "-o",
        "ev",
    ],
    "evaluate-output-empty": ["evaluate", "--pieces", "1", "-o", ""],
}


@pytest.mark.parametrize("name", list(BAD_FLAGS))
def test_bad_flags_are_one_line_and_exit_2(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    outcome = run_cli(BAD_FLAGS[name], hang_s=60)
    assert judge(outcome, "reject") == "ok", outcome
    assert not any(tmp_path.iterdir())


def all_cases_count() -> int:
    return (
        len(corpus_cases()) + len(NOT_FILES) * len(COMMANDS) + len(_output_cases()) + len(BAD_FLAGS)
    )


def main() -> int:
    """Count the corpus outcomes over every command (the slow cases included)."""
    import tempfile

    counts: dict[str, int] = {}
    for command, name, verdict in corpus_cases():
        with tempfile.TemporaryDirectory() as tmp:
            result, _ = check_corpus(command, name, verdict, Path(tmp))
        kind = result.split()[0]
        counts[kind] = counts.get(kind, 0) + 1
        if result != "ok":
            print(f"{command:8} {name}: {result}", flush=True)
    print(f"{len(corpus_cases())} corpus runs: {counts}; {all_cases_count()} cases in all")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
