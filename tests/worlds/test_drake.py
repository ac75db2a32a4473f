"""The Drake world end to end: from a rendered image to an inserted piece."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from pydrake.math import RigidTransform

from tamp.domain.actions import Action, ObserveTable, Pick
from tamp.domain.observations import Outcome
from tamp.domain.scene import TABLE_TOP_Z, TABLE_X
from tamp.domain.shapes import PIECE_HEIGHT
from tamp.executive.events import ReplanEvent, ReplanReason
from tamp.executive.loop import ExecutiveConfig, run_episode
from tamp.sim.recording import external_urls
from tamp.worlds.drake import DrakeConfig, DrakeWorld, kit_and_layout

ONE_PIECE_SEED = 7
"""Its one piece is the hexagon, the shape with the widest cavity clearance (2.6 mm)."""
HTN = ExecutiveConfig(planner="tamp-htn", encoding="htn", timeout_s=30.0)


def test_the_layout_is_seeded_and_the_kit_has_its_size() -> None:
    kit, layout = kit_and_layout(3, 5)
    assert (kit, layout) == kit_and_layout(3, 5)
    assert len(kit) == 3 and sorted(p.shape for p in layout) == sorted(kit)


def test_a_one_piece_episode_from_pixels_to_an_inserted_piece(tmp_path: Path) -> None:
    replay = tmp_path / "replay.html"
    with DrakeWorld(DrakeConfig(pieces=1, seed=ONE_PIECE_SEED, record=replay)) as world:
        instance = world.reset()
        assert instance.truth is None and instance.n == 1
        episode = run_episode(world, HTN)
        assert episode.summary.success, episode.summary.failure
        # The push went in by contact, and the piece really fell into the ball (truth).
        (record,) = world.metrics.insertions
        assert record.sensed_in and record.true_in and not record.wrong_cavity
        assert world.sim.truth.in_ball() == {world.sim.pieces[0]}
    html = replay.read_text()
    assert external_urls(html) == []
    assert "animation" in html.lower() and len(html) > 100_000


@pytest.mark.slow
def test_a_dropped_piece_is_replanned_and_still_inserted() -> None:
    dropped: list[str] = []

    def drop(world: DrakeWorld, action: Action, phase: str) -> None:
        if phase == "lifted" and not dropped:
            truth = world.sim.truth
            label = truth.held_piece()
            assert label is not None
            X = truth.piece_pose(label)
            p = X.translation()
            # Out of the fingers (still commanded closed: they close on nothing) onto the table.
            truth.set_piece_pose(
                label,
                RigidTransform([p[0] - 0.03, p[1] + 0.02, TABLE_TOP_Z + PIECE_HEIGHT / 2 + 0.002]),
            )
            world.sim.advance(0.5)
            dropped.append(label)

    with DrakeWorld(DrakeConfig(pieces=1, seed=ONE_PIECE_SEED), fault=drop) as world:
        episode = run_episode(world, HTN)
    assert dropped
    reasons = [e.reason for e in episode.events if isinstance(e, ReplanEvent)]
    assert ReplanReason.GRASP_FAILED in reasons
    assert episode.summary.success and episode.summary.grasp_failures == 1
    assert world.stats.slips == 1  # sensed: the fingers closed on after the lift


@pytest.mark.slow
def test_a_piece_knocked_off_the_table_ends_the_episode_as_lost() -> None:
    def knock_off(world: DrakeWorld, action: Action, phase: str) -> None:
        if phase == "lifted":
            truth = world.sim.truth
            label = truth.held_piece()
            assert label is not None
            # Out of the closed fingers, which close on nothing: a slip the encoders feel.
            truth.set_piece_pose(label, RigidTransform([TABLE_X[1] + 0.3, 0.0, TABLE_TOP_Z]))
            world.sim.advance(0.5)

    with DrakeWorld(DrakeConfig(pieces=1, seed=ONE_PIECE_SEED), fault=knock_off) as world:
        episode = run_episode(world, HTN)
    s = episode.summary
    assert not s.success and "not in sight" in s.failure and s.plans == 1, s.failure
    assert world.stats.slips == 1 and world.stats.lost == 1
    assert [(x["event"], x["where"]) for x in world.metrics.losses] == [
        ("given up", "fallen off the table")
    ]


@pytest.mark.slow
def test_a_jammed_piece_is_set_down_where_it_lay_and_picked_again() -> None:
    with DrakeWorld(DrakeConfig(pieces=1, seed=ONE_PIECE_SEED)) as world:
        world.reset()
        world.execute(ObserveTable())
        (label,) = world.sim.pieces
        lay = world.sim.truth.piece_pose(label).translation()
        assert world.execute(Pick("d1")).success
        jammed = Outcome(False, message="stuck", pose_error=True)
        out = world._set_down("d1", jammed)
        assert out.dropped and out.pose_error and not out.lost, out
        assert world.stats.set_downs == 1 and world.sim.truth.held_piece() is None
        # On the table, flat, where it lay (the experimenter's truth), and picked again.
        X = world.sim.truth.piece_pose(label)
        assert abs(X.translation()[2] - lay[2]) < 2e-3 and X.rotation().matrix()[2, 2] > 0.99
        assert np.linalg.norm(X.translation()[:2] - lay[:2]) < 0.01
        assert world.execute(Pick("d1")).success


@pytest.mark.slow
def test_physics_that_diverge_end_the_episode_as_one_clean_failure() -> None:
    # A non-finite pose is what Drake stops on when the contact solver blows up.
    def blow_up(world: DrakeWorld, action: Action, phase: str) -> None:
        if phase == "lifted":
            label = world.sim.truth.held_piece()
            assert label is not None
            world.sim.truth.set_piece_pose(label, RigidTransform([math.nan, 0.0, 1.0]))

    with DrakeWorld(DrakeConfig(pieces=1, seed=ONE_PIECE_SEED), fault=blow_up) as world:
        episode = run_episode(world, HTN)
    s = episode.summary
    assert not s.success and "the physics diverged" in s.failure, s.failure
    assert world.stats.diverged == 1


def test_tamp_run_drake_writes_the_log_and_replay_and_counts_actions_of_the_plan(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # What `make demo` runs, on one piece: the CLI's progress bar counts the plan's actions.
    from tamp.cli import main

    log, replay = tmp_path / "log.json", tmp_path / "replay.html"
    argv = ["run", "--world", "drake", "--pieces", "1", "--seed", str(ONE_PIECE_SEED)]
    assert main([*argv, "--log", str(log), "--record", str(replay)]) == 0
    out, err = capsys.readouterr()
    logged = json.loads(log.read_text())
    summary = logged["summary"]
    plans = [e for e in logged["events"] if e["kind"] == "plan"]
    assert [(e["planner"], e["encoding"]) for e in plans] == [("tamp-htn", "htn")]
    assert summary["success"] and summary["replans"] == 0
    n = summary["actions"]
    assert f"{n}/{n} " in err  # the bar's last state: every action of the one plan done
    assert "success" in out and str(replay) in out
    assert external_urls(replay.read_text()) == []
