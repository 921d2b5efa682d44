// The floor plan: the two inspection stations with their kits, the two build stations, the three
// workers' avatars at the stations the trial view puts them (trial.positions) and the co-leader's
// speech bubble. Positions are the task view's fractions (0..1) of the floor's box; the stations
// are DOM cards placed there, so their labels stay text at every size.
import { agentLabel, buildStationOf, el, kindOf } from "./names.js";

// Where each worker stands beside a station's card (fractions of the card), so that two workers
// at one station never hide each other.
const SPOT = { subject: [0.18, 1.0], "co-leader": [0.5, 1.0], assistant: [0.82, 1.0] };

// The floor's cards are placed by CSS from --x and --y (kitting.css: .station), so that a phone's
// narrower floor can give them more of its width. `bubble` is the co-leader's speech bubble, above
// the floor (it never covers a station or a worker).
export function buildFloor(task, floor, bubble) {
  const stations = new Map();
  const kits = new Map();
  for (const s of task.stations) {
    const card = el("div", `station ${s.kind}`);
    card.dataset.station = s.name;
    card.style.setProperty("--x", String(s.x));
    card.style.setProperty("--y", String(s.y));
    card.append(el("h3", "", s.label));
    const shelf = el("div", "kits");
    shelf.setAttribute("role", "list");
    card.append(shelf);
    floor.append(card);
    stations.set(s.name, { card, shelf, station: s });
  }
  for (const k of task.kits) {
    const chip = el("span", "kit-chip", k.label.replace(/^Kit /, "K"));
    chip.setAttribute("role", "listitem");
    chip.dataset.kit = k.name;
    kits.set(k.name, chip);
  }
  const avatars = new Map();
  for (const a of task.agents) {
    const av = el(a.name === "subject" ? "button" : "div", `avatar ${a.name}`);
    av.dataset.agent = a.name;
    if (a.name === "subject") {
      av.type = "button";
      av.disabled = true;
    }
    // Short names under the avatars (two workers at one station stand side by side); the full
    // label ("Robot co-leader") is in the bubble, the header and the avatar's aria-label.
    const short = { subject: "You", "co-leader": "Co-leader" }[a.name] || a.label;
    av.append(el("span", "avatar-head"), el("span", "avatar-name", short));
    floor.append(av);
    avatars.set(a.name, av);
  }
  return { floor, stations, kits, avatars, bubble };
}

// A kit's place, from the subtasks: on its inspection station until fetched, then on the build
// station of whoever builds it, built or waiting.
function kitPlace(task, trial, kit) {
  const of = (kind) => (trial.subtasks || []).find((s) => s.subtask === `${kit.name}.${kind}`);
  const fetch = of("fetch"), build = of("build");
  if (!fetch || fetch.status !== "done") return { station: kit.station, state: fetch && fetch.status === "running" ? "taken" : "waiting" };
  const builder = (build && build.agent) || "subject";
  const at = buildStationOf(task, builder);
  return { station: at ? at.name : kit.station, state: build && build.status === "done" ? "built" : "delivered" };
}

export function drawFloor(plan, task, trial, current) {
  for (const { shelf } of plan.stations.values()) shelf.replaceChildren();
  for (const k of task.kits) {
    const chip = plan.kits.get(k.name);
    const place = kitPlace(task, trial, k);
    chip.className = `kit-chip ${place.state}${current && current.startsWith(`${k.name}.`) ? " mine" : ""}`;
    chip.title = `${k.label}: ${{ waiting: "at its station", taken: "being fetched", delivered: "waiting to be built", built: "built" }[place.state]}`;
    chip.setAttribute("aria-label", chip.title);
    plan.stations.get(place.station).shelf.append(chip);
  }
  // The station of the participant's running subtask is marked: where to go, or where to build.
  const target = current ? currentStation(task, trial, current) : null;
  for (const [name, s] of plan.stations) s.card.classList.toggle("target", name === target);
  const floorBox = plan.floor.getBoundingClientRect();
  for (const [agent, av] of plan.avatars) {
    const at = plan.stations.get((trial.positions || {})[agent]);
    av.hidden = !at;
    if (!at) continue;
    const c = at.card.getBoundingClientRect();
    const [fx, fy] = SPOT[agent] || [0.5, 1.0];
    av.style.left = `${Math.round(c.left - floorBox.left + c.width * fx)}px`;
    av.style.top = `${Math.round(c.top - floorBox.top + c.height * fy)}px`;
    av.setAttribute("aria-label", `${agent === "subject" ? "You" : agentLabel(task, agent)}: at ${at.station.label}`);
  }
  // An empty bubble keeps its room (the floor below never jumps under a finger or a drag).
  plan.bubble.querySelector(".speech-text").textContent = trial.message || "…";
  plan.bubble.classList.toggle("quiet", !trial.message);
  plan.bubble.hidden = false;
}

// Where the participant's subtask is done: a fetch's inspection station until the kit is carried,
// a build at the builder's station.
export function currentStation(task, trial, subtask) {
  const kit = task.kits.find((k) => k.name === subtask.split(".")[0]);
  if (kindOf(subtask) === "fetch") return kit.station;
  const s = buildStationOf(task, "subject");
  return s ? s.name : null;
}
