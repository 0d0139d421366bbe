/* city/envelope.js — road borders of a road graph, as the boundary of the union of the roads' envelopes.
 * Owns: the envelope pieces of every edge (one rectangle per polyline segment, one disc at every
 * vertex, both of the edge's half-width), the clipping of each piece's outline against all the
 * other pieces, and the "barriers" that close the side streets of a route. Must not import
 * anything but grid; never touches the browser.
 *
 * Why a union: a junction of any degree, a width change, a tight bend and a dead end are all the
 * same case. A point of a piece's outline is on the border exactly when no other piece contains
 * it, so clipping every outline against the other (convex) pieces leaves the union's boundary:
 * no segment across a junction mouth (it lies inside the crossing road's piece) and none missing
 * (every boundary point is on some piece's outline). Discs round the joins and the dead ends.
 * Rectangle ends are never emitted: each lies inside the disc at its vertex.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/envelope', ['grid'], function (grid) {
  'use strict';

  const DEFAULTS = Object.freeze({
    discSides: 16, // sides of the polygon that stands for a vertex disc (plus the vertices where segment sides end)
    insideEpsPx: 1e-7, // px: a point must be this far inside a piece to be covered (touching is not)
    minSegmentPx: 1e-6, // px: shorter border pieces are dropped
    // px: endpoints this close are made one (clipping two outlines at their crossing gives two roundings of one point)
    weldPx: 0.01,
    // px: a hole in the union smaller than this across is a sliver between pieces, not a place (a car
    // is 50 px long); it is removed (dropSlivers)
    maxSliverPx: 60,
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

  function emit(out, ax, ay, bx, by, parts, minLen) {
    const len = Math.hypot(bx - ax, by - ay);
    for (const [t0, t1] of parts) {
      if ((t1 - t0) * len < minLen) continue;
      out.push(ax + (bx - ax) * t0, ay + (by - ay) * t0, ax + (bx - ax) * t1, ay + (by - ay) * t1);
    }
  }

  /** Snaps endpoints closer than tol to one point and drops the segments that became points, so
   * the border is a set of closed chains joined exactly. An outline two pieces share appears
   * twice: it is kept once, or dropped when inside(a, b) says the union lies on both sides. */
  function weld(flat, tol, inside) {
    const cells = new Map();
    const inv = 1 / (tol * 4);
    const out = [];
    const snap = (x, y) => {
      const cx = Math.floor(x * inv);
      const cy = Math.floor(y * inv);
      for (let dx = -1; dx <= 1; dx++)
        for (let dy = -1; dy <= 1; dy++) {
          const list = cells.get(((cx + dx) * 73856093) ^ ((cy + dy) * 19349663));
          if (list) for (const p of list) if (Math.abs(p[0] - x) <= tol && Math.abs(p[1] - y) <= tol) return p;
        }
      const p = [x, y];
      const k = (cx * 73856093) ^ (cy * 19349663);
      if (!cells.has(k)) cells.set(k, []);
      cells.get(k).push(p);
      return p;
    };
    const seen = new Map(); // "a|b" of welded endpoints → count, to find outlines two pieces share
    const pairs = [];
    for (let i = 0; i < flat.length; i += 4) {
      const a = snap(flat[i], flat[i + 1]);
      const b = snap(flat[i + 2], flat[i + 3]);
      if (a === b) continue;
      const key = a[0] < b[0] || (a[0] === b[0] && a[1] < b[1]) ? `${a}|${b}` : `${b}|${a}`;
      seen.set(key, (seen.get(key) || 0) + 1);
      pairs.push([a, b, key]);
    }
    const kept = new Set();
    for (const [a, b, key] of pairs) {
      if (seen.get(key) > 1) {
        // shared outline: once if it bounds the union, never if the union is on both sides
        if (kept.has(key) || (inside && inside(a, b))) continue;
        kept.add(key);
      }
      out.push(a[0], a[1], b[0], b[1]);
    }
    return Float64Array.from(out);
  }

  /** Is the union on both sides of segment a–b (tested just off its midpoint)? */
  function bothSidesInside(pieces, near) {
    return (a, b) => {
      const mx = (a[0] + b[0]) / 2;
      const my = (a[1] + b[1]) / 2;
      const l = Math.hypot(b[0] - a[0], b[1] - a[1]) || 1;
      const nx = (-(b[1] - a[1]) / l) * 1e-4;
      const ny = ((b[0] - a[0]) / l) * 1e-4;
      const list = near(mx - 1, my - 1, mx + 1, my + 1);
      const covered = (x, y) => {
        for (const q of list) if (insideInterval(pieces[q].poly, x, y, x, y, 0, pieces[q].sign)) return true;
        return false;
      };
      return covered(mx + nx, my + ny) && covered(mx - nx, my - ny);
    };
  }

  /** The border segments (flat x1, y1, x2, y2 …) of the union of all pieces. */
  function unionBorders(pieces, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const near = pieceIndex(pieces);
    const out = [];
    pieces.forEach((p, i) => {
      forEachOutline(p, (ax, ay, bx, by) => {
        const list = near(Math.min(ax, bx), Math.min(ay, by), Math.max(ax, bx), Math.max(ay, by));
        emit(out, ax, ay, bx, by, uncovered(pieces, list, i, ax, ay, bx, by, o.insideEpsPx), o.minSegmentPx);
      });
    });
    return dropSlivers(weld(out, o.weldPx, bothSidesInside(pieces, near)), pieces, o.maxSliverPx);
  }

  /** Removes the holes in the union smaller than maxPx across: where three or more pieces meet
   * inside a junction, their polygonal outlines can leave a tiny uncovered triangle in the middle
   * of the carriageway, and a car touching it would crash. A closed chain of borders is such a
   * sliver when it is that small and the road lies all round it (just outside its box, on all
   * four sides); a small road of its own (the road inside the chain) is kept. */
  function dropSlivers(flat, pieces, maxPx) {
    const comps = chains(flat);
    const drop = new Uint8Array(flat.length / 4);
    for (const c of comps) {
      const size = Math.hypot(c.box[2] - c.box[0], c.box[3] - c.box[1]);
      if (size >= maxPx) continue;
      const cx = (c.box[0] + c.box[2]) / 2;
      const cy = (c.box[1] + c.box[3]) / 2;
      const r = size / 2 + 1;
      const around = [cx - r, cy, cx + r, cy, cx, cy - r, cx, cy + r];
      let covered = true;
      for (let k = 0; k < 8 && covered; k += 2) covered = containsPoint(pieces, around[k], around[k + 1]);
      if (covered) for (const s of c.segs) drop[s] = 1;
    }
    const out = [];
    for (let s = 0; s < drop.length; s++) {
      if (!drop[s]) out.push(flat[4 * s], flat[4 * s + 1], flat[4 * s + 2], flat[4 * s + 3]);
    }
    return Float64Array.from(out);
  }

  /** The connected chains of welded segments (shared endpoints): [{ segs, box }]. */
  function chains(flat) {
    const n = flat.length / 4;
    const parent = Int32Array.from({ length: n }, (_, i) => i);
    const find = (i) => {
      while (parent[i] !== i) i = parent[i] = parent[parent[i]];
      return i;
    };
    const byPoint = new Map();
    for (let s = 0; s < n; s++) {
      for (const k of [0, 2]) {
        const key = `${flat[4 * s + k]},${flat[4 * s + k + 1]}`;
        const t = byPoint.get(key);
        if (t === undefined) byPoint.set(key, s);
        else parent[find(s)] = find(t);
      }
    }
    const comps = new Map();
    for (let s = 0; s < n; s++) {
      const r = find(s);
      if (!comps.has(r)) comps.set(r, { segs: [], box: [Infinity, Infinity, -Infinity, -Infinity] });
      const c = comps.get(r);
      c.segs.push(s);
      for (const k of [0, 2]) {
        c.box[0] = Math.min(c.box[0], flat[4 * s + k]);
        c.box[1] = Math.min(c.box[1], flat[4 * s + k + 1]);
        c.box[2] = Math.max(c.box[2], flat[4 * s + k]);
        c.box[3] = Math.max(c.box[3], flat[4 * s + k + 1]);
      }
    }
    return Array.from(comps.values());
  }

  /** Barriers that close every street a route does not take: the parts of the route's own
   * union boundary (pieces owned by an edge in routeEdges, a Set) that lie inside another
   * street's envelope — junction mouths, and crossings without a shared node. */
  function routeBarriers(pieces, routeEdges, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const near = pieceIndex(pieces);
    const out = [];
    const onRoute = pieces.map((p) => p.owners.some((e) => routeEdges.has(e)));
    pieces.forEach((p, i) => {
      if (!onRoute[i]) return;
      forEachOutline(p, (ax, ay, bx, by) => {
        const list = near(Math.min(ax, bx), Math.min(ay, by), Math.max(ax, bx), Math.max(ay, by));
        const free = uncovered(pieces, list, i, ax, ay, bx, by, o.insideEpsPx, (q) => onRoute[q]);
        const len = Math.hypot(bx - ax, by - ay);
        for (const [t0, t1] of free) {
          if ((t1 - t0) * len < o.minSegmentPx) continue;
          const px = ax + (bx - ax) * t0;
          const py = ay + (by - ay) * t0;
          const qx = ax + (bx - ax) * t1;
          const qy = ay + (by - ay) * t1;
          // of this piece of the route's boundary, keep what another street covers
          const inner = uncovered(pieces, list, i, px, py, qx, qy, o.insideEpsPx, (q) => !onRoute[q]);
          const covered = [];
          let t = 0;
          for (const [f0, f1] of inner) {
            if (f0 > t) covered.push([t, f0]);
            t = f1;
          }
          if (t < 1) covered.push([t, 1]);
          emit(out, px, py, qx, qy, covered, o.minSegmentPx);
        }
      });
    });
    return weld(out, o.weldPx);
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

  return { DEFAULTS, buildPieces, unionBorders, routeBarriers, containsPoint, insideInterval, weld };
});
