/* city/envelope.js — road borders of a road graph, as the boundary of the union of the roads' envelopes.
 * Owns: the clipping of each envelope piece's outline (city/pieces.js: one rectangle per polyline
 * segment, one disc at every vertex) against all the other pieces, the welding of what is left into
 * closed borders without slivers, and the "barriers" that close the side streets of a route. Must
 * not import anything but city/pieces and utils; never touches the browser.
 *
 * Why a union: a junction of any degree, a width change, a tight bend and a dead end are all the
 * same case. A point of a piece's outline is on the border exactly when no other piece contains
 * it, so clipping every outline against the other (convex) pieces leaves the union's boundary:
 * no segment across a junction mouth (it lies inside the crossing road's piece) and none missing
 * (every boundary point is on some piece's outline). Discs round the joins and the dead ends.
 * Rectangle ends are never emitted: each lies inside the disc at its vertex.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/envelope', [
  'city/pieces',
  'utils',
], function (pieces, utils) {
  'use strict';

  // (below, "pieces" names a list of pieces: the module is only read here)
  const { buildPieces, insideInterval, pieceIndex, forEachOutline, uncovered, containsPoint } = pieces;

  const DEFAULTS = Object.freeze({
    discSides: pieces.DEFAULTS.discSides, // city/pieces.js: a vertex disc's sides
    insideEpsPx: 1e-7, // px: a point must be this far inside a piece to be covered (touching is not)
    minSegmentPx: 1e-6, // px: shorter border pieces are dropped
    // px: endpoints this close are made one (clipping two outlines at their crossing gives two roundings of one point)
    weldPx: 0.01,
    // px: a hole in the union smaller than this across is a sliver between pieces, not a place (a car
    // is 50 px long); it is removed (dropSlivers)
    maxSliverPx: 60,
  });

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

  /** The border segments (flat x1, y1, x2, y2 …) of the union of all pieces. The closed chains
   * dropped as slivers are pushed to `slivers` (an array) when it is given, one flat array each:
   * routeBarriers needs them. */
  function unionBorders(pieces, options, slivers) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const near = pieceIndex(pieces);
    const out = [];
    pieces.forEach((p, i) => {
      forEachOutline(p, (ax, ay, bx, by) => {
        const list = near(Math.min(ax, bx), Math.min(ay, by), Math.max(ax, bx), Math.max(ay, by));
        emit(out, ax, ay, bx, by, uncovered(pieces, list, i, ax, ay, bx, by, o.insideEpsPx), o.minSegmentPx);
      });
    });
    return dropSlivers(weld(out, o.weldPx, bothSidesInside(pieces, near)), pieces, o.maxSliverPx, slivers);
  }

  /** Removes the holes in the union smaller than maxPx across: where three or more pieces meet
   * inside a junction, their polygonal outlines can leave a tiny uncovered triangle in the middle
   * of the carriageway, and a car touching it would crash. A closed chain of borders is such a
   * sliver when it is that small and the road lies all round it (just outside its box, on all
   * four sides); a small road of its own (the road inside the chain) is kept. Each dropped chain
   * goes to `slivers` when it is given. */
  function dropSlivers(flat, pieces, maxPx, slivers) {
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
      if (!covered) continue;
      for (const s of c.segs) drop[s] = 1;
      if (slivers) slivers.push(Float64Array.from(c.segs.flatMap((s) => Array.from(flat.subarray(4 * s, 4 * s + 4)))));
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
   * street's envelope — junction mouths, and crossings without a shared node — and the parts that
   * bound a sliver (`slivers`, from unionBorders) which also touches another street. unionBorders
   * made such a sliver road, so without its side on the route the corridor would open into the
   * other street through it. A sliver the route's own pieces bound all round stays road. */
  function routeBarriers(pieces, routeEdges, options, slivers) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const near = pieceIndex(pieces);
    const out = [];
    const edgeParts = []; // the route's boundary that no piece covers: map border, or a sliver's side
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
          emit(edgeParts, px, py, qx, qy, inner, o.minSegmentPx);
        }
      });
    });
    for (const chain of slivers || []) closeSliver(chain, edgeParts, out, 4 * o.weldPx);
    return weld(out, o.weldPx);
  }

  /** Pushes to `out` the parts of the route's uncovered boundary (`edgeParts`) that lie on a sliver
   * chain, when the chain also has a side off the route (so it joins the route to another street). */
  function closeSliver(chain, edgeParts, out, tol) {
    const box = [Infinity, Infinity, -Infinity, -Infinity];
    for (let k = 0; k < chain.length; k += 2) {
      box[0] = Math.min(box[0], chain[k] - tol);
      box[1] = Math.min(box[1], chain[k + 1] - tol);
      box[2] = Math.max(box[2], chain[k] + tol);
      box[3] = Math.max(box[3], chain[k + 1] + tol);
    }
    const onSeg = (x, y, f, i) => utils.pointSegmentDistance(x, y, f[i], f[i + 1], f[i + 2], f[i + 3]) <= tol;
    const parts = []; // indices of the edge parts whose midpoints lie on the chain
    const sideOnRoute = new Uint8Array(chain.length / 4);
    for (let e = 0; e < edgeParts.length; e += 4) {
      const mx = (edgeParts[e] + edgeParts[e + 2]) / 2;
      const my = (edgeParts[e + 1] + edgeParts[e + 3]) / 2;
      if (mx < box[0] || mx > box[2] || my < box[1] || my > box[3]) continue;
      for (let k = 0; k < chain.length; k += 4) {
        if (!onSeg(mx, my, chain, k)) continue;
        parts.push(e);
        sideOnRoute[k / 4] = 1;
        break;
      }
    }
    if (!parts.length) return;
    for (let k = 0; k < chain.length; k += 4) {
      // a side split otherwise than the edge parts: its own midpoint on one of them
      const mx = (chain[k] + chain[k + 2]) / 2;
      const my = (chain[k + 1] + chain[k + 3]) / 2;
      if (parts.some((e) => onSeg(mx, my, edgeParts, e))) sideOnRoute[k / 4] = 1;
    }
    if (sideOnRoute.every((v) => v === 1)) return;
    for (const e of parts) out.push(edgeParts[e], edgeParts[e + 1], edgeParts[e + 2], edgeParts[e + 3]);
  }

  return { DEFAULTS, buildPieces, unionBorders, routeBarriers, containsPoint, insideInterval, weld };
});
