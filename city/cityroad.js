/* city/cityroad.js — the geometry of a city track (a road graph) that road.js turns into a road: the
 * map's borders, the route's centre line with its junction zones, the barriers that close the
 * streets the route does not take, and the paths of the traffic on the graph.
 * Owns: the per-map cache (borders of a big map are built once per graph object, however many
 * routes use it), route finding for the track's start → destination, and traffic lane offsets.
 * Must not import anything but graph, envelope, navigate and trackformat; never touches the browser.
 *
 * Open streets (route.open, issue 17): no barriers; the route is the destination, and
 * city/navigate.js's plan (the shortest drive from anywhere) is what the car's progress is
 * measured against, whichever way it takes.
 *
 * Right-hand traffic: on a two-way street the route's car and the traffic drive a quarter of the
 * width right of the centre line; on a one-way street, on the centre line.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/cityroad', [
  'city/graph',
  'city/envelope',
  'city/navigate',
  'formats/trackformat',
], function (graph, envelope, navigate, trackformat) {
  'use strict';

  const DEFAULTS = Object.freeze({
    // barriers across the streets a route does not take (an [8-10-2] car sees no route: docs/city.md)
    closeSideStreets: true,
    zoneMarginPx: 12, // px added to a junction's largest half-width: no checkpoint gate inside that zone
    turnRad: 0.5, // rad: a route node where the direction turns more than this is a junction zone too
  });

  const cache = new WeakMap(); // graph data object → { g, pieces, borders, slivers }

  /** The map part, shared by every route on the same graph object. */
  function mapOf(data) {
    let m = cache.get(data.graph);
    if (m) return m;
    const g = graph.createGraph(data.graph);
    const pieces = envelope.buildPieces(
      g.edges.map((e) => ({
        xs: Float64Array.from(e.pts, (p) => p[0]),
        ys: Float64Array.from(e.pts, (p) => p[1]),
        halfWidth: e.width / 2,
      })),
    );
    const slivers = [];
    m = { g, pieces, borders: envelope.unionBorders(pieces, undefined, slivers), slivers };
    cache.set(data.graph, m);
    return m;
  }

  /** Everything road.js needs from a validated city track: { g, pieces, borders, barriers,
   * route, centre: { xs, ys, ws }, zones: [[s0, s1], …] along the centre line, startOffsetPx,
   * lanes, trafficPaths: [{ xs, ys, ws }], nav (open streets: city/navigate.js's plan, else null) }. */
  function buildCity(data, file) {
    const m = mapOf(data);
    const g = m.g;
    const spec = data.route || {};
    const open = spec.open === true;
    const closeAsked = spec.closeSideStreets !== undefined ? spec.closeSideStreets : DEFAULTS.closeSideStreets;
    const close = !open && closeAsked;
    const route = graph.routeThrough(g, [spec.from].concat(spec.via || [], [spec.to]));
    if (!route)
      throw new trackformat.TrackError(
        file,
        'route',
        `there is no drivable route from node ` +
          `${spec.from}${spec.via && spec.via.length ? ` via ${spec.via.join(', ')}` : ''} to node ${spec.to} ` +
          `(one-way streets, or an unconnected part of the map)`,
      );
    const centre = graph.routePolyline(g, route);
    // the car's lane per segment of the centre line (segment k ends at point k + 1, on edge es[k + 1]): on a
    // two-way street a quarter of its width right of the centre, where the traffic drives; on a one-way, the centre
    const routeLanePx = Float64Array.from(centre.xs.slice(1), (_, k) => laneRightPx(g.edges[centre.es[k + 1]]));
    const routeEdges = new Set(route.arcs.map((a) => a.edge));
    const barriers = close ? envelope.routeBarriers(m.pieces, routeEdges, undefined, m.slivers) : new Float64Array(0);
    const first = g.edges[route.arcs[0].edge];
    return {
      g,
      pieces: m.pieces,
      borders: m.borders,
      barriers,
      route,
      centre,
      routeLanePx,
      zones: junctionZones(g, route),
      startOffsetPx: laneRightPx(first),
      lanes: first.lanes,
      trafficPaths: (data.traffic || []).map((t, i) => trafficPath(g, t, file, i)),
      nav: open ? navigate.buildNav(g, spec.to) : null,
    };
  }

  /** Arc-length intervals of the route's centre line around junctions (nodes of degree ≥ 3) and
   * sharp turns, where a checkpoint gate could be skipped by a car cutting the corner. */
  function junctionZones(g, route) {
    const zones = [];
    let s = 0;
    for (let k = 0; k < route.arcs.length; k++) {
      s += g.edges[route.arcs[k].edge].length;
      if (k === route.arcs.length - 1) break;
      const v = route.nodes[k + 1];
      const inE = g.edges[route.arcs[k].edge];
      const outE = g.edges[route.arcs[k + 1].edge];
      const turn = Math.abs(turnAngle(inE, route.arcs[k].forward, outE, route.arcs[k + 1].forward));
      if (g.degree[v] < 3 && turn < DEFAULTS.turnRad) continue;
      let r = 0;
      for (const e of g.edges) if (e.a === v || e.b === v) r = Math.max(r, e.width / 2);
      zones.push([s - r - DEFAULTS.zoneMarginPx, s + r + DEFAULTS.zoneMarginPx]);
    }
    return zones;
  }

  function turnAngle(inE, inFwd, outE, outFwd) {
    const p = inE.pts;
    const q = outE.pts;
    const a0 = inFwd ? p[p.length - 2] : p[1];
    const a1 = inFwd ? p[p.length - 1] : p[0];
    const b0 = outFwd ? q[0] : q[q.length - 1];
    const b1 = outFwd ? q[1] : q[q.length - 2];
    const h1 = Math.atan2(a1[1] - a0[1], a1[0] - a0[0]);
    const h2 = Math.atan2(b1[1] - b0[1], b1[0] - b0[0]);
    let d = h2 - h1;
    while (d > Math.PI) d -= 2 * Math.PI;
    while (d < -Math.PI) d += 2 * Math.PI;
    return d;
  }

  /** Right-hand traffic: how far right of a street's centre line its lane runs, a quarter of the width on a
   * two-way street (the car's start, its route inputs on the lane, the traffic); a one-way street's is the centre. */
  const laneRightPx = (e) => (e.oneway ? 0 : e.width / 4);

  /** A traffic car's lane: its shortest route from → to, offset to the right half of two-way streets. */
  function trafficPath(g, t, file, i) {
    const r = graph.routeThrough(g, [t.from].concat(t.via || [], [t.to]));
    if (!r)
      throw new trackformat.TrackError(
        file,
        `traffic[${i}]`,
        `there is no drivable route from node ${t.from} to node ${t.to}`,
      );
    const line = graph.routePolyline(g, r);
    const offs = line.es.map((k) => laneRightPx(g.edges[k]));
    return offsetPolyline(line.xs, line.ys, line.ws, offs);
  }

  /** Shifts each point right (of the travel direction, y down) by offs[i], mitred at corners
   * (at most twice the offset) so straight stretches keep their lane exactly. */
  function offsetPolyline(xs, ys, ws, offs) {
    const n = xs.length;
    const ox = [];
    const oy = [];
    const normal = (a, b) => {
      const dx = xs[b] - xs[a];
      const dy = ys[b] - ys[a];
      const l = Math.hypot(dx, dy) || 1;
      return [-dy / l, dx / l];
    };
    for (let i = 0; i < n; i++) {
      const na = normal(Math.max(0, i - 1), Math.max(1, i));
      const nb = normal(Math.min(n - 2, i), Math.min(n - 1, i + 1));
      let mx = na[0] + nb[0];
      let my = na[1] + nb[1];
      const ml = Math.hypot(mx, my) || 1;
      mx /= ml;
      my /= ml;
      const scale = offs[i] * Math.min(2, 1 / Math.max(0.5, mx * nb[0] + my * nb[1]));
      ox.push(xs[i] + mx * scale);
      oy.push(ys[i] + my * scale);
    }
    // drop points the offset made coincide
    const X = [ox[0]];
    const Y = [oy[0]];
    const W = [ws[0]];
    for (let i = 1; i < n; i++)
      if (Math.hypot(ox[i] - X[X.length - 1], oy[i] - Y[Y.length - 1]) > 1e-6) {
        X.push(ox[i]);
        Y.push(oy[i]);
        W.push(ws[i]);
      }
    return { xs: X, ys: Y, ws: W };
  }

  /** Name of the street at arc length s of the route's centre line ('' when it has none). */
  function streetAt(city, s) {
    let acc = 0;
    for (const arc of city.route.arcs) {
      const e = city.g.edges[arc.edge];
      acc += e.length;
      if (s <= acc) return e.name;
    }
    return '';
  }

  return { DEFAULTS, buildCity, mapOf, junctionZones, streetAt };
});
