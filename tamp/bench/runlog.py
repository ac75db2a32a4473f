"""The run log both harnesses keep: JSON lines, one record per finished run, never lost.

Each record is appended the moment its run finishes, flushed and fsynced, so killing an
experiment (``tamp compare``) or an evaluation (``tamp evaluate``) loses at most the runs
in flight; a resumed call reads the log and skips the ``run_id``s already there. A torn
last line (a kill in the middle of a write) is dropped on reading and cut before the next
append.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, TextIO, TypeVar

from tqdm import tqdm

from tamp.bench.executors import Done
from tamp.io import fsync_path

V = TypeVar("V")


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
        fsync_path(path.parent)  # the new file's directory entry too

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


def progress_bar(total: int, desc: str, unit: str, reused: int, enabled: bool) -> tqdm[Any]:
    """A harness call's bar: the runs still to do, and how many the log held already."""
    desc += f" ({reused} done before)" if reused else ""
    return tqdm(
        total=total, desc=desc, unit=unit, disable=not enabled, file=sys.stderr,
        dynamic_ncols=True,
    )  # fmt: skip


def log_as_finished(
    path: Path,
    finished: Iterable[Done[Any, V]],
    bar: tqdm[Any],
    to_record: Callable[[V], dict[str, Any]],
    succeeded: Callable[[V], bool],
    ok_label: str,
) -> tuple[dict[str, V], list[str]]:
    """Append each finished run's record to the run log at ``path`` the moment it comes, and
    move ``bar`` with the counts (a run that could not execute counts as failed). Returns the
    new values by ``run_id`` (the items' attribute), and the runs that could not execute as
    ``"run_id: error"``: they are not logged, so a resumed call runs them again."""
    new: dict[str, V] = {}
    lost: list[str] = []
    counts = {ok_label: 0, "failed": 0}
    with RunLog(path) as log, bar:
        for done in finished:
            run_id = done.item.run_id
            if done.value is None:
                lost.append(f"{run_id}: {done.error}")
                counts["failed"] += 1
            else:
                log.append(to_record(done.value))
                new[run_id] = done.value
                counts[ok_label if succeeded(done.value) else "failed"] += 1
            bar.set_postfix(counts, refresh=False)
            bar.update(1)
    return new, lost
