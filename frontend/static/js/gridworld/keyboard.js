// The grid's keyboard: a cursor on the car's 3 x 3 neighbourhood, moved by the arrow keys and
// committed with Enter or Space; S (or 5 on the number pad) stays; the number pad moves at once.
//
// Our choice where the issue is silent: arrows move a cursor rather than the car, so a diagonal is
// two arrows (Up then Right) and nothing is sent before Enter. The cursor keeps its direction after a
// move while that move is still legal, so "Right, Enter, Enter, Enter" drives right three times.

const ARROWS = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] };
// The number pad's layout is a compass: 7 8 9 / 4 5 6 / 1 2 3.
const NUMPAD = {
  Numpad7: [-1, -1], Numpad8: [0, -1], Numpad9: [1, -1],
  Numpad4: [-1, 0], Numpad5: [0, 0], Numpad6: [1, 0],
  Numpad1: [-1, 1], Numpad2: [0, 1], Numpad3: [1, 1],
};

// What a key means on the board: {kind: "cursor", dx, dy} (move the cursor by one),
// {kind: "commit"} (move to the cursor), {kind: "go", dx, dy} (move there now), {kind: "stay"},
// {kind: "reset"} (cursor back on the car), or null for keys the board leaves alone.
export function keyIntent(event) {
  if (event.altKey || event.ctrlKey || event.metaKey) return null;
  if (event.code in NUMPAD) {
    const [dx, dy] = NUMPAD[event.code];
    return dx === 0 && dy === 0 ? { kind: "stay" } : { kind: "go", dx, dy };
  }
  if (event.key in ARROWS) {
    const [dx, dy] = ARROWS[event.key];
    return { kind: "cursor", dx, dy };
  }
  if (event.key === "Enter" || event.key === " ") return { kind: "commit" };
  if (event.key === "s" || event.key === "S") return { kind: "stay" };
  if (event.key === "Escape") return { kind: "reset" };
  return null;
}

const clamp = (v) => Math.max(-1, Math.min(1, v));

const NAMES = {
  "-1,-1": "up and left", "0,-1": "up", "1,-1": "up and right",
  "-1,0": "left", "0,0": "the car's own cell (stay)", "1,0": "right",
  "-1,1": "down and left", "0,1": "down", "1,1": "down and right",
};

// The offset (dx, dy) of the chosen cell from the car, each in -1..1.
export class Cursor {
  constructor() {
    this.dx = 0;
    this.dy = 0;
  }

  // Moves the cursor by one step, staying within the car's neighbourhood and the board.
  nudge(dx, dy, car, task) {
    const nx = clamp(this.dx + dx);
    const ny = clamp(this.dy + dy);
    if (car.x + nx >= 0 && car.x + nx < task.width) this.dx = nx;
    if (car.y + ny >= 0 && car.y + ny < task.height) this.dy = ny;
  }

  reset() {
    this.dx = 0;
    this.dy = 0;
  }

  cell(car) {
    return { x: car.x + this.dx, y: car.y + this.dy };
  }

  // After a move: keep the direction while it is still a legal move from the new cell.
  keepIfLegal(car, legalMoves) {
    const c = this.cell(car);
    if (!legalMoves.some((m) => m.x === c.x && m.y === c.y)) this.reset();
  }

  describe() {
    return NAMES[`${this.dx},${this.dy}`];
  }
}
