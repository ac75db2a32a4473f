"""``--ask``: the terminal's answers to receive_feedback, whatever standard input holds.

A person gets asked again (a bounded number of times) for an answer that is not a
candidate, not text or absurdly long; input that ends, a runaway line or too many refusals
end the command with one line and exit 2 (``AskError``, a ``TampError``).
"""

from __future__ import annotations

import io
import subprocess
import sys
from pathlib import Path

import pytest

from tamp.cli.ask import MAX_LINE_BYTES, MAX_TRIES, AskError, TerminalAsker
from tamp.errors import TampError

CANDIDATES = ("star5", "star6", "cross")


def ask(data: bytes, guess: str = "star6") -> tuple[str, str]:
    out = io.StringIO()
    answer = TerminalAsker(io.BytesIO(data), out)("d3", guess, CANDIDATES)
    return answer, out.getvalue()


def refused(data: bytes) -> str:
    out = io.StringIO()
    with pytest.raises(AskError) as e:
        TerminalAsker(io.BytesIO(data), out)("d3", "star6", CANDIDATES)
    assert isinstance(e.value, TampError)
    assert "\n" not in str(e.value) and "d3" in str(e.value)
    return str(e.value)


def test_a_candidate_is_the_answer() -> None:
    answer, prompt = ask(b"  cross \n")
    assert answer == "cross"
    assert prompt.startswith("Which shape is d3? (star5, star6, cross; planner guesses star6)")


def test_an_empty_line_takes_the_guess() -> None:
    assert ask(b"\n")[0] == "star6"


@pytest.mark.parametrize(
    "bad",
    [
        b"triangle\n",  # a shape of the kit, not a candidate
        b"hexagonal prism\n",  # not a shape at all
        b"cr\x00oss\n",  # NUL
        b"\xff\xfe\x00c\x00r\n",  # binary, not UTF-8
        b"\x1b[2Jstar5\n",  # a terminal escape
        b"x" * 20_000_000 + b"\n",  # a 20 MB line
    ],
    ids=["not-candidate", "not-shape", "nul", "binary", "escape", "20MB-line"],
)
def test_a_bad_answer_is_asked_again(bad: bytes) -> None:
    answer, prompt = ask(bad + b"star5\n")
    assert answer == "star5"
    assert prompt.count("Which shape is d3?") == 2
    assert len(prompt) < 2000  # the refusal does not echo a huge answer


@pytest.mark.parametrize(
    ("data", "why"),
    [
        (b"", "ended"),  # empty, /dev/null
        (b"garbage\n", "ended"),
        (b"\x00" * 1000, "ended"),  # NUL bytes and no line end
        (b"triangle\n" * 1000, f"in {MAX_TRIES} tries"),
    ],
    ids=["empty", "garbage", "nul-bytes", "refused-often"],
)
def test_input_without_a_valid_answer_ends_the_command(data: bytes, why: str) -> None:
    assert why in refused(data)


def test_a_line_that_never_ends_is_read_only_so_far() -> None:
    with open("/dev/zero", "rb") as zero, pytest.raises(AskError) as e:
        TerminalAsker(zero, io.StringIO())("d3", "star6", CANDIDATES)
    assert f"more than {MAX_LINE_BYTES} bytes" in str(e.value)


def test_dev_null_and_a_closed_stdin_are_one_error_line() -> None:
    with open("/dev/null", "rb") as null, pytest.raises(AskError, match="ended"):
        TerminalAsker(null, io.StringIO())("d1", "cross", CANDIDATES)
    code = (
        "import sys\nfrom tamp.cli.ask import terminal_asker\n"
        "try:\n    terminal_asker()\nexcept Exception as e:\n    print(type(e).__name__, e)\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], stdin=subprocess.DEVNULL, capture_output=True, text=True
    )
    assert result.stdout == "", result  # /dev/null is a usable, empty input
    closed = subprocess.run(
        ["sh", "-c", f'exec "{sys.executable}" -c "$0" <&-', code], capture_output=True, text=True
    )
    assert closed.stdout.strip() == "AskError --ask: standard input or output is closed", closed


@pytest.mark.slow
def test_run_drake_ask_with_no_input_is_one_line_and_exit_2(tmp_path: Path) -> None:
    """The whole command: standard input ends before the first question is answered. Ten
    pieces share colours, so the plan asks (six questions per episode in
    bench/results/drake-world.md); the episode ends at the first, writing nothing."""
    argv = ["run", "--world", "drake", "--pieces", "10", "--ask", "--quiet",
            "--log", str(tmp_path / "log.json"), "--record", str(tmp_path / "r.html")]  # fmt: skip
    result = subprocess.run(
        [sys.executable, "-m", "tamp", *argv], stdin=subprocess.DEVNULL,
        capture_output=True, text=True, timeout=1200, cwd=tmp_path,
    )  # fmt: skip
    assert "Which shape is" in result.stdout, result.stderr[-2000:]
    lines = [ln for ln in result.stderr.splitlines() if ln.strip() and "INFO:drake" not in ln]
    assert result.returncode == 2, result.stderr[-2000:]
    assert lines[-1].startswith("tamp run: error: --ask: standard input ended"), lines[-3:]
    assert "Traceback" not in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # no log, no replay, no temporary
