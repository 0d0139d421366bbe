/* city/pieces.js — the envelope pieces of a road graph, and the queries the border is built with.
 * Owns: one rectangle per polyline segment of an edge and one disc (a polygon) at every vertex, both
 * of the edge's half-width, each with its box and orientation; which part of a segment lies inside
 * a piece (Cyrus–Beck); the index of which pieces may touch a box; the parts of a segment no piece
 * covers. city/envelope.js joins them into borders and barriers. Must not import anything but grid;
 * never touches the browser.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/pieces', ['grid'], function (grid) {
  'use strict';

  const DEFAULTS = Object.freeze({
    discSides: 16, // sides of the polygon that stands for a vertex disc (plus the vertices where segment sides end)
  });

  /** Edge polylines: edges[e] = { xs, ys, halfWidth } (Float64Array points, travel order). Returns
   * the pieces: convex polygons, counter-clockwise in a y-down frame turned to math (we only need
   * consistency: all are built with the same orientation), with owner edge lists. */
  function buildPieces(edges, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const pieces = [];
    const discs = new Map(); // "x,y,r" → disc under construction (vertices shared by edges of one width merge)
    const addDisc = (x, y, r, e, angles) => {
      const key = `${x},${y},${r}`;
      let d = discs.get(key);
      if (!d) {
        d = { x, y, r, owners: [], angles: [] };
        discs.set(key, d);
      }
      if (!d.owners.includes(e)) d.owners.push(e);
      for (const a of angles) d.angles.push(a);
    };
    edges.forEach((ed, e) => {
      const n = ed.xs.length;
      const r = ed.halfWidth;
      for (let i = 0; i + 1 < n; i++) {
        const ax = ed.xs[i];
        const ay = ed.ys[i];
        const bx = ed.xs[i + 1];
        const by = ed.ys[i + 1];
        const len = Math.hypot(bx - ax, by - ay);
        if (len === 0) continue;
        const nx = (-(by - ay) / len) * r;
        const ny = ((bx - ax) / len) * r; // left normal × r
        // rectangle a+n, a−n, b−n, b+n: sides 1 (a−n → b−n) and 3 (b+n → a+n) are the outline
        pieces.push({
          kind: 'rect',
          owners: [e],
          poly: Float64Array.of(ax + nx, ay + ny, ax - nx, ay - ny, bx - nx, by - ny, bx + nx, by + ny),
          sides: [1, 3],
        });
        const an = Math.atan2(ny, nx);
        addDisc(ax, ay, r, e, [an, an + Math.PI]);
        addDisc(bx, by, r, e, [an, an + Math.PI]);
      }
      if (n === 1) addDisc(ed.xs[0], ed.ys[0], r, e, []);
    });
    for (const d of discs.values()) {
      const angles = d.angles.map(normAngle);
      for (let k = 0; k < o.discSides; k++) angles.push(normAngle((2 * Math.PI * k) / o.discSides));
      angles.sort((a, b) => a - b);
      const kept = [];
      for (const a of angles) if (!kept.length || a - kept[kept.length - 1] > 1e-9) kept.push(a);
      if (kept.length > 1 && kept[0] + 2 * Math.PI - kept[kept.length - 1] <= 1e-9) kept.pop();
      const poly = new Float64Array(kept.length * 2);
      kept.forEach((a, k) => {
        poly[2 * k] = d.x + d.r * Math.cos(a);
        poly[2 * k + 1] = d.y + d.r * Math.sin(a);
      });
      pieces.push({ kind: 'disc', owners: d.owners, poly, sides: null, x: d.x, y: d.y, r: d.r });
    }
    for (const p of pieces) {
      p.box = polyBox(p.poly);
      p.sign = orientation(p.poly);
    }
    return pieces;
  }

  function normAngle(a) {
    const t = a % (2 * Math.PI);
    return t < 0 ? t + 2 * Math.PI : t;
  }

  function polyBox(poly) {
    let x0 = Infinity;
    let y0 = Infinity;
    let x1 = -Infinity;
    let y1 = -Infinity;
    for (let k = 0; k < poly.length; k += 2) {
      if (poly[k] < x0) x0 = poly[k];
      if (poly[k] > x1) x1 = poly[k];
      if (poly[k + 1] < y0) y0 = poly[k + 1];
      if (poly[k + 1] > y1) y1 = poly[k + 1];
    }
    return [x0, y0, x1, y1];
  }

  /** +1 or −1: the sign of a polygon's area (its orientation). */
  function orientation(poly) {
    const m = poly.length / 2;
    let area = 0;
    for (let k = 0; k < m; k++) {
      const j = (k + 1) % m;
      area += poly[2 * k] * poly[2 * j + 1] - poly[2 * j] * poly[2 * k + 1];
    }
    return area > 0 ? 1 : -1;
  }

  /** The interval (t0, t1) of segment a→b strictly inside convex polygon poly (of orientation
   * sign, computed when not given), or null. Cyrus–Beck: one half-plane per polygon edge. */
  function insideInterval(poly, ax, ay, bx, by, eps, sign) {
    const m = poly.length / 2;
    const s = sign || orientation(poly);
    let t0 = 0;
    let t1 = 1;
    const dx = bx - ax;
    const dy = by - ay;
    for (let k = 0; k < m; k++) {
      const j = (k + 1) % m;
      const ex = poly[2 * j] - poly[2 * k];
      const ey = poly[2 * j + 1] - poly[2 * k + 1];
      const el = Math.hypot(ex, ey);
      if (el === 0) continue;
      // inward distance of a point p from this edge: s · cross(e, p − q) / |e|; inside needs > eps
      const f0 = (s * (ex * (ay - poly[2 * k + 1]) - ey * (ax - poly[2 * k]))) / el - eps;
      const df = (s * (ex * dy - ey * dx)) / el;
      if (df === 0) {
        if (f0 <= 0) return null;
        continue;
      }
      const t = -f0 / df;
      if (df > 0) {
        if (t > t0) t0 = t;
      } else if (t < t1) t1 = t;
      if (t0 >= t1) return null;
    }
    return [t0, t1];
  }

  /** A grid over the pieces, for "which pieces may touch this box". Each piece is entered by its
   * centre (a rectangle's centre line, a disc's centre), and a box is looked up grown by the widest
   * piece's half-width: every point of a piece is that near its centre. (Entered by its box's
   * diagonal, as before, a piece was found only where the grid keeps a segment's whole box: on a map
   * too large for the dense grid, which keeps only the cells a segment crosses, a box met off that
   * diagonal missed it, and disc arcs across street mouths stayed borders.) */
  function pieceIndex(pieces) {
    const flat = new Float64Array(pieces.length * 4);
    let reach = 0;
    pieces.forEach((p, i) => {
      const q = p.poly;
      const rect = p.kind === 'rect';
      // a rectangle by its centre line (its corners are a+n, a−n, b−n, b+n), a disc by its centre
      const ax = rect ? (q[0] + q[2]) / 2 : p.x;
      const ay = rect ? (q[1] + q[3]) / 2 : p.y;
      flat.set(rect ? [ax, ay, (q[4] + q[6]) / 2, (q[5] + q[7]) / 2] : [ax, ay, ax, ay], i * 4);
      const r = rect ? Math.hypot(q[2] - q[0], q[3] - q[1]) / 2 : p.r;
      if (r > reach) reach = r;
    });
    const g = grid.buildSegmentGrid(flat, { cellSizePx: 128 });
    const out = new Int32Array(pieces.length + 1);
    const box = new Float64Array(4);
    const grow = reach + 1; // + 1 px against rounding
    return (x0, y0, x1, y1) => {
      box[0] = x0 - grow;
      box[1] = y0 - grow;
      box[2] = x1 + grow;
      box[3] = y1 + grow;
      const k = grid.collectSegments(g, box, out);
      return out.subarray(0, k);
    };
  }

  /** Calls fn(ax, ay, bx, by, pieceIndex) for every outline segment of a piece. */
  function forEachOutline(p, fn) {
    const poly = p.poly;
    const m = poly.length / 2;
    const sides = p.sides || Array.from({ length: m }, (_, k) => k);
    for (const k of sides) {
      const j = (k + 1) % m;
      fn(poly[2 * k], poly[2 * k + 1], poly[2 * j], poly[2 * j + 1]);
    }
  }

  /** Splits segment a→b by the intervals covered by the pieces in `list` (indices) other than
   * `self`, and returns the uncovered parts as [t0, t1] pairs. */
  function uncovered(pieces, list, self, ax, ay, bx, by, eps, accept) {
    const cover = [];
    const sx0 = Math.min(ax, bx);
    const sx1 = Math.max(ax, bx);
    const sy0 = Math.min(ay, by);
    const sy1 = Math.max(ay, by);
    for (const q of list) {
      if (q === self || (accept && !accept(q))) continue;
      const b = pieces[q].box;
      if (b[0] > sx1 || b[2] < sx0 || b[1] > sy1 || b[3] < sy0) continue;
      const iv = insideInterval(pieces[q].poly, ax, ay, bx, by, eps, pieces[q].sign);
      if (iv) cover.push(iv);
    }
    cover.sort((u, v) => u[0] - v[0]);
    const free = [];
    let t = 0;
    for (const [c0, c1] of cover) {
      if (c0 > t) free.push([t, c0]);
      if (c1 > t) t = c1;
    }
    if (t < 1) free.push([t, 1]);
    return free;
  }

  /** Is point (x, y) inside the union (strictly inside at least one piece)? For tests and tools. */
  function containsPoint(pieces, x, y) {
    for (const p of pieces) {
      const b = p.box;
      if (x < b[0] || x > b[2] || y < b[1] || y > b[3]) continue;
      if (insideInterval(p.poly, x, y, x, y, 0, p.sign)) return true;
    }
    return false;
  }

  return { DEFAULTS, buildPieces, insideInterval, pieceIndex, forEachOutline, uncovered, containsPoint };
});
