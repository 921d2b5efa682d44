// Where everything sits on the tower stage, in stage pixels (the stage is scaled only when even the
// narrow arrangement is wider than the page). Two arrangements, chosen by the room there is:
//   wide   (about 880 px): storage | prep | table | target tower, side by side;
//   narrow (300-560 px, phones): the target tower beside the table on top, prep below them,
//          storage at the bottom, so that a block travels up the screen as it goes to the tower.
// Each area holds its blocks on a grid (storage: one cell per block id; prep: in id order) or as a
// stack (table and target: bottom to top). Sizes follow the number of blocks and the widest block.

export function blockWidth(units) {
  return 36 + 22 * units;
}

const LABEL = 24; // room above an area for its name
const WIDE_MIN = 800; // below this many page pixels, the narrow arrangement

function gridHeight(cells, cols, blockH) {
  return 10 + Math.ceil(cells / cols) * (blockH + 8);
}

// The arrangement for `blocks` (the view's task.blocks) in a page `room` pixels wide.
export function makeLayout(blocks, room) {
  const n = blocks.length;
  const widest = Math.max(...blocks.map((b) => blockWidth(b.units)));
  return room >= WIDE_MIN ? wide(n, widest) : narrow(n, widest, Math.max(300, Math.min(room, 560)));
}

function wide(n, widest) {
  const blockH = 34;
  const colW = widest + 32;
  const storage = { left: 10, width: 2 * colW + 16, cols: 2, pitchY: blockH + 22 };
  const prep = { left: storage.left + storage.width + 40, width: widest + 68, cols: 1, pitchY: blockH + 8 };
  const table = { left: prep.left + prep.width + 20, width: widest + 48 };
  const target = { left: table.left + table.width + 30, width: widest + 68 };
  const height = Math.max(
    200,
    12 + Math.ceil(n / 2) * storage.pitchY,
    12 + n * prep.pitchY,
    16 + n * (blockH + 2),
  );
  for (const a of [storage, prep, table, target]) Object.assign(a, { top: LABEL, height });
  return {
    kind: "wide", blockH, width: target.left + target.width + 10, height: LABEL + height + 8,
    areas: { storage, prep, table }, target,
    // The overlay leaves the target tower in view: it covers the three areas only.
    overlay: { left: 0, top: 0, width: target.left - 12, height: LABEL + height + 8 },
  };
}

function narrow(n, widest, width) {
  const blockH = 28;
  const half = (width - 8 - 10) / 2;
  const stackH = 16 + n * (blockH + 2);
  const cols = Math.max(1, Math.floor((width - 8 - 8) / (widest + 8)));
  const rowsH = gridHeight(n, cols, blockH);
  const target = { left: 4, top: LABEL, width: half, height: stackH };
  const table = { left: 4 + half + 10, top: LABEL, width: half, height: stackH };
  const prep = { left: 4, top: table.top + stackH + LABEL + 4, width: width - 8, height: rowsH, cols, pitchY: blockH + 8 };
  const storage = { left: 4, top: prep.top + rowsH + LABEL + 4, width: width - 8, height: rowsH, cols, pitchY: blockH + 8 };
  const height = storage.top + rowsH + 6;
  return {
    kind: "narrow", blockH, width, height, areas: { storage, prep, table }, target,
    // The overlay leaves the target tower and the table in view: it covers prep and storage.
    overlay: { left: 0, top: prep.top - LABEL - 2, width, height: height - (prep.top - LABEL - 2) },
  };
}

// The top-left corner of the cell `i` of a grid area, for a block `w` wide.
function cell(a, i, w, blockH) {
  const cellW = (a.width - 8) / a.cols;
  const col = i % a.cols;
  const row = Math.floor(i / a.cols);
  return { x: a.left + 4 + col * cellW + (cellW - w) / 2, y: a.top + 10 + row * a.pitchY + (a.pitchY - 8 - blockH) / 2 };
}

// The top-left corner of a block at height `h` (0 the bottom) of a stack in `a`.
export function stackSlot(geo, a, h, w) {
  return { x: a.left + (a.width - w) / 2, y: a.top + a.height - 8 - (h + 1) * (geo.blockH + 2) };
}

// The top-left corner of `block` in area `area` given the full state.
export function slot(geo, state, block, area, blocks) {
  const w = blockWidth(blocks[block].units);
  const a = geo.areas[area];
  if (area === "table") return stackSlot(geo, a, state.table.indexOf(block), w);
  if (area === "prep") return cell(a, [...state.prep].sort((p, q) => p - q).indexOf(block), w, geo.blockH);
  return cell(a, block, w, geo.blockH);
}

// Where a block would land if moved to `area` now (the next free slot there).
export function landing(geo, state, block, area, blocks) {
  const next = { storage: [...state.storage], prep: [...state.prep], table: [...state.table] };
  for (const k of Object.keys(next)) next[k] = next[k].filter((b) => b !== block);
  next[area].push(block);
  return slot(geo, next, block, area, blocks);
}

export function areaOf(state, block) {
  if (state.table.includes(block)) return "table";
  if (state.prep.includes(block)) return "prep";
  return "storage";
}

// The area under a point of the stage, or null.
export function areaAt(geo, x, y) {
  for (const [name, a] of Object.entries(geo.areas)) {
    if (x >= a.left && x <= a.left + a.width && y >= a.top && y <= a.top + a.height) return name;
  }
  return null;
}
