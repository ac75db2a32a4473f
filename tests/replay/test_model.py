"""The replay model read from an episode log: belief events on the log, one clock that maps
every action to display and simulated time, the same lines as the text timeline, and a
clear exit 2 for a log that is empty, truncated or not one."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pytest

from tamp.cli.main import main
from tamp.domain.generate import generate
from tamp.executive.events import Episode
from tamp.executive.loop import ExecutiveConfig, run_episode
from tamp.executive.timeline import format_timeline
from tamp.replay.model import HOLD_ACTION_S, LogError, build_model, moment, read_log
from tamp.worlds.abstract import AbstractWorld, FaultConfig


@pytest.fixture(scope="module")
def episode() -> Episode:
    """Four pieces with wrong answers and missed grasps: questions, failures and replans."""
    inst = generate(4, 3, None, 0.1)
    world = AbstractWorld(inst, 3, FaultConfig(0.1, 0.3, 0.2, 0.1))
    return run_episode(world, ExecutiveConfig(planner="fast-downward", timeout_s=30))


@pytest.fixture(scope="module")
def log_file(episode: Episode, tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("log") / "episode.json"
    episode.write(path)
    return path


def test_a_belief_event_follows_every_plan_and_every_action(log_file: Path) -> None:
    events = json.loads(log_file.read_text())["events"]
    kinds = [e["kind"] for e in events]
    assert kinds[0] == "plan" and kinds[1] == "belief" and kinds[-1] == "end"
    for i, e in enumerate(events):
        if e["kind"] == "action":  # its outcome, then the belief after it (or a replan)
            rest = kinds[i + 1 :]
            assert "belief" in rest[: rest.index("action")] if "action" in rest else True
        if e["kind"] == "observation" and e["sensor"] == "table":
            after = next(b for b in events[i:] if b["kind"] == "belief")
            assert after["eps_xyz"] == e["values"]["eps_xyz"]
        if e["kind"] == "observation" and e["sensor"] == "show":
            after = next(b for b in events[i:] if b["kind"] == "belief")
            blob = after["blobs"][e["values"]["blob"]]
            assert after["eps_rot"] == e["values"]["eps_rot"]
            assert blob["eta"] == e["values"]["eta"] and blob["ml_shape"] == e["values"]["ml_shape"]
    beliefs = [e for e in events if e["kind"] == "belief"]
    assert all(b["sim_time_s"] is None for b in beliefs)  # the abstract world keeps no clock
    for b in beliefs:
        assert b["threshold"] == 0.75 or 0 < b["threshold"] < 1
        for row in b["blobs"].values():
            assert sum(row["probability"].values()) == pytest.approx(1.0, abs=1e-6)


def test_the_model_has_one_monotone_clock(log_file: Path) -> None:
    model = build_model(read_log(log_file))
    assert model["clock"] is False and model["duration"] > 0
    segments = model["segments"]
    for (d0, d1, s0, s1, _), (n0, *_rest) in itertools.pairwise(segments):
        assert d0 < d1 and s0 <= s1 and n0 == pytest.approx(d1)
    actions = model["actions"]
    assert [a["step"] for a in actions] == list(range(1, len(actions) + 1))
    for a in actions:  # no simulated time here: every action is held the same display time
        assert a["d1"] - a["d0"] == pytest.approx(HOLD_ACTION_S) and a["s0"] == a["s1"] == 0
        assert (
            model["plans"][[p["index"] for p in model["plans"]].index(a["plan"])]["actions"][
                a["pos"]
            ]
            == a["action"]
        )
    assert moment(model, 3) == pytest.approx((actions[2]["d0"] + actions[2]["d1"]) / 2)
    assert [b["d"] for b in model["beliefs"]] == sorted(b["d"] for b in model["beliefs"])


def test_the_page_lists_the_text_timeline_line_for_line(episode: Episode, log_file: Path) -> None:
    model = build_model(read_log(log_file))
    assert "\n".join(e["text"] for e in model["entries"]) == format_timeline(episode)
    classes = {e["cls"] for e in model["entries"]}
    assert {"plan", "replan", "question", "answer", "table", "show", "end"} <= classes


def _bad_logs(good: Path, folder: Path) -> dict[str, tuple[Path, str]]:
    text = good.read_text()
    log = json.loads(text)
    cases = {
        "empty": ("", "empty file"),
        "truncated": (text[: len(text) // 2], "truncated: its JSON stops early"),
        "foreign": (json.dumps({"name": "x", "blobs": []}), "not an episode log"),
        "not json": ("[project]\nname = 'tamp'\n", "not JSON, so not an episode log"),
        "no end": (json.dumps({**log, "events": log["events"][:-1]}), "truncated: the last"),
        "unknown kind": (
            json.dumps({**log, "events": [{"kind": "teleport"}, *log["events"]]}),
            "events[0]: unknown event kind 'teleport'",
        ),
    }
    out = {}
    for name, (content, why) in cases.items():
        path = folder / f"{name.replace(' ', '-')}.json"
        path.write_text(content)
        out[name] = (path, why)
    return out


def test_a_bad_log_is_one_line_naming_the_file(log_file: Path, tmp_path: Path) -> None:
    for name, (path, why) in _bad_logs(log_file, tmp_path).items():
        with pytest.raises(LogError) as e:
            read_log(path)
        assert str(path) in str(e.value) and why in str(e.value), name
    with pytest.raises(LogError, match="no such file"):
        read_log(tmp_path / "missing.json")


def test_tamp_replay_exits_2_on_a_bad_log_and_writes_nothing(
    log_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "page.html"
    for name, (path, why) in _bad_logs(log_file, tmp_path).items():
        assert main(["replay", str(path), "-o", str(out)]) == 2, name
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and str(path) in err and why in err, (name, err)
        assert not out.exists()
    scene = tmp_path / "scene.html"
    scene.write_text("<html><body>not meshcat</body></html>")
    assert main(["replay", str(log_file), "--scene", str(scene), "-o", str(out)]) == 2
    assert "not a Meshcat replay page" in capsys.readouterr().err
    assert main(["replay", str(log_file), "-o", str(out)]) == 0
    assert "the panel alone" in capsys.readouterr().out and out.stat().st_size > 10_000
