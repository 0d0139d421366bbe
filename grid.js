/* grid.js — the broad phase: a uniform grid over line segments (road borders, obstacle edges).
 * Owns: building the grid in compressed (CSR) form, collecting the segments near a box without
 * allocating, and each car's list of the segments near it (kept a few steps; on city maps, of those not
 * behind it). Must not import anything but utils; never touches the browser.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('grid', [], function () {
  'use strict';

  const DEFAULTS = Object.freeze({
    cellSizePx: 64, // px; about half a ray, so a sensor circle touches 4 × 4 to 6 × 6 cells
  });

  // Past this many cells in the box around the segments, the grid is sparse: only the cells a
  // segment crosses are stored, in a hash table, so memory grows with the roads' length and not
  // with the empty space between them (two towns 100 km apart). Every shipped map is dense.
  const MAX_DENSE_CELLS = 1 << 22;

  /** Builds a grid over segs (Float64Array, 4 numbers a segment: x1, y1, x2, y2). Dense: each
   * segment is listed in every cell its bounding box overlaps (conservative). Sparse (a box of
   * more than MAX_DENSE_CELLS cells, or options.sparse): in every cell the segment crosses. */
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
    const g = {
      segs,
      cellSizePx: cell,
      invCell: 1 / cell,
      minX,
      minY,
      cols,
      rows,
      cellStart: null,
      items: null,
      // sparse only: cell (r, c) is slot h of the hash table when keyRow[h] === r and keyCol[h] === c
      keyRow: null,
      keyCol: null,
      mask: 0,
      stamp: new Uint32Array(m), // last query that saw each segment (dedupe without allocation)
      query: 0,
    };
    if (cols * rows <= MAX_DENSE_CELLS && !(options && options.sparse)) fillDense(g, segs, m);
    else fillSparse(g, segs, m);
    return g;
  }

  function fillDense(g, segs, m) {
    const { cols, rows, minX, minY, cellSizePx: cell } = g;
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
    g.cellStart = counts.slice();
    g.items = new Int32Array(counts[cols * rows]);
    const fill = counts.slice(0, cols * rows);
    for (let i = 0; i < m; i++)
      forEachCell(i * 4, (k) => {
        g.items[fill[k]++] = i;
      });
  }

  /** Calls fn(r, c) for every cell segment s crosses: row by row, the columns of the part of the
   * segment inside that row's band (exact, so a long diagonal costs its length, not its box). */
  function forEachCrossedCell(g, segs, s, fn) {
    const x1 = (segs[s] - g.minX) * g.invCell;
    const y1 = (segs[s + 1] - g.minY) * g.invCell;
    const x2 = (segs[s + 2] - g.minX) * g.invCell;
    const y2 = (segs[s + 3] - g.minY) * g.invCell;
    const r0 = Math.floor(Math.min(y1, y2));
    const r1 = Math.floor(Math.max(y1, y2));
    for (let r = r0; r <= r1; r++) {
      let xa = x1;
      let xb = x2;
      if (r0 !== r1) {
        const ya = Math.max(r, Math.min(y1, y2));
        const yb = Math.min(r + 1, Math.max(y1, y2));
        xa = x1 + ((x2 - x1) * (ya - y1)) / (y2 - y1);
        xb = x1 + ((x2 - x1) * (yb - y1)) / (y2 - y1);
      }
      const c0 = Math.floor(Math.min(xa, xb) - 1e-9); // rounding never drops a cell the segment touches
      const c1 = Math.floor(Math.max(xa, xb) + 1e-9);
      for (let c = c0; c <= c1; c++) fn(r, c);
    }
  }

  const hashOf = (r, c, mask) => (Math.imul(r, 0x9e3779b1) ^ Math.imul(c, 0x85ebca6b)) & mask;

  /** The slot of cell (r, c) in the sparse table, or -1. */
  function slotOf(g, r, c) {
    for (let h = hashOf(r, c, g.mask); ; h = (h + 1) & g.mask) {
      if (g.keyRow[h] === -1) return -1;
      if (g.keyRow[h] === r && g.keyCol[h] === c) return h;
    }
  }

  function fillSparse(g, segs, m) {
    let crossed = 0;
    for (let i = 0; i < m; i++)
      forEachCrossedCell(g, segs, i * 4, () => {
        crossed++;
      });
    let size = 16;
    while (size < crossed * 2) size *= 2;
    g.mask = size - 1;
    g.keyRow = new Int32Array(size).fill(-1);
    g.keyCol = new Int32Array(size);
    const counts = new Int32Array(size + 1);
    const slot = (r, c) => {
      let h = hashOf(r, c, g.mask);
      while (g.keyRow[h] !== -1 && (g.keyRow[h] !== r || g.keyCol[h] !== c)) h = (h + 1) & g.mask;
      g.keyRow[h] = r;
      g.keyCol[h] = c;
      return h;
    };
    for (let i = 0; i < m; i++)
      forEachCrossedCell(g, segs, i * 4, (r, c) => {
        counts[slot(r, c) + 1]++;
      });
    for (let k = 0; k < size; k++) counts[k + 1] += counts[k];
    g.cellStart = counts.slice();
    g.items = new Int32Array(counts[size]);
    const fill = counts.slice(0, size);
    for (let i = 0; i < m; i++)
      forEachCrossedCell(g, segs, i * 4, (r, c) => {
        g.items[fill[slotOf(g, r, c)]++] = i;
      });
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
    const sparse = g.keyRow !== null;
    if (sparse && (r1 - r0 + 1) * (c1 - c0 + 1) > g.keyRow.length) return collectBySlot(g, r0, c0, r1, c1, out, q);
    for (let r = r0; r <= r1; r++) {
      for (let c = c0; c <= c1; c++) {
        const k = sparse ? slotOf(g, r, c) : r * g.cols + c;
        if (k < 0) continue;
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

  /** collectSegments on a sparse grid for a box with more cells than the table has slots: each
   * stored cell inside the box, so a query costs at most the roads' length, never the box's area. */
  function collectBySlot(g, r0, c0, r1, c1, out, q) {
    let n = 0;
    const stamp = g.stamp;
    for (let h = 0; h < g.keyRow.length; h++) {
      const r = g.keyRow[h];
      const c = g.keyCol[h];
      if (r < r0 || r > r1 || c < c0 || c > c1) continue;
      for (let p = g.cellStart[h], e = g.cellStart[h + 1]; p < e; p++) {
        const s = g.items[p];
        if (stamp[s] !== q) {
          stamp[s] = q;
          out[n++] = s;
        }
      }
    }
    return n;
  }

  /** A list per car of the segments near it, so the step does not walk the grid's cells every
   * step. Car i's list holds every segment within radiusPx + marginPx (+ 1 px against rounding)
   * of the point where it was made, so while the car is within marginPx of that point it holds
   * every segment within radiusPx of the car: the lists change which segments are tested, never
   * a result (the tests that follow are exact, and ties go to the lowest segment index).
   * capacity: segments a list may hold; a car with more that near is answered by the grid. */
  function createNearCache(count, m, radiusPx, marginPx, capacity, ahead) {
    const reach = radiusPx + marginPx + 1;
    return {
      ahead: ahead === true, // lists of what is not behind the car, for a fan no wider than 180° (nearSegmentsAhead)
      radiusPx,
      marginPx,
      margin2: marginPx * marginPx,
      reach,
      reach2: reach * reach,
      cap: capacity,
      cx: new Float64Array(count).fill(NaN), // where car i's list was made (NaN: no list)
      cy: new Float64Array(count),
      count: new Int32Array(count), // segments in car i's list; -1: too many, ask the grid
      items: new Int32Array(count * capacity), // car i's list: items[i × cap ..]
      scratch: new Int32Array(m + 1),
      box: new Float64Array(4),
      made: 0, // lists made so far (tests/nearlists.test.js checks they are kept, and remade)
      fx: new Float64Array(count), // the heading where car i's list was made (nearSegmentsAhead)
      fy: new Float64Array(count),
    };
  }

  // nearSegmentsAhead: a list is made again once the car's heading has turned this far (rad) from the list's
  const AHEAD_TURN = 0.1;
  const AHEAD_COS = Math.cos(AHEAD_TURN);

  /** nearSegments for a fan no wider than 180°, whose rays cannot meet a segment wholly behind the car: the list
   * leaves out the segments wholly more than marginPx + radiusPx × AHEAD_TURN + 1 px behind the line across the car
   * where it was made, and is made again once the car is marginPx from there or has turned AHEAD_TURN. While it is
   * kept, what it leaves out is wholly behind the car within radiusPx of it (a point p within r of the car, behind
   * the old line by d, is behind the new one by at least d − margin − r × |f − f0|). The car's heading is
   * (−sins[i], −coss[i]), as car.js keeps it (arrays and an index: a double passed to a call is boxed on the
   * heap). */
  function nearSegmentsAhead(cache, g, xs, ys, sins, coss, i) {
    const dx = xs[i] - cache.cx[i];
    const dy = ys[i] - cache.cy[i];
    const turn = -sins[i] * cache.fx[i] - coss[i] * cache.fy[i]; // cos of the turn since the list was made
    if (dx * dx + dy * dy <= cache.margin2 && turn >= AHEAD_COS) return cache.count[i];
    return makeList(cache, g, xs, ys, sins, coss, i);
  }

  /** The segments of grid g within cache.radiusPx of car i at (xs[i], ys[i]): how many, listed
   * in cache.items from i × cache.cap; or -1 when more than cache.cap segments are that near
   * (the caller then asks collectSegments). Remakes the list when the car has left its margin. */
  function nearSegments(cache, g, xs, ys, i) {
    const dx = xs[i] - cache.cx[i];
    const dy = ys[i] - cache.cy[i];
    if (dx * dx + dy * dy <= cache.margin2) return cache.count[i]; // false for NaN: no list yet
    return makeList(cache, g, xs, ys, null, null, i);
  }

  /** Makes car i's list where it is (nearSegments); with its heading's sins and coss (nearSegmentsAhead), without
   * the segments wholly behind it by more than the list can be kept for. */
  function makeList(cache, g, xs, ys, sins, coss, i) {
    const x = xs[i];
    const y = ys[i];
    const ahead = sins !== null;
    const fx = ahead ? -sins[i] : 0;
    const fy = ahead ? -coss[i] : 0;
    // with no heading (fx = fy = 0) no segment is behind a line at 0
    const back = ahead ? -(cache.marginPx + cache.radiusPx * AHEAD_TURN + 1) : 0;
    cache.made++;
    const box = cache.box;
    const R = cache.reach;
    box[0] = x - R;
    box[1] = y - R;
    box[2] = x + R;
    box[3] = y + R;
    const found = collectSegments(g, box, cache.scratch);
    const segs = g.segs;
    const list = cache.items;
    const o = i * cache.cap;
    let n = 0;
    for (let c = 0; c < found; c++) {
      const s = cache.scratch[c];
      const p = s * 4;
      const ax = segs[p] - x;
      const ay = segs[p + 1] - y;
      const vx = segs[p + 2] - segs[p];
      const vy = segs[p + 3] - segs[p + 1];
      if (ax * fx + ay * fy < back && (ax + vx) * fx + (ay + vy) * fy < back) continue;
      const len2 = vx * vx + vy * vy;
      let t = len2 > 0 ? -(ax * vx + ay * vy) / len2 : 0;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      const ox = ax + t * vx;
      const oy = ay + t * vy;
      if (ox * ox + oy * oy > cache.reach2) continue;
      if (n === cache.cap) {
        n = -1;
        break;
      }
      list[o + n++] = s;
    }
    cache.cx[i] = x;
    cache.cy[i] = y;
    cache.fx[i] = fx;
    cache.fy[i] = fy;
    cache.count[i] = n;
    return n;
  }

  /** Points (items with x and y: obstacles) bucketed by square cells of cellPx, so that those within
   * cellPx of a place are found in its cell and the eight around it (pointsNear). For the
   * evaluation's look-ups, not the step: it builds a Map. */
  function bucketPoints(items, cellPx) {
    const cells = new Map();
    items.forEach((it, k) => {
      const key = pointKey(Math.floor(it.x / cellPx), Math.floor(it.y / cellPx));
      if (!cells.has(key)) cells.set(key, []);
      cells.get(key).push(k);
    });
    return { cellPx, cells };
  }

  // a cell's key: cells up to 2^19 either side of the origin, far beyond any map
  const pointKey = (gx, gy) => gx * 1048576 + gy;

  /** Calls visit(k) for every item of bucketPoints' b in the cell of (x, y) and the eight around it:
   * every item within b.cellPx of it, and some farther. */
  function pointsNear(b, x, y, visit) {
    const cx = Math.floor(x / b.cellPx);
    const cy = Math.floor(y / b.cellPx);
    for (let gx = cx - 1; gx <= cx + 1; gx++) {
      for (let gy = cy - 1; gy <= cy + 1; gy++) {
        const cell = b.cells.get(pointKey(gx, gy));
        if (cell !== undefined) for (let k = 0; k < cell.length; k++) visit(cell[k]);
      }
    }
  }

  return {
    DEFAULTS,
    MAX_DENSE_CELLS,
    bucketPoints,
    pointsNear,
    buildSegmentGrid,
    collectSegments,
    createNearCache,
    nearSegmentsAhead,
    nearSegments,
  };
});
