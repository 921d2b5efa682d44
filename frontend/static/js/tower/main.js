// The tower task page: press a block to begin a time step, drag it (speed capped by size), drop it.
// The server decides the robot's move at the press, applies both moves at the drop, and owns the
// exhaustion meter; this page only shows what the server says.
import { api } from "../api.js";
import { hideOverlay, partOver, setPhase as markPhase, showError, showOverlay } from "../page.js";
import { AREAS, areaAt, areaOf, blockWidth, landing, slot } from "./layout.js";

const root = document.querySelector(".play");
const sid = root.dataset.session;
const stage = document.getElementById("stage");
const els = {
  turn: document.getElementById("turn"),
  progress: document.getElementById("progress"),
  score: document.getElementById("score"),
  overlayButton: document.getElementById("overlay-button"),
  meterFill: document.getElementById("meter-fill"),
  meterValue: document.getElementById("meter-value"),
  target: document.getElementById("target"),
};

let view = null;
let blocks = [];
const blockEls = new Map();
let phase = "loading"; // ready | input | step | busy | completed
let idleTimer = null;
let drag = null;
let scale = 1;

function setPhase(p) {
  phase = p;
  markPhase(p === "input" ? "your-turn" : p);
}


function fit() {
  const wrap = stage.parentElement;
  scale = Math.min(1, wrap.clientWidth / 880);
  stage.style.transform = `scale(${scale})`;
  wrap.style.height = `${420 * scale}px`;
}
window.addEventListener("resize", fit);

function place(el, pos) {
  el.style.left = `${pos.x}px`;
  el.style.top = `${pos.y}px`;
  el._pos = { ...pos };
}

function buildBlocks(task) {
  blocks = task.blocks;
  for (const b of blocks) {
    const el = document.createElement("div");
    el.className = "block";
    el.dataset.block = String(b.id);
    el.style.width = `${blockWidth(b.units)}px`;
    el.style.background = b.color;
    el.textContent = `${b.id}`;
    el.title = `block ${b.id} (${b.size})`;
    el.addEventListener("pointerdown", (e) => onPress(e, b.id));
    stage.appendChild(el);
    blockEls.set(b.id, el);
  }
}

function drawTarget(order) {
  els.target.querySelectorAll(".block").forEach((n) => n.remove());
  if (!order) return;
  order.forEach((id, h) => {
    const b = blocks[id];
    const el = document.createElement("div");
    el.className = "block fixed";
    el.style.width = `${blockWidth(b.units)}px`;
    el.style.background = b.color;
    el.textContent = `${id}`;
    el.style.left = `${(170 - blockWidth(b.units)) / 2}px`;
    el.style.top = `${380 - (h + 1) * 36}px`;
    els.target.appendChild(el);
  });
}

function layout(state) {
  for (const b of blocks) {
    const el = blockEls.get(b.id);
    el.classList.remove("dragging", "robot");
    place(el, slot(state, b.id, areaOf(state, b.id), blocks));
  }
}


function outcomeText(prev) {
  if (!prev) return "";
  const built = prev.status === "succeeded" ? "Tower built!" : "This tower ran out of time.";
  return `${built} Points: ${prev.reward}. Exhaustion at the end: ${Math.round(prev.exhaustion || 0)}%. `;
}

function render(v) {
  view = v;
  if (!blocks.length) buildBlocks(v.task);
  fit();
  clearTimeout(idleTimer);
  const t = v.trial;
  hideOverlay();
  if (partOver(v, outcomeText(v.previous_trial))) return;
  const label = t.practice ? "practice tower" : "tower";
  els.progress.textContent = `${t.practice ? "Practice" : "Tower"} ${t.number} of ${v.trial_count}`;
  drawTarget(t.target);
  if (v.status === "ready") {
    layout({ storage: blocks.map((b) => b.id), prep: [], table: [] });
    meter(0);
    showOverlay(outcomeText(v.previous_trial) + "Build the tower shown on the right, bottom block first.", `Start ${label} ${t.number} of ${v.trial_count}`);
    els.turn.textContent = "";
    setPhase("ready");
    return;
  }
  layout(t.state);
  meter(t.exhaustion);
  els.score.textContent = `Points so far: ${t.reward} · Restarts: ${t.restarts}`;
  document.body.dataset.step = String(t.step_index);
  if (t.pending) {
    // A step was under way when the page was left (a refresh): end it without a move.
    setPhase("busy");
    send(api.drop(sid, t.step_index, t.pending.block, null));
    return;
  }
  els.turn.textContent = "Drag a block. If you wait, the robot moves on its own.";
  setPhase("input");
  idleTimer = setTimeout(onIdle, v.task.idle_timeout_ms);
}

function meter(value) {
  const pct = Math.max(0, Math.min(100, value));
  els.meterFill.style.width = `${pct}%`;
  els.meterValue.textContent = `${Math.round(value)}%`;
  els.meterValue.dataset.value = String(value);
}

// Moves a block's element to `to` at `speed` px/s; resolves when it gets there.
function glide(el, to, speed) {
  return new Promise((resolve) => {
    let last = performance.now();
    const tick = (now) => {
      const dt = (now - last) / 1000;
      last = now;
      const p = el._pos;
      const dx = to.x - p.x, dy = to.y - p.y;
      const dist = Math.hypot(dx, dy);
      const step = speed * dt;
      if (dist <= step) { place(el, to); resolve(); return; }
      place(el, { x: p.x + (dx / dist) * step, y: p.y + (dy / dist) * step });
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
}

function animateRobot(plan) {
  if (!plan || plan.block === null || plan.block === undefined) return Promise.resolve();
  const el = blockEls.get(plan.block);
  el.classList.add("robot");
  const to = landing(view.trial.state, plan.block, plan.to, blocks);
  return glide(el, to, view.task.speed_cap / blocks[plan.block].units);
}

async function send(promise) {
  try {
    const next = await promise;
    const restarted = (next.events || []).some((e) => e.action === "restart");
    render(next);
    if (restarted) showError("You reached 100% exhaustion: the tower starts over.");
    else showError("");
  } catch (err) {
    if (err.body && err.body.state) render(err.body.state);
    else showError(err.message);
  }
}

async function onIdle() {
  if (phase !== "input") return;
  if (document.hidden) {
    // Nobody is looking: do not let the robot play on alone; wait for the participant to return.
    idleTimer = setTimeout(onIdle, view.task.idle_timeout_ms);
    return;
  }
  setPhase("step");
  const step = view.trial.step_index;
  els.turn.textContent = "The robot is moving…";
  try {
    const pressed = await api.press(sid, step, null);
    await animateRobot(pressed.robot);
    setPhase("busy");
    await send(api.drop(sid, step, null, null));
  } catch (err) {
    if (err.body && err.body.state) render(err.body.state);
    else showError(err.message);
  }
}

function stagePoint(e) {
  const box = stage.getBoundingClientRect();
  return { x: (e.clientX - box.left) / scale, y: (e.clientY - box.top) / scale };
}

function onPress(e, block) {
  if (phase !== "input") return;
  const drops = view.trial.legal_drops[String(block)] || [];
  if (!drops.length) return; // under another block on the table: it cannot move
  e.preventDefault();
  clearTimeout(idleTimer);
  setPhase("step");
  const el = blockEls.get(block);
  el.setPointerCapture(e.pointerId);
  el.classList.add("dragging");
  const p = stagePoint(e);
  const step = view.trial.step_index;
  drag = { block, el, step, drops, offset: { x: p.x - el._pos.x, y: p.y - el._pos.y },
           target: { ...el._pos }, speed: view.task.speed_cap / blocks[block].units, done: false };
  for (const area of drops) document.getElementById(`area-${area}`).classList.add("drop-ok");
  els.turn.textContent = "Drop the block on a highlighted area.";
  const pressed = api.press(sid, step, block);
  drag.robot = pressed.then((r) => animateRobot(r.robot));
  drag.pressed = pressed;
  follow(drag);
  el.onpointermove = (ev) => {
    const q = stagePoint(ev);
    drag.target = { x: q.x - drag.offset.x, y: q.y - drag.offset.y };
  };
  el.onpointerup = () => release(drag);
  el.onpointercancel = () => release(drag);
}

// The dragged block chases the pointer, at most `speed` px/s (a big block lags behind).
function follow(d) {
  let last = performance.now();
  const tick = (now) => {
    if (d.done) return;
    // A frame's timestamp can precede the performance.now() taken before it: never a negative
    // step (which would move the block away, and at zero distance divide 0 by 0 into NaN).
    const dt = Math.max(0, Math.min(0.05, (now - last) / 1000));
    last = Math.max(last, now);
    const p = d.el._pos;
    const dx = d.target.x - p.x, dy = d.target.y - p.y;
    const dist = Math.hypot(dx, dy);
    const step = d.speed * dt;
    if (dist <= step || dist === 0) place(d.el, d.target);
    else place(d.el, { x: p.x + (dx / dist) * step, y: p.y + (dy / dist) * step });
    d.el.dataset.lag = String(Math.round(Math.max(0, dist - step)));
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}

async function release(d) {
  if (!d || d.done) return;
  d.done = true;
  d.el.onpointermove = d.el.onpointerup = d.el.onpointercancel = null;
  document.querySelectorAll(".area.drop-ok").forEach((a) => a.classList.remove("drop-ok"));
  const w = blockWidth(blocks[d.block].units);
  const area = areaAt(d.el._pos.x + w / 2, d.el._pos.y + 17);
  const to = area && d.drops.includes(area) ? area : null; // an illegal drop returns the block
  setPhase("busy");
  els.turn.textContent = "…";
  try {
    await d.pressed;
    await d.robot;
  } catch (err) {
    if (err.body && err.body.state) { render(err.body.state); return; }
    showError(err.message);
    return;
  }
  await send(api.drop(sid, d.step, d.block, to));
}

els.overlayButton.addEventListener("click", () => {
  if (phase !== "ready" || !view) return;
  hideOverlay();
  setPhase("busy");
  send(api.startTrial(sid, view.trial.index));
});

api.session(sid).then(render).catch((err) => showError(err.message));
