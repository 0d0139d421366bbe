/* city/navigate.js — open streets (issue 17): the satnav's plan of a destination over a map's streets
 * (city/streets.js), how far a car still has to drive, and where its plan goes from where it is.
 * Owns: the plan (graph.distancesTo: the shortest drive from every node, so the route "recomputed from
 * where the car is" after a wrong turn is read off it without a search; and the plan over arcs, which
 * never turns round at a junction with another way out), the distance to go from a place on a street,
 * what a wrong turn is, and a point of the plan a given distance ahead. Must not import anything but
 * city/graph and city/streets; never touches the browser; nothing here allocates after buildNav (but
 * planLine, for drawing).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/navigate', [
  'city/graph',
  'city/streets',
], function (graph, streets) {
  'use strict';

  const DEFAULTS = Object.freeze({
    // steps a car must be on a new street, clear of the junctions and of every other street's road,
    // before it counts as settled there (a car drifting across a fork's other road for a moment did
    // not turn into it)
    settleSteps: 20,
  });

  /** The plan of destination node `to` on graph g: the streets; graph.distancesTo's toGo, nextEdge
   * and nextForward (the shortest drive from each node, a turn on the spot allowed: what progress
   * is measured against); and the satnav's plan a car follows, which never turns round at a
   * junction that has another way out (at a dead end, or a one-way street's end, it does):
   * arcToGo[d], the shortest drive on from the end of arc d without driving d back, and arcNext[d],
   * the arc it goes on with (−1 at the destination). */
  function buildNav(g, to) {
    const st = streets.streets(g);
    const plan = graph.distancesTo(g, to);
    // a literal: Object.assign of this many fields onto { to } made a slow (dictionary-mode) object
    return { to, ...st, ...plan, ...arcPlan(st, to) };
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

  /** For car i on edge cur[i] at arc length along[i], going toward its b end when fwd[i] is 1: out[0] = planToGo
   * (the satnav's plan still to drive), out[1] = toGoAt (the best drive still to go). Arrays and an index in, an
   * array out, not doubles: a double passed to or returned from a call that is not inlined is boxed on the heap,
   * and the step does this for every car (city/onstreets.js scoreCar). */
  function toGoOf(nav, cur, along, fwd, i, out) {
    const e = cur[i];
    const s = along[i];
    const f = fwd[i] === 1;
    // planToGo and toGoAt written out: called with s, a double, they box it whenever V8 does not inline them
    const d = arcOf(e, f);
    // against a one-way street; not `c ? x : Infinity`, with which V8 boxed x: 16 bytes a car-step
    out[0] = Infinity;
    if (drivable(nav, d)) out[0] = (f ? nav.edgeLen[e] - s : s) + nav.arcToGo[d];
    const viaB = nav.edgeLen[e] - s + nav.toGo[nav.edgeB[e]];
    const viaA = s + nav.toGo[nav.edgeA[e]];
    out[1] = nav.edgeOneway[e] || !(viaA < viaB) ? viaB : viaA;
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

  /** Writes into out[0], out[1] the point `ahead` px further along the satnav's plan from the place
   * at = [edge e, arc length s along it, 1 when going toward its b end], the car going toward its b end
   * (fwd) or a end — on along the street (a car against a one-way street is planned to turn round), then
   * arc by arc; the destination itself when the plan ends sooner. lane (beyond the paper, sensor.js
   * routeLane): the point on the lane the plan drives there, a quarter of a two-way street's width right of
   * its centre line. The place comes in an array, and the arc length goes to streets.pointOnAt in out[0]: a
   * double passed to a call that is not inlined is boxed on the heap (16–31 bytes a car-step, sense.js). */
  function pointAhead(nav, at, ahead, out, lane) {
    const e = at[0];
    const s = at[1];
    const fwd = at[2] === 1;
    const f = drivable(nav, arcOf(e, fwd)) ? fwd : !fwd;
    const rest = f ? nav.edgeLen[e] - s : s;
    if (ahead <= rest) {
      out[0] = f ? s + ahead : s - ahead;
      return streets.pointOnAt(nav, e, out, lane ? (f ? 1 : -1) : 0);
    }
    let d = ahead - rest;
    let arc = arcOf(e, f);
    for (let hops = 0; hops < nav.arcNext.length; hops++) {
      const next = nav.arcNext[arc];
      if (next < 0) break;
      const len = nav.edgeLen[next >> 1];
      const nf = (next & 1) === 0;
      if (d <= len) {
        out[0] = nf ? d : len - d;
        return streets.pointOnAt(nav, next >> 1, out, lane ? (nf ? 1 : -1) : 0);
      }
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
    streets.pointOn(nav, e, s, tmp);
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

  return {
    DEFAULTS,
    buildNav,
    toGoAt,
    offPlan,
    arcOf,
    planToGo,
    toGoOf,
    offArcPlan,
    pointAhead,
    planLine,
  };
});
