// The one image comparator of the browser specs (crates/render/tests/common/image.rs is its
// twin for the renderer's tests): a pixel differs when its largest RGB channel difference
// exceeds a tolerance; an image is judged by the share of differing pixels. A spec that fails
// on a comparison writes a difference image (|a − b| per channel, ×4, opaque) with writeDifference.

import { writeFileSync } from 'node:fs';
import assert from 'node:assert/strict';
import pngjs from 'pngjs';

const { PNG } = pngjs;

/** Share of pixels of PNGs `a` and `b` (same size) whose largest RGB difference exceeds `tolerance`. */
export function diffFraction(a, b, tolerance = 16) {
  assert.equal(a.width, b.width, 'images of different widths');
  assert.equal(a.height, b.height, 'images of different heights');
  let differ = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.max(
      Math.abs(a.data[i] - b.data[i]),
      Math.abs(a.data[i + 1] - b.data[i + 1]),
      Math.abs(a.data[i + 2] - b.data[i + 2]),
    );
    if (d > tolerance) differ++;
  }
  return differ / (a.width * a.height);
}

/** A PNG of `png`'s size filled with its top-left (background) pixel. */
export function background(png) {
  const out = new PNG({ width: png.width, height: png.height });
  for (let i = 0; i < out.data.length; i += 4) png.data.copy(out.data, i, 0, 4);
  return out;
}

/** Share of pixels that differ from the top-left (background) pixel: what was drawn. */
export function foregroundFraction(png, tolerance = 16) {
  return diffFraction(png, background(png), tolerance);
}

/**
 * View `index` (row by row) of a canvas screenshot split `cols` × `rows`, less `inset` px at
 * each edge (where the views' outlines are drawn over the canvas); every view of a split comes
 * out the same size, so that views can be compared.
 */
export function viewOf(png, index, cols = 2, rows = 2, inset = 4) {
  const [col, row] = [index % cols, Math.floor(index / cols)];
  const [x0, y0] = [Math.round((png.width * col) / cols), Math.round((png.height * row) / rows)];
  const width = Math.floor(png.width / cols) - 2 * inset;
  const height = Math.floor(png.height / rows) - 2 * inset;
  const out = new PNG({ width, height });
  PNG.bitblt(png, out, x0 + inset, y0 + inset, out.width, out.height, 0, 0);
  return out;
}

/** Writes |a − b| (×4, opaque) as a PNG at `path`, for a failed comparison. */
export function writeDifference(path, a, b) {
  const out = new PNG({ width: a.width, height: a.height });
  for (let i = 0; i < a.data.length; i += 4) {
    for (let k = 0; k < 3; k++) out.data[i + k] = Math.min(255, 4 * Math.abs(a.data[i + k] - b.data[i + k]));
    out.data[i + 3] = 255;
  }
  writeFileSync(path, PNG.sync.write(out));
  return path;
}

/** The bounding box (fractions of width and height) of the strongly coloured pixels: the arm's
 * links and frames (the background and grid are grey). */
export function colouredBox(png) {
  let [x0, y0, x1, y1] = [png.width, png.height, -1, -1];
  for (let y = 0; y < png.height; y++) {
    for (let x = 0; x < png.width; x++) {
      const i = 4 * (y * png.width + x);
      const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      if (Math.max(r, g, b) - Math.min(r, g, b) > 60) {
        x0 = Math.min(x0, x);
        x1 = Math.max(x1, x);
        y0 = Math.min(y0, y);
        y1 = Math.max(y1, y);
      }
    }
  }
  return x1 < 0 ? { w: 0, h: 0 } : { w: (x1 - x0 + 1) / png.width, h: (y1 - y0 + 1) / png.height };
}
