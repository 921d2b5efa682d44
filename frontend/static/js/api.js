// The participant API client: every call returns {ok, status, body}; a lost connection is retried.

export class ApiError extends Error {
  constructor(status, body) {
    super((body && body.detail) || `request failed (${status})`);
    this.status = status;
    this.body = body;
  }
}

async function request(method, url, body, { retries = 4 } = {}) {
  let delay = 500;
  for (let attempt = 0; ; attempt++) {
    let response;
    try {
      response = await fetch(url, {
        method,
        headers: body ? { "Content-Type": "application/json" } : {},
        body: body ? JSON.stringify(body) : undefined,
        credentials: "same-origin",
      });
    } catch (networkError) {
      // The same request may be sent again safely: the server refuses a step applied twice (409).
      if (attempt >= retries) throw new ApiError(0, { detail: "The connection to the server was lost. Please check your internet connection and reload the page." });
      await new Promise((r) => setTimeout(r, delay));
      delay *= 2;
      continue;
    }
    let data = null;
    try { data = await response.json(); } catch { data = null; }
    if (response.ok) return data;
    if (response.status >= 500 && attempt < retries) {
      await new Promise((r) => setTimeout(r, delay));
      delay *= 2;
      continue;
    }
    throw new ApiError(response.status, data);
  }
}

// A participant event of the running trial: one route, the event's `type` says which (each task
// registers its own; see the API's POST /api/sessions/{id}/events).
const event = (sid, type, stepIndex, fields = {}) =>
  request("POST", `/api/sessions/${sid}/events`, { type, step_index: stepIndex, ...fields });

// The reply to an event that leaves its trial running carries the trial alone ("scope": "trial"):
// it updates the view the page holds. Any other reply (a trial that ended, a 409's state) is a
// whole view.
export const applyReply = (view, reply) => (reply && reply.scope === "trial" ? { ...view, ...reply } : reply);

export const api = {
  session: (sid) => request("GET", `/api/sessions/${sid}`),
  startTrial: (sid, index) => request("POST", `/api/sessions/${sid}/trials/${index}/start`),
  event,
  act: (sid, stepIndex, action) => event(sid, "move", stepIndex, { action }),
  predict: (sid, stepIndex, goal, confidence) => event(sid, "predict", stepIndex, { goal, confidence }),
  press: (sid, stepIndex, block) => event(sid, "press", stepIndex, { block }),
  // `extra`: the tower page's held_ms (pointer-down to pointer-up) and input (pointer | keyboard | resume).
  drop: (sid, stepIndex, block, to, extra = {}) => event(sid, "drop", stepIndex, { block, to, ...extra }),
};
