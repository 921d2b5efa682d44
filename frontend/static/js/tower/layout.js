// Where each block sits on the stage: storage in two columns, prep in a column, the table as a stack.

export const BLOCK_H = 34;
export const AREAS = {
  storage: { left: 10, width: 280 },
  prep: { left: 330, width: 170 },
  table: { left: 520, width: 150 },
};
const TOP = 30;
const FLOOR = TOP + 380;

export function blockWidth(units) {
  return 36 + 22 * units;
}

// The top-left corner of `block` in area `area` given the full state.
export function slot(state, block, area, blocks) {
  const w = blockWidth(blocks[block].units);
  const a = AREAS[area];
  if (area === "table") {
    const h = state.table.indexOf(block);
    return { x: a.left + (a.width - w) / 2, y: FLOOR - (h + 1) * (BLOCK_H + 2) };
  }
  if (area === "prep") {
    const i = [...state.prep].sort((p, q) => p - q).indexOf(block);
    return { x: a.left + (a.width - w) / 2, y: TOP + 12 + i * (BLOCK_H + 12) };
  }
  const col = block % 2;
  const row = Math.floor(block / 2);
  return { x: a.left + 12 + col * 134, y: TOP + 12 + row * (BLOCK_H + 30) };
}

// Where a block would land if moved to `area` now (the next free slot there).
export function landing(state, block, area, blocks) {
  const next = { storage: [...state.storage], prep: [...state.prep], table: [...state.table] };
  for (const k of Object.keys(next)) next[k] = next[k].filter((b) => b !== block);
  if (area === "table") next.table.push(block);
  else next[area].push(block);
  return slot(next, block, area, blocks);
}

export function areaOf(state, block) {
  if (state.table.includes(block)) return "table";
  if (state.prep.includes(block)) return "prep";
  return "storage";
}

// The area under a point of the stage, or null.
export function areaAt(x, y) {
  for (const [name, a] of Object.entries(AREAS)) {
    if (x >= a.left && x <= a.left + a.width && y >= TOP && y <= FLOOR) return name;
  }
  return null;
}
