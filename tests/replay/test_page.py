"""The replay page: self-contained, rebuilt from itself, and in headless Chromium showing at
each chosen moment the action, the belief numbers and the events the log has there (read
from the panel's DOM). A recorded Drake episode also moves Meshcat's animation there."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

from tamp.cli.main import main
from tamp.domain.generate import generate
from tamp.executive.loop import ExecutiveConfig, run_episode
from tamp.replay.check import check_moments, open_time, pick_moments
from tamp.replay.model import build_model, read_log
from tamp.replay.page import BEGIN, END, compose, strip_panel
from tamp.sim.browser import Browser, chromium
from tamp.worlds.abstract import AbstractWorld, FaultConfig

needs_chromium = pytest.mark.skipif(
    chromium() is None, reason="chromium is not installed (apt-get install chromium)"
)
_URL = re.compile(r"https?://")


@pytest.fixture(scope="module")
def ten(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """A ten-piece abstract episode (it asks questions), its log and its page."""
    folder = tmp_path_factory.mktemp("ten")
    world = AbstractWorld(generate(10, 1, None, 0.1), 1, FaultConfig(0.1, 0.2, 0.1))
    run_episode(world, ExecutiveConfig(planner="fast-downward", timeout_s=60)).write(
        folder / "log.json"
    )
    assert main(["replay", str(folder / "log.json"), "-o", str(folder / "page.html")]) == 0
    return folder / "log.json", folder / "page.html"


def test_the_page_is_self_contained_and_rebuilds_from_itself(ten: tuple[Path, Path]) -> None:
    log, page = ten
    html = page.read_text()
    assert not _URL.search(html) and "<script src" not in html and "<link" not in html
    assert html.count(BEGIN) == 1 and html.count(END) == 1
    model = build_model(read_log(log))
    assert strip_panel(compose(model, None)) == strip_panel(html)
    fake_scene = "<html><body><script>var viewer = new MeshCat.Viewer(x);</script></body></html>"
    with pytest.raises(Exception, match="no simulated times"):
        compose(model, fake_scene)


@needs_chromium
def test_chromium_shows_each_moment_as_the_log_has_it(
    ten: tuple[Path, Path], tmp_path: Path
) -> None:
    log, page = ten
    data = read_log(log)
    moments = pick_moments(build_model(data))
    assert [m.label for m in moments] == ["table look", "question", "insertion"]
    checks = check_moments(page, data, shots=tmp_path)
    for c in checks:
        assert c.ok, (c.moment, c.problems)
        assert c.screenshot is not None and c.screenshot.stat().st_size > 20_000
    question = checks[1].shown
    assert question["running"].endswith(moments[1].action)
    assert question["last_events"][-1].strip().startswith(f"{moments[1].step}  receive_feedback(")
    assert open_time(page, runs=1).median_ms > 0


@pytest.mark.slow
@needs_chromium
def test_a_drake_episode_page_moves_meshcat_to_each_moment(tmp_path: Path) -> None:
    """tamp run --world drake writes the page with the panel; the arms go where the log says."""
    record, log = tmp_path / "episode.html", tmp_path / "log.json"
    argv = ["run", "--world", "drake", "--pieces", "1", "--seed", "0", "--quiet"]
    assert main([*argv, "--record", str(record), "--log", str(log)]) == 0
    data = read_log(log)
    model = build_model(data)
    assert model["clock"] and model["sim_duration"] > 5
    moving = [a for a in model["actions"] if a["s1"] > a["s0"]]
    assert moving and all(a["d1"] - a["d0"] >= a["s1"] - a["s0"] - 1e-9 for a in moving)
    html = record.read_text()
    assert html.count(BEGIN) == 1 and "new MeshCat.Viewer(" in html
    checks = check_moments(record, data, shots=tmp_path)
    assert {c.moment.label for c in checks} == {"table look", "insertion"}  # one piece: no question
    for c in checks:
        assert c.ok, (c.moment, c.problems)
    insertion = next(c for c in checks if c.moment.label == "insertion")
    assert insertion.shown["meshcat_time"] > 5  # the arms are well into the episode
    _meshcat_leads(record, model)
    rebuilt = tmp_path / "again.html"  # tamp replay rebuilds the page from itself
    assert main(["replay", str(log), "--scene", str(record), "-o", str(rebuilt)]) == 0
    assert strip_panel(rebuilt.read_text()) == strip_panel(html)


def _meshcat_leads(page: Path, model: dict[str, Any]) -> None:
    """Meshcat's own time slider and play button move the panel: scrubbed to the middle of
    the longest action, the panel shows that action; played, the panel's clock runs."""
    longest = max(model["actions"], key=lambda a: a["s1"] - a["s0"])
    sim = (longest["s0"] + longest["s1"]) / 2
    panel = "document.getElementById('tamp-panel')"
    with Browser() as browser:
        browser.open(page, "step=1")
        browser.wait_for(f"!!{panel} && {panel}.dataset.meshcatTime !== undefined", 120)
        browser.evaluate(f"viewer.animator.time = {sim}; viewer.animator.seek({sim}); 0")
        browser.wait_for(f"{panel}.dataset.step === '{longest['step']}'", 10)
        assert browser.evaluate(f"{panel}.dataset.running") == longest["action"]
        before = float(browser.evaluate(f"{panel}.dataset.displayTime"))
        browser.evaluate("viewer.animator.play(); 0")
        browser.wait_for(f"Number({panel}.dataset.displayTime) > {before + 0.2}", 10)
        browser.evaluate("viewer.animator.pause(); 0")
