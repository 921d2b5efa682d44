// What the kitting page calls things, from the task's view (the floor plan): the kits, the
// subtasks ("k3.fetch"), the agents, and the manipulations a subtask is made of.

export const el = (tag, cls, text) => {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
};

// The 16 subtasks in the order the page lists them: each kit's fetch, then its build.
export const subtaskNames = (task) => task.kits.flatMap((k) => [`${k.name}.fetch`, `${k.name}.build`]);

export const kitOf = (task, subtask) => task.kits.find((k) => k.name === subtask.split(".")[0]);
export const kindOf = (subtask) => subtask.split(".")[1];

// "Fetch Kit 3", "Build Kit 3".
export function subtaskLabel(task, subtask) {
  const kind = kindOf(subtask);
  return `${kind === "fetch" ? "Fetch" : "Build"} ${kitOf(task, subtask).label}`;
}

export function agentLabel(task, agent) {
  const a = task.agents.find((x) => x.name === agent);
  return a ? a.label : agent;
}

export const stationOf = (task, name) => task.stations.find((s) => s.name === name);

// The build station of a builder (the subject's or the assistant's); a kit is carried there.
export const buildStationOf = (task, builder) => task.stations.find((s) => s.kind === "build" && s.builder === builder);

// The manipulations of a subtask, in the contract's order: walk, a check per part, carry; or a
// place per piece. The task view lists them per kit (task.manipulations.k3.fetch); where it does
// not, they follow from the kit's parts and pieces (the contract's rule).
export function manipulationsOf(task, subtask) {
  const kit = kitOf(task, subtask);
  const listed = task.manipulations && task.manipulations[kit.name] && task.manipulations[kit.name][kindOf(subtask)];
  if (Array.isArray(listed)) return listed;
  if (kindOf(subtask) === "fetch") return ["walk", ...kit.parts.map((p) => `check:${p.name}`), "carry"];
  return kit.pieces.map((p) => `place:${p.name}`);
}

// An expected duration as the allocation screen shows it: "9.8 s", "18.0 s", "2 min 0 s" past a minute.
export function secondsText(s) {
  if (s === null || s === undefined) return "";
  if (s < 60) return `${s.toFixed(1)} s`;
  const m = Math.floor(s / 60), r = Math.round(s - 60 * m);
  return `${m} min ${r} s`;
}

// When something due at `dueMs` (server clock) comes, from `nowMs`: "now", "in about 12 s".
export function whenText(dueMs, nowMs) {
  if (dueMs === null || dueMs === undefined) return "";
  const s = Math.round((dueMs - nowMs) / 1000);
  if (s <= 0) return "now";
  return s < 60 ? `in about ${s} s` : `in about ${Math.floor(s / 60)} min ${s % 60} s`;
}

// A coloured swatch of a part or piece, in its shape (brick, plate, round...), for the lists.
export function swatch(item) {
  const s = el("span", `swatch shape-${item.shape || "brick"}`);
  s.style.setProperty("--swatch", item.color);
  s.setAttribute("aria-hidden", "true");
  return s;
}
