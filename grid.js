/* grid.js — the broad phase: a uniform grid over line segments (road borders, obstacle edges).
 * Owns: building the grid in compressed (CSR) form and collecting the segments near a box,
 * without allocating. Must not import anything but utils; never touches the browser.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('grid', [], function () {
  'use strict';

  const DEFAULTS = Object.freeze({
    cellSizePx: 64, // px; about half a ray, so a sensor circle touches 4 × 4 to 6 × 6 cells
  });

  /** Builds a grid over segs (Float64Array, 4 numbers a segment: x1, y1, x2, y2).
   * Each segment is listed in every cell its bounding box overlaps (conservative). */
  function buildSegmentGrid(segs, options) {
    const cell = (options && options.cellSizePx) || DEFAULTS.cellSizePx;
    const m = segs.length / 4;
    let minX = Infinity;
    let minY = Infinity;
    let maxX = -Infinity;
    let maxY = -Infinity;
    for (let i = 0; i < segs.length; i += 2) {
      if (segs[i] < minX) minX = segs[i];
      if (segs[i] > maxX) maxX = segs[i];
      if (segs[i + 1] < minY) minY = segs[i + 1];
      if (segs[i + 1] > maxY) maxY = segs[i + 1];
    }
    if (m === 0) {
      minX = minY = 0;
      maxX = maxY = 1;
    }
    const cols = Math.max(1, Math.ceil((maxX - minX) / cell) + 1);
    const rows = Math.max(1, Math.ceil((maxY - minY) / cell) + 1);
    const counts = new Int32Array(cols * rows + 1);
    const forEachCell = (s, fn) => {
      const c0 = Math.floor((Math.min(segs[s], segs[s + 2]) - minX) / cell);
      const c1 = Math.floor((Math.max(segs[s], segs[s + 2]) - minX) / cell);
      const r0 = Math.floor((Math.min(segs[s + 1], segs[s + 3]) - minY) / cell);
      const r1 = Math.floor((Math.max(segs[s + 1], segs[s + 3]) - minY) / cell);
      for (let r = r0; r <= r1; r++) for (let c = c0; c <= c1; c++) fn(r * cols + c);
    };
    for (let i = 0; i < m; i++)
      forEachCell(i * 4, (k) => {
        counts[k + 1]++;
      });
    for (let k = 0; k < cols * rows; k++) counts[k + 1] += counts[k];
    const start = counts.slice();
    const items = new Int32Array(counts[cols * rows]);
    const fill = counts.slice(0, cols * rows);
    for (let i = 0; i < m; i++)
      forEachCell(i * 4, (k) => {
        items[fill[k]++] = i;
      });
    return {
      segs,
      cellSizePx: cell,
      invCell: 1 / cell,
      minX,
      minY,
      cols,
      rows,
      cellStart: start,
      items,
      stamp: new Uint32Array(m), // last query that saw each segment (dedupe without allocation)
      query: 0,
    };
  }

  /** Writes the indices of the segments whose cells overlap the box [x0, x1] × [y0, y1], given
   * as box = Float64Array [x0, y0, x1, y1], into out (Int32Array, large enough: segs.length / 4)
   * once each, and returns how many. (The box comes in an array because doubles passed to a
   * call that V8 does not inline are boxed on the heap; the hot loop must not allocate.) */
  function collectSegments(g, box, out) {
    let c0 = Math.floor((box[0] - g.minX) * g.invCell);
    let c1 = Math.floor((box[2] - g.minX) * g.invCell);
    let r0 = Math.floor((box[1] - g.minY) * g.invCell);
    let r1 = Math.floor((box[3] - g.minY) * g.invCell);
    if (c0 < 0) c0 = 0;
    if (r0 < 0) r0 = 0;
    if (c1 >= g.cols) c1 = g.cols - 1;
    if (r1 >= g.rows) r1 = g.rows - 1;
    let n = 0;
    const q = (g.query = (g.query + 1) >>> 0) || (g.stamp.fill(0), (g.query = 1));
    const stamp = g.stamp;
    const items = g.items;
    const cellStart = g.cellStart;
    for (let r = r0; r <= r1; r++) {
      for (let c = c0; c <= c1; c++) {
        const k = r * g.cols + c;
        for (let p = cellStart[k], e = cellStart[k + 1]; p < e; p++) {
          const s = items[p];
          if (stamp[s] !== q) {
            stamp[s] = q;
            out[n++] = s;
          }
        }
      }
    }
    return n;
  }

  return { DEFAULTS, buildSegmentGrid, collectSegments };
});
