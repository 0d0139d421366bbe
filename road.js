/* road.js — turns a track file (data) into the geometry the simulation uses.
 * Owns: centre-line smoothing, border offsetting, lane centres, the route with its ordered
 * checkpoint gates, obstacle polygons, traffic lanes, and the spatial index over everything
 * solid. A city track (a road graph) gets its borders, route centre line and barriers from
 * cityroad.js; from the centre line on, both kinds are the same. Must not import anything but
 * utils, grid, trackformat and cityroad; never touches the browser.
 *
 * Coordinates are canvas pixels, y down; heading angle 0 points up the screen (−y), as in the
 * classic course. "along" is arc length in px from the first point of the road.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('road', [
  'utils',
  'grid',
  'trackformat',
  'city/cityroad',
], function (utils, grid, trackformat, cityroad) {
  'use strict';

  const DEFAULTS = Object.freeze({
    checkpointSpacingPx: 100, // px of centre line between two checkpoint gates
    laps: 1, // laps of a closed route that complete an episode
    lanes: 1, // lanes when a road does not say
    smooth: 0, // Catmull–Rom subdivisions per control segment (0 = straight segments)
    maxMiter: 3, // cap on the border offset at sharp corners, in half-widths
    endGapPx: 40, // px kept between the last gate of an open road and its end cap
  });

  /** Catmull–Rom expansion of a road's control points; widths are interpolated linearly. */
  function expandRoad(road) {
    const pts = road.points;
    const n = pts.length;
    const closed = !!road.closed;
    const widths = road.widths || pts.map(() => road.width);
    const sub = road.smooth || DEFAULTS.smooth;
    const xs = [];
    const ys = [];
    const ws = [];
    const at = (i) => (closed ? pts[(i + n) % n] : pts[Math.max(0, Math.min(n - 1, i))]);
    const segCount = closed ? n : n - 1;
    for (let i = 0; i < segCount; i++) {
      const p0 = at(i - 1);
      const p1 = at(i);
      const p2 = at(i + 1);
      const p3 = at(i + 2);
      const w1 = widths[i];
      const w2 = widths[(i + 1) % n];
      const steps = sub > 0 ? sub : 1;
      for (let k = 0; k < steps; k++) {
        const t = k / steps;
        const t2 = t * t;
        const t3 = t2 * t;
        if (sub > 0) {
          xs.push(
            0.5 *
              (2 * p1[0] +
                (-p0[0] + p2[0]) * t +
                (2 * p0[0] - 5 * p1[0] + 4 * p2[0] - p3[0]) * t2 +
                (-p0[0] + 3 * p1[0] - 3 * p2[0] + p3[0]) * t3),
          );
          ys.push(
            0.5 *
              (2 * p1[1] +
                (-p0[1] + p2[1]) * t +
                (2 * p0[1] - 5 * p1[1] + 4 * p2[1] - p3[1]) * t2 +
                (-p0[1] + 3 * p1[1] - 3 * p2[1] + p3[1]) * t3),
          );
        } else {
          xs.push(p1[0]);
          ys.push(p1[1]);
        }
        ws.push(w1 + (w2 - w1) * t);
      }
    }
    if (!closed) {
      xs.push(pts[n - 1][0]);
      ys.push(pts[n - 1][1]);
      ws.push(widths[n - 1]);
    }
    return makePath(xs, ys, ws, closed);
  }

  /** A polyline with cumulative arc length; closed paths wrap from the last point to the first. */
  function makePath(xs, ys, ws, closed) {
    const n = xs.length;
    const segs = closed ? n : n - 1;
    const cum = new Float64Array(segs + 1);
    for (let i = 0; i < segs; i++) {
      const j = (i + 1) % n;
      cum[i + 1] = cum[i] + Math.hypot(xs[j] - xs[i], ys[j] - ys[i]);
    }
    return {
      x: Float64Array.from(xs),
      y: Float64Array.from(ys),
      w: Float64Array.from(ws),
      closed,
      n,
      segs,
      cum,
      length: cum[segs],
    };
  }

  /** Point, unit tangent and width at arc length s on a path, written into out
   * ([x, y, tx, ty, width]); hint (a segment index) makes sequential look-ups O(1).
   * Returns the segment index, to pass back as the next hint. Allocation-free. */
  function pointAt(path, s, out, hint) {
    out[0] = s;
    return pointAtInPlace(path, out, hint);
  }

  /** pointAt with s read from out[0]: the hot-loop form (a double passed as an argument to a
   * call that is not inlined is boxed on the heap; one read from an array is not). */
  function pointAtInPlace(path, out, hint) {
    let s = out[0];
    const L = path.length;
    const cum = path.cum;
    if (path.closed) {
      s %= L;
      if (s < 0) s += L;
    } else s = s < 0 ? 0 : s > L ? L : s;
    let i = hint > 0 && hint < path.segs ? hint : 0;
    while (i > 0 && cum[i] > s) i--;
    while (i < path.segs - 1 && cum[i + 1] < s) i++;
    const j = (i + 1) % path.n;
    const len = cum[i + 1] - cum[i];
    const t = len > 0 ? (s - cum[i]) / len : 0;
    const dx = path.x[j] - path.x[i];
    const dy = path.y[j] - path.y[i];
    out[0] = path.x[i] + dx * t;
    out[1] = path.y[i] + dy * t;
    out[2] = len > 0 ? dx / len : 0;
    out[3] = len > 0 ? dy / len : -1;
    out[4] = path.w[i] + (path.w[j] - path.w[i]) * t;
    return i;
  }

  /** Heading angle (0 = up, the classic convention) of a unit direction (tx, ty). */
  function headingOf(tx, ty) {
    return Math.atan2(-tx, -ty);
  }

  /** Left and right border polylines of a path (offset by ± width / 2 along the mitred normal). */
  function offsetBorders(path) {
    const n = path.n;
    const lx = new Float64Array(n);
    const ly = new Float64Array(n);
    const rx = new Float64Array(n);
    const ry = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      const hasPrev = path.closed || i > 0;
      const hasNext = path.closed || i < n - 1;
      const p = (i - 1 + n) % n;
      const q = (i + 1) % n;
      let ax = 0;
      let ay = 0;
      let bx = 0;
      let by = 0;
      if (hasPrev) {
        const d = Math.hypot(path.x[i] - path.x[p], path.y[i] - path.y[p]);
        ax = -(path.y[i] - path.y[p]) / d;
        ay = (path.x[i] - path.x[p]) / d;
      }
      if (hasNext) {
        const d = Math.hypot(path.x[q] - path.x[i], path.y[q] - path.y[i]);
        bx = -(path.y[q] - path.y[i]) / d;
        by = (path.x[q] - path.x[i]) / d;
      }
      if (!hasPrev) {
        ax = bx;
        ay = by;
      }
      if (!hasNext) {
        bx = ax;
        by = ay;
      }
      let nx = ax + bx;
      let ny = ay + by;
      const nl = Math.hypot(nx, ny) || 1;
      nx /= nl;
      ny /= nl;
      const cos = nx * bx + ny * by;
      const scale = Math.min(DEFAULTS.maxMiter, 1 / Math.max(cos, 1e-6)) * path.w[i] * 0.5;
      rx[i] = path.x[i] + nx * scale;
      ry[i] = path.y[i] + ny * scale;
      lx[i] = path.x[i] - nx * scale;
      ly[i] = path.y[i] - ny * scale;
    }
    return { lx, ly, rx, ry };
  }

  /** Throws a TrackError when a border polyline of path runs backwards against the centre line
   * or crosses itself: both mean a curve too tight for the road's width. */
  function checkBorder(path, xs, ys, fileName, field, pointsPerControl) {
    const n = xs.length;
    const closed = path.closed;
    const segs = closed ? n : n - 1;
    const tooTight = (i) =>
      new trackformat.TrackError(
        fileName,
        field,
        `the road border crosses itself near point ${Math.floor(i / pointsPerControl)} (a curve too tight for the ` +
          `road width)`,
      );
    const flat = new Float64Array(segs * 4);
    for (let i = 0; i < segs; i++) {
      const j = (i + 1) % n;
      flat.set([xs[i], ys[i], xs[j], ys[j]], i * 4);
      const dot = (xs[j] - xs[i]) * (path.x[j] - path.x[i]) + (ys[j] - ys[i]) * (path.y[j] - path.y[i]);
      if (dot <= 0) throw tooTight(i);
    }
    const g = grid.buildSegmentGrid(flat);
    const near = new Int32Array(segs);
    for (let i = 0; i < segs; i++) {
      const o = i * 4;
      const box = [
        Math.min(flat[o], flat[o + 2]),
        Math.min(flat[o + 1], flat[o + 3]),
        Math.max(flat[o], flat[o + 2]),
        Math.max(flat[o + 1], flat[o + 3]),
      ];
      const k = grid.collectSegments(g, box, near);
      for (let a = 0; a < k; a++) {
        const j = near[a];
        if (j <= i + 1 || (closed && i === 0 && j === segs - 1)) continue;
        const p = j * 4;
        if (
          utils.segmentHit(
            flat[o],
            flat[o + 1],
            flat[o + 2],
            flat[o + 3],
            flat[p],
            flat[p + 1],
            flat[p + 2],
            flat[p + 3],
          ) >= 0
        ) {
          throw tooTight(i);
        }
      }
    }
  }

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
    const laneOffset = (lane, width) => ((lane + 0.5) * width) / lanes - width / 2;
    const route = buildRoute(data, file, path, lanes, city, laneOffset);
    const obstacles = (data.obstacles || []).map((o) => placeObstacle(o, path, city, addSeg));
    const traffic = (data.traffic || []).map((t, i) => placeTraffic(t, i, path, city, laneOffset));
    const segs = Float64Array.from(segList);
    const r = route;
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
      routeLengthPx: r.routeLengthPx,
      startAlong: r.startAlong,
      start: r.start,
      obstacles,
      traffic,
      maxSteps: data.maxSteps, // undefined: simulation.stepBudget derives one from the route and the car
    };
  }

  /** The route along the path: gates (gate 0 is the start line; a closed route's last checkpoint
   * is gate 0 again), checkpoints, laps, its length and the start pose. */
  function buildRoute(data, file, path, lanes, city, laneOffset) {
    const routeSpec = data.route || {};
    const spacing = routeSpec.checkpointSpacingPx || DEFAULTS.checkpointSpacingPx;
    const laps = city ? 1 : routeSpec.laps || DEFAULTS.laps;
    const start = data.start || {};
    const s0 = start.along !== undefined ? start.along : city ? DEFAULTS.endGapPx : 0;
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

  /** Route position (arc length) of the point of path nearest (x, y), or undefined when the point
   * is farther from the centre line than half the road's width plus reachPx. */
  function alongOf(path, x, y, reachPx) {
    let best = Infinity;
    let bestS = 0;
    let bestW = 0;
    for (let i = 0; i < path.segs; i++) {
      const j = (i + 1) % path.n;
      const ax = path.x[i];
      const ay = path.y[i];
      const vx = path.x[j] - ax;
      const vy = path.y[j] - ay;
      const l2 = vx * vx + vy * vy;
      let t = l2 > 0 ? ((x - ax) * vx + (y - ay) * vy) / l2 : 0;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      const d = Math.hypot(ax + t * vx - x, ay + t * vy - y);
      if (d < best) {
        best = d;
        bestS = path.cum[i] + t * (path.cum[i + 1] - path.cum[i]);
        bestW = path.w[i];
      }
    }
    return best <= bestW / 2 + reachPx ? bestS : undefined;
  }

  return { DEFAULTS, buildRoad, expandRoad, makePath, pointAt, pointAtInPlace, headingOf, offsetBorders, alongOf };
});
