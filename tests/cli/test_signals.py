"""Ctrl-C and SIGTERM from the first moment of a command: 130 or 143 and one line, never a
traceback, never swallowed (tamp.cli.signals).

The unit tests run a few lines of Python in a child that signals itself at the awkward
moments (inside a log call whose caller drops every exception, as spdlog does with Drake's
Python sink; inside an import); the slow ones sweep real signals over the first seconds of
the Drake-side commands, pydrake's import included.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

PYTHON = sys.executable


def _default_sigint() -> None:
    # A background job starts with SIGINT ignored and tamp keeps an inherited SIG_IGN:
    # give the children the default a terminal's foreground job has.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _python(code: str, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [PYTHON, "-c", textwrap.dedent(code)],
        capture_output=True, text=True, timeout=timeout, preexec_fn=_default_sigint,
    )  # fmt: skip


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_signal_inside_a_swallowing_log_call_still_ends_the_command(sig: str) -> None:
    result = _python(f"""
        import logging, os, signal, time
        from tamp.cli.signals import raising

        class Signalling(logging.Handler):
            def emit(self, record):
                os.kill(os.getpid(), signal.{sig})
                time.sleep(0.2)  # the signal is handled in here, inside logging

        log = logging.getLogger("drake")
        log.addHandler(Signalling())
        with raising() as received:
            try:
                try:
                    log.warning("from C++")
                except BaseException:  # what spdlog does with an exception from its sink
                    print("swallowed")
                time.sleep(5)
                print("ran on")
            except KeyboardInterrupt as e:  # Terminated is one too
                print("raised", type(e).__name__, received.signum)
    """)
    assert result.returncode == 0, result.stderr
    code = getattr(signal, sig)
    name = "Terminated" if sig == "SIGTERM" else "KeyboardInterrupt"
    assert result.stdout.split() == ["raised", name, str(int(code))]


def test_a_signal_inside_an_import_waits_for_the_import(tmp_path: Path) -> None:
    (tmp_path / "slowmod.py").write_text(
        "import os, signal, time\n"
        "os.kill(os.getpid(), signal.SIGINT)\n"
        "time.sleep(0.5)\n"
        "DONE = True\n"
    )
    result = _python(f"""
        import sys, time
        sys.path.insert(0, {str(tmp_path)!r})
        from tamp.cli.signals import raising
        with raising():
            try:
                import slowmod
                time.sleep(5)
            except KeyboardInterrupt:
                print("interrupted after the import:", sys.modules["slowmod"].DONE)
    """)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "interrupted after the import: True"


@pytest.mark.parametrize(("sig", "code", "word"), [("SIGINT", 130, "interrupted"),
                                                   ("SIGTERM", 143, "terminated")])  # fmt: skip
def test_a_signal_while_the_cli_imports_exits_at_once(sig: str, code: int, word: str) -> None:
    result = _python(f"""
        import os, signal, time
        from tamp.cli.signals import exit_at_once
        with exit_at_once():
            os.kill(os.getpid(), signal.{sig})
            time.sleep(5)
        print("ran on")
    """)
    assert (result.returncode, result.stdout, result.stderr) == (code, "", f"tamp: {word}\n")


def test_an_inherited_ignored_sigint_is_kept() -> None:
    result = subprocess.run(
        [PYTHON, "-c", "from tamp.cli.signals import _handled; print(_handled())"],
        capture_output=True, text=True, timeout=60,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN),
    )  # fmt: skip
    assert result.stdout.strip() == "(<Signals.SIGTERM: 15>,)", result.stderr


# ----------------------------------------------------------------------------- the sweeps

SWEEP_S = (0.0, 0.15, 0.3, 0.5, 0.8, 1.2, 1.6, 2.0, 2.5, 3.0, 3.5, 4.0)


def _signal_at(argv: list[str], sig: signal.Signals, delay: float, cwd: Path) -> tuple[int, str]:
    proc = subprocess.Popen(
        [PYTHON, "-m", "tamp", *argv], cwd=cwd,
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
        preexec_fn=_default_sigint,
    )  # fmt: skip
    time.sleep(delay)
    proc.send_signal(sig)
    try:
        _, err = proc.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        return -999, err
    return proc.returncode, err


def _check(rc: int, err: str, sig: signal.Signals, code: int, delay: float) -> None:
    lines = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("INFO:drake:")]
    # A process killed before any tamp code ran (the interpreter's first ~0.1 s, only at
    # delay 0) dies by the default action: the shell's 128 + signal, silently.
    assert rc == code or (rc == -sig and delay == 0.0 and not lines), (delay, rc, err)
    assert "Traceback" not in err, (delay, err)
    if rc == code:
        assert len(lines) == 1 and lines[0].endswith(("interrupted", "terminated")), (delay, err)


@pytest.mark.slow
@pytest.mark.parametrize(("sig", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)],
                         ids=["SIGINT", "SIGTERM"])  # fmt: skip
def test_signals_over_the_first_seconds_of_a_drake_episode(
    sig: signal.Signals, code: int, tmp_path: Path
) -> None:
    """``tamp run --world drake``: pydrake's import, the station's build, perception, the
    first plan and the first motions all fall in the first four seconds."""
    for delay in SWEEP_S:
        argv = ["run", "--world", "drake", "--pieces", "2", "--quiet",
                "--log", str(tmp_path / "log.json"), "--record", str(tmp_path / "r.html")]  # fmt: skip
        rc, err = _signal_at(argv, sig, delay, tmp_path)
        _check(rc, err, sig, code, delay)
        assert not (tmp_path / "log.json").exists()  # an interrupted episode writes nothing


@pytest.mark.slow
@pytest.mark.parametrize("command", ["render", "perceive", "motion", "view"])
def test_signals_over_the_start_of_every_drake_command(command: str, tmp_path: Path) -> None:
    out = tmp_path / "out"
    argv = {
        "render": ["render", "-o", str(out)],
        "perceive": ["perceive", "-o", str(out)],
        "motion": ["motion", "--duration", "0", "--html", str(out)],
        "view": ["view", "--duration", "30"],
    }[command]
    for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
        for delay in (0.2, 0.6, 1.0, 1.5):
            rc, err = _signal_at(argv, sig, delay, tmp_path)
            if rc == 0 and (out.exists() or (command == "view" and sig == signal.SIGINT)):
                continue  # done before the signal came, or view's normal stop (Ctrl-C)
            _check(rc, err, sig, code, delay)
            assert not out.exists(), (delay, "an interrupted command left its output")
