// The task list: the participant's own subtasks, prominent (what to do now, what next and when),
// and the team's, smaller (who does what, and where it stands), from trial.subtasks.
import { agentLabel, el, subtaskLabel, whenText } from "./names.js";

const TEAM_NEXT = 4; // the team's next subtasks listed
const STATUS = { waiting: "scheduled", due: "start now", running: "under way", done: "done" };

function item(task, s, nowMs, withAgent) {
  const li = el("li", `task ${s.status}`);
  li.dataset.subtask = s.subtask;
  const what = withAgent ? `${agentLabel(task, s.agent)}: ${subtaskLabel(task, s.subtask)}` : subtaskLabel(task, s.subtask);
  const when = s.status === "waiting" ? whenText(s.scheduled_begin_ms, nowMs) : STATUS[s.status];
  li.append(el("span", "task-what", what), el("span", "task-when", when === "now" ? "soon" : when));
  return li;
}

export function drawTasks(mineEl, teamEl, task, trial, nowMs) {
  const subtasks = [...(trial.subtasks || [])].sort((a, b) => a.scheduled_begin_ms - b.scheduled_begin_ms);
  const mine = subtasks.filter((s) => s.agent === "subject");
  const team = subtasks.filter((s) => s.agent !== "subject");
  mineEl.replaceChildren(...(mine.length ? mine.map((s) => item(task, s, nowMs, false))
    : [el("li", "task none", !trial.phase ? "Given out when the round starts."
      : trial.phase === "allocate" ? "Not allocated yet." : "None: the team does every subtask.")]));
  // The team's: what is under way and the next few; the rest as a count (the list stays short).
  const now = team.filter((s) => s.status === "running" || s.status === "due");
  const later = team.filter((s) => s.status === "waiting");
  const done = team.length - now.length - later.length;
  const shown = [...now, ...later.slice(0, TEAM_NEXT)].map((s) => item(task, s, nowMs, true));
  const rest = later.length - Math.min(later.length, TEAM_NEXT);
  if (done || rest) shown.push(el("li", "task summary", [done ? `${done} done` : "", rest ? `${rest} more later` : ""].filter(Boolean).join(", ")));
  teamEl.replaceChildren(...shown);
}
