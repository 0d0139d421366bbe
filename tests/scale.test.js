'use strict';
// Issue 14, items 7, 8, 10, 12: maps whose size, or one bad number, must not blow up.
const test = require('node:test');
const assert = require('node:assert/strict');
const grid = require('../grid.js');
const road = require('../road.js');
const utils = require('../utils.js');

/** Does segment (x1, y1)–(x2, y2) meet the box? (Liang–Barsky clipping.) */
function segmentMeetsBox(x1, y1, x2, y2, box) {
  let t0 = 0;
  let t1 = 1;
  const dx = x2 - x1;
  const dy = y2 - y1;
  const edges = [
    [-dx, x1 - box[0]],
    [dx, box[2] - x1],
    [-dy, y1 - box[1]],
    [dy, box[3] - y1],
  ];
  for (const [p, q] of edges) {
    if (p === 0) {
      if (q < 0) return false;
      continue;
    }
    const t = q / p;
    if (p < 0) t0 = Math.max(t0, t);
    else t1 = Math.min(t1, t);
  }
  return t0 <= t1;
}

test('the sparse grid returns every segment that meets a box, and no more than the dense one', () => {
  const r = utils.createRng(5);
  const m = 300;
  const segs = new Float64Array(m * 4);
  for (let i = 0; i < segs.length; i += 4) {
    segs[i] = Math.round(r() * 20) * 50; // on cell boundaries too
    segs[i + 1] = r() * 1000;
    const kind = i % 3;
    segs[i + 2] = kind === 0 ? segs[i] : segs[i] + (r() - 0.5) * 600; // vertical ones
    segs[i + 3] = kind === 1 ? segs[i + 1] : segs[i + 1] + (r() - 0.5) * 600; // horizontal ones
  }
  const dense = grid.buildSegmentGrid(segs, { cellSizePx: 50 });
  const sparse = grid.buildSegmentGrid(segs, { cellSizePx: 50, sparse: true });
  assert.equal(dense.keyRow, null);
  assert.ok(sparse.keyRow instanceof Int32Array);
  assert.ok(sparse.items.length < dense.items.length, 'a crossed cell list is shorter than a box list');
  const a = new Int32Array(m);
  const b = new Int32Array(m);
  for (let q = 0; q < 400; q++) {
    const x0 = r() * 1100 - 50;
    const y0 = r() * 1100 - 50;
    const box = [x0, y0, x0 + r() * 120, y0 + r() * 120];
    const fromDense = new Set(a.subarray(0, grid.collectSegments(dense, box, a)));
    const n = grid.collectSegments(sparse, box, b);
    const fromSparse = new Set(b.subarray(0, n));
    assert.equal(fromSparse.size, n, 'no duplicates');
    for (const s of fromSparse) assert.ok(fromDense.has(s), `segment ${s}: sparse returned what dense did not`);
    for (let s = 0; s < m; s++) {
      const p = s * 4;
      if (segmentMeetsBox(segs[p], segs[p + 1], segs[p + 2], segs[p + 3], box))
        assert.ok(fromSparse.has(s), `segment ${s} meets the box but the sparse grid missed it`);
    }
  }
});

test('memory grows with the roads\' length, not their bounding box', () => {
  const track = {
    format: 'neuroevo-track',
    version: 1,
    name: 'far',
    roads: [{ points: [[0, 0], [800000, 800000]], closed: false, width: 120 }],
  };
  const rd = road.buildRoad(track, 'far.json'); // dense, this box is 156 million cells (4.8 GB)
  const g = rd.grid;
  assert.ok(g.keyRow, 'a map this size gets the sparse grid');
  assert.ok(g.cellStart.length < 2e5 && g.items.length < 2e5, `${g.cellStart.length} slots, ${g.items.length} items`);
  const out = new Int32Array(rd.segs.length / 4);
  const box = Float64Array.from([400000 - 50, 400000 - 50, 400000 + 50, 400000 + 50]);
  assert.ok(grid.collectSegments(g, box, out) >= 2, 'both borders are found half way along');
  // a box with more cells than the table has slots is answered slot by slot, with the same result
  const all = Float64Array.from([-1000, -1000, 900000, 900000]);
  assert.equal(grid.collectSegments(g, all, out), rd.segs.length / 4, 'every segment, once');
  const half = Float64Array.from([-1000, -1000, 400000, 400000]);
  const n = grid.collectSegments(g, half, out);
  assert.ok(n >= 2 && n < rd.segs.length / 4, `${n} of ${rd.segs.length / 4} segments in the first half`);
});
