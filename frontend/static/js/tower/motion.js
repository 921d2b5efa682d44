// How a block moves on the stage: at most a given distance per frame toward a point, by the clock
// (not by the frame count), so a busy machine's slow frames never slow a block down or break it.

function finite(p) {
  return p !== null && p !== undefined && Number.isFinite(p.x) && Number.isFinite(p.y);
}

export function distance(a, b) {
  return Math.hypot(b.x - a.x, b.y - a.y);
}

// The point at most `maxStep` from `pos` toward `to` (exactly `to` when it is within reach). A
// negative or broken step is no step; a broken target is ignored; a broken position jumps to the
// target. At zero distance the result is `to` itself: nothing is ever divided by zero.
export function stepToward(pos, to, maxStep) {
  if (!finite(to)) return finite(pos) ? { x: pos.x, y: pos.y } : { x: 0, y: 0 };
  if (!finite(pos)) return { x: to.x, y: to.y };
  const step = Number.isFinite(maxStep) && maxStep > 0 ? maxStep : 0;
  const dist = distance(pos, to);
  if (dist <= step) return { x: to.x, y: to.y };
  const k = step / dist; // dist > step >= 0 here
  return { x: pos.x + (to.x - pos.x) * k, y: pos.y + (to.y - pos.y) * k };
}

// Moves an element (with `_pos` and a `place(el, pos)` function) to `to` at `speed` px/s on
// animation frames. Returns {done: a Promise resolved on arrival, hurry(seconds): arrive within
// about that long from now, stop(): end where it is}.
export function glide(el, to, speed, place) {
  let resolve;
  const done = new Promise((r) => { resolve = r; });
  let last = performance.now();
  let stopped = false;
  const tick = () => {
    if (stopped) return;
    const now = performance.now(); // read here, never the frame's timestamp (it may be earlier)
    const dt = Math.max(0, now - last) / 1000;
    last = now;
    const next = stepToward(el._pos, to, speed * dt);
    place(el, next);
    if (next.x === to.x && next.y === to.y) { stopped = true; resolve(); return; }
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
  return {
    done,
    hurry(seconds = 0.2) {
      speed = Math.max(speed, distance(el._pos, to) / seconds);
    },
    stop() {
      stopped = true;
      resolve();
    },
  };
}
