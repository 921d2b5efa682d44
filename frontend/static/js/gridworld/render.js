// Draws the navigation gridworld on a canvas, as in the TASC paper's Figure 1.

export const COLORS = {
  empty: "#ffffff",
  line: "#d5d9e0",
  obstacle: "#111111",
  start: "#b9b9b9",
  goal: "#1b7a35",
  otherGoal: "#a6dcae",
  move: "#8fb8ff",
  car: "#d6402b",
};

export class GridRenderer {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.task = null;
  }

  setTask(task) {
    this.task = task;
    const ratio = window.devicePixelRatio || 1;
    const size = 520;
    this.canvas.width = size * ratio;
    this.canvas.height = size * ratio;
    this.ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    this.cell = size / Math.max(task.width, task.height);
  }

  // The grid cell under a pointer event, or null.
  cellAt(event) {
    const box = this.canvas.getBoundingClientRect();
    const scale = box.width / (this.cell * this.task.width);
    const x = Math.floor((event.clientX - box.left) / (this.cell * scale));
    const y = Math.floor((event.clientY - box.top) / (this.cell * scale));
    if (x < 0 || y < 0 || x >= this.task.width || y >= this.task.height) return null;
    return { x, y };
  }

  draw({ goal, car, moves = [] }) {
    const { ctx, cell, task } = this;
    ctx.clearRect(0, 0, task.width * cell, task.height * cell);
    const fill = (c, color) => {
      ctx.fillStyle = color;
      ctx.fillRect(c.x * cell, c.y * cell, cell, cell);
    };
    for (let y = 0; y < task.height; y++) for (let x = 0; x < task.width; x++) fill({ x, y }, COLORS.empty);
    fill(task.start, COLORS.start);
    for (const o of task.obstacles) fill(o, COLORS.obstacle);
    for (const g of task.goals) fill(g, g.name === goal ? COLORS.goal : COLORS.otherGoal);
    for (const m of moves) if (m.action !== "idle") fill(m, COLORS.move);
    ctx.strokeStyle = COLORS.line;
    ctx.lineWidth = 1;
    for (let i = 0; i <= task.width; i++) {
      ctx.beginPath(); ctx.moveTo(i * cell + 0.5, 0); ctx.lineTo(i * cell + 0.5, task.height * cell); ctx.stroke();
    }
    for (let j = 0; j <= task.height; j++) {
      ctx.beginPath(); ctx.moveTo(0, j * cell + 0.5); ctx.lineTo(task.width * cell, j * cell + 0.5); ctx.stroke();
    }
    if (!task.participant_knows_goal) {
      ctx.fillStyle = "#12391c";
      ctx.font = `${Math.round(cell * 0.45)}px system-ui, sans-serif`;
      ctx.textAlign = "center";
      ctx.textBaseline = "middle";
      for (const g of task.goals) ctx.fillText(g.name, (g.x + 0.5) * cell, (g.y + 0.5) * cell);
    }
    if (car) {
      ctx.fillStyle = COLORS.car;
      ctx.beginPath();
      ctx.arc((car.x + 0.5) * cell, (car.y + 0.5) * cell, cell * 0.32, 0, 2 * Math.PI);
      ctx.fill();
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
