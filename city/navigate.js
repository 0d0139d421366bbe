/* city/navigate.js — open streets (issue 17): where a car is on the road graph, how far it still
 * has to drive to the destination, and where its plan goes from there.
 * Owns: the street geometry of a map in flat typed arrays with a grid over its centre-line
 * segments (built once per graph), the satnav plan of a destination (graph.distancesTo: the
 * shortest drive from every node, so the route "recomputed from where the car is" after a wrong
 * turn is read off it without a search), locating a point on a street, the distance to go from
 * there, and a point of the plan a given distance ahead. Must not import anything but grid and
 * city/graph; never touches the browser; nothing here allocates after buildNav (but planLine, for
 * drawing).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/navigate', [
  'grid',
  'city/graph',
], function (grid, graph) {
  'use strict';

  const DEFAULTS = Object.freeze({
    zoneMarginPx: 12, // px beyond a junction's widest street half-width where a car is "at" the junction
    locateSlackPx: 8, // px beyond the widest half-width searched round a car for its street
    // steps a car must be on a new street, clear of the junctions and of every other street's road,
    // before it counts as settled there (a car drifting across a fork's other road for a moment did
    // not turn into it)
    settleSteps: 20,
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

  /** The plan of destination node `to` on graph g: the streets; graph.distancesTo's toGo, nextEdge
   * and nextForward (the shortest drive from each node, a turn on the spot allowed: what progress
   * is measured against); and the satnav's plan a car follows, which never turns round at a
   * junction that has another way out (at a dead end, or a one-way street's end, it does):
   * arcToGo[d], the shortest drive on from the end of arc d without driving d back, and arcNext[d],
   * the arc it goes on with (−1 at the destination). */
  function buildNav(g, to) {
    const st = streets(g);
    const plan = graph.distancesTo(g, to);
    return Object.assign({ to }, st, plan, arcPlan(st, to));
  }

  const arcFrom = (nav, d) => ((d & 1) === 0 ? nav.edgeA[d >> 1] : nav.edgeB[d >> 1]);
  const arcTo = (nav, d) => ((d & 1) === 0 ? nav.edgeB[d >> 1] : nav.edgeA[d >> 1]);

  /** Reverse Dijkstra over arcs: arcToGo and arcNext of buildNav. */
  function arcPlan(st, to) {
    const A = st.edgeLen.length * 2;
    const arcToGo = new Float64Array(A).fill(Infinity);
    const arcNext = new Int32Array(A).fill(-1);
    const done = new Uint8Array(A);
    const heap = [];
    for (let p = st.arrStart[to]; p < st.arrStart[to + 1]; p++) {
      const d = st.arrList[p];
      arcToGo[d] = 0;
      graph.heapPush(heap, [0, d]);
    }
    while (heap.length) {
      const [D, next] = graph.heapPop(heap);
      if (done[next]) continue;
      done[next] = 1;
      const u = arcFrom(st, next);
      const cost = D + st.edgeLen[next >> 1];
      for (let p = st.arrStart[u]; p < st.arrStart[u + 1]; p++) {
        const d = st.arrList[p];
        if (arcTo(st, d) === to) continue; // arriving is reaching the destination
        if (d >> 1 === next >> 1 && st.exits[u] > 1) continue; // no turning round where there is another way
        if (cost < arcToGo[d]) {
          arcToGo[d] = cost;
          arcNext[d] = next;
          graph.heapPush(heap, [cost, d]);
        }
      }
    }
    return { arcToGo, arcNext };
  }

  /** Writes into out [edge, arc length along it from its a end, distance, segment, shared] the street a car
   * at (x, y) heading (fx, fy) (a unit vector) is on: of the centre lines within reachPx, the
   * nearest one whose road it is inside (within the street's half-width), going its way (a one-way
   * street driven the other way comes last); returns false (out untouched) when none is near.
   * (Nearest alone would put a car on one carriageway of a dual carriageway onto the other.)
   * shared is 1 when the car is inside another street's road too (a fork at a shallow angle, streets
   * side by side), where which street it is on is not yet decided. */
  function locate(nav, x, y, fx, fy, out) {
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

  /** px still to drive from arc length s of edge e to the destination, on the best way from there. */
  function toGoAt(nav, e, s) {
    const viaB = nav.edgeLen[e] - s + nav.toGo[nav.edgeB[e]];
    if (nav.edgeOneway[e]) return viaB;
    const viaA = s + nav.toGo[nav.edgeA[e]];
    return viaA < viaB ? viaA : viaB;
  }

  /** Does driving edge e from node `entry` leave every shortest way to the destination? (The
   * test for a wrong turn; 1 px of slack for rounding.) A one-way street driven against its
   * direction always does. */
  function offPlan(nav, e, entry) {
    const fwd = entry === nav.edgeA[e];
    if (!fwd && nav.edgeOneway[e]) return true;
    const far = fwd ? nav.edgeB[e] : nav.edgeA[e];
    return nav.edgeLen[e] + nav.toGo[far] > nav.toGo[entry] + 1;
  }

  /** The arc a car on edge e drives, going toward its b end (fwd) or its a end. */
  const arcOf = (e, fwd) => 2 * e + (fwd ? 0 : 1);

  /** Can arc d be driven (not a one-way street backwards)? */
  const drivable = (nav, d) => (d & 1) === 0 || nav.edgeOneway[d >> 1] === 0;

  /** px the satnav's plan still drives from arc length s of edge e, the car going toward the b end
   * (fwd) or the a end: on to the street's end, then the plan (Infinity against a one-way street). */
  function planToGo(nav, e, s, fwd) {
    const d = arcOf(e, fwd);
    if (!drivable(nav, d)) return Infinity;
    return (fwd ? nav.edgeLen[e] - s : s) + nav.arcToGo[d];
  }

  /** Does the car, arriving by arc `from` (the street it was settled on, the way it drove it), leave
   * the satnav's plan by driving edge e toward its b end (fwd) or a end? 1 px of slack for rounding.
   * When `from` does not end where e is entered (short streets crossed unsettled), the test is
   * against every shortest way from the entry node (offPlan). */
  function offArcPlan(nav, from, e, fwd) {
    const d = arcOf(e, fwd);
    if (!drivable(nav, d)) return true;
    const entry = arcFrom(nav, d);
    if (from < 0 || arcTo(nav, from) !== entry) return offPlan(nav, e, entry);
    return nav.edgeLen[e] + nav.arcToGo[d] > nav.arcToGo[from] + 1;
  }

  /** Writes into out[0], out[1] the point `ahead` px further along the satnav's plan from arc
   * length s of edge e, the car going toward its b end (fwd) or a end — on along the street (a car
   * against a one-way street is planned to turn round), then arc by arc; the destination itself
   * when the plan ends sooner. lane (beyond the paper, sensor.js routeLane): the point on the lane the
   * plan drives there, a quarter of a two-way street's width right of its centre line. */
  function pointAhead(nav, e, s, fwd, ahead, out, lane) {
    const f = drivable(nav, arcOf(e, fwd)) ? fwd : !fwd;
    const rest = f ? nav.edgeLen[e] - s : s;
    if (ahead <= rest) return pointOn(nav, e, f ? s + ahead : s - ahead, out, lane ? (f ? 1 : -1) : 0);
    let d = ahead - rest;
    let arc = arcOf(e, f);
    for (let hops = 0; hops < nav.arcNext.length; hops++) {
      const next = nav.arcNext[arc];
      if (next < 0) break;
      const len = nav.edgeLen[next >> 1];
      const nf = (next & 1) === 0;
      if (d <= len) return pointOn(nav, next >> 1, nf ? d : len - d, out, lane ? (nf ? 1 : -1) : 0);
      d -= len;
      arc = next;
    }
    const v = arcTo(nav, arc);
    out[0] = nav.nodeX[v];
    out[1] = nav.nodeY[v];
    return out;
  }

  /** The satnav's plan from arc length s of edge e (going toward b when fwd) to the destination as a
   * polyline, into xs, ys (array-likes of at least 2 points; the line stops when they are full);
   * returns the number of points. */
  function planLine(nav, e, s, fwd, xs, ys) {
    const max = xs.length;
    let n = 0;
    const push = (x, y) => {
      if (n < max) {
        xs[n] = x;
        ys[n] = y;
        n++;
      }
    };
    const tmp = [0, 0];
    pointOn(nav, e, s, tmp);
    push(tmp[0], tmp[1]);
    const f = drivable(nav, arcOf(e, fwd)) ? fwd : !fwd;
    const p0 = nav.ptStart[e];
    const p1 = nav.ptStart[e + 1] - 1;
    if (f) for (let p = p0; p <= p1; p++) if (nav.ptS[p] > s) push(nav.ptX[p], nav.ptY[p]);
    if (!f) for (let p = p1; p >= p0; p--) if (nav.ptS[p] < s) push(nav.ptX[p], nav.ptY[p]);
    let arc = arcOf(e, f);
    for (let hops = 0; hops < nav.arcNext.length && n < max; hops++) {
      const next = nav.arcNext[arc];
      if (next < 0) break;
      const q0 = nav.ptStart[next >> 1];
      const q1 = nav.ptStart[(next >> 1) + 1] - 1;
      if ((next & 1) === 0) for (let p = q0 + 1; p <= q1; p++) push(nav.ptX[p], nav.ptY[p]);
      else for (let p = q1 - 1; p >= q0; p--) push(nav.ptX[p], nav.ptY[p]);
      arc = next;
    }
    return n;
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
    return bestS;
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

  return {
    DEFAULTS,
    buildNav,
    locate,
    toGoAt,
    offPlan,
    arcOf,
    planToGo,
    offArcPlan,
    pointAhead,
    alongOf,
    lateralOf,
    pointOn,
    planLine,
  };
});
