/* city/streets.js — the streets of a map for open streets (issue 17): their geometry in flat typed
 * arrays with a grid over their centre-line segments (built once per graph), which street a point is
 * on, and points and distances along one street's centre line. The satnav's plan over these streets is
 * city/navigate.js's. Must not import anything but grid; never touches the browser; nothing here
 * allocates after streets().
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/streets', ['grid'], function (grid) {
  'use strict';

  const DEFAULTS = Object.freeze({
    zoneMarginPx: 12, // px beyond a junction's widest street half-width where a car is "at" the junction
    locateSlackPx: 8, // px beyond the widest half-width searched round a car for its street
  });

  const cache = new WeakMap(); // graph (createGraph) → street geometry

  /** The streets of graph g as flat arrays: per edge its end nodes, length, one-way flag and the
   * range of its points; per point x, y and arc length from the edge's a end; per centre-line
   * segment its edge, start arc length and unit direction; a grid over the segments; per node the
   * radius of its junction zone. */
  function streets(g) {
    let s = cache.get(g);
    if (s) return s;
    const E = g.edges.length;
    const ptStart = new Int32Array(E + 1);
    for (let e = 0; e < E; e++) ptStart[e + 1] = ptStart[e] + g.edges[e].pts.length;
    const P = ptStart[E];
    const ptX = new Float64Array(P);
    const ptY = new Float64Array(P);
    const ptS = new Float64Array(P);
    const segs = new Float64Array((P - E) * 4);
    const segEdge = new Int32Array(P - E);
    const segS0 = new Float64Array(P - E);
    const segLen = new Float64Array(P - E);
    let k = 0;
    let maxHalf = 0;
    for (let e = 0; e < E; e++) {
      const pts = g.edges[e].pts;
      maxHalf = Math.max(maxHalf, g.edges[e].width / 2);
      for (let j = 0; j < pts.length; j++) {
        const p = ptStart[e] + j;
        ptX[p] = pts[j][0];
        ptY[p] = pts[j][1];
        ptS[p] = j ? ptS[p - 1] + Math.hypot(pts[j][0] - pts[j - 1][0], pts[j][1] - pts[j - 1][1]) : 0;
        if (!j) continue;
        segs.set([pts[j - 1][0], pts[j - 1][1], pts[j][0], pts[j][1]], k * 4);
        segEdge[k] = e;
        segS0[k] = ptS[p - 1];
        segLen[k] = Math.hypot(pts[j][0] - pts[j - 1][0], pts[j][1] - pts[j - 1][1]);
        k++;
      }
    }
    const arrivals = arrivalLists(g);
    const nodeRadius = new Float64Array(g.nodeCount);
    for (const ed of g.edges) {
      const r = ed.width / 2 + DEFAULTS.zoneMarginPx;
      if (r > nodeRadius[ed.a]) nodeRadius[ed.a] = r;
      if (r > nodeRadius[ed.b]) nodeRadius[ed.b] = r;
    }
    s = {
      edgeA: Int32Array.from(g.edges, (ed) => ed.a),
      edgeB: Int32Array.from(g.edges, (ed) => ed.b),
      edgeLen: Float64Array.from(g.edges, (ed) => ed.length),
      edgeOneway: Uint8Array.from(g.edges, (ed) => (ed.oneway ? 1 : 0)),
      edgeHalf: Float64Array.from(g.edges, (ed) => ed.width / 2),
      edgeLanes: Int32Array.from(g.edges, (ed) => ed.lanes),
      ptStart,
      ptX,
      ptY,
      ptS,
      segs,
      segEdge,
      segS0,
      segLen,
      grid: grid.buildSegmentGrid(segs),
      nodeX: Float64Array.from(g.nodes, (p) => p[0]),
      nodeY: Float64Array.from(g.nodes, (p) => p[1]),
      nodeRadius,
      exits: Int32Array.from(g.out, (arcs) => arcs.length), // arcs leaving each node
      arrStart: arrivals.start,
      arrList: arrivals.list,
      reachPx: maxHalf + DEFAULTS.locateSlackPx,
      candidates: new Int32Array(P - E + 1),
      box: new Float64Array(4),
    };
    cache.set(g, s);
    return s;
  }

  /** Arcs (a street driven one way: 2·edge, + 1 when driven b → a) arriving at each node, in
   * compressed rows: list[start[v] .. start[v + 1]). */
  function arrivalLists(g) {
    const count = new Int32Array(g.nodeCount + 1);
    const arcs = [];
    g.edges.forEach((ed, e) => {
      arcs.push([2 * e, ed.b]);
      if (!ed.oneway) arcs.push([2 * e + 1, ed.a]);
    });
    for (const [, v] of arcs) count[v + 1]++;
    for (let v = 0; v < g.nodeCount; v++) count[v + 1] += count[v];
    const list = new Int32Array(arcs.length);
    const fill = count.slice(0, g.nodeCount);
    for (const [d, v] of arcs) list[fill[v]++] = d;
    return { start: count, list };
  }

  /** Writes into out [edge, arc length along it from its a end, distance, segment, shared] the street car i,
   * at (xs[i], ys[i]) heading (−sins[i], −coss[i]) (a unit vector, as car.js keeps it), is on: of the centre
   * lines within reachPx, the nearest one whose road it is inside (within the street's half-width), going its
   * way (a one-way street driven the other way comes last); returns false (out untouched) when none is near.
   * (Nearest alone would put a car on one carriageway of a dual carriageway onto the other.)
   * shared is 1 when the car is inside another street's road too (a fork at a shallow angle, streets
   * side by side), where which street it is on is not yet decided. Takes arrays and an index, not doubles: a
   * double passed to a call that is not inlined is boxed on the heap (this one is not: 64 bytes a car-step). */
  function locate(nav, xs, ys, sins, coss, i, out) {
    const x = xs[i];
    const y = ys[i];
    const fx = -sins[i];
    const fy = -coss[i];
    const box = nav.box;
    const r = nav.reachPx;
    box[0] = x - r;
    box[1] = y - r;
    box[2] = x + r;
    box[3] = y + r;
    const n = grid.collectSegments(nav.grid, box, nav.candidates);
    const segs = nav.segs;
    let best = -1;
    let bestCost = Infinity;
    let bestT = 0;
    let bestD = 0;
    let firstInside = -1; // the first street whose road holds the car
    let shared = 0; // and another one does too
    for (let c = 0; c < n; c++) {
      const k = nav.candidates[c];
      const o = k * 4;
      const vx = segs[o + 2] - segs[o];
      const vy = segs[o + 3] - segs[o + 1];
      const l2 = vx * vx + vy * vy;
      let t = l2 > 0 ? ((x - segs[o]) * vx + (y - segs[o + 1]) * vy) / l2 : 0;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      const dx = segs[o] + t * vx - x;
      const dy = segs[o + 1] + t * vy - y;
      const d = Math.sqrt(dx * dx + dy * dy);
      if (d > r) continue;
      const e = nav.segEdge[k];
      let cost = d;
      if (d > nav.edgeHalf[e]) cost += 2 * r; // outside this street's road
      else if (firstInside < 0) firstInside = e;
      else if (e !== firstInside) shared = 1;
      if (nav.edgeOneway[e] === 1 && vx * fx + vy * fy < 0) cost += 4 * r; // against a one-way street
      if (cost < bestCost) {
        bestCost = cost;
        best = k;
        bestT = t;
        bestD = d;
      }
    }
    if (best < 0) return false;
    out[0] = nav.segEdge[best];
    out[1] = nav.segS0[best] + bestT * nav.segLen[best];
    out[2] = bestD;
    out[3] = best;
    out[4] = shared;
    return true;
  }

  /** How far (x, y) lies from edge e's centre line at arc length s (from its a end), px, + to the
   * right of the a → b direction. */
  function lateralOf(nav, e, s, x, y) {
    const p = pieceAt(nav, e, s);
    const tx = nav.ptX[p + 1] - nav.ptX[p];
    const ty = nav.ptY[p + 1] - nav.ptY[p];
    const len = Math.sqrt(tx * tx + ty * ty) || 1;
    return ((x - nav.ptX[p]) * -ty + (y - nav.ptY[p]) * tx) / len;
  }

  /** The arc length (from the a end) of the point of edge e's centre line nearest (x, y). */
  function alongOf(nav, e, x, y) {
    const out = [0];
    alongAt(nav, e, [x], [y], 0, out, 0);
    return out[0];
  }

  /** alongOf for car i, from the cars' arrays (xs, ys), into out[k]: arrays and an index, for the step (a
   * double passed to or returned from a call that is not inlined is boxed on the heap). */
  function alongAt(nav, e, xs, ys, i, out, k) {
    const x = xs[i];
    const y = ys[i];
    const p1 = nav.ptStart[e + 1] - 1;
    let best = Infinity;
    let bestS = 0;
    for (let p = nav.ptStart[e]; p < p1; p++) {
      const ax = nav.ptX[p];
      const ay = nav.ptY[p];
      const vx = nav.ptX[p + 1] - ax;
      const vy = nav.ptY[p + 1] - ay;
      const l2 = vx * vx + vy * vy;
      let t = l2 > 0 ? ((x - ax) * vx + (y - ay) * vy) / l2 : 0;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      const dx = ax + t * vx - x;
      const dy = ay + t * vy - y;
      const d2 = dx * dx + dy * dy;
      if (d2 < best) {
        best = d2;
        bestS = nav.ptS[p] + t * (nav.ptS[p + 1] - nav.ptS[p]);
      }
    }
    out[k] = bestS;
  }

  /** The piece of edge e's centre line (its first point's index) that holds arc length s. */
  function pieceAt(nav, e, s) {
    const p1 = nav.ptStart[e + 1] - 1;
    let p = nav.ptStart[e];
    while (p < p1 - 1 && nav.ptS[p + 1] < s) p++;
    return p;
  }

  /** The point at arc length s (from the a end) of edge e, into out[0], out[1]; with laneDir ±1, on the lane
   * of a car driving the edge toward its b end (+1) or its a end (−1), as pointAhead's lane. */
  function pointOn(nav, e, s, out, laneDir) {
    out[0] = s;
    return pointOnAt(nav, e, out, laneDir);
  }

  /** pointOn with the arc length s given in out[0] (the step's form: a double passed to a call that is not
   * inlined is boxed on the heap). */
  function pointOnAt(nav, e, out, laneDir) {
    const s = out[0];
    const p = pieceAt(nav, e, s);
    const l = nav.ptS[p + 1] - nav.ptS[p];
    const t = l > 0 ? Math.min(1, Math.max(0, (s - nav.ptS[p]) / l)) : 0;
    const dx = nav.ptX[p + 1] - nav.ptX[p];
    const dy = nav.ptY[p + 1] - nav.ptY[p];
    out[0] = nav.ptX[p] + t * dx;
    out[1] = nav.ptY[p] + t * dy;
    // laneDir ±1 (driven toward the edge's b end, or its a end): on a two-way street, the lane right of the centre
    if (laneDir && l > 0 && nav.edgeOneway[e] === 0) {
      const off = (laneDir * nav.edgeHalf[e]) / 2 / l;
      out[0] -= dy * off;
      out[1] += dx * off;
    }
    return out;
  }

  return { DEFAULTS, streets, locate, alongOf, alongAt, lateralOf, pointOn, pointOnAt };
});
