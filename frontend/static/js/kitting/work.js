// The participant's subtask, as real manipulations (the contract's `manipulate` events):
// - a fetch: walk to the kit's station (drag your avatar onto it, or press Walk), tick each part
//   of the kit against its list, carry the kit to your build station (drag it there, or press Carry);
//   in that order (the checks in any order), as the server requires;
// - a build: drag each piece into its outline, or press it (any order).
// Every control is a button or a checkbox, so the keyboard does all of it; drags work by mouse,
// pen or finger (assembly's `draggable`). A manipulation shows as done when the server counts it
// (trial.mine.done), so a reloaded page redraws the subtask where it was.
import { draggable } from "../assembly/workspace.js";
import { buildStationOf, el, kitOf, kindOf, manipulationsOf, stationOf, swatch } from "./names.js";

// A drop target that is whichever element `pick()` gives when asked (the floor's station of the
// subtask under way), for `draggable`, which takes one target for good.
export const targetOf = (pick) => ({
  getBoundingClientRect: () => pick().getBoundingClientRect(),
  classList: { toggle: (c, on) => pick().classList.toggle(c, on), remove: (c) => pick().classList.remove(c) },
});

// Builds the steps of `subtask` in `box`; `manipulate(what)` sends one. Returns {update(done, busy)}.
export function buildWork(task, subtask, box, plan, manipulate) {
  box.replaceChildren();
  const kit = kitOf(task, subtask);
  const controls = new Map(); // manipulation -> control
  if (kindOf(subtask) === "fetch") {
    const station = stationOf(task, kit.station);
    const walk = el("button", "step-button", `Walk to ${station.label}`);
    walk.type = "button";
    walk.dataset.what = "walk";
    walk.addEventListener("click", () => manipulate("walk"));
    const walkStep = el("li", "step");
    walkStep.append(el("span", "step-n", "1"), walk, el("span", "muted hint", "or drag your avatar onto the station"));
    controls.set("walk", walk);
    const checkStep = el("li", "step checks");
    const list = el("fieldset", "parts");
    list.append(el("legend", "", `Tick each part of ${kit.label} against the list`));
    for (const p of kit.parts) {
      const label = el("label", "part-check");
      const box = el("input");
      box.type = "checkbox";
      box.dataset.what = `check:${p.name}`;
      box.addEventListener("change", () => { if (box.checked) manipulate(`check:${p.name}`); });
      label.append(box, swatch(p), el("span", "", p.label));
      list.append(label);
      controls.set(`check:${p.name}`, box);
    }
    checkStep.append(el("span", "step-n", "2"), list);
    const builder = buildStationOf(task, "subject");
    const carry = el("button", "step-button kit-box", `Carry ${kit.label} to ${builder ? builder.label.replace(/^Your/, "your") : "the build station"}`);
    carry.type = "button";
    carry.dataset.what = "carry";
    const carryStep = el("li", "step");
    carryStep.append(el("span", "step-n", "3"), carry, el("span", "muted hint", "or drag the kit onto the station"));
    controls.set("carry", carry);
    const ol = el("ol", "steps");
    ol.append(walkStep, checkStep, carryStep);
    box.append(ol);
    draggable(carry, targetOf(() => plan.stations.get(builder.name).card), () => manipulate("carry"), () => manipulate("carry"));
  } else {
    box.append(el("p", "muted", `Drag each piece of ${kit.label} into its outline, or press it.`));
    const row = el("div", "build-row");
    const tray = el("div", "tray");
    tray.setAttribute("role", "group");
    tray.setAttribute("aria-label", "Pieces to place");
    const outline = el("div", "outline");
    outline.setAttribute("role", "group");
    outline.setAttribute("aria-label", `The outline of ${kit.label}`);
    for (const p of kit.pieces) {
      const slot = el("span", `slot shape-${p.shape || "brick"}`);
      slot.dataset.piece = p.name;
      slot.style.left = `${100 * p.x}%`;
      slot.style.top = `${100 * p.y}%`;
      slot.style.setProperty("--piece", p.color);
      outline.append(slot);
      const piece = el("button", `piece shape-${p.shape || "brick"}`);
      piece.type = "button";
      piece.dataset.what = `place:${p.name}`;
      piece.style.setProperty("--piece", p.color);
      piece.setAttribute("aria-label", `${p.label}: place it in the outline`);
      piece.title = p.label;
      const place = () => manipulate(`place:${p.name}`);
      draggable(piece, slot, place, place);
      tray.append(piece);
      controls.set(`place:${p.name}`, piece);
      controls.set(`slot:${p.name}`, slot);
    }
    row.append(tray, outline);
    box.append(row);
  }
  const all = manipulationsOf(task, subtask);
  return {
    // What is left, in the order the server takes it: the first of them is the next step.
    left: (done) => all.filter((m) => !done.includes(m)),
    update(done, sentBefore) {
      const has = (m) => done.includes(m) || sentBefore.has(m);
      const walked = has("walk");
      const checked = all.filter((m) => m.startsWith("check:")).every(has);
      for (const m of all) {
        const c = controls.get(m);
        if (!c) continue;
        const isDone = done.includes(m);
        if (m.startsWith("check:")) {
          c.checked = has(m);
          c.disabled = has(m) || !walked;
          c.closest("label").classList.toggle("done", isDone);
        } else if (m.startsWith("place:")) {
          c.hidden = has(m);
          controls.get(`slot:${m.slice(6)}`).classList.toggle("filled", has(m));
        } else {
          c.disabled = has(m) || (m === "carry" && (!walked || !checked));
          c.classList.toggle("done", isDone);
          c.closest("li").classList.toggle("done", isDone);
          c.dataset.doneMark = isDone ? "✓ " : "";
        }
      }
      const avatar = plan.avatars.get("subject");
      if (avatar) avatar.disabled = !(kindOf(subtask) === "fetch" && !has("walk"));
    },
    // The subject's avatar is dragged onto the station for the walk (floor.js made it a button).
    walkTarget: kindOf(subtask) === "fetch" ? () => plan.stations.get(kit.station).card : null,
  };
}
