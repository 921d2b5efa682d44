// What every task page shares: the phase tests wait on, the error line, the between-trials overlay.

export function setPhase(phase) {
  document.body.dataset.phase = phase; // your-turn | busy | ready | completed | step
}

export function showError(message) {
  const el = document.getElementById("error");
  el.textContent = message || "";
  el.hidden = !message;
}

export function showOverlay(text, buttonLabel) {
  const overlay = document.getElementById("overlay");
  const button = document.getElementById("overlay-button");
  document.getElementById("overlay-text").textContent = text;
  button.hidden = !buttonLabel;
  button.textContent = buttonLabel || "";
  overlay.hidden = false;
}

export function hideOverlay() {
  document.getElementById("overlay").hidden = true;
}

// When the trials of this part are over the server moves on to a form page (a questionnaire, the
// completion page): say how the last trial went, and reload to show what comes next.
export function partOver(view, lastTrialText) {
  if (view.status !== "page" && view.status !== "completed") return false;
  showOverlay(`${lastTrialText}This part is finished.`, "Continue");
  document.getElementById("overlay-button").onclick = () => window.location.reload();
  setPhase("page");
  return true;
}
