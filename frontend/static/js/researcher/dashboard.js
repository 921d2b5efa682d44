// The dashboard's figures, refreshed in place: every 10 s (while the tab is visible) the
// progress fragment is fetched and replaces the old one; no full reload, the scroll stays.
// A lapsed login (the server redirects to the login form) takes the page to the login form.

const PERIOD_MS = 10000;
const box = document.getElementById("progress");
const note = document.getElementById("refreshed");

async function refresh() {
  if (document.hidden || !box) return;
  let response;
  try {
    response = await fetch(box.dataset.url, { credentials: "same-origin", headers: { Accept: "text/html" } });
  } catch {
    note.textContent = "Could not reach the server; the figures shown may be out of date. Retrying…";
    return;
  }
  if (response.redirected && new URL(response.url).pathname === "/researcher/login") {
    window.location.assign("/researcher/login");
    return;
  }
  if (!response.ok) {
    note.textContent = `The server answered ${response.status}; the figures shown may be out of date. Retrying…`;
    return;
  }
  const html = await response.text();
  const open = new Set([...box.querySelectorAll("details[open]")].map((d) => d.closest("section")?.id));
  box.innerHTML = html;
  for (const id of open) box.querySelector(`#${CSS.escape(id)} details`)?.setAttribute("open", "");
  box.dataset.refreshed = String(Number(box.dataset.refreshed || 0) + 1);
  note.textContent = `Updated at ${new Date().toLocaleTimeString()}; updates by itself every 10 seconds.`;
}

setInterval(refresh, PERIOD_MS);
document.addEventListener("visibilitychange", () => { if (!document.hidden) refresh(); });
