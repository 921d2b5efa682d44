// The assembly task page. The server owns the timeline: this page sends the participant's updates
// (begin, end, command), polls the session about once a second (sooner when a robot event falls
// due), and animates from the schedule it receives, on the server's clock (view.trial.now_ms, taken
// when the view arrived). An activity's end is sent when its bar (which fills over the activity's
// lower bound) is full and, for a build, every piece is placed: an honest page never ends early.
//
// Views arrive out of order when a poll and an event cross: a view is taken only if its request
// was sent after the request of the view shown (a poll sent before an event answers with the state
// before it, and must not undo it). The participant's requests go one at a time, in order: a piece
// placed while a request is under way waits its turn (each piece is an event, so that a reloaded
// page redraws the pieces already placed). A piece whose answer was lost is sent again (api.js) and
// refused as sent twice: the refusal's state counts it, so it is taken as placed and the queue goes on.
import { api, applyReply } from "../api.js";
import { fail, hideOverlay, partOver, setPhase, showOverlay, showTeammate } from "../page.js";
import { placeRobot } from "./robot.js";
import { buildBags, buildPieces, buildStructures, swatch } from "./workspace.js";

const root = document.querySelector(".play");
const sid = root.dataset.session;
const $ = (id) => document.getElementById(id);
const els = {
  turn: $("turn"), feedback: $("feedback"), progress: $("progress"), score: $("score"),
  workspace: $("workspace"), bags: $("bags"), table: $("table"), structures: $("structures"),
  robot: $("robot"), bubble: $("bubble"), work: $("work"), workTitle: $("work-title"), tray: $("tray"),
  outline: $("outline"), bar: $("bar"), barFill: $("bar-fill"), commands: $("commands"),
  commandButtons: $("command-buttons"), commandNote: $("command-note"), overlayButton: $("overlay-button"),
};

let view = null;
let receivedAt = 0;
let inFlight = false;
let bagEls = null;
let board = null; // {parts, tableBags, goal}
let work = null; // the participant's activity under way, as this page shows it
let poll = null;
let sent = 0; // requests sent, in order
let shownSeq = 0; // the request whose view is shown
let staleViews = 0; // views dropped for a later one (body data-stale-views: tests wait on it)
const queue = []; // pieces placed, waiting for the request under way
const bagsByName = new Map();

const now = () => view.trial.now_ms + (performance.now() - receivedAt); // ms since the trial's start

function take(v) {
  view = v;
  receivedAt = performance.now();
  render();
}

// A request's view, taken unless a view of a later request is already shown.
function taker(seq) {
  return (v) => {
    if (seq < shownSeq) { document.body.dataset.staleViews = String(++staleViews); return false; }
    shownSeq = seq;
    take(v);
    return true;
  };
}

function label(activity) {
  const [kind, a, b] = activity.split(":");
  if (kind === "fetch") return `the ${bagsByName.get(a).label}`;
  const s = view.task.structures.find((x) => x.name === a);
  return `the ${b} of ${s.label}`;
}

function outcomeText(prev) {
  if (!prev || prev.completion_s === undefined || prev.completion_s === null) return "";
  return `Finished in ${Math.round(prev.completion_s)} s. Best time so far: ${Math.round(prev.best_time_s)} s. `;
}

// ---- rendering the server's view ---------------------------------------------------------------

function render() {
  const v = view;
  showTeammate(v);
  if (v.teammate) els.workspace.style.setProperty("--teammate", v.teammate.color); // the avatar and its bubble
  if (!bagEls) {
    for (const b of v.task.bags) bagsByName.set(b.name, b);
    bagEls = buildBags(v.task, els.bags, els.table, (name) => begin(`fetch:${name}`));
    buildCommands(v.task);
  }
  const over = v.status === "page" || v.status === "completed";
  // A trial that just ended is drawn as it ended before its card comes up (the last view shown was
  // the one before its last update).
  if ((over || v.status === "ready") && v.previous_trial && board && board.trial === v.previous_trial.index) {
    drawEnded(v.previous_trial);
  }
  if (partOver(v, outcomeText(v.previous_trial))) { stopPolling(); queue.length = 0; return; }
  const t = v.trial;
  els.progress.textContent = t.label;
  const goal = (t.structures_to_build || []).join(",");
  // A new board for each trial, once it begins (a ready card shows the trial before it as it ended).
  if (!board || (v.status === "playing" ? board.trial !== t.index : board.trial !== t.index && !board.ended)) {
    board = { ...buildStructures(v.task, t.structures_to_build || [], els.structures, (a) => begin(a)), goal,
              trial: t.index, ended: false };
    for (const el of bagEls.values()) el.classList.remove("gone");
  }
  if (v.status === "ready") {
    work = null;
    queue.length = 0;
    els.work.hidden = true;
    els.commands.hidden = true;
    showOverlay(`${outcomeText(v.previous_trial)}Build ${t.practice ? "this structure" : "all three structures"} as fast as you can.`,
      `Start ${t.label.replace(/^Practice\b/, "practice").replace(/^Trial\b/, "trial")}`);
    els.turn.textContent = "";
    setPhase("ready");
    els.overlayButton.focus();
    stopPolling();
    return;
  }
  hideOverlay();
  document.body.dataset.step = String(t.step_index);
  for (const p of t.parts) {
    const shown = board.parts.get(p.activity);
    shown.el.className = `part ${p.state}`;
    shown.button.hidden = p.state !== "waiting";
    shown.button.disabled = !p.may_begin || inFlight || !!t.human;
    shown.button.title = p.why_not || "";
  }
  const atTable = [];
  for (const b of t.bags) {
    const el = bagEls.get(b.name);
    el.disabled = !b.may_fetch || inFlight || !!t.human;
    el.classList.toggle("gone", b.place === "table");
    el.setAttribute("aria-label", `${bagsByName.get(b.name).label}: ${placeText(b)}`);
    if (b.place === "table") atTable.push(b.name);
  }
  board.tableBags.replaceChildren(...atTable.map((name) => {
    const chip = document.createElement("span");
    chip.className = "table-bag";
    chip.append(swatch(bagsByName.get(name)), bagsByName.get(name).label);
    return chip;
  }));
  els.commands.hidden = !t.takes_commands;
  let anyFloor = false;
  for (const button of els.commandButtons.children) {
    const b = t.bags.find((x) => x.name === button.dataset.bag);
    // Only the bags still on the floor can be asked for; a disabled button says why.
    button.hidden = !b.needed || b.place !== "floor";
    anyFloor = anyFloor || !button.hidden;
    button.disabled = !b.may_command || inFlight;
    button.title = button.disabled ? "The robot is busy: ask again when it is back." : "";
  }
  els.commandNote.textContent = !anyFloor ? "Every bag you need is at the table or on its way."
    : t.robot ? "The robot is busy: you can ask again when it is back." : "";
  showWork(t.human);
  instruct();
  setPhase(inFlight ? "busy" : t.human ? "working" : "your-turn");
  schedulePoll();
}

// The trial's last state: every part of its structures built (a trial ends with its last build).
function drawEnded(outcome) {
  board.ended = true;
  work = null;
  els.work.hidden = true;
  els.commands.hidden = true;
  if (outcome.status === "succeeded") {
    for (const shown of board.parts.values()) { shown.el.className = "part done"; shown.button.hidden = true; }
  }
  for (const el of bagEls.values()) { el.classList.remove("moving"); el.style.transform = ""; }
  placeRobot(els.robot, els.workspace, els.table, null, null, 0);
  els.bubble.textContent = "";
  els.turn.textContent = "";
}

function placeText(b) {
  if (b.place === "table") return "at the table";
  if (b.place === "robot") return "the robot is bringing it";
  if (b.place === "human") return "you are bringing it";
  return b.may_fetch ? "on the floor: press or drag it to the table to fetch it" : `on the floor${b.why_not ? ` (${b.why_not})` : ""}`;
}

function buildCommands(task) {
  for (const b of task.bags) {
    const button = document.createElement("button");
    button.type = "button";
    button.dataset.bag = b.name;
    button.textContent = `Robot, bring me the ${b.label}`;
    button.addEventListener("click", () => send("command", { bag: b.name }));
    els.commandButtons.appendChild(button);
  }
}

// The instruction line: what to do next.
function instruct() {
  const t = view.trial;
  let text;
  if (work) {
    const left = work.pieces - work.placed;
    if (work.kind === "build" && left > 0) text = `Place the pieces of ${label(work.activity)} in the outline (${left} left).`;
    else if (work.kind === "build") text = "Hold on: the part is finished when the bar is full.";
    else text = `You are walking to fetch ${label(work.activity)}…`;
  } else {
    const build = t.parts.find((p) => p.may_begin);
    const fetch = t.bags.find((b) => b.may_fetch);
    const next = t.parts.find((p) => p.state === "waiting");
    if (build) text = `Press Build on ${label(build.activity)}.`;
    else if (fetch) text = `${next && next.why_not ? `${next.why_not[0].toUpperCase()}${next.why_not.slice(1)}. ` : ""}Fetch a bag: drag it onto the table, or press it.`;
    else if (t.takes_commands && t.bags.some((b) => b.may_command)) text = "Ask the robot to bring a bag you need.";
    else text = next && next.why_not ? `Wait: ${next.why_not}.` : "Wait for the robot.";
  }
  els.turn.textContent = text;
}

// ---- the participant's activity ----------------------------------------------------------------

function showWork(human) {
  if (!human) { work = null; els.work.hidden = true; return; }
  if (work && work.activity === human.activity && work.begin === human.begin_ms) return;
  const kind = human.activity.split(":")[0];
  // `placed`: the pieces the server has (a reloaded page resumes the build where it was).
  work = { activity: human.activity, kind, begin: human.begin_ms, lo: human.bounds_ms[0], pieces: 0,
           placed: human.placed || 0, sent: false };
  els.work.hidden = false;
  // On a small screen the panel opens below the workspace: bring it into view.
  els.work.scrollIntoView({ block: "nearest" });
  els.workTitle.textContent = kind === "build" ? `Building ${label(human.activity)}` : `Fetching ${label(human.activity)}`;
  if (kind === "build") {
    const part = view.task.structures.flatMap((s) => s.parts).find((p) => p.activity === human.activity);
    const bag = part.bags.length ? bagsByName.get(part.bags[0]) : null;
    work.pieces = part.pieces;
    buildPieces(part.pieces, work.placed, bag ? bag.color : "#8a94a6", els.tray, els.outline, placed);
    const first = els.tray.querySelector("button");
    if (first) first.focus();
  } else {
    els.tray.replaceChildren();
    els.outline.replaceChildren();
  }
}

function placed() {
  if (!work) return;
  const slot = els.outline.children[work.placed];
  if (slot) slot.classList.add("filled");
  work.placed += 1;
  send("place", { activity: work.activity, placed: work.placed }, { queued: true });
  const next = els.tray.querySelector("button");
  if (next) next.focus();
  instruct();
}

function tick() {
  requestAnimationFrame(tick);
  if (!view || !bagEls) return;
  if (!view.trial || view.status !== "playing") {
    // Between trials (a ready card, the part's end) the robot waits at its place.
    placeRobot(els.robot, els.workspace, els.table, null, null, 0);
    return;
  }
  const t = now();
  if (work) {
    const f = Math.min(1, (t - work.begin) / Math.max(1, work.lo));
    els.barFill.style.width = `${Math.round(f * 100)}%`;
    els.bar.setAttribute("aria-valuenow", String(Math.round(f * 100)));
    els.bar.classList.toggle("full", f >= 1);
    if (work.kind === "fetch") {
      // Measured every frame from where the bag lies, so a resized page (a phone turned) keeps it on its way.
      const bag = bagEls.get(work.activity.split(":")[1]);
      bag.style.transform = "";
      const from = bag.getBoundingClientRect(), to = els.table.getBoundingClientRect();
      const dx = (to.left + to.width / 2 - from.left - from.width / 2) * f;
      const dy = (to.top + Math.min(40, to.height / 2) - from.top - from.height / 2) * f;
      bag.style.transform = `translate(${Math.round(dx)}px, ${Math.round(dy)}px)`;
      bag.classList.add("moving");
    }
    if (f >= 1 && work.placed >= work.pieces && !work.sent && !inFlight && !queue.length) {
      work.sent = true;
      send("end", { activity: work.activity });
    }
  } else {
    for (const el of bagEls.values()) if (el.classList.contains("moving")) { el.classList.remove("moving"); el.style.transform = ""; }
  }
  const robot = view.trial.robot;
  const bagEl = robot ? bagEls.get(robot.activity.split(":")[1]) : null;
  const carrying = placeRobot(els.robot, els.workspace, els.table, bagEl, robot, t);
  if (bagEl) bagEl.classList.toggle("gone", carrying);
  const last = view.trial.robot_last;
  els.bubble.textContent = robot ? robot.say : last && t - last.end_ms < 4000 ? last.say : "";
}

// ---- requests ----------------------------------------------------------------------------------

// One request at a time. A placed piece (`queued`) waits for the request under way; a press while
// one is under way is dropped (its button is disabled then). The step index is read when the event
// goes, from the view of the request before it.
async function send(type, fields, { queued = false } = {}) {
  if (inFlight) { if (queued) queue.push({ type, fields }); return; }
  inFlight = true;
  setPhase("busy");
  els.feedback.textContent = "";
  const seq = ++sent;
  try {
    const next = applyReply(view, await api.event(sid, type, view.trial.step_index, fields));
    inFlight = false;
    taker(seq)(next);
  } catch (err) {
    inFlight = false;
    if (type === "place" && counted(fields, err)) {
      // The piece's first request was applied and its answer lost; the retry was refused as a
      // piece sent twice. The server counts it: the pieces placed since go on, nothing to redo.
      taker(seq)(err.body.state);
      sendQueued();
      return;
    }
    if (work && type === "end") work.sent = false;
    queue.length = 0; // the refusal's state says where the trial is: the page redraws from it
    fail(err, taker(seq));
    const human = view.status === "playing" ? view.trial.human : null;
    if (work && human && human.activity === work.activity && (human.placed || 0) !== work.placed) resumeFrom(human);
    if (err.body && err.body.detail) els.feedback.textContent = err.body.detail;
  }
  sendQueued();
}

// The next piece placed while a request was under way, if any.
function sendQueued() {
  if (!inFlight && queue.length && view.status === "playing") {
    const nextEvent = queue.shift();
    send(nextEvent.type, nextEvent.fields, { queued: true });
  }
}

// Whether a refused piece is one the server already counts (the refusal's state has the same build
// under way with this piece or more placed): a retried request whose first attempt was applied.
function counted(fields, err) {
  const state = err.body && err.body.state;
  const human = state && state.status === "playing" && state.trial ? state.trial.human : null;
  return !!human && human.activity === fields.activity && (human.placed || 0) >= fields.placed;
}

// After a refused piece: show the pieces as the server counts them.
function resumeFrom(human) {
  work = null;
  showWork(human);
}

function begin(activity) {
  send("begin", { activity });
}

function stopPolling() {
  clearTimeout(poll);
  poll = null;
}

function schedulePoll() {
  stopPolling();
  const due = view.trial.next_due_ms;
  const wait = due === null || due === undefined ? 1000 : Math.max(50, Math.min(1000, due - now() + 30));
  poll = setTimeout(() => {
    if (inFlight) { schedulePoll(); return; }
    const seq = ++sent;
    api.session(sid).then(taker(seq), (err) => { fail(err, taker(seq)); schedulePoll(); });
  }, wait);
}

els.overlayButton.addEventListener("click", () => {
  if (document.body.dataset.phase !== "ready") return;
  setPhase("busy");
  const seq = ++sent;
  api.startTrial(sid, view.trial.index).then(taker(seq), (err) => fail(err, taker(seq)));
});

const first = ++sent;
api.session(sid).then(taker(first), (err) => fail(err, taker(first)));
requestAnimationFrame(tick);
