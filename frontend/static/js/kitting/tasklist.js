// The task list: the participant's own subtasks, prominent (what to do now, what next and when),
// and the team's, smaller (who does what, and where it stands), from trial.subtasks.
import { agentLabel, el, subtaskLabel, whenText } from "./names.js";

const TEAM_NEXT = 4; // the team's next subtasks listed
const MINE_NEXT = 4; // the participant's
const STATUS = { waiting: "scheduled", due: "start now", running: "under way", done: "done" };

function item(task, s, nowMs, withAgent) {
  const li = el("li", `task ${s.status}`);
  li.dataset.subtask = s.subtask;
  const what = withAgent ? `${agentLabel(task, s.agent)}: ${subtaskLabel(task, s.subtask)}` : subtaskLabel(task, s.subtask);
  const when = s.status === "waiting" ? whenText(s.scheduled_begin_ms, nowMs) : STATUS[s.status];
  li.append(el("span", "task-what", what), el("span", "task-when", when === "now" ? "soon" : when));
  return li;
}

// A list of at most `next` subtasks not yet begun after those under way, the rest as a count
// (the training round gives the participant all 16: the list stays short on a phone).
function shortList(task, subtasks, nowMs, withAgent, next) {
  const now = subtasks.filter((s) => s.status === "running" || s.status === "due");
  const later = subtasks.filter((s) => s.status === "waiting");
  const done = subtasks.length - now.length - later.length;
  const shown = [...now, ...later.slice(0, next)].map((s) => item(task, s, nowMs, withAgent));
  const rest = later.length - Math.min(later.length, next);
  if (done || rest) shown.push(el("li", "task summary", [done ? `${done} done` : "", rest ? `${rest} more later` : ""].filter(Boolean).join(", ")));
  return shown;
}

export function drawTasks(mineEl, teamEl, task, trial, nowMs) {
  const subtasks = [...(trial.subtasks || [])].sort((a, b) => a.scheduled_begin_ms - b.scheduled_begin_ms);
  const mine = subtasks.filter((s) => s.agent === "subject");
  const team = subtasks.filter((s) => s.agent !== "subject");
  mineEl.replaceChildren(...(mine.length ? shortList(task, mine, nowMs, false, MINE_NEXT)
    : [el("li", "task none", !trial.phase ? "Given out when the round starts."
      : trial.phase === "allocate" ? "Not allocated yet." : "None: the team does every subtask.")]));
  // The team's: what is under way and the next few; hidden when the participant does everything.
  teamEl.replaceChildren(...shortList(task, team, nowMs, true, TEAM_NEXT));
  const heading = document.getElementById(teamEl.getAttribute("aria-labelledby"));
  if (heading) heading.hidden = !team.length;
}
