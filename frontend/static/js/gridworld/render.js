// Draws the navigation gridworld on a canvas, as in the TASC paper's Figure 1, and the legend's
// swatches with the same code, so the legend always matches the board.

export const COLORS = {
  empty: "#ffffff",
  line: "#d5d9e0",
  obstacle: "#111111",
  start: "#b9b9b9",
  goal: "#1b7a35",
  goalMark: "#ffffff",   // the star on the participant's goal: 5.4:1 on the dark green
  otherGoal: "#a6dcae",
  letter: "#12391c",     // goal letters (nav 2): 9.6:1 on the light green
  move: "#8fb8ff",
  moveMark: "#123e8c",   // the dot on a cell you can move to: 6.0:1 on the light blue
  car: "#d6402b",
  cursor: "#1d2330",     // the keyboard cursor's frame
  highlight: "#0b3d18",  // the ring round the goal while the overlay talks about it
};

// The drawing's cell size in CSS pixels: the stylesheet scales the canvas to the viewport, keeping
// the grid's own aspect ratio (--cols / --rows).
export const CELL_PX = 52;

// A five-pointed star centred on (cx, cy): the goal's mark, so the goal is not told by colour alone.
function star(ctx, cx, cy, r) {
  ctx.beginPath();
  for (let i = 0; i < 10; i++) {
    const radius = i % 2 ? r * 0.45 : r;
    const angle = -Math.PI / 2 + (i * Math.PI) / 5;
    ctx.lineTo(cx + radius * Math.cos(angle), cy + radius * Math.sin(angle));
  }
  ctx.closePath();
  ctx.fill();
}

function dot(ctx, cx, cy, r, color) {
  ctx.fillStyle = color;
  ctx.beginPath();
  ctx.arc(cx, cy, r, 0, 2 * Math.PI);
  ctx.fill();
}

// One cell of kind ("empty" | "start" | "obstacle" | "goal" | "otherGoal" | "move") at pixel
// (px, py) with side s; ``letter`` is written on goals when given (nav 2 names its goals).
function paintCell(ctx, px, py, s, kind, letter) {
  ctx.fillStyle = COLORS[kind];
  ctx.fillRect(px, py, s, s);
  const cx = px + s / 2;
  const cy = py + s / 2;
  if (kind === "goal") {
    ctx.fillStyle = COLORS.goalMark;
    star(ctx, cx, cy, s * 0.36);
  } else if (kind === "move") {
    dot(ctx, cx, cy, s * 0.09, COLORS.moveMark);
  }
  if (letter && (kind === "goal" || kind === "otherGoal")) {
    ctx.fillStyle = kind === "goal" ? COLORS.goalMark : COLORS.letter;
    ctx.font = `600 ${Math.round(s * 0.45)}px system-ui, sans-serif`;
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.fillText(letter, cx, cy);
  }
}

// A legend swatch: a small canvas drawn as the board draws that kind of cell (or the car).
export function drawSwatch(canvas, kind, letter) {
  const ratio = window.devicePixelRatio || 1;
  const s = 20;
  canvas.width = s * ratio;
  canvas.height = s * ratio;
  const ctx = canvas.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  if (kind === "car") {
    paintCell(ctx, 0, 0, s, "empty");
    dot(ctx, s / 2, s / 2, s * 0.32, COLORS.car);
  } else {
    paintCell(ctx, 0, 0, s, kind, letter);
  }
  ctx.strokeStyle = "#889";
  ctx.strokeRect(0.5, 0.5, s - 1, s - 1);
}

export class GridRenderer {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.task = null;
  }

  setTask(task) {
    this.task = task;
    const ratio = window.devicePixelRatio || 1;
    this.cell = CELL_PX;
    // The backing store has the grid's own shape (a 12 x 8 grid is 3:2, not a square with a blank
    // third); the stylesheet sizes the element from the same two numbers.
    this.canvas.width = task.width * CELL_PX * ratio;
    this.canvas.height = task.height * CELL_PX * ratio;
    this.canvas.style.setProperty("--cols", String(task.width));
    this.canvas.style.setProperty("--rows", String(task.height));
    this.ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  }

  // The grid cell under a pointer event, or null. Measured on the content box (inside the border),
  // column and row each by their own scale.
  cellAt(event) {
    const { canvas, task } = this;
    const box = canvas.getBoundingClientRect();
    const cellW = canvas.clientWidth / task.width;
    const cellH = canvas.clientHeight / task.height;
    const x = Math.floor((event.clientX - box.left - canvas.clientLeft) / cellW);
    const y = Math.floor((event.clientY - box.top - canvas.clientTop) / cellH);
    if (x < 0 || y < 0 || x >= task.width || y >= task.height) return null;
    return { x, y };
  }

  // ``highlight`` rings the participant's goal (while the overlay names it); ``cursor`` is the
  // keyboard's chosen cell, framed.
  draw({ goal, car, moves = [], cursor = null, highlight = false }) {
    const { ctx, cell, task } = this;
    const letters = !task.participant_knows_goal;
    ctx.clearRect(0, 0, task.width * cell, task.height * cell);
    const kinds = new Map();
    const key = (c) => `${c.x},${c.y}`;
    kinds.set(key(task.start), "start");
    for (const o of task.obstacles) kinds.set(key(o), "obstacle");
    for (const g of task.goals) kinds.set(key(g), g.name === goal ? "goal" : "otherGoal");
    const movable = new Set(moves.filter((m) => m.action !== "idle").map(key));
    const names = new Map(task.goals.map((g) => [key(g), g.name]));
    for (let y = 0; y < task.height; y++) {
      for (let x = 0; x < task.width; x++) {
        const k = key({ x, y });
        let kind = kinds.get(k) || "empty";
        const goalHere = kind === "goal" || kind === "otherGoal";
        if (movable.has(k) && !goalHere) kind = "move";
        paintCell(ctx, x * cell, y * cell, cell, kind, letters ? names.get(k) : null);
        if (movable.has(k) && goalHere) {
          // A goal you can step on keeps its colour and mark, framed in the move colour.
          ctx.strokeStyle = COLORS.move;
          ctx.lineWidth = 5;
          ctx.strokeRect(x * cell + 3.5, y * cell + 3.5, cell - 7, cell - 7);
        }
      }
    }
    ctx.strokeStyle = COLORS.line;
    ctx.lineWidth = 1;
    for (let i = 0; i <= task.width; i++) {
      ctx.beginPath(); ctx.moveTo(i * cell + 0.5, 0); ctx.lineTo(i * cell + 0.5, task.height * cell); ctx.stroke();
    }
    for (let j = 0; j <= task.height; j++) {
      ctx.beginPath(); ctx.moveTo(0, j * cell + 0.5); ctx.lineTo(task.width * cell, j * cell + 0.5); ctx.stroke();
    }
    const g = highlight && task.goals.find((c) => c.name === goal);
    if (g) {
      ctx.strokeStyle = COLORS.highlight;
      ctx.lineWidth = 4; // inside the cell, so a goal on the edge of the board is ringed all round
      ctx.strokeRect(g.x * cell + 2, g.y * cell + 2, cell - 4, cell - 4);
    }
    if (car) dot(ctx, (car.x + 0.5) * cell, (car.y + 0.5) * cell, cell * 0.32, COLORS.car);
    if (cursor) {
      ctx.lineWidth = 4;
      ctx.strokeStyle = COLORS.cursor;
      ctx.strokeRect(cursor.x * cell + 3, cursor.y * cell + 3, cell - 6, cell - 6);
      ctx.lineWidth = 1.5;
      ctx.strokeStyle = "#ffffff";
      ctx.strokeRect(cursor.x * cell + 6, cursor.y * cell + 6, cell - 12, cell - 12);
    }
  }

  // Slides the car from one cell to the next; resolves when done.
  animate(frame, from, to, ms) {
    return new Promise((resolve) => {
      const t0 = performance.now();
      const tick = (now) => {
        const k = Math.min(1, (now - t0) / ms);
        const car = { x: from.x + (to.x - from.x) * k, y: from.y + (to.y - from.y) * k };
        this.draw({ ...frame, car });
        if (k < 1) requestAnimationFrame(tick);
        else resolve();
      };
      requestAnimationFrame(tick);
    });
  }
}
