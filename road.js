/* road.js — turns a track file (data) into the geometry the simulation uses.
 * Owns: the borders of a circuit's roads, lane centres, the route with its ordered checkpoint
 * gates, obstacle polygons, traffic lanes, and the spatial index over everything solid. The
 * centre line itself (smoothing, points along it, offset borders) is roadpath.js. A city track
 * (a road graph) gets its borders, route centre line and barriers from city/cityroad.js; from the
 * centre line on, both kinds are the same. Must not import anything but utils, grid,
 * trackformat, roadpath, city/cityroad, city/streets and city/navigate; never touches the browser.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('road', [
  'utils',
  'grid',
  'formats/trackformat',
  'roadpath',
  'city/cityroad',
  'city/streets',
  'city/navigate',
], function (utils, grid, trackformat, roadpath, cityroad, streets, navigate) {
  'use strict';

  const { expandRoad, makePath, pointAt, headingOf, offsetBorders, checkBorder, alongOf } = roadpath;

  const DEFAULTS = Object.freeze({
    checkpointSpacingPx: 100, // px of centre line between two checkpoint gates
    laps: 1, // laps of a closed route that complete an episode
    lanes: 1, // lanes when a road does not say
    endGapPx: 40, // px kept between the last gate of an open road and its end cap
  });

  /** Circuit tracks: each road's centre line, offset borders (checked) and end caps. */
  function buildRoads(data, file, addSeg) {
    return data.roads.map((r, ri) => {
      const path = expandRoad(r);
      const b = offsetBorders(path);
      const per = Math.max(1, r.smooth || 0);
      checkBorder(path, b.lx, b.ly, file, `roads[${ri}]`, per);
      checkBorder(path, b.rx, b.ry, file, `roads[${ri}]`, per);
      for (let i = 0; i < path.segs; i++) {
        const j = (i + 1) % path.n;
        addSeg(b.lx[i], b.ly[i], b.lx[j], b.ly[j], 0);
        addSeg(b.rx[i], b.ry[i], b.rx[j], b.ry[j], 0);
      }
      if (!path.closed) {
        // end caps keep cars on an open road
        addSeg(b.lx[0], b.ly[0], b.rx[0], b.ry[0], 0);
        addSeg(b.lx[path.n - 1], b.ly[path.n - 1], b.rx[path.n - 1], b.ry[path.n - 1], 0);
      }
      return { path, borders: b, lanes: r.lanes || DEFAULTS.lanes };
    });
  }

  /** Evenly spaced gate positions (arc length) from s0 over span; a city route drops those inside
   * junction zones (a car may cut a corner past them), keeping the first and the last. */
  function gatePositions(path, s0, spacing, zones) {
    const span = path.closed ? path.length : path.length - DEFAULTS.endGapPx - s0;
    const count = Math.max(path.closed ? 3 : 1, Math.round(span / spacing));
    const gap = span / count;
    const gateCount = path.closed ? count : count + 1;
    const at = [];
    for (let g = 0; g < gateCount; g++) {
      const s = s0 + g * gap;
      if (zones && g > 0 && g < gateCount - 1 && zones.some(([a, b]) => s > a && s < b)) continue;
      at.push(s);
    }
    return { at, gap, count: path.closed ? count : at.length - 1 };
  }

  /** Builds the road geometry of a validated track. */
  function buildRoad(data, fileName) {
    const file = fileName || `tracks/${data && data.name}.js`;
    trackformat.validateTrack(data, file);
    const segList = [];
    const kindList = []; // kind 0 = border, 1 = obstacle edge, 2 = barrier (a street the route does not take)
    const addSeg = (x1, y1, x2, y2, kind) => {
      segList.push(x1, y1, x2, y2);
      kindList.push(kind);
    };
    const addFlat = (flat, kind) => {
      for (let i = 0; i < flat.length; i += 4) addSeg(flat[i], flat[i + 1], flat[i + 2], flat[i + 3], kind);
    };
    let roads = [];
    let city = null;
    let path;
    let lanes;
    if (data.graph) {
      city = cityroad.buildCity(data, file);
      addFlat(city.borders, 0);
      addFlat(city.barriers, 2);
      path = makePath(city.centre.xs, city.centre.ys, city.centre.ws, false);
      lanes = city.lanes;
    } else {
      roads = buildRoads(data, file, addSeg);
      const main = roads[(data.route && data.route.road) || 0];
      path = main.path;
      lanes = main.lanes;
    }
    const laneOffset = (lane, width) => laneCentre(lane, width, lanes);
    const route = buildRoute(data, file, path, lanes, city, laneOffset);
    if (!path.closed) pastTheEnd(data, file, path.length, city !== null);
    const obstacles = (data.obstacles || []).map((o) => placeObstacle(o, path, city, addSeg));
    const traffic = (data.traffic || []).map((t, i) => placeTraffic(t, i, path, city, laneOffset));
    const segs = Float64Array.from(segList);
    const r = route;
    const nav = city ? city.nav : null;
    const navStart = nav ? startOnStreets(nav, r.start, file) : null;
    // one literal with every field, always in this order: the step reads the road in its hot loop,
    // and an object built in one go keeps its fields in-object, under one shape
    return {
      name: data.name,
      title: data.title || data.name,
      file,
      source: data,
      roads,
      city,
      path,
      lanes,
      laneOffset,
      // the car's lane right of the path, per path segment, for route inputs that point at it (sensor.routeLane);
      // null but on a city route
      routeLanePx: city ? city.routeLanePx : null,
      segs,
      segKind: Uint8Array.from(kindList),
      grid: grid.buildSegmentGrid(segs),
      gates: r.gates,
      gateX: r.gateX,
      gateY: r.gateY,
      gateLen: r.gateLen,
      gateAt: r.gateAt,
      gateCount: r.gateCount,
      checkpointsPerLap: r.checkpointsPerLap,
      totalCheckpoints: r.totalCheckpoints,
      laps: r.laps,
      gateSkip: r.gateSkip,
      gateSpacing: r.gateSpacing,
      routeLengthPx: r.routeLengthPx,
      startAlong: r.startAlong,
      start: r.start,
      obstacles,
      traffic,
      nav, // open streets: the destination's plan (city/navigate.js); null on a corridor or a circuit
      navStartEdge: navStart ? navStart.edge : -1,
      navStartToGo: navStart ? navStart.toGo : 0, // px from the start pose to the destination
      maxSteps: data.maxSteps, // undefined: simulation.stepBudget derives one from the route and the car
    };
  }

  /** Open streets: the street of the start pose and the drive from it to the destination. */
  function startOnStreets(nav, start, file) {
    const loc = new Float64Array(5);
    const a = start.angleRad;
    if (!streets.locate(nav, [start.x], [start.y], [Math.sin(a)], [Math.cos(a)], 0, loc)) {
      throw new trackformat.TrackError(file, 'route.from', 'the start is on no street of the map');
    }
    return { edge: loc[0], toGo: navigate.toGoAt(nav, loc[0], loc[1]) };
  }

  /** The route along the path: gates (gate 0 is the start line; a closed route's last checkpoint
   * is gate 0 again), checkpoints, laps, its length and the start pose. */
  function buildRoute(data, file, path, lanes, city, laneOffset) {
    const routeSpec = data.route || {};
    const spacing = routeSpec.checkpointSpacingPx || DEFAULTS.checkpointSpacingPx;
    const laps = city ? 1 : routeSpec.laps || DEFAULTS.laps;
    const start = data.start || {};
    // an open road's car starts clear of its end cap: unset, endGapPx; set nearer, refused
    const s0 = start.along !== undefined ? start.along : city || !path.closed ? DEFAULTS.endGapPx : 0;
    if (!path.closed && !city && s0 < DEFAULTS.endGapPx) {
      const problem = `${s0} px puts the car on the open road's end cap: start at least ${DEFAULTS.endGapPx} px along`;
      throw new trackformat.TrackError(file, 'start.along', problem);
    }
    if (!path.closed && s0 > path.length - DEFAULTS.endGapPx - spacing) {
      const what = city ? 'route' : 'road';
      const length = `${what} length ${path.length.toFixed(0)} px`;
      const problem = `must leave room for a checkpoint before the ${what} ends (${length})`;
      throw new trackformat.TrackError(file, city ? 'route' : 'start.along', problem);
    }
    const tmp = new Float64Array(5);
    const gp = gatePositions(path, s0, spacing, city && city.zones);
    const gates = buildGates(path, gp, s0, city, tmp);
    const totalCheckpoints = path.closed ? gp.count * laps : gp.count;
    const routeLengthPx = city ? gp.at[gates.gateCount - 1] - s0 : totalCheckpoints * gp.gap;
    pointAt(path, s0, tmp, 0);
    const startLane = start.lane !== undefined ? start.lane : Math.floor(lanes / 2);
    const off = city ? city.startOffsetPx : lanes > 1 ? laneOffset(startLane, tmp[4]) : 0;
    const startPose = { x: tmp[0] - tmp[3] * off, y: tmp[1] + tmp[2] * off, angleRad: headingOf(tmp[2], tmp[3]) };
    return Object.assign(gates, {
      checkpointsPerLap: gp.count,
      totalCheckpoints,
      laps,
      gateSkip: city ? 1 : 0, // a city car may also cross the gate after the next one (then both count)
      gateSpacing: gp.gap, // px between gates before a city route drops those in junction zones
      routeLengthPx,
      startAlong: s0,
      start: startPose,
    });
  }

  /** The gate lines across the road at gp.at, their centres, lengths to the next gate, and (on a
   * city route, where gates are not evenly spaced) the route progress at each. */
  function buildGates(path, gp, s0, city, tmp) {
    const gateCount = gp.at.length;
    const gates = new Float64Array(gateCount * 4);
    const gateX = new Float64Array(gateCount);
    const gateY = new Float64Array(gateCount);
    const gateLen = new Float64Array(gateCount); // distance from this gate to the next
    const gateAt = city ? new Float64Array(gateCount) : null;
    for (let g = 0; g < gateCount; g++) {
      pointAt(path, gp.at[g], tmp, 0);
      const half = tmp[4] / 2;
      const nx = -tmp[3];
      const ny = tmp[2];
      gates[g * 4] = tmp[0] - nx * half;
      gates[g * 4 + 1] = tmp[1] - ny * half;
      gates[g * 4 + 2] = tmp[0] + nx * half;
      gates[g * 4 + 3] = tmp[1] + ny * half;
      gateX[g] = tmp[0];
      gateY[g] = tmp[1];
      gateLen[g] = city ? (g + 1 < gateCount ? gp.at[g + 1] - gp.at[g] : 0) : gp.gap;
      if (gateAt) gateAt[g] = gp.at[g] - s0;
    }
    return { gates, gateX, gateY, gateLen, gateAt, gateCount };
  }

  /** An obstacle placed at (x, y) or along the route, its corners added to the segments as kind 1. */
  function placeObstacle(o, path, city, addSeg) {
    const tmp = new Float64Array(5);
    let x = o.x;
    let y = o.y;
    let a = o.angleRad || 0;
    let along = o.along;
    if (o.along !== undefined && o.x === undefined) {
      pointAt(path, o.along, tmp, 0);
      const d = o.offsetPx || 0;
      x = tmp[0] - tmp[3] * d;
      y = tmp[1] + tmp[2] * d;
      a = headingOf(tmp[2], tmp[3]) + (o.angleRad || 0);
    } else along = city ? alongOf(path, x, y, Math.max(o.w, o.h)) : undefined;
    const poly = new Float64Array(8);
    utils.rectCorners(x, y, a, o.w, o.h, poly, 0);
    for (let k = 0; k < 8; k += 2) addSeg(poly[k], poly[k + 1], poly[(k + 2) % 8], poly[(k + 3) % 8], 1);
    return { x, y, angleRad: a, w: o.w, h: o.h, poly, along };
  }

  /** An open circuit road ends, and so does a city map's route: a block (or on a circuit a traffic car) placed along
   * it farther than its length would stand at its end (pointAt stops there: on a city route, at the destination), so
   * such a file is refused, naming the field (a closed road goes round; a city's traffic drives paths of its own). */
  function pastTheEnd(data, file, length, city) {
    const what = city ? 'route' : 'road';
    const check = (list, name) =>
      (list || []).forEach((o, i) => {
        if (o.along === undefined || o.along <= length) return;
        const problem = `${o.along} px is past the end of the ${what} (${what} length ${length.toFixed(0)} px)`;
        throw new trackformat.TrackError(file, `${name}[${i}].along`, problem);
      });
    check(data.obstacles, 'obstacles');
    if (!city) check(data.traffic, 'traffic');
  }

  /** Traffic car i: on a lane of the route, or (city) on a path of its own through the graph. */
  function placeTraffic(t, i, path, city, laneOffset) {
    const adv = t.behaviour ? { behaviour: t.behaviour, level: t.level || 1 } : {}; // adversary.js drives these
    if (city) {
      const p = city.trafficPaths[i];
      const own = { along: t.along, lane: 0, offsetPx: 0, speed: t.speed, path: makePath(p.xs, p.ys, p.ws, false) };
      return Object.assign(own, { loop: true }, adv);
    }
    const tmp = new Float64Array(5);
    pointAt(path, t.along, tmp, 0);
    return Object.assign({ along: t.along, lane: t.lane, offsetPx: laneOffset(t.lane, tmp[4]), speed: t.speed }, adv);
  }

  /** Where lane `lane` of `lanes` lanes across a road `width` px wide has its centre, px from the
   * road's centre line (lane 0 on the left of its direction). */
  function laneCentre(lane, width, lanes) {
    return ((lane + 0.5) * width) / lanes - width / 2;
  }

  return { DEFAULTS, buildRoad, laneCentre };
});
