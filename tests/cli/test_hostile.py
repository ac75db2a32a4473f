"""The hostile-input corpus (tests/data/hostile/) against belief, plan, export, run and
compare: no traceback, no hang, the right exit code and one error line, every time.

Each case runs the CLI entry in this process (fast) under an alarm that turns a hang into
a failure. FIFOs and a character device are made at test time. Run as a script to count
the outcomes (the issue's before/after figures):

    .venv/bin/python tests/cli/test_hostile.py
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import io
import json
import os
import signal
import tempfile
import traceback
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from types import FrameType

import pytest

CORPUS = Path(__file__).resolve().parents[1] / "data" / "hostile"
EXPECTED: dict[str, str] = json.loads((CORPUS / "expected.json").read_text())
HANG_S = 30
PLAN = ["--planner", "tamp-htn", "--encoding", "htn", "--timeout", "10"]
COMMANDS = ("belief", "plan", "export", "run")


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


@functools.cache
def _parser() -> argparse.ArgumentParser:
    from tamp.cli.main import build_parser

    return build_parser()


def run_cli(argv: list[str], hang_s: int = HANG_S) -> Outcome:
    """``tamp ARGV`` in this process, as ``tamp.cli.main.main`` runs it (with the parser
    built once): its exit code, stderr, and any traceback."""
    from tamp.cli.common import UsageError, run_guarded
    from tamp.cli.signals import Received

    err = io.StringIO()
    try:
        with (
            _alarm(hang_s),
            contextlib.redirect_stderr(err),
            contextlib.redirect_stdout(io.StringIO()),
        ):
            args = _parser().parse_args(argv)
            code = run_guarded(args.command, args.run, args, Received())
    except UsageError as e:  # what main prints for a bad command line
        return Outcome(2, f"{e}\n")
    except SystemExit as e:  # argparse's own exits (--help)
        code = e.code if isinstance(e.code, int) else 2
    except Hang:
        return Outcome(None, err.getvalue(), hung=True)
    except BaseException:
        return Outcome(None, err.getvalue(), traceback.format_exc())
    if "Traceback (most recent call last)" in err.getvalue():
        return Outcome(None, err.getvalue(), err.getvalue())
    return Outcome(code, err.getvalue())


def argv_for(command: str, path: Path, out: Path) -> list[str]:
    if command == "belief":
        return ["belief", str(path)]
    if command == "plan":
        return ["plan", str(path), *PLAN]
    if command == "export":
        return ["export", str(path), "-o", str(out / "export")]
    if command == "run":
        return ["run", "--instance", str(path), "--planner", "tamp-htn", "--quiet"]
    return ["compare", str(path), "-o", str(out / "compare"), "--no-progress"]


def verdict_for(command: str, name: str) -> str:
    verdict = EXPECTED[name]
    if command == "run" and "no-truth" in name:
        return "reject"  # an episode needs the truth to simulate
    return verdict


def judge(command: str, name: str, outcome: Outcome) -> str:
    """'ok', or what went wrong: traceback, hang, wrong-exit (with the code)."""
    if outcome.hung:
        return "hang"
    if outcome.code is None:
        return "traceback"
    if verdict_for(command, name) == "reject":
        lines = [ln for ln in outcome.stderr.splitlines() if ln.strip()]
        if outcome.code != 2:
            return f"wrong-exit {outcome.code}"
        if not lines or "error" not in lines[-1]:
            return "no error line"
        return "ok"
    allowed = (0, 1) if command in ("plan", "run") else (0,)
    return "ok" if outcome.code in allowed else f"wrong-exit {outcome.code}"


def cases() -> list[tuple[str, str]]:
    out = []
    for name in sorted(EXPECTED):
        commands = ("compare",) if name.startswith("suites/") else COMMANDS
        out.extend((command, name) for command in commands)
    return out


def _slow(command: str, name: str) -> bool:
    """By default every input meets belief (or compare) and one of plan, export and run in
    turn, and one accepted input of each kind does the real work (a planner, an encoding);
    the whole cross product runs with the slow tests."""
    if command in ("belief", "compare") and EXPECTED[name] == "reject":
        return False
    if name.endswith(("/000-valid.json", "/000-valid.yaml")):
        return False
    if EXPECTED[name] == "accept":
        return command != "belief"
    index = int(Path(name).name[:3])
    return command != ("plan", "export", "run")[index % 3]


def _params() -> list[object]:
    return [
        pytest.param(c, n, marks=pytest.mark.slow) if _slow(c, n) else pytest.param(c, n)
        for c, n in cases()
    ]


def check(command: str, name: str) -> tuple[str, Outcome]:
    with tempfile.TemporaryDirectory() as tmp:
        outcome = run_cli(argv_for(command, CORPUS / name, Path(tmp)))
    return judge(command, name, outcome), outcome


@pytest.mark.parametrize(("command", "name"), _params())
def test_hostile_input(command: str, name: str) -> None:
    verdict, outcome = check(command, name)
    assert verdict == "ok", f"{command} {name}: {verdict}\n{outcome.stderr}\n{outcome.traceback}"


# ----------------------------------------------------------------------------- not files


def _fifo(tmp: Path) -> Path:
    path = tmp / "pipe.json"
    os.mkfifo(path)
    return path


@pytest.mark.parametrize("command", [*COMMANDS, "compare"])
@pytest.mark.parametrize("kind", ["fifo", "zero-device", "directory", "missing"])
def test_inputs_that_are_not_regular_files(command: str, kind: str, tmp_path: Path) -> None:
    """A FIFO would block for ever and /dev/zero never ends: both are refused unread."""
    path = {
        "fifo": lambda: _fifo(tmp_path),
        "zero-device": lambda: Path("/dev/zero"),
        "directory": lambda: tmp_path,
        "missing": lambda: tmp_path / "absent.json",
    }[kind]()
    # A writer that never comes: were the FIFO opened blocking, the alarm would fire.
    outcome = run_cli(argv_for(command, path, tmp_path / "out"), hang_s=20)
    assert not outcome.hung and outcome.code == 2, outcome
    assert len(outcome.stderr.strip().splitlines()) == 1
    assert str(path) in outcome.stderr


def test_corpus_is_large_and_small() -> None:
    """At least 150 inputs, each a small file."""
    assert len(EXPECTED) >= 150
    for name in EXPECTED:
        assert (CORPUS / name).stat().st_size < 300_000


def main() -> int:
    """Count the outcomes over the whole corpus, per command and in total."""
    counts: dict[str, int] = {}
    worst: dict[str, str] = {}
    rank = {"ok": 0, "wrong-exit": 1, "no": 1, "traceback": 2, "hang": 3}
    all_cases = cases()
    for command, name in all_cases:
        verdict, _ = check(command, name)
        kind = verdict.split()[0]
        counts[kind] = counts.get(kind, 0) + 1
        if verdict != "ok":
            print(f"{command:8} {name}: {verdict}", flush=True)
        if rank[kind] >= rank[worst.get(name, "ok").split()[0]]:
            worst[name] = kind
    per_input: dict[str, int] = {}
    for kind in worst.values():
        per_input[kind] = per_input.get(kind, 0) + 1
    print(f"{len(EXPECTED)} inputs (worst outcome over the commands): {per_input}")
    print(f"{len(all_cases)} command runs: {counts}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
