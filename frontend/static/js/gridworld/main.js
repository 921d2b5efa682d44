// The navigation task page: shows the server's state, sends the participant's chosen move.
import { api } from "../api.js";
import { hideOverlay, partOver, setPhase as markPhase, showError, showOverlay } from "../page.js";
import { GridRenderer } from "./render.js";

const ROBOT_MOVE_MS = 450;
const HUMAN_MOVE_MS = 150;

const root = document.querySelector(".play");
const sid = root.dataset.session;
const canvas = document.getElementById("grid");
const renderer = new GridRenderer(canvas);
const els = {
  turn: document.getElementById("turn"),
  stay: document.getElementById("stay"),
  progress: document.getElementById("progress"),
  score: document.getElementById("score"),
  overlayButton: document.getElementById("overlay-button"),
  legendGoal: document.getElementById("legend-goal"),
  legendOther: document.getElementById("legend-other"),
};

let view = null;
let busy = false;

const setPhase = markPhase;


function frame(v) {
  const t = v.trial || {};
  return { goal: t.goal, car: t.position || v.task.start, moves: t.next_actor === "human" ? t.legal_moves : [] };
}

function outcomeText(prev) {
  if (!prev) return "";
  const result = prev.status === "succeeded" ? "The car reached the goal." : "The trial ran out of moves.";
  return `${result} Moves: ${prev.moves}. Points: ${prev.reward}. `;
}

function render(v) {
  view = v;
  if (!renderer.task) {
    renderer.setTask(v.task);
    if (!v.task.participant_knows_goal) {
      // Nav 2: no goal is the participant's; every goal is drawn light green with its letter.
      els.legendGoal.previousElementSibling.hidden = true;
      els.legendGoal.hidden = true;
      els.legendOther.textContent = "possible goals (only the robot knows which)";
    }
  }
  const t = v.trial;
  els.progress.textContent = t ? `Trial ${t.number} of ${v.trial_count}` : `${v.trial_count} trials done`;
  renderer.draw(frame(v));
  hideOverlay();
  els.stay.disabled = true;
  if (partOver(v, outcomeText(v.previous_trial))) return;
  if (v.status === "ready") {
    const label = `Start trial ${t.number} of ${v.trial_count}`;
    showOverlay(outcomeText(v.previous_trial) + (t.goal ? "Your goal is the dark green cell." : "Watch the robot: it knows the goal."), label);
    els.turn.textContent = "";
    setPhase("ready");
    return;
  }
  document.body.dataset.step = String(t.step_index);
  els.score.textContent = `Moves so far: ${t.moves} · Points so far: ${t.reward}`;
  if (t.awaiting_prediction !== null && t.awaiting_prediction !== undefined) {
    askPrediction(v);
    return;
  }
  if (predictionForm) predictionForm.hidden = true;
  if (t.next_actor === "human") {
    els.turn.textContent = "Your turn: click a blue cell, or Stay.";
    els.stay.disabled = false;
    setPhase("your-turn");
  } else {
    els.turn.textContent = "The robot is moving…";
    setPhase("busy");
  }
}


async function play(events, before) {
  let car = before;
  for (const e of events) {
    const robot = e.actor === "robot";
    els.turn.textContent = robot ? "The robot is moving…" : "Moving…";
    await renderer.animate({ ...frame(view), moves: [] }, e.from, e.to, robot ? ROBOT_MOVE_MS : HUMAN_MOVE_MS);
    car = e.to;
  }
  return car;
}

async function send(promise, carBefore) {
  busy = true;
  setPhase("busy");
  showError("");
  els.stay.disabled = true;
  try {
    const next = await promise;
    view = { ...view, trial: view.trial && { ...view.trial, goal: next.trial ? next.trial.goal : view.trial.goal } };
    await play(next.events || [], carBefore);
    render(next);
  } catch (err) {
    if (err.body && err.body.state) {
      render(err.body.state); // stale page or retried request: show the server's state
    } else {
      showError(err.message);
      if (view) render(view);
    }
  } finally {
    busy = false;
  }
}

function act(action) {
  if (busy || !view || !view.trial || view.trial.next_actor !== "human") return;
  send(api.act(sid, view.trial.step_index, action), view.trial.position);
}

canvas.addEventListener("click", (event) => {
  if (!view || !view.trial || view.trial.next_actor !== "human") return;
  const cell = renderer.cellAt(event);
  if (!cell) return;
  const move = view.trial.legal_moves.find((m) => m.x === cell.x && m.y === cell.y && m.action !== "idle");
  if (move) act(move.action);
});
els.stay.addEventListener("click", () => act("idle"));
els.overlayButton.addEventListener("click", () => {
  if (busy || !view || view.status !== "ready") return;
  hideOverlay();
  send(api.startTrial(sid, view.trial.index), view.task.start);
});

api.session(sid).then(render).catch((err) => showError(err.message));

// Nav 2: after each robot move the participant says which goal it is heading to, and how sure.
const predictionForm = document.getElementById("prediction");

function askPrediction(v) {
  const box = document.getElementById("prediction-goals");
  if (!box.childElementCount) {
    for (const g of v.task.goals) {
      // Built as nodes, not HTML: a goal's name is text, whatever the study file holds.
      const label = document.createElement("label");
      const input = document.createElement("input");
      input.type = "radio";
      input.name = "goal";
      input.value = g.name;
      label.append(input, ` ${g.name} `);
      box.appendChild(label);
    }
  }
  predictionForm.reset();
  predictionForm.hidden = false;
  els.turn.textContent = "Before you move: which goal is the robot heading to?";
  setPhase("predict");
}

if (predictionForm) {
  predictionForm.addEventListener("submit", (event) => {
    event.preventDefault();
    const data = new FormData(predictionForm);
    const goal = data.get("goal");
    const confidence = Number(data.get("confidence"));
    if (!goal || !confidence) {
      showError("Please choose a goal and how confident you are.");
      return;
    }
    showError("");
    predictionForm.hidden = true;
    send(api.predict(sid, view.trial.awaiting_prediction, goal, confidence), view.trial.position);
  });
}
