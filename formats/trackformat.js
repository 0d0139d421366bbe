/* formats/trackformat.js — what a track file may contain, and the check that rejects a bad one.
 * Owns: validateTrack(data, fileName) which throws one Error naming the file, the field and
 * what is wrong. Must not import anything but utils; never touches the browser. The format is described
 * in docs/formats.md ("Track format").
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('formats/trackformat', [
  'utils',
], function (utils) {
  'use strict';

  const FORMAT = 'neuroevo-track';
  // adversary.js (which imports road, so it cannot be imported here)
  const ADVERSARY_BEHAVIOURS = ['cut-in', 'brake', 'block', 'swerve', 'yield']; // yield: traffic braking for the car
  const VERSION = 1;

  class TrackError extends utils.DataError {
    constructor(fileName, field, problem) {
      super(fileName, field, problem);
      this.name = 'TrackError';
    }
  }

  const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
  const show = (v) => {
    try {
      const s = JSON.stringify(v);
      return s === undefined ? String(v) : s.length > 40 ? s.slice(0, 40) + '…' : s;
    } catch (e) {
      return String(v);
    }
  };

  /** Checks a track object field by field; throws a TrackError naming the file and the first bad
   * field, else returns the object. */
  function validateTrack(data, fileName) {
    const file = fileName || 'track';
    const fail = (field, problem) => {
      throw new TrackError(file, field, problem);
    };
    const num = (v, field, min, max) => {
      if (!isNum(v)) fail(field, `expected a finite number, got ${show(v)}`);
      if (min !== undefined && v < min) fail(field, `must be at least ${min}, got ${v}`);
      if (max !== undefined && v > max) fail(field, `must be at most ${max}, got ${v}`);
    };
    const int = (v, field, min, max) => {
      num(v, field, min, max);
      if (!Number.isInteger(v)) fail(field, `expected a whole number, got ${v}`);
    };
    const v = { fail, num, int };
    if (!data || typeof data !== 'object' || Array.isArray(data)) {
      fail('(top level)', `expected a track object, got ${show(data)}`);
    }
    if (data.format !== FORMAT) fail('format', `expected "${FORMAT}", got ${show(data.format)}`);
    if (data.version !== VERSION) fail('version', `expected ${VERSION}, got ${show(data.version)}`);
    if (typeof data.name !== 'string' || !/^[a-z0-9][a-z0-9_-]*$/i.test(data.name)) {
      fail('name', `expected a name of letters, digits, - or _, got ${show(data.name)}`);
    }
    for (const k of ['title', 'description']) {
      if (data[k] !== undefined && (typeof data[k] !== 'string' || data[k].length > MAX_TEXT)) {
        fail(k, `expected a text of at most ${MAX_TEXT} characters, got ${show(data[k])}`);
      }
    }
    if (data.graph !== undefined) return validateCity(data, v);
    onlyFields(data, FIELDS.circuit, '', 'a track of roads', fail);
    if (!Array.isArray(data.roads) || data.roads.length === 0) {
      fail('roads', `expected a non-empty array of roads (or a road graph), got ${show(data.roads)}`);
    }
    data.roads.forEach((road, r) => validateRoad(road, `roads[${r}]`, v));
    const route = data.route || {};
    if (data.route !== undefined && (typeof data.route !== 'object' || data.route === null)) {
      fail('route', `expected an object, got ${show(data.route)}`);
    }
    onlyFields(route, FIELDS.circuitRoute, 'route', "a circuit's route", fail);
    if (route.road !== undefined) int(route.road, 'route.road', 0, data.roads.length - 1);
    const spacing = route.checkpointSpacingPx;
    if (spacing !== undefined) num(spacing, 'route.checkpointSpacingPx', 10, 10000);
    if (route.laps !== undefined) int(route.laps, 'route.laps', 1, 100);
    if (route.laps !== undefined && route.laps > 1 && !data.roads[route.road || 0].closed) {
      fail('route.laps', 'more than one lap needs a closed road');
    }
    const lanesOf = data.roads[route.road || 0].lanes || 1;
    validateStart(data, v);
    if (data.start && data.start.lane !== undefined) int(data.start.lane, 'start.lane', 0, lanesOf - 1);
    const routeRoad = data.roads[route.road || 0];
    validateObstacles(data, fail, num, Math.max(...(routeRoad.widths || [routeRoad.width])) / 2);
    validateTraffic(data, v, (t, f) => {
      onlyFields(t, FIELDS.circuitTraffic, f, 'a traffic car on a circuit', fail);
      num(t.along, `${f}.along`, 0);
      int(t.lane, `${f}.lane`, 0, lanesOf - 1);
      num(t.speed, `${f}.speed`, 0, 20);
    });
    if (data.maxSteps !== undefined) int(data.maxSteps, 'maxSteps', 10, 1e7);
    return data;
  }

  /** One road of a circuit track: its points (no repeats), closed flag, widths, lanes, smoothing. */
  function validateRoad(road, f, v) {
    const { fail, num, int } = v;
    if (!road || typeof road !== 'object') fail(f, `expected a road object, got ${show(road)}`);
    onlyFields(road, FIELDS.road, f, 'a road', fail);
    if (!Array.isArray(road.points)) {
      fail(`${f}.points`, `expected an array of [x, y] points, got ${show(road.points)}`);
    }
    const minPts = road.closed ? 3 : 2;
    if (road.points.length < minPts) {
      const kind = road.closed ? 'closed' : 'open';
      fail(`${f}.points`, `a ${kind} road needs at least ${minPts} points, got ${road.points.length}`);
    }
    road.points.forEach((p, i) => {
      if (!isPoint(p)) fail(`${f}.points[${i}]`, `${NOT_POINT} ${show(p)}`);
      const q = road.points[(i + 1) % road.points.length];
      if ((road.closed || i + 1 < road.points.length) && Array.isArray(q) && q[0] === p[0] && q[1] === p[1]) {
        fail(`${f}.points[${i}]`, 'repeats the next point (a road segment of length 0)');
      }
    });
    if (road.closed !== undefined && typeof road.closed !== 'boolean') {
      fail(`${f}.closed`, `expected true or false, got ${show(road.closed)}`);
    }
    if (road.widths !== undefined) {
      if (!Array.isArray(road.widths) || road.widths.length !== road.points.length) {
        fail(`${f}.widths`, `expected one width per point (${road.points.length}), got ${show(road.widths)}`);
      }
      road.widths.forEach((w, i) => num(w, `${f}.widths[${i}]`, 20, 2000));
      if (road.width !== undefined) {
        fail(`${f}.width`, 'a road takes width or widths (one per point), not both: road.js would ignore width');
      }
    } else num(road.width, `${f}.width`, 20, 2000);
    if (road.lanes !== undefined) int(road.lanes, `${f}.lanes`, 1, 16);
    if (road.smooth !== undefined) int(road.smooth, `${f}.smooth`, 0, 64);
  }

  function validateStart(data, v) {
    if (data.start !== undefined && (typeof data.start !== 'object' || data.start === null)) {
      v.fail('start', `expected an object, got ${show(data.start)}`);
    }
    if (data.start) onlyFields(data.start, FIELDS.start, 'start', 'the start', v.fail);
    if (data.start && data.start.along !== undefined) v.num(data.start.along, 'start.along', 0);
  }

  /** The traffic list: objects, each checked by place (t, field) — lane or route — then its
   * adversary behaviour and level, then by after (t, field) when given. */
  function validateTraffic(data, v, place, after) {
    if (data.traffic !== undefined && !Array.isArray(data.traffic)) {
      v.fail('traffic', `expected an array, got ${show(data.traffic)}`);
    }
    (data.traffic || []).forEach((t, i) => {
      const f = `traffic[${i}]`;
      if (!t || typeof t !== 'object') v.fail(f, `expected a traffic object, got ${show(t)}`);
      place(t, f);
      if (t.behaviour !== undefined && !ADVERSARY_BEHAVIOURS.includes(t.behaviour)) {
        v.fail(`${f}.behaviour`, `expected one of ${ADVERSARY_BEHAVIOURS.join(', ')}, got ${show(t.behaviour)}`);
      }
      if (t.level !== undefined) v.int(t.level, `${f}.level`, 1, 3);
      if (after) after(t, f);
    });
  }

  // an obstacle's fields; `block`: a city route's own block (city/cityroutes.js), not one of the map's parked cars
  const OBSTACLE_FIELDS = Object.freeze(['x', 'y', 'along', 'offsetPx', 'angleRad', 'w', 'h', 'block']);
  const MAX_TEXT = 10000; // characters of a title or description

  // The fields each part of a track may have (docs/formats.md); a misspelt one would be ignored, so any other is
  // refused, naming it. `osm` (where a city map came from: cli/osm2track.js) is a record and is not checked.
  const TOP = ['format', 'version', 'name', 'title', 'description', 'route', 'start', 'obstacles', 'traffic'];
  const FIELDS = Object.freeze({
    circuit: TOP.concat(['roads', 'maxSteps']),
    city: TOP.concat(['graph', 'attribution', 'osm', 'buildings', 'maxSteps']),
    road: ['points', 'closed', 'smooth', 'width', 'widths', 'lanes'],
    circuitRoute: ['road', 'checkpointSpacingPx', 'laps'],
    cityRoute: ['from', 'to', 'via', 'checkpointSpacingPx', 'closeSideStreets', 'open'],
    start: ['along', 'lane'],
    circuitTraffic: ['along', 'lane', 'speed', 'behaviour', 'level'],
    cityTraffic: ['from', 'to', 'via', 'along', 'speed', 'behaviour', 'level'],
    graph: ['nodes', 'edges'],
    edge: ['a', 'b', 'points', 'width', 'lanes', 'oneway', 'name', 'highway'],
  });

  /** Refuses the first field of object o that is not one of fields, naming it as f.field ("what" has …). */
  function onlyFields(o, fields, f, what, fail) {
    const stray = Object.keys(o).find((k) => !fields.includes(k));
    if (stray !== undefined) fail(f ? `${f}.${stray}` : stray, `no such field (${what} has ${fields.join(', ')})`);
  }

  /** Obstacles (both kinds of track): placed by along / offsetPx on the route, or by x, y. A field of another
   * name is refused, not ignored: `offset` for `offsetPx` would otherwise put the block in the middle of the road. */
  function validateObstacles(data, fail, num, halfWidthPx) {
    if (data.obstacles !== undefined && !Array.isArray(data.obstacles)) {
      fail('obstacles', `expected an array, got ${show(data.obstacles)}`);
    }
    (data.obstacles || []).forEach((o, i) => {
      const f = `obstacles[${i}]`;
      if (!o || typeof o !== 'object') fail(f, `expected an obstacle object, got ${show(o)}`);
      onlyFields(o, OBSTACLE_FIELDS, f, 'an obstacle', fail);
      if (o.block !== undefined && typeof o.block !== 'boolean')
        fail(`${f}.block`, `expected true or false, got ${show(o.block)}`);
      num(o.w, `${f}.w`, 1, 1000);
      num(o.h, `${f}.h`, 1, 1000);
      if (o.x !== undefined || o.y !== undefined) {
        num(o.x, `${f}.x`, -MAX_COORD, MAX_COORD);
        num(o.y, `${f}.y`, -MAX_COORD, MAX_COORD);
        // road.js places such a block by x, y alone: an along or offsetPx beside them would be ignored
        for (const k of ['along', 'offsetPx'])
          if (o[k] !== undefined) fail(`${f}.${k}`, `an obstacle placed by x, y takes no along or offsetPx`);
      } else num(o.along, `${f}.along`, 0);
      if (o.offsetPx !== undefined) num(o.offsetPx, `${f}.offsetPx`, -MAX_COORD, MAX_COORD);
      if (o.offsetPx !== undefined && halfWidthPx !== undefined) onTheRoad(o, f, halfWidthPx, fail);
      if (o.angleRad !== undefined) num(o.angleRad, `${f}.angleRad`);
    });
  }

  /** A circuit's block placed by along / offsetPx must touch its road: farther from the centre line than the
   * road's widest half-width (halfWidthPx) + half the block's larger side, it stands beyond the wall, where only
   * split rays see it (a typo: 570 for 57). A block meant to stand there is placed by x, y. */
  function onTheRoad(o, f, halfWidthPx, fail) {
    const side = Math.max(o.w, o.h);
    const reach = halfWidthPx + side / 2;
    if (Math.abs(o.offsetPx) <= reach) return;
    const why = `the road reaches at most ${halfWidthPx} px either side of its centre line, the block is ${side} px`;
    const hint = 'a block meant to stand off the road is placed by x, y';
    fail(`${f}.offsetPx`, `${o.offsetPx} px puts the block off the road (${why}): at most ±${reach}; ${hint}`);
  }

  // |x|, |y| of any point, px: 625 km at a city map's 16 px/m; past it a number is a typo (1e308)
  const MAX_COORD = 1e7;
  const isCoord = (v) => isNum(v) && Math.abs(v) <= MAX_COORD;
  const isPoint = (p) => Array.isArray(p) && p.length === 2 && isCoord(p[0]) && isCoord(p[1]);
  const NOT_POINT = 'expected [x, y] with finite numbers within ±1e7 px, got';

  /** A city track: a road graph (city/cityroad.js) with a route from node to node, obstacles placed
   * by x, y, traffic on routes of its own, and buildings and attribution for drawing. */
  function validateCity(data, v) {
    const { fail, num, int } = v;
    if (data.roads !== undefined) fail('roads', 'a track has either roads or a graph, not both');
    onlyFields(data, FIELDS.city, '', 'a city track (a road graph)', fail);
    validateGraph(data.graph, v);
    const N = data.graph.nodes.length;
    validateCityRoute(data.route, N, v);
    validateStart(data, v);
    validateObstacles(data, fail, num);
    validateTraffic(data, v, (t, f) => {
      onlyFields(t, FIELDS.cityTraffic, f, 'a traffic car on a city map', fail);
      int(t.from, `${f}.from`, 0, N - 1);
      int(t.to, `${f}.to`, 0, N - 1);
      if (t.from === t.to && !(t.via && t.via.length)) fail(`${f}.to`, 'the destination is the start node');
      if (t.via !== undefined) {
        if (!Array.isArray(t.via)) fail(`${f}.via`, 'expected an array of node indices');
        t.via.forEach((n, k) => int(n, `${f}.via[${k}]`, 0, N - 1));
      }
    }, (t, f) => {
      num(t.along, `${f}.along`, 0);
      num(t.speed, `${f}.speed`, 0, 20);
    });
    validateBuildings(data, v);
    if (data.attribution !== undefined && typeof data.attribution !== 'string') {
      fail('attribution', `expected a text, got ${show(data.attribution)}`);
    }
    if (data.maxSteps !== undefined) int(data.maxSteps, 'maxSteps', 10, 1e7);
    return data;
  }

  /** The road graph: at least two nodes, and edges between them with points, width, lanes,
   * one-way flag and name. */
  function validateGraph(g, v) {
    const { fail, num, int } = v;
    if (!g || typeof g !== 'object' || Array.isArray(g)) fail('graph', `expected { nodes, edges }, got ${show(g)}`);
    onlyFields(g, FIELDS.graph, 'graph', 'a road graph', fail);
    if (!Array.isArray(g.nodes) || g.nodes.length < 2) {
      fail('graph.nodes', `expected an array of at least 2 [x, y] points, got ${show(g.nodes)}`);
    }
    g.nodes.forEach((p, i) => {
      if (!isPoint(p)) fail(`graph.nodes[${i}]`, `${NOT_POINT} ${show(p)}`);
    });
    if (!Array.isArray(g.edges) || g.edges.length === 0) {
      fail('graph.edges', `expected a non-empty array of edges, got ${show(g.edges)}`);
    }
    const N = g.nodes.length;
    g.edges.forEach((e, i) => {
      const f = `graph.edges[${i}]`;
      if (!e || typeof e !== 'object') fail(f, `expected an edge object, got ${show(e)}`);
      onlyFields(e, FIELDS.edge, f, 'a street', fail);
      int(e.a, `${f}.a`, 0, N - 1);
      int(e.b, `${f}.b`, 0, N - 1);
      if (e.points !== undefined && !Array.isArray(e.points)) {
        fail(`${f}.points`, `expected an array of [x, y] points, got ${show(e.points)}`);
      }
      const pts = [g.nodes[e.a]].concat(e.points || [], [g.nodes[e.b]]);
      pts.forEach((p, k) => {
        if (!isPoint(p)) fail(`${f}.points[${k - 1}]`, `${NOT_POINT} ${show(p)}`);
        if (k > 0 && p[0] === pts[k - 1][0] && p[1] === pts[k - 1][1]) {
          fail(`${f}.points`, `two consecutive points are the same (${show(p)}): a road segment of length 0`);
        }
      });
      num(e.width, `${f}.width`, 20, 2000);
      if (e.lanes !== undefined) int(e.lanes, `${f}.lanes`, 1, 16);
      if (e.oneway !== undefined && typeof e.oneway !== 'boolean') {
        fail(`${f}.oneway`, `expected true or false, got ${show(e.oneway)}`);
      }
      if (e.name !== undefined && (typeof e.name !== 'string' || e.name.length > 200)) {
        fail(`${f}.name`, `expected a text of at most 200 characters, got ${show(e.name)}`);
      }
      if (e.highway !== undefined && (typeof e.highway !== 'string' || e.highway.length > 200)) {
        fail(`${f}.highway`, `expected a text of at most 200 characters (OSM's highway tag), got ${show(e.highway)}`);
      }
    });
  }

  /** A city route: from and to (and stops on the way) as node indices. */
  function validateCityRoute(route, N, v) {
    const { fail, num, int } = v;
    if (!route || typeof route !== 'object') {
      fail('route', `a city track needs { from, to } (node indices), got ${show(route)}`);
    }
    onlyFields(route, FIELDS.cityRoute, 'route', "a city track's route", fail);
    int(route.from, 'route.from', 0, N - 1);
    int(route.to, 'route.to', 0, N - 1);
    if (route.via !== undefined) {
      if (!Array.isArray(route.via) || route.via.length > 50) {
        fail('route.via', `expected an array of at most 50 node indices, got ${show(route.via)}`);
      }
      route.via.forEach((n, k) => int(n, `route.via[${k}]`, 0, N - 1));
    }
    const stops = route.via && route.via.length;
    if (route.from === route.to && !stops) fail('route.to', 'the destination is the start node');
    const spacing = route.checkpointSpacingPx;
    if (spacing !== undefined) num(spacing, 'route.checkpointSpacingPx', 10, 10000);
    if (route.closeSideStreets !== undefined && typeof route.closeSideStreets !== 'boolean') {
      fail('route.closeSideStreets', `expected true or false, got ${show(route.closeSideStreets)}`);
    }
    if (route.open !== undefined && typeof route.open !== 'boolean') {
      fail('route.open', `expected true or false, got ${show(route.open)}`);
    }
    if (route.open && stops) {
      fail('route.open', 'open streets lead to one destination: a route with via stops is a corridor');
    }
    if (route.open && route.closeSideStreets === true) {
      fail('route.open', 'open streets have no barriers, but route.closeSideStreets is true');
    }
  }

  function validateBuildings(data, v) {
    if (data.buildings === undefined) return;
    if (!Array.isArray(data.buildings)) {
      v.fail('buildings', `expected an array of polygons, got ${show(data.buildings)}`);
    }
    data.buildings.forEach((b, i) => {
      if (!Array.isArray(b) || b.length < 3) {
        v.fail(`buildings[${i}]`, `expected a polygon of at least 3 [x, y] points, got ${show(b)}`);
      }
      b.forEach((p, k) => {
        if (!isPoint(p)) v.fail(`buildings[${i}][${k}]`, `${NOT_POINT} ${show(p)}`);
      });
    });
  }

  return { FORMAT, VERSION, ADVERSARY_BEHAVIOURS, TrackError, validateTrack };
});
