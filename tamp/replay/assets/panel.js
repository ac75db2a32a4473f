/* The tamp replay panel: the plan, belief and events of an episode on one clock with
   Meshcat's animation. The model and its clock are described in tamp/replay/model.py:
   display time d runs through segments [d0, d1, s0, s1, label]; s is simulated time,
   which is Meshcat's animation time. The page opens playing, or paused at the moment its
   address names: #step=N (the middle of action N), #t=SECONDS (display time) or
   #sim=SECONDS. Meshcat's own play, pause and time controls move the panel too. */
(function () {
  "use strict";
  const $ = (id) => document.getElementById(id);
  const model = JSON.parse($("tamp-episode").textContent);
  const panel = $("tamp-panel");
  const D = model.duration;
  const segs = model.segments;
  const acts = model.actions;
  const plans = model.plans;
  const beliefs = model.beliefs;
  const entries = model.entries;
  const mc = (typeof viewer !== "undefined" && viewer && viewer.animator) ? viewer : null;

  // ---------------------------------------------------------------- first frame drawn
  // The first render after every scene command embedded in the page was handled.
  function markFirstFrame() {
    if (!("firstFrameMs" in document.body.dataset)) {
      document.body.dataset.firstFrameMs = performance.now().toFixed(1);
    }
  }
  if (mc) {
    const expected = Number(panel.dataset.sceneCommands || 0);
    let handled = 0;
    const handle = mc.handle_command_bytearray.bind(mc);
    mc.handle_command_bytearray = function (bytes) {
      const out = handle(bytes);
      handled += 1;
      if (handled === expected) document.body.dataset.sceneLoadedMs = performance.now().toFixed(1);
      return out;
    };
    const render = mc.render.bind(mc);
    mc.render = function () {
      render();
      if (handled >= expected) markFirstFrame();
    };
  } else {
    requestAnimationFrame(() => requestAnimationFrame(markFirstFrame));
  }

  // ---------------------------------------------------------------- the clock
  function lastAtOrBefore(list, key, d) {
    let lo = 0, hi = list.length - 1, found = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (list[mid][key] <= d + 1e-9) { found = mid; lo = mid + 1; } else { hi = mid - 1; }
    }
    return found;
  }
  const segStarts = segs.map((s) => ({ d: s[0] }));
  function displayToSim(d) {
    const i = lastAtOrBefore(segStarts, "d", d);
    if (i < 0) return segs.length ? segs[0][2] : 0;
    const [d0, d1, s0, s1] = segs[i];
    if (d1 <= d0 || d >= d1) return d >= d1 ? s1 : s0;
    return s0 + (s1 - s0) * (d - d0) / (d1 - d0);
  }
  function simToDisplay(s, hint) {
    if (Math.abs(displayToSim(hint) - s) < 1e-4) return hint;  // within a held moment
    for (const [d0, d1, s0, s1] of segs) {
      if (s1 > s0 && s >= s0 && s < s1) return d0 + (d1 - d0) * (s - s0) / (s1 - s0);
    }
    let d = 0;
    for (const [d0, d1, s0] of segs) if (s0 <= s) d = (s >= model.sim_duration) ? d1 : d0;
    return s >= model.sim_duration ? D : d;
  }

  // ---------------------------------------------------------------- rendering
  const fmt = (v, n) => (v === null || v === undefined) ? "-" : Number(v).toFixed(n);
  const esc = (t) => String(t).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;",
    ">": "&gt;", '"': "&quot;" }[c]));
  const blobOrder = (a, b) => (parseInt(a.replace(/\D+/g, ""), 10) || 0) -
    (parseInt(b.replace(/\D+/g, ""), 10) || 0) || a.localeCompare(b);

  function bar(fraction, mark, over) {
    const w = Math.max(0, Math.min(1, fraction)) * 100;
    const m = mark === null ? "" : `<b style="left:${(Math.max(0, Math.min(1, mark)) * 100).toFixed(1)}%"></b>`;
    return `<span class="tamp-bar${over ? " over" : ""}"><i style="width:${w.toFixed(1)}%"></i>${m}</span>`;
  }
  const logFraction = (v) => v <= 0 ? 0 : (Math.log10(v) + 3) / 3;  // 1e-3 .. 1
  function num(field, value, digits, extra) {
    return `<span class="tamp-num" data-field="${field}" data-value="${value}"${extra || ""}>` +
      `${digits === "p" ? Number(value).toPrecision(3) : fmt(value, digits)}</span>`;
  }

  function renderBelief(b) {
    const epsMax = b.eps_max === undefined ? null : b.eps_max;
    const level = (name, v) => `<div><span class="tamp-label">${name}</span>` +
      bar(logFraction(v), epsMax === null ? null : logFraction(epsMax), epsMax !== null && v > epsMax) +
      ` ${num(name, v, "p")}</div>`;
    $("tamp-levels").innerHTML = level("eps_xyz", b.eps_xyz) + level("eps_rot", b.eps_rot) +
      `<div><span class="tamp-label">ask at</span>eta &ge; ${num("threshold", b.threshold, 3)}` +
      (epsMax === null ? "" : `; eps &le; ${num("eps_max", epsMax, "p")} to pick / insert`) +
      (b.holding ? `; holding <b data-field="holding">${esc(b.holding)}</b>` : "") + `</div>`;
    let rows = "<tr><th>blob</th><th>shape</th><th>eta</th><th>S / P(match)</th></tr>";
    const held = (id) => (id === b.holding ? 0 : 1);  // the held blob first
    for (const id of Object.keys(b.blobs).sort((x, y) => held(x) - held(y) || blobOrder(x, y))) {
      const x = b.blobs[id];
      const shapes = Object.keys(x.similarity).map((s) =>
        `<span class="tamp-shape" data-shape="${esc(s)}">${esc(s)} ` +
        `${num("S", x.similarity[s], 2)}/${num("P", x.probability[s], 2)}</span>`).join("");
      rows += `<tr data-blob="${esc(id)}" class="${b.holding === id ? "held" : ""}">` +
        `<td>${esc(id)}${b.holding === id ? " (held)" : ""}</td>` +
        `<td data-field="ml" data-value="${esc(x.ml_shape)}">${esc(x.ml_shape)}${x.committed ? " &#10003;" : ""}</td>` +
        `<td>${bar(x.eta, b.threshold, x.eta >= b.threshold)} ${num("eta", x.eta, 3)}</td>` +
        `<td>${shapes}</td></tr>`;
    }
    for (const id of (b.inserted || []).slice().sort(blobOrder)) {
      rows += `<tr data-blob="${esc(id)}" class="inserted"><td>${esc(id)}</td>` +
        `<td colspan="3" data-field="inserted">inserted</td></tr>`;
    }
    $("tamp-blobs").innerHTML = rows;
    $("tamp-belief").scrollTop = 0;
  }

  // What an action does, in words (the Now box).
  function describe(action) {
    const m = /^(\w+)\((.*)\)$/.exec(action);
    if (action === "observe_table") return "looks at the table: every blob's position";
    if (!m) return "";
    const [blob, shape] = m[2].split(", ");
    switch (m[1]) {
      case "pick": return `picks ${blob} from the table`;
      case "show_blob": return `shows ${blob} to the camera: its shape and rotation`;
      case "receive_feedback": return `asks which shape ${blob} is; the plan expects ${shape}`;
      case "insert": return `inserts ${blob} as ${shape}`;
      case "assume_pose": return `moves the ${blob} to ${shape}`;
      default: return "";
    }
  }

  let shownPlan = -1;
  function renderPlan(pi) {
    shownPlan = pi;
    const list = $("tamp-plan-list");
    if (pi < 0) { list.innerHTML = ""; return; }
    list.innerHTML = plans[pi].actions.map((a, i) =>
      `<li data-pos="${i}">${esc(a)}</li>`).join("");
  }
  function markPlan(pi, running, done, d) {
    const p = plans[pi];
    const items = $("tamp-plan-list").children;
    let executed = 0;
    for (const a of acts) if (a.plan === p.index && a.d1 <= d + 1e-9) executed = Math.max(executed, a.pos + 1);
    const runPos = running && running.plan === p.index ? running.pos : -1;
    const next = plans[pi + 1];
    const dropped = entries.some((e) => e.cls === "replan" && e.d > p.d && e.d <= d &&
      (!next || e.d <= next.d)) && runPos < 0;
    for (let i = 0; i < items.length; i++) {
      const c = i === runPos ? "running" : i < executed ? "done" : dropped ? "dropped" : "";
      if (items[i].className !== c) items[i].className = c;
    }
    const status = p.cost === null ? p.status : `${p.status}, cost ${fmt(p.cost, 1)}`;
    $("tamp-plan").querySelector("[data-field=plan-title]").textContent =
      `Plan ${p.index} (${p.planner}, ${status}): ` +
      (runPos >= 0 ? `action ${runPos + 1} of ${items.length}` : `${executed} of ${items.length} done`);
    const li = items[runPos >= 0 ? runPos : Math.max(0, executed - 1)];
    if (li) keepInView(li, $("tamp-plan"));
  }
  function keepInView(li, box) {
    const top = li.offsetTop - box.offsetTop;
    if (top < box.scrollTop || top + li.offsetHeight > box.scrollTop + box.clientHeight) {
      box.scrollTop = Math.max(0, top - box.clientHeight / 2);
    }
  }

  const eventList = $("tamp-event-list");
  eventList.innerHTML = entries.map((e, i) =>
    `<li data-index="${i}" data-kind="${e.cls}" class="future ev-${e.cls}">${esc(e.text)}</li>`).join("");
  const eventItems = eventList.children;
  let shownEvents = 0;
  function renderEvents(n) {
    for (let i = Math.min(n, shownEvents); i < Math.max(n, shownEvents); i++) {
      eventItems[i].className = (i < n ? "" : "future ") + "ev-" + entries[i].cls;
    }
    if (shownEvents > 0 && shownEvents <= eventItems.length) eventItems[shownEvents - 1].classList.remove("latest");
    if (n > 0) { eventItems[n - 1].classList.add("latest"); keepInView(eventItems[n - 1], $("tamp-events")); }
    shownEvents = n;
  }

  let shownD = null, shownBelief = -2;
  function show(d) {
    if (d === shownD) return;
    shownD = d;
    const s = displayToSim(d);
    panel.dataset.displayTime = d.toFixed(3);
    panel.dataset.simTime = s.toFixed(3);
    const ai = lastAtOrBefore(acts, "d0", d);
    const running = ai >= 0 && d < acts[ai].d1 - 1e-9 ? acts[ai] : null;
    const done = running ? (ai > 0 ? acts[ai - 1] : null) : (ai >= 0 ? acts[ai] : null);
    panel.dataset.step = running ? running.step : (done ? done.step : 0);
    panel.dataset.running = running ? running.action : "";
    const nowBox = $("tamp-now");
    nowBox.querySelector("[data-field=running]").textContent = running ?
      `${running.step}. ${running.action}` : "-";
    nowBox.querySelector("[data-field=what]").textContent = running ? describe(running.action) : "";
    nowBox.querySelector("[data-field=done]").textContent = done ?
      `${done.step}. ${done.action}` : "-";
    const pi = lastAtOrBefore(plans, "d", d);
    if (pi !== shownPlan) renderPlan(pi);
    if (pi >= 0) markPlan(pi, running, done, d);
    const bi = lastAtOrBefore(beliefs, "d", d);
    if (bi !== shownBelief) { shownBelief = bi; if (bi >= 0) renderBelief(beliefs[bi]); }
    renderEvents(lastAtOrBefore(entries, "d", d) + 1);
    $("tamp-clock").textContent = `${fmt(d, 1)} / ${fmt(D, 1)} s` +
      (model.clock ? ` \u00b7 sim ${fmt(s, 2)} s` : "");
    $("tamp-scrub").value = d;
  }

  // ---------------------------------------------------------------- Meshcat and the player
  let d = 0, playing = false, speed = 1, lastSeek = null, took = false, lastFrame = null;
  let autoplay = true;
  const animReady = () => mc !== null && mc.animator.duration > 0;
  function seekMeshcat(s) {
    if (!animReady()) return;
    const an = mc.animator;
    for (const a of an.actions) if (!a.isScheduled()) a.play();
    an.seek(s);
    an.display_progress(s);
    lastSeek = an.time;
    panel.dataset.meshcatTime = Number(an.time).toFixed(3);
  }
  function setPlaying(on) {
    playing = on && d < D;
    $("tamp-play").innerHTML = playing ? "&#10074;&#10074;" : "&#9654;";
    panel.dataset.playing = playing ? "1" : "0";
    if (playing && animReady() && mc.animator.playing) mc.animator.pause();
  }
  function seek(to) {
    d = Math.max(0, Math.min(D, to));
    seekMeshcat(displayToSim(d));
    show(d);
  }
  function tick(now) {
    const dt = lastFrame === null ? 0 : (now - lastFrame) / 1000;
    lastFrame = now;
    if (animReady()) {
      const an = mc.animator;
      if (!took) {  // the animation just loaded: take over its clock
        took = true;
        an.pause();
        seekMeshcat(displayToSim(d));
        if (autoplay) setPlaying(true);
      } else if (an.playing || (lastSeek !== null && Math.abs(an.time - lastSeek) > 1e-6)) {
        if (playing) setPlaying(false);  // Meshcat's own controls lead: follow them
        d = simToDisplay(an.time, d);
        lastSeek = an.time;
        panel.dataset.meshcatTime = Number(an.time).toFixed(3);
      }
    }
    if (playing) {
      d = Math.min(D, d + dt * speed);
      seekMeshcat(displayToSim(d));
      if (d >= D) setPlaying(false);
    }
    show(d);
    requestAnimationFrame(tick);
  }

  function fromAddress() {
    const h = new URLSearchParams(location.hash.replace(/^#/, ""));
    if (h.has("step")) {
      const a = acts.find((x) => String(x.step) === h.get("step"));
      if (a) return (a.d0 + a.d1) / 2;
    }
    if (h.has("t")) return Number(h.get("t"));
    if (h.has("sim")) return simToDisplay(Number(h.get("sim")), -1);
    return null;
  }
  function goToAddress() {
    const to = fromAddress();
    if (to === null || !isFinite(to)) return false;
    setPlaying(false);
    autoplay = false;
    seek(to);
    return true;
  }

  // ---------------------------------------------------------------- controls
  const sm = model.summary;
  $("tamp-title").textContent = `${sm.instance}: ${sm.pieces} pieces, ${sm.planner} ` +
    `(${sm.encoding})` + (model.clock ? "" : " \u00b7 abstract world");
  const verdict = $("tamp-verdict");
  verdict.textContent = (sm.success ? "success" : `FAILURE: ${sm.failure || ""}`) +
    ` \u00b7 ${sm.actions} actions, ${sm.plans} plans, ${sm.questions} questions`;
  verdict.className = sm.success ? "ok" : "bad";
  const scrub = $("tamp-scrub");
  scrub.max = String(D);
  scrub.addEventListener("input", () => { setPlaying(false); seek(Number(scrub.value)); });
  $("tamp-play").addEventListener("click", () => {
    if (!playing && d >= D) seek(0);
    setPlaying(!playing);
  });
  function step(dir) {
    setPlaying(false);
    if (dir > 0) {
      const a = acts.find((x) => x.d0 > d + 1e-6);
      seek(a ? a.d0 : D);
    } else {
      const i = lastAtOrBefore(acts, "d0", d - 1e-6);
      seek(i >= 0 && acts[i].d0 < d - 1e-6 ? acts[i].d0 : 0);
    }
  }
  $("tamp-prev").addEventListener("click", () => step(-1));
  $("tamp-next").addEventListener("click", () => step(1));
  $("tamp-speed").addEventListener("change", (e) => { speed = Number(e.target.value); });
  document.addEventListener("keydown", (e) => {
    if (e.target && e.target.tagName === "INPUT" && e.target.type !== "range") return;
    if (e.key === " ") { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === "ArrowLeft") step(-1);
    else if (e.key === "ArrowRight") step(1);
  });
  window.addEventListener("hashchange", goToAddress);
  const ticks = $("tamp-ticks");
  ticks.innerHTML = entries.map((e, i) => (["question", "replan", "failure", "inserted", "table"]
    .includes(e.cls) && D > 0) ? `<span class="tick-${e.cls}" data-index="${i}" title="${esc(e.text)}" ` +
      `style="left:${(100 * e.d / D).toFixed(2)}%"></span>` : "").join("");
  ticks.addEventListener("click", (e) => {
    const i = e.target.dataset && e.target.dataset.index;
    if (i !== undefined) { setPlaying(false); seek(entries[Number(i)].d); }
  });

  if (mc) {
    document.getElementById("meshcat-pane").classList.add("tamp-beside");
    window.dispatchEvent(new Event("resize"));
  }
  if (!beliefs.length) {
    $("tamp-levels").textContent = "This log has no belief snapshots (it was written before " +
      "tamp logged them): the plan and the events only.";
  }
  goToAddress();
  show(d);
  if (!mc && autoplay) setPlaying(true);
  requestAnimationFrame(tick);
})();
