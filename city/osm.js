/* city/osm.js — an OpenStreetMap extract (the object osmxml.js reads) → a city track.
 * Owns: the drivable-highway filter, widths from width / lanes / class, one-way rules, the
 * equirectangular projection around the map centre, cropping to a box, joining ways into a
 * graph at shared nodes, buildings for drawing, parked cars, and the ODbL attribution.
 * DOM-free; must not import anything but utils, osmxml (for its error), trackformat and
 * cityroutes.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/osm', [
  'utils',
  'city/osmxml',
  'formats/trackformat',
  'city/cityroutes',
], function (utils, osmxml, trackformat, cityroutes) {
  'use strict';

  const ATTRIBUTION = 'Map data © OpenStreetMap contributors, ODbL 1.0 (https://www.openstreetmap.org/copyright)';
  const EARTH_RADIUS_M = 6371008.8; // mean Earth radius (IUGG)

  /** Lanes of a way without a lanes tag: [two-way, one-way]. */
  const CLASS_LANES = Object.freeze({
    motorway: [4, 2],
    trunk: [4, 2],
    primary: [4, 2],
    secondary: [2, 1],
    tertiary: [2, 1],
    unclassified: [2, 1],
    residential: [2, 1],
    living_street: [2, 1],
    service: [1, 1],
    motorway_link: [1, 1],
    trunk_link: [1, 1],
    primary_link: [1, 1],
    secondary_link: [1, 1],
    tertiary_link: [1, 1],
  });

  const DEFAULTS = Object.freeze({
    pxPerMetre: 16, // px per metre: the 30 × 50 px car is 1.9 × 3.1 m, its top speed 3 px/step is 40 km/h
    laneWidthM: 3.5, // m per lane
    kerbM: 1, // m added to lanes × lane width (both kerbs)
    minWidthM: 4.5, // m: no street narrower (the car is 1.9 m wide)
    service: false, // keep highway=service too
    // 'skip': drop the parts of ways whose nodes are not in the file (a bbox export has them), with a warning; 'error'
    missingNodes: 'skip',
    buildings: true, // keep building outlines for drawing
    parkedPerKm: 6, // parked cars per km of each side of a street at least parkMinWidthM wide
    parkMinWidthM: 7, // m
    parkedSize: [30, 64], // px: width, length of a parked car
    maxNodes: 200000, // drivable nodes; more is too big to drive on (crop with a bbox)
    seed: 1, // parked cars and the default route
  });

  const drivable = (tags, o) => {
    const h = tags.highway;
    if (!h || tags.area === 'yes' || tags.access === 'no' || tags.access === 'private') return false;
    return h === 'service' ? o.service : Object.prototype.hasOwnProperty.call(CLASS_LANES, h);
  };

  const firstNumber = (v) => {
    const m = /-?\d+(?:[.,]\d+)?/.exec(v || '');
    return m ? Number(m[0].replace(',', '.')) : NaN;
  };

  /** Width (m), lanes and one-way direction of a drivable way, from its tags. */
  function wayShape(tags, o) {
    const oneway =
      tags.oneway === 'yes' ||
      tags.oneway === 'true' ||
      tags.oneway === '1' ||
      tags.oneway === '-1' ||
      tags.junction === 'roundabout' ||
      tags.highway === 'motorway';
    const reverse = tags.oneway === '-1';
    const lanesTag = Math.round(firstNumber(tags.lanes));
    const lanes = lanesTag >= 1 && lanesTag <= 16 ? lanesTag : CLASS_LANES[tags.highway][oneway ? 1 : 0];
    let widthM = firstNumber(tags.width);
    // no width, or one in feet (rare enough to fall back): the lanes' width and the kerbs
    if (!(widthM > 0) || /ft|'/.test(tags.width)) widthM = lanes * o.laneWidthM + o.kerbM;
    return { widthM: Math.max(o.minWidthM, widthM), lanes, oneway, reverse };
  }

  /** Equirectangular projection around (lat0, lon0) to px, y down (north up). */
  function projector(lat0, lon0, pxPerMetre) {
    const k = (Math.PI / 180) * EARTH_RADIUS_M * pxPerMetre;
    const c = Math.cos((lat0 * Math.PI) / 180);
    return (lat, lon) => [(lon - lon0) * c * k, -(lat - lat0) * k];
  }

  /** Great-circle distance in metres (haversine), to check the projection against. */
  function haversineM(lat1, lon1, lat2, lon2) {
    const r = Math.PI / 180;
    const dl = (lat2 - lat1) * r;
    const dn = (lon2 - lon1) * r;
    const h = Math.sin(dl / 2) ** 2 + Math.cos(lat1 * r) * Math.cos(lat2 * r) * Math.sin(dn / 2) ** 2;
    return 2 * EARTH_RADIUS_M * Math.asin(Math.sqrt(h));
  }

  const round1 = (v) => Math.round(v * 10) / 10;

  /** Converts an OSM object to a city track. options: DEFAULTS plus file, name, title, bbox
   * ([minLon, minLat, maxLon, maxLat]). Returns { track, report } or throws an OsmError. */
  function toTrack(data, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const file = o.file || 'map.osm';
    const fail = (field, problem) => {
      throw new osmxml.OsmError(file, field, problem);
    };
    const warnings = [];
    const inBox = o.bbox
      ? (p) => p[1] >= o.bbox[0] && p[0] >= o.bbox[1] && p[1] <= o.bbox[2] && p[0] <= o.bbox[3]
      : () => true;
    const ways = data.ways.filter((w) => drivable(w.tags, o));
    if (!ways.length) {
      const classes = Object.keys(CLASS_LANES).filter((h) => h !== 'service');
      const which = `${classes.join(', ')}${o.service ? ', service' : ''}`;
      fail('(file)', `no drivable roads: none of its ${data.ways.length} ways is a highway of the classes ${which}`);
    }
    const runs = roadRuns(data, ways, inBox, o, fail, warnings);
    const used = new Map();
    for (const r of runs) {
      r.ids.forEach((id, k) => used.set(id, (used.get(id) || 0) + (k === 0 || k === r.ids.length - 1 ? 2 : 1)));
    }
    if (used.size > o.maxNodes) {
      const why = `${used.size} road nodes is more than this simulator drives on (${o.maxNodes})`;
      fail('(file)', `${why}: crop it with a box (--bbox)`);
    }
    checkSpan(data, used, o, fail);
    const [lat0, lon0] = centreOf(data, used, o, warnings);
    const project = projector(lat0, lon0, o.pxPerMetre);
    const { nodes, edges } = graphOf(data, runs, used, project, o);
    if (!edges.length) fail('(file)', 'no drivable road is longer than a point');
    const name = file.split(/[\\/]/).pop();
    const track = {
      format: trackformat.FORMAT,
      version: trackformat.VERSION,
      name: o.name || 'osm-map',
      title: o.title || o.name || 'OpenStreetMap',
      description: `${edges.length} streets imported from ${name}`,
      attribution: ATTRIBUTION,
      osm: { file: name, centre: [lat0, lon0], pxPerMetre: o.pxPerMetre, bbox: o.bbox || null },
      graph: { nodes, edges },
      route: { from: 0, to: 1 },
    };
    track.osm.projection = 'equirectangular';
    if (o.buildings) track.buildings = buildingsOf(data, project, inBox);
    track.obstacles = parkedCars(track, o);
    addRoute(track, o, fail);
    trackformat.validateTrack(track, file);
    const report = {
      ways: data.ways.length,
      drivableWays: ways.length,
      nodes: nodes.length,
      edges: edges.length,
      buildings: (track.buildings || []).length,
      parked: track.obstacles.filter((ob) => !ob.block).length,
      blocks: track.obstacles.filter((ob) => ob.block).length,
      warnings,
    };
    return { track, report };
  }

  /** Runs of consecutive nodes of the drivable ways that exist and lie in the box: [{ way, ids }]. */
  function roadRuns(data, ways, inBox, o, fail, warnings) {
    let missing = 0;
    let firstMissing = null;
    const runs = [];
    for (const w of ways) {
      let run = [];
      for (const id of w.refs) {
        const p = data.nodes.get(id);
        if (!p) {
          missing++;
          if (!firstMissing) firstMissing = `way ${w.id} references node ${id}`;
          if (o.missingNodes === 'error') fail(`way ${w.id}`, `references node ${id}, which is not in the file`);
        }
        if (p && inBox(p)) {
          if (run[run.length - 1] !== id) run.push(id);
          continue;
        }
        if (run.length >= 2) runs.push({ way: w, ids: run });
        run = [];
      }
      if (run.length >= 2) runs.push({ way: w, ids: run });
    }
    if (missing) {
      const where = `${missing} node references of drivable ways are not in the file (${firstMissing}, …)`;
      warnings.push(`${where}: those parts were left out`);
    }
    if (!runs.length) {
      const reasons = [];
      if (ways.every((w) => new Set(w.refs).size < 2)) reasons.push('have fewer than two distinct nodes each');
      else {
        if (o.bbox) reasons.push('lie outside the box');
        if (missing) reasons.push('reference nodes that are not in the file');
      }
      const why = reasons.join(', or ') || 'have no two consecutive nodes in the file';
      fail('(file)', `no drivable roads left: the ${ways.length} drivable ways ${why}`);
    }
    return runs;
  }

  /** The projection's centre [lat, lon]: the box, the file's bounds (unless they miss the roads,
   * with a warning), or the roads' extent. */
  function centreOf(data, used, o, warnings) {
    if (o.bbox) return [(o.bbox[1] + o.bbox[3]) / 2, (o.bbox[0] + o.bbox[2]) / 2];
    const b = data.bounds;
    const roads = extentOf(data, used);
    if (b && Number.isFinite(b.minlat + b.maxlat + b.minlon + b.maxlon)) {
      const centre = [(b.minlat + b.maxlat) / 2, (b.minlon + b.maxlon) / 2];
      const misses = b.maxlat < roads[0] || b.minlat > roads[2] || b.maxlon < roads[1] || b.minlon > roads[3];
      if (!misses) return centre;
      const box = `${b.minlat},${b.minlon} – ${b.maxlat},${b.maxlon}`;
      warnings.push(`<bounds> ${box} does not contain the roads: the map is centred on the roads instead`);
    }
    return [(roads[0] + roads[2]) / 2, (roads[1] + roads[3]) / 2];
  }

  /** [minLat, minLon, maxLat, maxLon] of the road nodes. */
  function extentOf(data, used) {
    let a = Infinity;
    let z = -Infinity;
    let c = Infinity;
    let d = -Infinity;
    for (const id of used.keys()) {
      const p = data.nodes.get(id);
      a = Math.min(a, p[0]);
      z = Math.max(z, p[0]);
      c = Math.min(c, p[1]);
      d = Math.max(d, p[1]);
    }
    return [a, c, z, d];
  }

  /** Refuses a map whose road nodes reach past what a track holds (trackformat: ±1e7 px), naming
   * the node farthest from the median of them all: one stray node at (0, 0) is found at once. */
  function checkSpan(data, used, o, fail) {
    const ids = Array.from(used.keys());
    const median = (k) => ids.map((id) => data.nodes.get(id)[k]).sort((x, y) => x - y)[ids.length >> 1];
    const lat = median(0);
    const lon = median(1);
    let far = ids[0];
    let farM = -1;
    for (const id of ids) {
      const p = data.nodes.get(id);
      const m = haversineM(lat, lon, p[0], p[1]);
      if (m > farM) {
        far = id;
        farM = m;
      }
    }
    const limitKm = 0.5e7 / o.pxPerMetre / 1000;
    if (farM / 1000 <= limitKm) return;
    const p = data.nodes.get(far);
    const where = `at ${p[0]}, ${p[1]} lies ${(farM / 1000).toFixed(0)} km from the middle of the roads`;
    fail(`node ${far}`, `${where}; a map reaches at most ${limitKm.toFixed(0)} km from it (fix the node, or --bbox)`);
  }

  /** The road graph: nodes at the ends of runs and where runs meet (or one meets itself), an edge
   * per stretch between them with the way's width, lanes, one-way flag and name. */
  function graphOf(data, runs, used, project, o) {
    const xy = (id) => {
      const p = data.nodes.get(id);
      const q = project(p[0], p[1]);
      return [round1(q[0]), round1(q[1])];
    };
    const index = new Map();
    const nodes = [];
    const nodeOf = (id) => {
      if (!index.has(id)) {
        index.set(id, nodes.length);
        nodes.push(xy(id));
      }
      return index.get(id);
    };
    const edges = [];
    for (const r of runs) {
      const s = wayShape(r.way.tags, o);
      const ids = s.reverse ? r.ids.slice().reverse() : r.ids;
      let a = nodeOf(ids[0]);
      let pts = [];
      for (let k = 1; k < ids.length; k++) {
        const id = ids[k];
        if (used.get(id) < 2 && k < ids.length - 1) {
          pushPoint(pts, xy(id), nodes[a]);
          continue;
        }
        const b = nodeOf(id);
        while (pts.length && same(pts[pts.length - 1], nodes[b])) pts.pop();
        if (pts.length || !same(nodes[a], nodes[b])) edges.push(edgeOf(a, b, pts, s, r.way.tags, o));
        a = b;
        pts = [];
      }
    }
    return { nodes, edges };
  }

  function edgeOf(a, b, pts, shape, tags, o) {
    const e = { a, b, width: round1(shape.widthM * o.pxPerMetre), lanes: shape.lanes, oneway: shape.oneway };
    e.highway = tags.highway;
    if (pts.length) e.points = pts;
    if (tags.name) e.name = String(tags.name).slice(0, 200);
    return e;
  }

  /** The map's first route (cityroutes.pickRoute), its traffic and its road-works blocks. */
  function addRoute(track, o, fail) {
    try {
      const r = cityroutes.pickRoute(track, o.seed, { pool: 'all' });
      track.route = { from: r.from, to: r.to };
      track.traffic = r.traffic;
      track.obstacles = track.obstacles.concat(r.blocks); // the route's road-works blocks
    } catch (e) {
      const length = `${cityroutes.DEFAULTS.minRouteM}–${cityroutes.DEFAULTS.maxRouteM} m`;
      fail('(file)', `its ${track.graph.edges.length} streets hold no route of ${length} to drive (${e.message})`);
    }
  }

  const same = (p, q) => Math.abs(p[0] - q[0]) < 1e-9 && Math.abs(p[1] - q[1]) < 1e-9;
  function pushPoint(pts, p, a) {
    if (!same(p, pts.length ? pts[pts.length - 1] : a)) pts.push(p);
  }

  function buildingsOf(data, project, inBox) {
    const out = [];
    for (const w of data.ways) {
      if (!w.tags.building || w.refs.length < 4 || w.refs[0] !== w.refs[w.refs.length - 1]) continue;
      const ps = w.refs.map((id) => data.nodes.get(id));
      if (ps.some((p) => !p) || !ps.some(inBox)) continue;
      out.push(ps.slice(0, -1).map((p) => project(p[0], p[1]).map(round1)));
    }
    return out;
  }

  /** Parked cars along the kerbs of wide streets (seeded), kept away from junctions. */
  function parkedCars(track, o) {
    const rng = utils.createRng(utils.deriveSeed(o.seed, 91));
    const out = [];
    const [pw, pl] = o.parkedSize;
    for (const e of track.graph.edges) {
      if (e.width < o.parkMinWidthM * o.pxPerMetre) continue;
      const pts = [track.graph.nodes[e.a]].concat(e.points || [], [track.graph.nodes[e.b]]);
      for (let i = 1; i < pts.length; i++) {
        const [ax, ay] = pts[i - 1];
        const [bx, by] = pts[i];
        const len = Math.hypot(bx - ax, by - ay);
        if (len < 2 * 120 + pl) continue;
        for (const side of e.oneway ? [1] : [1, -1]) {
          const expected = (len / (1000 * o.pxPerMetre)) * o.parkedPerKm;
          if (rng() >= expected) continue; // at most one per straight piece and side
          const s = 120 + pl / 2 + rng() * (len - 240 - pl);
          const tx = (bx - ax) / len;
          const ty = (by - ay) / len;
          const off = side * (e.width / 2 - pw / 2 - 3); // + = right of a → b
          const dirX = side > 0 ? tx : -tx;
          const dirY = side > 0 ? ty : -ty;
          out.push({
            x: round1(ax + tx * s - ty * off),
            y: round1(ay + ty * s + tx * off),
            angleRad: Math.round(Math.atan2(-dirX, -dirY) * 1e4) / 1e4,
            w: pw,
            h: pl,
          });
        }
      }
    }
    return out;
  }

  return { ATTRIBUTION, DEFAULTS, CLASS_LANES, toTrack, projector, haversineM, wayShape };
});
