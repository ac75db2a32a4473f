"""Open a replay page in headless Chromium and check what its panel shows.

``check_moments`` seeks the page to chosen moments of the episode (``#step=N``: the middle
of action N) and reads back, from the panel's DOM, the running action, the plan row
highlighted, the belief numbers and the events listed; each is compared with what the log
says of that moment (``expected``), and a screenshot is taken. ``open_time`` measures how
long the page takes to draw its first full frame. The browser is driven over its
DevTools pipe (``tamp.sim.browser.Browser``, which needs no Drake).
"""

from __future__ import annotations

import json
import math
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tamp.errors import TampError
from tamp.replay.model import build_model
from tamp.sim.browser import Browser

SIZE = (1400, 900)
"""The browser window the checks and screenshots use (pixels)."""

READ_PANEL = """(() => {
  const p = document.getElementById("tamp-panel");
  const q = (s, root) => (root || document).querySelector(s);
  const value = (el) => el ? {text: el.textContent, value: el.dataset.value} : null;
  const blobs = {};
  for (const tr of document.querySelectorAll("#tamp-blobs tr[data-blob]")) {
    const b = {ml: value(q("[data-field=ml]", tr)), eta: value(q("[data-field=eta]", tr)),
               S: {}, P: {}, inserted: !!q("[data-field=inserted]", tr)};
    for (const s of tr.querySelectorAll("[data-shape]")) {
      b.S[s.dataset.shape] = value(q("[data-field=S]", s));
      b.P[s.dataset.shape] = value(q("[data-field=P]", s));
    }
    blobs[tr.dataset.blob] = b;
  }
  const events = Array.from(document.querySelectorAll("#tamp-event-list li"))
    .filter((li) => getComputedStyle(li).display !== "none").map((li) => li.textContent);
  const running = q("#tamp-plan-list li.running");
  return {
    step: p.dataset.step, display_time: Number(p.dataset.displayTime),
    meshcat_time: p.dataset.meshcatTime === undefined ? null : Number(p.dataset.meshcatTime),
    running: q("[data-field=running]").textContent,
    plan_title: q("[data-field=plan-title]").textContent,
    plan_running: running ? running.textContent : null,
    eps_xyz: value(q("#tamp-levels [data-field=eps_xyz]")),
    eps_rot: value(q("#tamp-levels [data-field=eps_rot]")),
    threshold: value(q("#tamp-levels [data-field=threshold]")),
    blobs: blobs, events_shown: events.length, last_events: events.slice(-4),
  };
})()"""


@dataclass(frozen=True)
class Moment:
    label: str
    step: int
    action: str


@dataclass(frozen=True)
class MomentCheck:
    moment: Moment
    shown: dict[str, Any]
    problems: tuple[str, ...]
    screenshot: Path | None = None

    @property
    def ok(self) -> bool:
        return not self.problems


@dataclass(frozen=True)
class OpenTime:
    """How long the page took to open: first full frame, ms after navigation start."""

    first_frame_ms: tuple[float, ...]
    scene_loaded_ms: tuple[float, ...] = field(default=())
    cpu_s: tuple[float, ...] = field(default=())
    """Chromium's CPU time (all its processes) from navigation to the first frame: what the
    opening costs whatever else the machine is doing."""

    @property
    def median_ms(self) -> float:
        return statistics.median(self.first_frame_ms)


def pick_moments(model: dict[str, Any]) -> list[Moment]:
    """A table look (the last before the first pick), the first question, and the first
    insertion after it (or the first insertion); kinds the episode lacks are left out."""
    actions = model["actions"]
    out: list[Moment] = []
    first_pick = next((a["step"] for a in actions if a["action"].startswith("pick(")), None)
    looks = [a for a in actions if a["action"] == "observe_table"]
    looks = [a for a in looks if first_pick is None or a["step"] < first_pick] or looks
    if looks:
        out.append(Moment("table look", looks[-1]["step"], looks[-1]["action"]))
    question = next((a for a in actions if a["action"].startswith("receive_feedback(")), None)
    if question is not None:
        out.append(Moment("question", question["step"], question["action"]))
    after = question["step"] if question is not None else 0
    inserts = [a for a in actions if a["action"].startswith("insert(")]
    insert = next((a for a in inserts if a["step"] > after), inserts[0] if inserts else None)
    if insert is not None:
        out.append(Moment("insertion", insert["step"], insert["action"]))
    return out


def expected(model: dict[str, Any], step: int) -> dict[str, Any]:
    """What the panel must show in the middle of action ``step``, from the model (the log)."""
    action = next(a for a in model["actions"] if a["step"] == step)
    d = (action["d0"] + action["d1"]) / 2
    s = action["s0"] + (action["s1"] - action["s0"]) * 0.5 * (action["d1"] > action["d0"])
    belief = [b for b in model["beliefs"] if b["d"] <= d + 1e-9][-1]
    events = [e["text"] for e in model["entries"] if e["d"] <= d + 1e-9]
    plan = [p for p in model["plans"] if p["d"] <= d + 1e-9][-1]
    return {"action": action, "sim_time": s, "belief": belief, "events": events, "plan": plan}


def _close(text: str, value: float, digits: int) -> bool:
    """``text`` (as displayed) is ``value`` rounded to ``digits`` decimals or significant
    digits (negative ``digits``)."""
    try:
        shown = float(text)
    except ValueError:
        return False
    if digits < 0:
        return math.isclose(shown, float(f"{value:.{-digits}g}"), rel_tol=1e-9, abs_tol=1e-12)
    return abs(shown - round(value, digits)) < 10**-digits / 2 + 1e-12


def compare(shown: dict[str, Any], want: dict[str, Any], clock: bool) -> list[str]:
    """The differences between what the panel showed and what the log says."""
    problems = []
    action, belief = want["action"], want["belief"]
    if shown["running"] != f"{action['step']}. {action['action']}":
        problems.append(f"running {shown['running']!r}, not {action['step']}. {action['action']}")
    plan_action = want["plan"]["actions"][action["pos"]]
    if shown["plan_running"] != plan_action or plan_action != action["action"]:
        problems.append(f"plan row highlighted {shown['plan_running']!r}, not {plan_action!r}")
    for name, digits in (("eps_xyz", -3), ("eps_rot", -3), ("threshold", 3)):
        cell = shown[name]
        if cell is None or float(cell["value"]) != belief[name]:
            problems.append(f"{name} shown {cell}, the log has {belief[name]}")
        elif not _close(cell["text"], belief[name], digits):
            problems.append(f"{name} displayed {cell['text']!r} for {belief[name]}")
    for blob, b in belief["blobs"].items():
        row = shown["blobs"].get(blob)
        if row is None:
            problems.append(f"no row for {blob}")
            continue
        if float(row["eta"]["value"]) != b["eta"] or not _close(row["eta"]["text"], b["eta"], 3):
            problems.append(f"{blob}: eta shown {row['eta']}, the log has {b['eta']}")
        if row["ml"]["value"] != b["ml_shape"]:
            problems.append(
                f"{blob}: shape shown {row['ml']['value']}, the log has {b['ml_shape']}"
            )
        for key, values in (("S", b["similarity"]), ("P", b["probability"])):
            for shape, v in values.items():
                cell = row[key].get(shape)
                if cell is None or float(cell["value"]) != v or not _close(cell["text"], v, 2):
                    problems.append(f"{blob}: {key}[{shape}] shown {cell}, the log has {v}")
    for blob in belief["inserted"]:
        if not shown["blobs"].get(blob, {}).get("inserted"):
            problems.append(f"{blob} not shown as inserted")
    if shown["events_shown"] != len(want["events"]):
        problems.append(f"{shown['events_shown']} events listed, the log has {len(want['events'])}")
    elif shown["last_events"] != want["events"][-4:]:
        problems.append(f"last events {shown['last_events']}, not {want['events'][-4:]}")
    if clock:
        t = shown["meshcat_time"]
        if t is None or abs(t - want["sim_time"]) > 2e-3:
            problems.append(f"Meshcat's animation at {t} s, not {want['sim_time']:.3f} s")
    return problems


def _wait_settled(browser: Browser, step: int, clock: bool, timeout: float) -> None:
    """Until the panel shows action ``step`` and (with a scene) Meshcat went there too."""
    p = "document.getElementById('tamp-panel')"
    ready = f"!!{p} && {p}.dataset.step === '{step}'"
    if clock:
        ready += " && document.body.dataset.firstFrameMs !== undefined"
        ready += f" && {p}.dataset.meshcatTime !== undefined"
    browser.wait_for(ready, timeout)
    time.sleep(0.4)  # a few frames: Meshcat draws the pose it was sent to


def check_moments(
    page: Path,
    log: dict[str, Any],
    moments: list[Moment] | None = None,
    shots: Path | None = None,
    timeout: float = 120.0,
) -> list[MomentCheck]:
    """Seek ``page`` to each moment (default ``pick_moments``) and compare its panel with
    the log ``log``; with ``shots``, a PNG of each moment goes there."""
    model = build_model(log)
    chosen = pick_moments(model) if moments is None else moments
    if not chosen:
        raise TampError(f"{page}: the episode has no moment to check")
    out = []
    with Browser(SIZE, timeout) as browser:
        for i, m in enumerate(chosen):
            if i == 0:
                browser.open(page, f"step={m.step}")
            else:
                browser.evaluate(f"location.hash = 'step={m.step}'")
            _wait_settled(browser, m.step, model["clock"], timeout)
            shown = browser.evaluate(READ_PANEL)
            problems = compare(shown, expected(model, m.step), model["clock"])
            png = None
            if shots is not None:
                png = browser.screenshot(shots / f"{m.label.replace(' ', '-')}.png")
            out.append(MomentCheck(m, shown, tuple(problems), png))
    return out


def open_time(page: Path, runs: int = 3, timeout: float = 120.0) -> OpenTime:
    """The page's first full frame (ms after navigation start), in ``runs`` fresh browsers."""
    first, loaded, cpu = [], [], []
    for _ in range(runs):
        with Browser(SIZE, timeout) as browser:
            before = browser.cpu_seconds()
            browser.open(page, "t=0")
            raw = browser.wait_for("document.body && document.body.dataset.firstFrameMs", timeout)
            cpu.append(browser.cpu_seconds() - before)
            first.append(float(raw))
            scene = browser.evaluate("document.body.dataset.sceneLoadedMs || null")
            if scene is not None:
                loaded.append(float(scene))
    return OpenTime(tuple(first), tuple(loaded), tuple(cpu))


def shown_json(check: MomentCheck) -> str:
    """What the panel showed at a moment, as indented JSON (for a report)."""
    return json.dumps(check.shown, indent=1)
