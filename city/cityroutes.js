/* city/cityroutes.js — routes on a city map: a start and a destination picked from a seed, the traffic
 * that crosses them, and the split of the map into a training area and a held-out area.
 * Owns: the seed pools (train / test routes in the training area, heldout routes in the held-out
 * area, and a validation pool in each area for design choices), route lengths, the traffic
 * generator, and route variants of a map track (same graph, obstacles and buildings; another
 * route and traffic). DOM-free; must not import anything but
 * utils and graph.
 *
 * Held-out area: the northern share of the map (by node count) — no training route enters it.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/cityroutes', [
  'utils',
  'city/graph',
], function (utils, graph) {
  'use strict';

  const RANGES = Object.freeze({
    train: [0, 1000000], // training routes, training area
    test: [1000000, 2000000], // routes never trained on, training area
    heldout: [2000000, 3000000], // routes in the held-out area of the map
    validation: [3000000, 4000000], // design choices: routes of the training area, never trained on or reported
    'validation-north': [4000000, 5000000], // design choices: routes in the held-out area
  });
  const NORTH = Object.freeze(['heldout', 'validation-north']); // the pools of the held-out area

  const DEFAULTS = Object.freeze({
    minRouteM: 250, // m: shortest route picked
    maxRouteM: 600, // m: longest route picked
    heldOutShare: 0.3, // share of the map's nodes (the northernmost) in the held-out area
    traffic: 3, // traffic cars per route, on routes of their own that cross it
    trafficSpeed: [1, 2], // px/step, drawn per car (the learner's top speed is 3)
    trafficReachPx: 700, // px: a traffic route starts and ends this near a node of the route
    trafficClearPx: 400, // px: no traffic car starts nearer than this to the route's start
    pxPerMetre: 16, // when the map does not say (osm2track writes osm.pxPerMetre)
    tries: 200, // start nodes tried before giving up
    blocks: 2, // road-works blocks on the route, in the lane the car drives in
    blockSize: [40, 30], // px: across, along (the circuits' blocks)
    blockMinWidthPx: 100, // only on streets at least this wide (the other half stays clear)
    adversaries: 0, // adversary level (adversary.js) of the route's adversaries: 0 none, 1–3
    adversaryCount: 2, // adversaries ahead on the route, in the car's lane, when the level is above 0
    moreTraffic: 0, // traffic cars on top of `traffic`, from a stream of their own (the rest of the route unchanged)
    adversarySpeed: [1.2, 2], // px/step (slower than the car, so it catches them up)
  });

  const cache = new WeakMap(); // graph data → { g, thresholdY }

  function mapInfo(data) {
    let m = cache.get(data.graph);
    if (!m) {
      const g = graph.createGraph(data.graph);
      const ys = data.graph.nodes.map((p) => p[1]).sort((a, b) => a - b);
      m = { g, thresholdY: ys[Math.floor(ys.length * DEFAULTS.heldOutShare)] };
      cache.set(data.graph, m);
    }
    return m;
  }

  function poolOf(seed) {
    for (const k of Object.keys(RANGES)) if (seed >= RANGES[k][0] && seed < RANGES[k][1]) return k;
    throw new RangeError(`route seed ${seed} is outside every pool (0 … ${RANGES['validation-north'][1] - 1})`);
  }

  /** Is node v in the area that pool's routes use? */
  function inArea(m, pool, v) {
    const y = m.g.nodes[v][1];
    return NORTH.includes(pool) ? y < m.thresholdY : y >= m.thresholdY;
  }

  /** { from, to, traffic } for route seed `seed` on map data (a city track). */
  function pickRoute(data, seed, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const m = mapInfo(data);
    const g = m.g;
    const pool = options && options.pool ? options.pool : poolOf(seed);
    const ppm = (data.osm && data.osm.pxPerMetre) || o.pxPerMetre;
    const rng = utils.createRng(utils.deriveSeed(seed, 71));
    const allow = pool === 'all' ? null : (e) => inArea(m, pool, e.a) && inArea(m, pool, e.b);
    const starts = [];
    for (let v = 0; v < g.nodeCount; v++)
      if (g.out[v].length && (pool === 'all' || inArea(m, pool, v))) starts.push(v);
    if (!starts.length) throw new Error(`${data.name}: no node of the ${pool} area has a street leaving it`);
    for (let tries = 0; tries < o.tries; tries++) {
      const from = starts[utils.randInt(rng, starts.length)];
      const sp = graph.shortestPaths(g, from, { allow });
      const ends = [];
      for (let v = 0; v < g.nodeCount; v++)
        if (sp.dist[v] >= o.minRouteM * ppm && sp.dist[v] <= o.maxRouteM * ppm) ends.push(v);
      if (!ends.length) continue;
      const to = ends[utils.randInt(rng, ends.length)];
      const route = graph.routeTo(sp, from, to);
      const more = utils.createRng(utils.deriveSeed(seed, 72));
      const parts = extras(g, route, [rng, more], o, data, { from, to });
      return Object.assign({ from, to, lengthPx: route.lengthPx }, parts);
    }
    throw new Error(
      `${data.name}: found no route of ${o.minRouteM}–${o.maxRouteM} m in the ${pool} area after ${o.tries} tries`,
    );
  }

  /** Traffic, blocks and (level > 0) adversaries of a route; rngs: [the route's stream, the stream
   * of o.moreTraffic], so more traffic leaves the rest as it was. */
  function extras(g, route, rngs, o, data, spec) {
    const rng = rngs[0];
    const traffic = pickTraffic(g, route, rng, o, o.traffic);
    const blocks = pickBlocks(g, route, rng, o, data.obstacles || []).map((b) => Object.assign({ block: true }, b));
    if (o.adversaries > 0) {
      const kinds = ['cut-in', 'brake', 'block', 'swerve'];
      for (let k = 0; k < o.adversaryCount; k++) {
        const along = Math.round(300 + (k + rng()) * Math.max(200, (route.lengthPx - 900) / o.adversaryCount));
        const speed =
          Math.round((o.adversarySpeed[0] + (o.adversarySpeed[1] - o.adversarySpeed[0]) * rng()) * 100) / 100;
        traffic.push({
          from: spec.from,
          to: spec.to,
          via: spec.via && spec.via.length ? spec.via : undefined,
          along,
          speed,
          behaviour: kinds[utils.randInt(rng, kinds.length)],
          level: o.adversaries,
        });
      }
    }
    if (o.moreTraffic > 0) traffic.push(...pickTraffic(g, route, rngs[1], o, o.moreTraffic));
    return { traffic, blocks };
  }

  /** Traffic, blocks and adversaries for a given route { from, to, via } of map data (race mode). */
  function routeExtras(data, spec, seed, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const g = mapInfo(data).g;
    const route = graph.routeThrough(g, [spec.from].concat(spec.via || [], [spec.to]));
    if (!route) throw new Error(`${data.name}: there is no drivable route from node ${spec.from} to node ${spec.to}`);
    const rngs = [utils.createRng(utils.deriveSeed(seed, 73)), utils.createRng(utils.deriveSeed(seed, 74))];
    return extras(g, route, rngs, o, data, spec);
  }

  /** `count` traffic cars on routes that pass near the route's nodes, started away from its start. */
  function pickTraffic(g, route, rng, o, count) {
    const out = [];
    const start = g.nodes[route.nodes[0]];
    for (let k = 0, tries = 0; k < count && tries < 40 * count; tries++) {
      const v = g.nodes[route.nodes[utils.randInt(rng, route.nodes.length)]];
      const near = [];
      for (let u = 0; u < g.nodeCount; u++)
        if (Math.hypot(g.nodes[u][0] - v[0], g.nodes[u][1] - v[1]) <= o.trafficReachPx) near.push(u);
      if (near.length < 2) continue;
      const from = near[utils.randInt(rng, near.length)];
      const to = near[utils.randInt(rng, near.length)];
      if (from === to) continue;
      const r = graph.shortestRoute(g, from, to);
      if (!r || r.lengthPx < 300) continue;
      const along = Math.round(rng() * r.lengthPx * 0.5);
      const p = pointAlong(graph.routePolyline(g, r), along);
      if (Math.hypot(p[0] - start[0], p[1] - start[1]) < o.trafficClearPx) continue;
      const speed = Math.round((o.trafficSpeed[0] + (o.trafficSpeed[1] - o.trafficSpeed[0]) * rng()) * 100) / 100;
      out.push({ from, to, along, speed });
      k++;
    }
    return out;
  }

  /** Blocks on the route's lane, away from its start, its end, every junction and every
   * parked car: { x, y, angleRad, w, h } obstacles. */
  function pickBlocks(g, route, rng, o, existing) {
    const out = [];
    const [bw, bh] = o.blockSize;
    const pieces = []; // the route's straight pieces: [ax, ay, bx, by, s0, width, oneway]
    let s = 0;
    for (const arc of route.arcs) {
      const e = g.edges[arc.edge];
      const pts = arc.forward ? e.pts : e.pts.slice().reverse();
      for (let k = 1; k < pts.length; k++) {
        const l = Math.hypot(pts[k][0] - pts[k - 1][0], pts[k][1] - pts[k - 1][1]);
        pieces.push([pts[k - 1][0], pts[k - 1][1], pts[k][0], pts[k][1], s, e.width, e.oneway, l]);
        s += l;
      }
    }
    const nodes = route.nodes.map((v) => g.nodes[v]);
    for (let tries = 0; out.length < o.blocks && tries < 60; tries++) {
      const at = 400 + rng() * (s - 650);
      const p = pieces.find((q) => at >= q[4] && at < q[4] + q[7]);
      if (!p || p[5] < o.blockMinWidthPx) continue;
      const t = (at - p[4]) / p[7];
      const tx = (p[2] - p[0]) / p[7];
      const ty = (p[3] - p[1]) / p[7];
      const side = p[6] ? (rng() < 0.5 ? -1 : 1) : 1;
      const off = (side * p[5]) / 4; // right lane of a two-way street
      const x = p[0] + (p[2] - p[0]) * t - ty * off;
      const y = p[1] + (p[3] - p[1]) * t + tx * off;
      if (nodes.some((q) => Math.hypot(q[0] - x, q[1] - y) < p[5] / 2 + 150)) continue;
      if (existing.concat(out).some((q) => Math.hypot(q.x - x, q.y - y) < 150)) continue;
      out.push({
        x: Math.round(x * 10) / 10,
        y: Math.round(y * 10) / 10,
        angleRad: Math.round(Math.atan2(-tx, -ty) * 1e4) / 1e4,
        w: bw,
        h: bh,
      });
    }
    return out;
  }

  function pointAlong(line, s) {
    for (let i = 1; i < line.xs.length; i++) {
      const l = Math.hypot(line.xs[i] - line.xs[i - 1], line.ys[i] - line.ys[i - 1]);
      if (s <= l)
        return [
          line.xs[i - 1] + ((line.xs[i] - line.xs[i - 1]) * s) / l,
          line.ys[i - 1] + ((line.ys[i] - line.ys[i - 1]) * s) / l,
        ];
      s -= l;
    }
    return [line.xs[line.xs.length - 1], line.ys[line.ys.length - 1]];
  }

  const adversaryText = (level) => (level ? `, adversaries level ${level}` : '');

  /** The map track with route `seed` (name MAP-rSEED, or MAP-rSEED-aL with adversaries of level
   * L, -tN with N traffic cars instead of DEFAULTS.traffic (N above it: the default ones and more),
   * and -open on open streets: no barriers, the destination reached any way, city/navigate.js):
   * same graph object (so its borders are built once), obstacles and buildings. The route, its
   * traffic and blocks are the same with and without adversaries, more traffic, open or not; these
   * come on top. */
  function variant(data, seed, adversaries, open, traffic, yielding) {
    const level = adversaries || 0;
    const cars = traffic === undefined ? DEFAULTS.traffic : traffic;
    if (!Number.isInteger(cars) || cars < DEFAULTS.traffic)
      throw new Error(`a route's traffic must be a whole number ≥ ${DEFAULTS.traffic} (its default), got ${traffic}`);
    const more = cars - DEFAULTS.traffic;
    const name = data.name + variantSuffix(seed, adversaries, open, traffic, yielding);
    const r = pickRoute(data, seed, { adversaries: level, moreTraffic: more });
    const route = Object.assign({}, data.route, { from: r.from, to: r.to });
    if (open) {
      route.open = true;
      delete route.closeSideStreets;
      delete route.via;
    }
    const streets = open ? ', open streets' : '';
    return Object.assign({}, data, {
      name,
      title:
        `${data.title || data.name} · route ${seed} (${poolOf(seed)})${adversaryText(level)}` +
        `${more ? `, ${cars} traffic cars` : ''}${yielding ? ', traffic that yields' : ''}${streets}`,
      route,
      traffic: yielding ? r.traffic.map(yieldingCar) : r.traffic,
      obstacles: (data.obstacles || []).filter((ob) => !ob.block).concat(r.blocks),
      start: undefined,
    });
  }

  /** A traffic car (no behaviour) as one that yields: adversary.js's yield, each car of a population meeting its
   * own copy, which brakes for that car when it is in its path ahead. Adversaries are left as they are. */
  const yieldingCar = (v) => (v.behaviour ? v : Object.assign({}, v, { behaviour: 'yield' }));

  /** What variant's arguments add to the map's name: -rSEED[-aL][-tN][-y][-open] (parseName reads it back). */
  function variantSuffix(seed, adversaries, open, traffic, yielding) {
    const level = adversaries || 0;
    const more = traffic === undefined ? 0 : traffic - DEFAULTS.traffic;
    const a = level ? `-a${level}` : '';
    const t = more ? `-t${traffic}` : '';
    return `-r${seed}${a}${t}${yielding ? '-y' : ''}${open ? '-open' : ''}`;
  }

  /** The parts of a route variant's name MAP-rSEED[-aL][-tN][-y][-open]: { map, seed, level, open,
   * traffic } (traffic undefined without -tN), or null. */
  function parseName(name) {
    const m = /^(.+)-r(\d+)(?:-a([1-3]))?(?:-t(\d+))?(-y)?(-open)?$/.exec(name);
    if (!m) return null;
    const traffic = m[4] ? Number(m[4]) : undefined;
    return { map: m[1], seed: Number(m[2]), level: m[3] ? Number(m[3]) : 0, open: !!m[6], traffic, yielding: !!m[5] };
  }

  /** The first `count` route seeds of a pool. */
  function seeds(pool, count) {
    if (!RANGES[pool]) throw new Error(`unknown route pool "${pool}" (${Object.keys(RANGES).join(', ')})`);
    return Array.from({ length: count }, (_, i) => RANGES[pool][0] + i);
  }

  const api = { RANGES, DEFAULTS, poolOf, pickRoute, routeExtras, variant, variantSuffix, parseName, seeds };
  return Object.assign(api, { mapInfo, inArea });
});
