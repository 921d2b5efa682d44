// What every task page shares: the phase tests wait on, the error line, the between-trials overlay.

export function setPhase(phase) {
  document.body.dataset.phase = phase; // your-turn | busy | ready | completed | step
}

export function showError(message) {
  const el = document.getElementById("error");
  el.textContent = message || "";
  el.hidden = !message;
}

// A request the server refused or that never got through. A stale page or a retried request gets
// the server's state with the refusal (err.body.state): the page shows that state through `render`,
// with the server's reason on the error line when `withReason`. Anything else goes on the error
// line. Returns whether the server's state was shown.
export function fail(err, render, { withReason = true } = {}) {
  if (err.body && err.body.state) {
    render(err.body.state);
    if (withReason) showError(err.body.detail || "");
    return true;
  }
  showError(err.message);
  return false;
}

// The overlay is a card that leaves the board visible (no opaque layer over the goal or the target
// tower it talks about). Its button takes the focus, so a keyboard user can go on with Enter.
export function showOverlay(text, buttonLabel) {
  const overlay = document.getElementById("overlay");
  const button = document.getElementById("overlay-button");
  document.getElementById("overlay-text").textContent = text;
  button.hidden = !buttonLabel;
  button.textContent = buttonLabel || "";
  overlay.hidden = false;
  if (buttonLabel) button.focus({ preventScroll: !isKeyboardUser() });
}

// Whether the participant's last input was a key (not a pointer): a keyboard user gets the board's
// cursor, and a new overlay scrolls itself into view; a mouse user's page does not jump.
let lastInput = "pointer";
document.addEventListener("keydown", () => { lastInput = "key"; }, true);
document.addEventListener("pointerdown", () => { lastInput = "pointer"; }, true);

export function isKeyboardUser() {
  return lastInput === "key";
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

// An overlay that waits for the participant (a restart, a new teammate): resolves when its button
// is pressed. The page's own overlay handler ignores the press (its phase is not "ready").
export function notice(text, buttonLabel) {
  showOverlay(text, buttonLabel);
  setPhase("notice");
  const button = document.getElementById("overlay-button");
  return new Promise((resolve) => {
    button.addEventListener("click", () => { hideOverlay(); resolve(); }, { once: true });
  });
}

// The robot of this part, by the name and colour the study file gives it (view.teammate).
export function showTeammate(view) {
  const el = document.getElementById("teammate");
  const teammate = view && view.teammate;
  if (!el) return;
  el.hidden = !teammate;
  if (!teammate) return;
  el.textContent = `Your teammate: ${teammate.name}`;
  el.style.setProperty("--teammate", teammate.color);
}
