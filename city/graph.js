/* city/graph.js — the road graph of a city track: nodes, edges (polylines with a width, lane count and
 * one-way flag), and shortest routes over it (Dijkstra).
 * Owns: adjacency from the track's graph data, edge polylines in travel order, Dijkstra with a
 * binary heap, and the polyline of a route. Must not import anything; never touches the browser.
 *
 * Track data: graph = { nodes: [[x, y], …] (px), edges: [{ a, b, points?: [[x, y], …] (interior,
 * from a to b), width (px), lanes, oneway, name?, highway? }] }. A one-way edge is driven a → b.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/graph', [], function () {
  'use strict';

  /** Adjacency and edge geometry of graph data (validated by trackformat). */
  function createGraph(data) {
    const nodeCount = data.nodes.length;
    const edges = data.edges.map((e, i) => {
      const pts = [data.nodes[e.a]].concat(e.points || [], [data.nodes[e.b]]);
      let length = 0;
      for (let k = 1; k < pts.length; k++) length += Math.hypot(pts[k][0] - pts[k - 1][0], pts[k][1] - pts[k - 1][1]);
      return {
        index: i,
        a: e.a,
        b: e.b,
        pts,
        length,
        width: e.width,
        lanes: e.lanes || 1,
        oneway: !!e.oneway,
        name: e.name || '',
      };
    });
    const out = Array.from({ length: nodeCount }, () => []); // arcs leaving each node: { edge, to, forward }
    for (const e of edges) {
      out[e.a].push({ edge: e.index, to: e.b, forward: true });
      if (!e.oneway) out[e.b].push({ edge: e.index, to: e.a, forward: false });
    }
    const degree = new Int32Array(nodeCount);
    for (const e of edges) {
      degree[e.a]++;
      degree[e.b]++;
    }
    return { nodes: data.nodes, edges, out, degree, nodeCount };
  }

  /** Dijkstra from node `from` over arcs allowed by opts.allow(edge) (all by default).
   * Returns { dist: Float64Array, prevArc: Array } (Infinity / null where unreachable). */
  function shortestPaths(g, from, opts) {
    const allow = opts && opts.allow;
    const dist = new Float64Array(g.nodeCount).fill(Infinity);
    const prevArc = new Array(g.nodeCount).fill(null);
    const done = new Uint8Array(g.nodeCount);
    const heap = [[0, from]];
    dist[from] = 0;
    while (heap.length) {
      const [d, u] = heapPop(heap);
      if (done[u]) continue;
      done[u] = 1;
      for (const arc of g.out[u]) {
        const e = g.edges[arc.edge];
        if (allow && !allow(e)) continue;
        const nd = d + e.length;
        if (nd < dist[arc.to]) {
          dist[arc.to] = nd;
          prevArc[arc.to] = { edge: arc.edge, from: u, forward: arc.forward };
          heapPush(heap, [nd, arc.to]);
        }
      }
    }
    return { dist, prevArc };
  }

  /** Reverse Dijkstra: the length of the shortest drive from every node to node `to`, and the arc
   * each node's shortest drive starts with (a satnav's plan from anywhere, in one pass).
   * Returns { toGo: Float64Array (Infinity where `to` cannot be reached), nextEdge: Int32Array
   * (−1 at `to` and where unreachable), nextForward: Uint8Array (1: the edge is driven a → b) }. */
  function distancesTo(g, to) {
    const into = Array.from({ length: g.nodeCount }, () => []); // arcs arriving at each node
    for (let u = 0; u < g.nodeCount; u++) for (const arc of g.out[u]) into[arc.to].push({ from: u, arc });
    const toGo = new Float64Array(g.nodeCount).fill(Infinity);
    const nextEdge = new Int32Array(g.nodeCount).fill(-1);
    const nextForward = new Uint8Array(g.nodeCount);
    const done = new Uint8Array(g.nodeCount);
    const heap = [[0, to]];
    toGo[to] = 0;
    while (heap.length) {
      const [d, v] = heapPop(heap);
      if (done[v]) continue;
      done[v] = 1;
      for (const { from, arc } of into[v]) {
        const nd = d + g.edges[arc.edge].length;
        if (nd < toGo[from]) {
          toGo[from] = nd;
          nextEdge[from] = arc.edge;
          nextForward[from] = arc.forward ? 1 : 0;
          heapPush(heap, [nd, from]);
        }
      }
    }
    return { toGo, nextEdge, nextForward };
  }

  /** The shortest route from → to: { nodes, arcs: [{ edge, forward }], lengthPx } or null. */
  function shortestRoute(g, from, to, opts) {
    const { dist, prevArc } = shortestPaths(g, from, opts);
    return routeTo({ dist, prevArc }, from, to);
  }

  /** The shortest route through stops [from, via…, to] in order (each leg shortest), or null. */
  function routeThrough(g, stops, opts) {
    const out = { nodes: [stops[0]], arcs: [], lengthPx: 0 };
    for (let k = 1; k < stops.length; k++) {
      if (stops[k] === stops[k - 1]) continue;
      const leg = shortestRoute(g, stops[k - 1], stops[k], opts);
      if (!leg) return null;
      out.nodes.push(...leg.nodes.slice(1));
      out.arcs.push(...leg.arcs);
      out.lengthPx += leg.lengthPx;
    }
    return out.arcs.length ? out : null;
  }

  /** The node nearest (x, y), and its distance: { node, distPx }. */
  function nearestNode(g, x, y) {
    let best = -1;
    let d2 = Infinity;
    for (let v = 0; v < g.nodeCount; v++) {
      const dx = g.nodes[v][0] - x;
      const dy = g.nodes[v][1] - y;
      const d = dx * dx + dy * dy;
      if (d < d2 && g.out[v].length + (g.degree[v] > 0 ? 1 : 0) > 0) {
        d2 = d;
        best = v;
      }
    }
    return { node: best, distPx: Math.sqrt(d2) };
  }

  /** The route to `to` from a shortestPaths result (null if unreachable). */
  function routeTo(sp, from, to) {
    if (!Number.isFinite(sp.dist[to]) || from === to) return null;
    const arcs = [];
    const nodes = [to];
    for (let v = to; v !== from;) {
      const p = sp.prevArc[v];
      arcs.push({ edge: p.edge, forward: p.forward });
      v = p.from;
      nodes.push(v);
    }
    return { nodes: nodes.reverse(), arcs: arcs.reverse(), lengthPx: sp.dist[to] };
  }

  /** The route's centre line: xs, ys, per-point widths and the edge each point is on (es),
   * junction points once. */
  function routePolyline(g, route) {
    const xs = [];
    const ys = [];
    const ws = [];
    const es = [];
    for (const arc of route.arcs) {
      const e = g.edges[arc.edge];
      const pts = arc.forward ? e.pts : e.pts.slice().reverse();
      for (let k = xs.length ? 1 : 0; k < pts.length; k++) {
        xs.push(pts[k][0]);
        ys.push(pts[k][1]);
        ws.push(e.width);
        es.push(arc.edge);
      }
    }
    return { xs, ys, ws, es };
  }

  function heapPush(h, item) {
    h.push(item);
    let i = h.length - 1;
    while (i > 0) {
      const p = (i - 1) >> 1;
      if (h[p][0] <= h[i][0]) break;
      [h[p], h[i]] = [h[i], h[p]];
      i = p;
    }
  }

  function heapPop(h) {
    const top = h[0];
    const last = h.pop();
    if (h.length) {
      h[0] = last;
      let i = 0;
      for (;;) {
        const l = 2 * i + 1;
        const r = l + 1;
        let m = i;
        if (l < h.length && h[l][0] < h[m][0]) m = l;
        if (r < h.length && h[r][0] < h[m][0]) m = r;
        if (m === i) break;
        [h[m], h[i]] = [h[i], h[m]];
        i = m;
      }
    }
    return top;
  }

  return {
    createGraph,
    shortestPaths,
    distancesTo,
    shortestRoute,
    routeThrough,
    nearestNode,
    routeTo,
    routePolyline,
    heapPush, // a binary heap of [key, value] pairs, for city/navigate.js's search over arcs
    heapPop,
  };
});
