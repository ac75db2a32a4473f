"""``tamp evaluate --world drake``: Drake episodes on the evaluation's run log, local or Dask."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import pytest

from tamp.bench.episodes import EPISODES_FILE, EpisodeSpec, run_episodes
from tamp.cli.main import main
from tamp.errors import TampError
from tamp.worlds.abstract import FaultConfig

ONE_PIECE_SEED = 7  # the hexagon, as in test_drake.py


def _spec(**kw: object) -> EpisodeSpec:
    return EpisodeSpec(1, ONE_PIECE_SEED, "tamp-htn", "htn", timeout_s=30.0, world="drake", **kw)  # type: ignore[arg-type]


def test_a_drake_spec_refuses_the_abstract_worlds_faults() -> None:
    with pytest.raises(TampError, match="grasp_failure_rate apply to the abstract world only"):
        _spec(faults=FaultConfig(grasp_failure_rate=0.1))
    with pytest.raises(TampError, match="one_per_colour"):
        _spec(one_per_colour=True)
    assert _spec(faults=FaultConfig(wrong_answer_rate=0.2)).world == "drake"


def test_the_world_names_a_drake_episode_and_leaves_abstract_ids_as_they_were() -> None:
    drake, abstract = _spec(), EpisodeSpec(1, ONE_PIECE_SEED, "tamp-htn", "htn", timeout_s=30.0)
    assert drake.run_id.startswith("drake:tamp-htn:htn-s7-")
    assert abstract.run_id == "tamp-htn:htn-s7-" + abstract.run_id.rsplit("-", 1)[1]
    assert drake.run_id.rsplit("-", 1)[1] != abstract.run_id.rsplit("-", 1)[1]
    assert EpisodeSpec.from_json(json.loads(json.dumps(asdict(drake)))) == drake


@pytest.mark.slow
def test_tamp_evaluate_runs_drake_episodes_into_its_run_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "eval"
    argv = ["evaluate", "--world", "drake", "--pieces", "1", "--episodes", "1"]
    argv += ["--seed", str(ONE_PIECE_SEED), "--planners", "tamp-htn", "--no-progress"]
    assert main([*argv, "-o", str(out)]) == 0
    (line,) = (out / EPISODES_FILE).read_text().splitlines()
    record = json.loads(line)
    assert record["spec"]["world"] == "drake" and record["run_id"].startswith("drake:")
    assert record["summary"]["success"], record["summary"]["failure"]
    assert record["summary"]["instance"] == f"drake-n1-s{ONE_PIECE_SEED}"
    assert (out / "report.md").exists()
    assert main([*argv, "-o", str(out), "--resume"]) == 0  # nothing left to run
    assert "0 episodes done, 1 reused" in capsys.readouterr().out


@pytest.mark.slow
def test_drake_episodes_run_on_a_dask_cluster(tmp_path: Path) -> None:
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=1, processes=True, host="127.0.0.1", dashboard_address=":0"
    ) as cluster:
        run = run_episodes(
            [_spec()], tmp_path / "dask", jobs=1, scheduler=cluster.scheduler_address,
            progress=False,
        )  # fmt: skip
    assert not run.lost and run.ran == 1
    (record,) = run.records
    assert record.summary.success, record.summary.failure
    assert record.summary.instance == f"drake-n1-s{ONE_PIECE_SEED}"
