"""Monte Carlo evaluation: parallel map, seeded episodes on a resumable run log, report,
plots and the CLI."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path

import pytest

from tamp.bench.episode_report import compare_guesses, render_report, summarise, write_report
from tamp.bench.episodes import (
    EPISODES_FILE,
    EpisodeRecord,
    EpisodeSpec,
    evaluate,
    make_instance,
    run_episodes,
)
from tamp.bench.executors import map_values
from tamp.bench.runlog import read_runs
from tamp.cli.episodes import add_evaluate_parser, add_run_parser, run_evaluate, run_run
from tamp.errors import TampError
from tamp.io import OutputError
from tamp.worlds.abstract import FaultConfig

TIMING = ("planning_time_s", "wall_time_s")


def _square(x: int) -> int:
    return x * x


def _untimed(r: EpisodeRecord) -> dict[str, object]:
    d = asdict(r.summary)
    return {k: v for k, v in d.items() if k not in TIMING}


def test_map_values_with_two_jobs_gives_the_results_of_one() -> None:
    items = list(range(20))
    assert sorted(map_values(_square, items, jobs=2)) == list(map_values(_square, items))


def test_parallel_episodes_equal_serial_ones() -> None:
    specs = [
        EpisodeSpec(pieces=2, seed=s, faults=FaultConfig(wrong_answer_rate=0.2)) for s in (1, 2)
    ]
    serial = evaluate(specs, jobs=1, progress=False)
    parallel = evaluate(specs, jobs=2, progress=False)
    assert [_untimed(r) for r in serial] == [_untimed(r) for r in parallel]
    assert all(r.summary.success for r in serial)


def test_one_piece_per_colour_keeps_four_pieces_of_distinct_colours() -> None:
    inst = make_instance(EpisodeSpec(pieces=0, seed=3, one_per_colour=True))
    assert sorted(b.colour for b in inst.blobs) == ["blue", "green", "red", "yellow"]
    assert inst.truth is not None and len(inst.truth.blobs) == 4
    assert make_instance(EpisodeSpec(pieces=3, seed=3)).n == 3


def _fake(seed: int, guess: str, success: bool, cost: float) -> EpisodeRecord:
    from tamp.executive.events import EpisodeSummary

    summary = EpisodeSummary(
        "x", 2, "fast-downward", "classical", success, "" if success else "budget", cost, cost,
        1, 0, 1 if guess == "any" else 0, 10, 8, 4, 0, 0, 0, 0, 0.5, 1.0,
    )  # fmt: skip
    spec = EpisodeSpec(pieces=2, seed=seed, feedback_guess=guess)  # type: ignore[arg-type]
    return EpisodeRecord(spec, summary)


def test_report_statistics_and_the_guess_comparison() -> None:
    records = [_fake(s, g, s != 2 or g == "ml", 10.0 + s + (g == "any")) for s in (1, 2, 3)
               for g in ("ml", "any")]  # fmt: skip
    stats = {g.feedback_guess: g for g in summarise(records)}
    assert stats["ml"].successes == 3 and stats["any"].successes == 2
    assert stats["ml"].mean_cost == pytest.approx(12.0)
    (c,) = compare_guesses(records)
    assert c.seeds == 3 and c.both_succeeded == 2
    assert c.cost_ml == pytest.approx(12.0) and c.cost_any == pytest.approx(13.0)
    text = render_report(records, "T")
    assert "| planner |" in text and "ml versus any" in text and "budget" in text


def test_write_report_writes_markdown_and_a_plot(tmp_path: Path) -> None:
    records = [_fake(s, "ml", True, 10.0 + s) for s in range(3)]
    paths = write_report(records, tmp_path, "T", wall_time_s=1.0)
    names = {p.name for p in paths}
    assert names == {"report.md", "summary.png"}
    assert "Wall time of the whole run: 1.0 s" in (tmp_path / "report.md").read_text()
    assert (tmp_path / "summary.png").stat().st_size > 1000


def test_a_record_reads_back_from_its_run_log_line() -> None:
    spec = EpisodeSpec(
        pieces=2, seed=4, faults=FaultConfig(wrong_answer_rate=0.1, poor_grasp_factor=(0.3, 0.4)),
        colours=("red", "blue"),
    )  # fmt: skip
    record = EpisodeRecord(spec, _fake(4, "ml", True, 11.0).summary, {"summary": {}})
    line = json.loads(json.dumps(record.to_json()))
    assert line["run_id"] == spec.run_id and EpisodeRecord.from_json(line) == record
    assert spec.run_id != EpisodeSpec(pieces=2, seed=4).run_id  # every field counts


def test_run_episodes_appends_each_episode_and_resume_runs_only_the_missing(
    tmp_path: Path,
) -> None:
    specs = [EpisodeSpec(pieces=1, seed=s) for s in (1, 2, 3)]
    first = run_episodes(specs[:2], tmp_path, progress=False)
    assert (first.ran, first.reused, first.lost) == (2, 0, ())
    log = tmp_path / EPISODES_FILE
    before = log.read_text()
    assert [r["run_id"] for r in read_runs(log)] == [s.run_id for s in specs[:2]]
    with pytest.raises(OutputError, match="--resume"):
        run_episodes(specs, tmp_path, progress=False)
    again = run_episodes(specs, tmp_path, resume=True, progress=False)
    assert (again.ran, again.reused) == (1, 2)
    assert log.read_text().startswith(before) and len(read_runs(log)) == 3
    assert [r.spec for r in again.records] == specs
    assert again.records[:2] == first.records  # read back, not rerun
    assert again.total_wall_time_s >= first.total_wall_time_s
    fresh = run_episodes(specs[:1], tmp_path, force=True, progress=False)
    assert fresh.ran == 1 and len(read_runs(log)) == 1
    with pytest.raises(TampError, match="twice"):
        run_episodes(specs[:1] * 2, tmp_path / "other", progress=False)


def test_resume_refuses_a_folder_that_is_not_an_evaluation(tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(OutputError, match="cannot resume"):
        run_episodes([EpisodeSpec(pieces=1, seed=1)], tmp_path, resume=True, progress=False)
    assert not (tmp_path / EPISODES_FILE).exists()


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="tamp")
    sub = parser.add_subparsers(dest="command")
    add_run_parser(sub)
    add_evaluate_parser(sub)
    return parser


def test_tamp_run_prints_a_timeline_and_writes_the_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "ep.json"
    args = _parser().parse_args(
        ["run", "--pieces", "1", "--seed", "2", "--grasp-failure-rate", "0.3", "--log", str(log)]
    )
    assert run_run(args) == 0
    out = capsys.readouterr().out
    assert "== plan 1" in out and "episode gen-n1-s2: success" in out
    data = json.loads(log.read_text())
    assert data["summary"]["success"] and data["events"][0]["kind"] == "plan"


def test_tamp_evaluate_writes_its_report(tmp_path: Path) -> None:
    argv = ["evaluate", "--pieces", "1", "--episodes", "2", "--wrong-answer-rate", "0,0.5",
            "--jobs", "2", "-o", str(tmp_path), "--no-progress"]  # fmt: skip
    assert run_evaluate(_parser().parse_args(argv)) == 0
    report = (tmp_path / "report.md").read_text()
    assert "wrong 0.5" in report and "wrong 0," in report
    assert len((tmp_path / "episodes.jsonl").read_text().splitlines()) == 4
    assert run_evaluate(_parser().parse_args([*argv, "--resume"])) == 0  # nothing left to run
    assert len((tmp_path / "episodes.jsonl").read_text().splitlines()) == 4


def test_a_failed_episode_keeps_its_log_and_the_instance_it_could_not_plan(
    tmp_path: Path,
) -> None:
    spec = EpisodeSpec(pieces=1, seed=1, planner="fast-downward", max_replans=0,
                       faults=FaultConfig(grasp_failure_rate=1.0))  # fmt: skip
    (record,) = run_episodes([spec], tmp_path, progress=False).records
    assert not record.summary.success and record.log is not None
    (line,) = read_runs(tmp_path / EPISODES_FILE)
    assert line["log"] == json.loads(json.dumps(record.log))  # a resumed report has it too
    write_report([record], tmp_path)
    (log,) = (tmp_path / "failed").iterdir()
    assert json.loads(log.read_text())["summary"]["failure"].startswith("replanning budget")


def test_evaluate_resumes_after_sigkill_losing_and_duplicating_nothing(
    tmp_path: Path, kill_after: Callable[..., str], resume: Callable[..., tuple[str, list[str]]]
) -> None:
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "tamp", "evaluate", "--pieces", "1", "--episodes", "4",
           "-o", str(out), "--no-progress"]  # fmt: skip
    log = out / EPISODES_FILE
    before = kill_after(cmd, log, 1, 90)
    done_before = len(read_runs(log))
    assert 1 <= done_before < 4

    stdout, ids = resume(cmd, log, before, 180)
    assert len(ids) == 4
    assert f"{4 - done_before} episodes done, {done_before} reused" in stdout
    assert "4 episodes in the abstract world" in (out / "report.md").read_text()
