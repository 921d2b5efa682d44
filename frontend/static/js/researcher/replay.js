// The replay's stepping: Previous / Next (links that work without script too) and the arrow
// keys show one step at a time, in place; the address follows (?step=K), so a reload or a shared
// link opens the same step. The stepper says which step is shown (#replay-status, and its
// data-shown), which is what the browser tests wait on.

const stepper = document.getElementById("stepper");
const steps = [...document.querySelectorAll("article.replay-step")];
const status = document.getElementById("replay-status");
const prev = document.getElementById("prev");
const next = document.getElementById("next");

function show(number) {
  const n = steps.length;
  const k = Math.min(Math.max(number, 1), n);
  for (const step of steps) step.hidden = Number(step.dataset.number) !== k;
  stepper.dataset.shown = String(k);
  status.textContent = `Step ${k} of ${n}`;
  for (const [link, target, edge] of [[prev, k - 1, k === 1], [next, k + 1, k === n]]) {
    const url = new URL(link.href);
    url.searchParams.set("step", String(Math.min(Math.max(target, 1), n)));
    link.href = url.toString();
    if (edge) link.setAttribute("aria-disabled", "true");
    else link.removeAttribute("aria-disabled");
  }
  const here = new URL(window.location.href);
  here.searchParams.set("step", String(k));
  window.history.replaceState(null, "", here.toString());
}

function move(delta) {
  show(Number(stepper.dataset.shown) + delta);
}

if (stepper && steps.length) {
  prev.addEventListener("click", (e) => { e.preventDefault(); move(-1); });
  next.addEventListener("click", (e) => { e.preventDefault(); move(1); });
  document.addEventListener("keydown", (e) => {
    if (e.altKey || e.ctrlKey || e.metaKey || e.shiftKey) return;
    const typing = e.target instanceof HTMLElement && e.target.closest("input, textarea, select");
    if (typing) return;
    if (e.key === "ArrowLeft") { e.preventDefault(); move(-1); }
    if (e.key === "ArrowRight") { e.preventDefault(); move(1); }
  });
  stepper.dataset.ready = "1";
}
