// The colour of a block's number: black or white, whichever contrasts more with the block
// (WCAG 2 relative luminance). One of the two always reaches at least 4.58:1, since the two
// ratios multiply to 21 for any colour.

function channel(c) {
  const s = c / 255;
  return s <= 0.04045 ? s / 12.92 : ((s + 0.055) / 1.055) ** 2.4;
}

export function luminance([r, g, b]) {
  return 0.2126 * channel(r) + 0.7152 * channel(g) + 0.0722 * channel(b);
}

export function contrast(a, b) {
  const [hi, lo] = [luminance(a), luminance(b)].sort((x, y) => y - x);
  return (hi + 0.05) / (lo + 0.05);
}

let canvas = null;

// [r, g, b] of any CSS colour, as drawn over white (a translucent block shows the white stage).
export function rgbOf(color) {
  canvas = canvas || Object.assign(document.createElement("canvas"), { width: 1, height: 1 });
  const ctx = canvas.getContext("2d", { willReadFrequently: true });
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, 1, 1);
  ctx.fillStyle = "#fff";
  ctx.fillStyle = color; // an invalid colour leaves white
  ctx.fillRect(0, 0, 1, 1);
  const [r, g, b] = ctx.getImageData(0, 0, 1, 1).data;
  return [r, g, b];
}

export function textOn(color) {
  const bg = rgbOf(color);
  return contrast(bg, [0, 0, 0]) >= contrast(bg, [255, 255, 255]) ? "#000000" : "#ffffff";
}
