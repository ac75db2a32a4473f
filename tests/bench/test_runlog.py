"""The run log of both harnesses: appends survive a torn line, duplicates are read once."""

from __future__ import annotations

from pathlib import Path

from tamp.bench.runlog import RunLog, read_runs


def test_run_log_survives_a_torn_line(tmp_path: Path) -> None:
    path = tmp_path / "runs.jsonl"
    path.write_text('{"run_id": "a"}\n{"run_id": "b"}\n{"run_id": "c", "sta')
    assert [r["run_id"] for r in read_runs(path)] == ["a", "b"]
    with RunLog(path) as log:
        log.append({"run_id": "c"})
        log.append({"run_id": "a"})  # a duplicate line is read once
    assert [r["run_id"] for r in read_runs(path)] == ["a", "b", "c"]
    assert path.read_text().count("\n") == 4
