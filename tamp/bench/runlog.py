"""The run log both harnesses keep: JSON lines, one record per finished run, never lost.

Each record is appended the moment its run finishes, flushed and fsynced, so killing an
experiment (``tamp compare``) or an evaluation (``tamp evaluate``) loses at most the runs
in flight; a resumed call reads the log and skips the ``run_id``s already there. A torn
last line (a kill in the middle of a write) is dropped on reading and cut before the next
append.
"""

from __future__ import annotations

import contextlib
import json
import os
from pathlib import Path
from typing import Any, TextIO


def read_runs(path: Path) -> list[dict[str, Any]]:
    """The records of a run log, the first of each ``run_id``; a torn last line is dropped."""
    if not path.exists():
        return []
    out: list[dict[str, Any]] = []
    seen: set[str] = set()
    for line in path.read_text().splitlines():
        try:
            rec = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(rec, dict) and "run_id" in rec and rec["run_id"] not in seen:
            seen.add(rec["run_id"])
            out.append(rec)
    return out


def _repair_tail(path: Path) -> None:
    """Cut a torn last line, so the next append starts on a line of its own."""
    if not path.exists():
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        with path.open("r+b") as f:
            f.truncate(data.rfind(b"\n") + 1)
            f.flush()
            os.fsync(f.fileno())


class RunLog:
    """Append-only JSON lines; every append is flushed and fsynced before it returns."""

    def __init__(self, path: Path) -> None:
        self.path = path
        _repair_tail(path)
        self._file: TextIO = path.open("a", encoding="utf-8")
        _fsync_dir(path.parent)

    def append(self, record: dict[str, Any]) -> None:
        self._file.write(json.dumps(record, separators=(",", ":")) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> RunLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _fsync_dir(path: Path) -> None:
    """Make a new file's directory entry durable too."""
    with contextlib.suppress(OSError):
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
