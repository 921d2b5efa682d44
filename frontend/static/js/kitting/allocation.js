// The allocation screen, the participant's part of the authority over who does what:
// - manual: a row per subtask (16), a choice per worker, each with that worker's expected time;
//   the co-leader only fetches; a count of what is left, and Send only when nothing is;
// - semi: the participant ticks the subtasks they will do, with their own expected times; the
//   co-leader allocates the rest (an empty choice is allowed: the contract's "may be empty").
// The participant's choices stay on the page while it polls (the screen is built once per trial);
// the server checks the allocation and its refusal is shown under the Send button.
import { agentLabel, el, secondsText, subtaskLabel, subtaskNames } from "./names.js";

const EXPLAIN = {
  manual: "You decide who does what. Choose a worker for each of the 16 subtasks: the times are what each "
    + "worker is expected to take (the co-leader can only fetch kits). The co-leader then schedules the work and tells everyone when to start.",
  semi: "Tick the subtasks you want to do yourself, with your expected times beside them. The co-leader "
    + "allocates the rest to itself and the assistant, then schedules the work and tells everyone when to start.",
};

// May `agent` do `subtask`? The co-leader fetches only; otherwise, any agent the server gives a time for.
const canDo = (trial, subtask, agent) => (agent !== "co-leader" || subtask.endsWith(".fetch"))
  && !!trial.expected_s && trial.expected_s[subtask] && trial.expected_s[subtask][agent] !== undefined;

export function buildAllocation(box, task, trial, onSend) {
  box.replaceChildren();
  const mode = trial.authority;
  const names = subtaskNames(task);
  const chosen = new Map(); // subtask -> agent (manual) or "subject" (semi)
  const title = el("h2", "", mode === "manual" ? "Allocate the subtasks" : "Choose your own subtasks");
  title.id = "alloc-title";
  box.append(title);
  const explain = el("p", "explain", EXPLAIN[mode]);
  explain.id = "alloc-explain";
  box.append(explain);
  const count = el("p", "alloc-count");
  count.id = "alloc-count";
  count.setAttribute("aria-live", "polite");
  const send = el("button", "primary", mode === "manual" ? "Send this allocation" : "Send my choices");
  send.id = "alloc-send";
  send.type = "button";
  const error = el("p", "error alloc-error");
  error.id = "alloc-error";
  error.setAttribute("role", "alert");
  const agents = task.agents.map((a) => a.name);
  const table = el("table", `alloc ${mode}`);
  table.setAttribute("aria-describedby", "alloc-explain");
  const head = el("tr");
  head.append(el("th", "", "Subtask"));
  if (mode === "manual") for (const a of agents) head.append(el("th", "", agentLabel(task, a)));
  else head.append(el("th", "", "I do it"), el("th", "", "Your expected time"));
  const thead = el("thead");
  thead.append(head);
  const tbody = el("tbody");
  for (const name of names) {
    const row = el("tr");
    row.dataset.subtask = name;
    const th = el("th", "", subtaskLabel(task, name));
    th.scope = "row";
    th.id = `row-${name.replace(".", "-")}`;
    row.append(th);
    if (mode === "manual") {
      for (const a of agents) {
        const td = el("td");
        if (canDo(trial, name, a)) {
          const label = el("label", "pick");
          const input = el("input");
          input.type = "radio";
          input.name = `alloc-${name}`;
          input.value = a;
          input.dataset.agent = a;
          input.setAttribute("aria-label", `${subtaskLabel(task, name)}: ${agentLabel(task, a)}, ${secondsText(trial.expected_s[name][a])}`);
          input.addEventListener("change", () => { chosen.set(name, a); update(); });
          label.append(input, el("span", "", secondsText(trial.expected_s[name][a])));
          td.append(label);
        } else {
          td.append(el("span", "muted cannot", "—"));
          td.title = `${agentLabel(task, a)} cannot do this`;
        }
        row.append(td);
      }
    } else {
      const td = el("td");
      const input = el("input");
      input.type = "checkbox";
      input.dataset.subtask = name;
      input.setAttribute("aria-labelledby", th.id);
      input.addEventListener("change", () => { if (input.checked) chosen.set(name, "subject"); else chosen.delete(name); update(); });
      td.append(input);
      const mine = trial.expected_s && trial.expected_s[name] ? trial.expected_s[name].subject : undefined;
      row.append(td, el("td", "", secondsText(mine)));
    }
    tbody.append(row);
  }
  table.append(thead, tbody);
  const scroller = el("div", "alloc-scroll");
  scroller.append(table);
  const bar = el("div", "alloc-bar");
  bar.append(count, send);
  box.append(scroller, bar, error);

  function update() {
    if (mode === "manual") {
      const left = names.length - chosen.size;
      count.textContent = left ? `${left} of ${names.length} subtasks left to assign.` : `All ${names.length} subtasks are assigned.`;
      send.disabled = left > 0 || busy;
    } else {
      const n = chosen.size;
      count.textContent = `You take ${n} of ${names.length} subtasks; the co-leader allocates the other ${names.length - n}.`;
      send.disabled = busy;
    }
  }
  let busy = false;
  send.addEventListener("click", () => {
    error.textContent = "";
    onSend(Object.fromEntries(names.filter((n) => chosen.has(n)).map((n) => [n, chosen.get(n)])));
  });
  update();
  return {
    setBusy(b) { busy = b; update(); },
    refused(message) { error.textContent = message; },
  };
}
