"""``tamp run --world drake --ask``: the person at the terminal answers receive_feedback.

The Drake world only calls an ``Asker`` (``tamp.worlds.drake.user``); this module is the one
that reads a terminal, or whatever a script pipes in, so it bounds everything: each answer
is one line of at most ``MAX_ANSWER_BYTES`` (a longer line is read on, up to
``MAX_LINE_BYTES``, and refused), binary or non-UTF-8 text and names that are not among
the candidates are refused and asked again, ``MAX_TRIES`` times in all. An empty line takes
the planner's guess. Standard input ending before a valid answer, a line past
``MAX_LINE_BYTES`` or too many refused answers end the command: one line, exit 2 (a
``TampError``), nothing written. A person who wants the guess can press Enter; a script
that runs dry is a mistake, not consent.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import BinaryIO, TextIO

from tamp.errors import TampError

MAX_TRIES = 5
MAX_ANSWER_BYTES = 256
"""No shape name is longer: anything past this is not an answer."""
MAX_LINE_BYTES = 64 * 1024 * 1024
"""A line is read on (and dropped) this far for its end; past it the input is not a person."""


class AskError(TampError):
    """The terminal gave no usable answer (end of input, too many refusals, a runaway line)."""


class TerminalAsker:
    """An ``Asker`` that prompts on ``out`` and reads answers from ``stream`` (bytes)."""

    def __init__(self, stream: BinaryIO, out: TextIO, max_tries: int = MAX_TRIES) -> None:
        self._in = stream
        self._out = out
        self._tries = max_tries

    def __call__(self, blob: str, guess: str, candidates: Sequence[str]) -> str:
        names = ", ".join(candidates)
        for _ in range(self._tries):
            self._out.write(f"Which shape is {blob}? ({names}; planner guesses {guess}) ")
            self._out.flush()
            answer, why = self._answer(blob)
            if why is None:
                answer = answer or guess
                if answer in candidates:
                    return answer
                why = f"{answer[:40]!r} is not one of {names}"
            self._out.write(f"  {why}\n")
        raise AskError(f"--ask: no valid answer for {blob} in {self._tries} tries")

    def _answer(self, blob: str) -> tuple[str, str | None]:
        """One line's answer, stripped, or why it is refused."""
        line = self._in.readline(MAX_ANSWER_BYTES + 1)
        if not line:
            raise AskError(f"--ask: standard input ended before an answer for {blob}")
        if not line.endswith(b"\n") and len(line) > MAX_ANSWER_BYTES:
            self._drop_rest(blob)
            return "", f"an answer is at most {MAX_ANSWER_BYTES} bytes"
        try:
            text = line.decode("utf-8").strip()
        except UnicodeDecodeError:
            return "", "not text"
        if not text.isprintable():
            return "", "not a name (control characters)"
        return text, None

    def _drop_rest(self, blob: str) -> None:
        read = MAX_ANSWER_BYTES
        while read < MAX_LINE_BYTES:
            chunk = self._in.readline(64 * 1024)
            if not chunk or chunk.endswith(b"\n"):
                return
            read += len(chunk)
        raise AskError(f"--ask: a line of more than {MAX_LINE_BYTES} bytes for {blob}")


def terminal_asker() -> TerminalAsker:
    """The asker on this process's standard input and output, checked before any work."""
    if sys.stdin is None or sys.stdout is None:
        raise AskError("--ask: standard input or output is closed")
    return TerminalAsker(sys.stdin.buffer, sys.stdout)
