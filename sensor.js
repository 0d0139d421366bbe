/* sensor.js — the ray sensor: 8 rays by default, each reading the nearest hit among road
 * borders, obstacles and traffic, normalised as Eq. 5.
 * Owns: sensor settings, the ray fan, ray casting through the segment grid. Must not import
 * anything but grid; never touches the browser.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('sensor', ['grid'], function (grid) {
  'use strict';

  const DEFAULTS = Object.freeze({
    rayCount: 8, // rays (Section 3.A: S = {s1 … s8})
    rayLengthPx: 150, // px, the classic course's reach
    raySpreadRad: Math.PI, // rad between the outermost rays, centred on the heading
    // beyond the paper (opt-in): each ray gives two readings, the nearest border and the nearest
    // obstacle or vehicle, so a network of 2 × rayCount inputs can tell a bend's wall from a block
    split: false,
    // beyond the paper (opt-in): two more inputs after the rays, the bearings of the route ahead
    // (simulation.js routeReadings), so the car knows which way the route turns before it sees it
    route: false,
  });

  const ROUTE_AHEAD_PX = Object.freeze([60, 180]); // px ahead of the car's route progress, one input each

  /** Sensor settings plus the precomputed fan (cos / sin of each ray's angle to the heading;
   * ray 0 is the leftmost, as in the classic course). Eq. 5: s' = (s − μ)/σ with s the hit
   * distance in px (the ray length when nothing is hit), μ = σ = rayLength / 2, so s' runs from
   * −1 (touching) to +1 (clear). */
  function createSensor(options) {
    const o = Object.assign({}, DEFAULTS);
    for (const k of Object.keys(options || {})) if (options[k] !== undefined) o[k] = options[k]; // unset: the default
    if (!Number.isInteger(o.rayCount) || o.rayCount < 1 || o.rayCount > 64)
      throw new Error(`sensor.rayCount must be a whole number 1..64, got ${o.rayCount}`);
    if (!(o.rayLengthPx > 0)) throw new Error(`sensor.rayLengthPx must be positive, got ${o.rayLengthPx}`);
    if (!(o.raySpreadRad >= 0 && o.raySpreadRad <= 2 * Math.PI))
      throw new Error(`sensor.raySpreadRad must be within 0..2π, got ${o.raySpreadRad}`);
    if (typeof o.split !== 'boolean') throw new Error(`sensor.split must be true or false, got ${o.split}`);
    if (typeof o.route !== 'boolean') throw new Error(`sensor.route must be true or false, got ${o.route}`);
    const n = o.rayCount;
    const cosRel = new Float64Array(n);
    const sinRel = new Float64Array(n);
    for (let r = 0; r < n; r++) {
      const a = n === 1 ? 0 : o.raySpreadRad / 2 - (o.raySpreadRad * r) / (n - 1);
      cosRel[r] = Math.cos(a);
      sinRel[r] = Math.sin(a);
    }
    const rayInputs = o.split ? 2 * n : n;
    const s = {
      rayCount: n,
      split: o.split,
      route: o.route,
      routeBase: rayInputs, // where a car's route readings start among its inputs
      inputs: rayInputs + (o.route ? ROUTE_AHEAD_PX.length : 0), // the network's inputs: readings per car
      rayLengthPx: o.rayLengthPx,
      raySpreadRad: o.raySpreadRad,
      mu: o.rayLengthPx / 2,
      sigma: o.rayLengthPx / 2, // Eq. 5
      cosRel,
      sinRel,
      names: null, // a label per input, for the network view (filled below: it reads the fields above)
    };
    s.names = inputNames(s);
    return s;
  }

  /** The settings a brain file stores, and that must match to drive with it. */
  function sensorSettings(s) {
    const out = { rayCount: s.rayCount, rayLengthPx: s.rayLengthPx, raySpreadRad: s.raySpreadRad };
    out.mu = s.mu;
    out.sigma = s.sigma;
    if (s.split) out.split = true; // written only when on: the paper's brains keep their files
    if (s.route) out.route = true;
    return out;
  }

  /** The sensor for a network of nIn inputs with these settings (any may be unset): rayCount
   * defaults to the inputs the rays get (nIn, less the route readings), halved for a split sensor. */
  function forInputs(nIn, settings) {
    const split = !!(settings && settings.split);
    const rays = nIn - (settings && settings.route ? ROUTE_AHEAD_PX.length : 0);
    return createSensor(Object.assign({ rayCount: split ? rays / 2 : rays }, settings || {}));
  }

  /** A short name per input of sensor s, in the network's order (the network view labels them). */
  function inputNames(s) {
    const out = [];
    for (let r = 0; r < s.rayCount; r++) out.push(s.split ? `wall ${r + 1}` : `ray ${r + 1}`);
    if (s.split) for (let r = 0; r < s.rayCount; r++) out.push(`object ${r + 1}`);
    if (s.route) for (const d of ROUTE_AHEAD_PX) out.push(`route ${d}`);
    return out;
  }

  /** The sensor settings of a brain file's `sensor` (network.fromJSON checked them), or of a
   * network of nIn inputs when the file has none. */
  function settingsOf(meta, nIn) {
    if (!meta) return { rayCount: nIn };
    const split = meta.split === true;
    const route = meta.route === true;
    return { rayCount: meta.rayCount, rayLengthPx: meta.rayLengthPx, raySpreadRad: meta.raySpreadRad, split, route };
  }

  /** Casts the fan of car i (pose from the cars arrays: x, y and the heading's sin / cos).
   * Writes normalised readings (Eq. 5) into out[o ..], and the raw hit distances into
   * dist[o ..] when dist is given, and what each ray hit into kinds[o ..] when kinds is given
   * (0 nothing, 1 a border or barrier, 2 an obstacle, 3 a vehicle: traffic, an adversary, or in a
   * real race another racer). world supplies the road (segs + grid), traffic corners and scratch
   * (candidate list, box). Takes indices, not doubles:
   * a double passed to a call that is not inlined is boxed on the heap, and this loop must not
   * allocate. Returns the number of exact ray–segment tests it did. o is car i's first ray (i ×
   * rayCount); its readings go to out[i × inputs ..] (the same place for the paper's sensor; a split
   * sensor writes rayCount border readings, then rayCount obstacle-and-vehicle readings). */
  function castRays(s, world, cars, i, out, o, dist, kinds) {
    const x = cars.x[i];
    const y = cars.y[i];
    const sn = cars.sin[i];
    const cs = cars.cos[i];
    const L = s.rayLengthPx;
    const n = s.rayCount;
    const cosRel = s.cosRel;
    const sinRel = s.sinRel;
    const segs = world.road.segs;
    const cand = world.candidates;
    const box = world.box;
    // Broad phase 1: the segments in the cells under the fan's bounding box.
    let x0 = x;
    let x1 = x;
    let y0 = y;
    let y1 = y;
    for (let r = 0; r < n; r++) {
      const ex = x - (sn * cosRel[r] + cs * sinRel[r]) * L;
      const ey = y - (cs * cosRel[r] - sn * sinRel[r]) * L;
      if (ex < x0) x0 = ex;
      if (ex > x1) x1 = ex;
      if (ey < y0) y0 = ey;
      if (ey > y1) y1 = ey;
    }
    box[0] = x0;
    box[1] = y0;
    box[2] = x1;
    box[3] = y1;
    const found = grid.collectSegments(world.road.grid, box, cand);
    // Broad phase 2: keep only segments within reach of a ray — nearer than L to the car, and
    // (for a fan no wider than 180°) not wholly behind it. Cheaper than 8 exact ray tests each.
    // The survivors' coordinates relative to the car go into near (4 numbers each, in a row) so
    // the 8 rays read them from one place instead of through the index list.
    const fx = -sn;
    const fy = -cs;
    const L2 = L * L;
    const cullBehind = s.raySpreadRad <= Math.PI;
    const rel = world.nearSegs;
    let m = 0;
    for (let c = 0; c < found; c++) {
      const p = cand[c] * 4;
      const ax = segs[p] - x;
      const ay = segs[p + 1] - y;
      const vx = segs[p + 2] - segs[p];
      const vy = segs[p + 3] - segs[p + 1];
      if (cullBehind && ax * fx + ay * fy < 0 && (ax + vx) * fx + (ay + vy) * fy < 0) continue;
      const len2 = vx * vx + vy * vy;
      let t = len2 > 0 ? -(ax * vx + ay * vy) / len2 : 0;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      const ox = ax + t * vx;
      const oy = ay + t * vy;
      if (ox * ox + oy * oy > L2) continue;
      const w = m * 4;
      rel[w] = ax;
      rel[w + 1] = ay;
      rel[w + 2] = vx;
      rel[w + 3] = vy;
      cand[m++] = cand[c];
    }
    // Broad phase 3: traffic within reach of the rays.
    const tn = world.trafficCount;
    const tx = world.trafficX;
    const ty = world.trafficY;
    const tc = world.trafficCorners;
    const reach = L + world.trafficRadius;
    const reach2 = reach * reach;
    let near = 0;
    const nearList = world.nearTraffic;
    for (let k = 0; k < tn; k++) {
      const dx = tx[k] - x;
      const dy = ty[k] - y;
      if (dx * dx + dy * dy <= reach2) nearList[near++] = k;
    }
    // This car's own adversaries (adversary.js), listed after the shared traffic as tn + j.
    const per = world.advPer;
    const ax = world.advX;
    const ay = world.advY;
    const ac = world.advCorners;
    const a0 = i * per;
    for (let j = 0; j < per; j++) {
      const dx = ax[a0 + j] - x;
      const dy = ay[a0 + j] - y;
      if (dx * dx + dy * dy <= reach2) nearList[near++] = tn + j;
    }
    // Solid racers (a real race, city/race.js): the other cars still driving, listed as tn + per + j.
    const pBase = tn + per;
    if (world.peerSolid) {
      const st = world.peerStatus;
      for (let j = 0; j < world.peerCount; j++) {
        if (j === i || st[j] !== 0) continue; // 0: car.STATUS.RUNNING
        const dx = cars.x[j] - x;
        const dy = cars.y[j] - y;
        if (dx * dx + dy * dy <= reach2) nearList[near++] = pBase + j;
      }
    }
    if (s.split) return castSplit(s, world, cars, i, out, o, dist, kinds, m, near);
    const w = i * s.inputs;
    for (let r = 0; r < n; r++) {
      // Ray direction: heading + relative angle, by the angle-sum identities (no trig here).
      const ex = x - (sn * cosRel[r] + cs * sinRel[r]) * L;
      const ey = y - (cs * cosRel[r] - sn * sinRel[r]) * L;
      // Narrow phase: utils.segmentHit written out here, because a call that returns a double
      // boxes it on the heap when V8 does not inline it, and this is the hottest loop.
      const rx = ex - x;
      const ry = ey - y;
      let best = 1;
      let bestC = -1; // bestC: the candidate hit (−2: a traffic car)
      for (let c = 0, w = 0; c < m; c++, w += 4) {
        const qx = rel[w];
        const qy = rel[w + 1];
        const sx = rel[w + 2];
        const sy = rel[w + 3];
        const den = rx * sy - ry * sx;
        if (den === 0) continue;
        const t = (qx * sy - qy * sx) / den;
        const u = (qx * ry - qy * rx) / den;
        if (t >= 0 && t < best && u >= 0 && u <= 1) {
          best = t;
          bestC = c;
        }
      }
      for (let q = 0; q < near; q++) {
        const id = nearList[q];
        const cs8 = id < tn ? tc : id < pBase ? ac : cars.corners;
        const b = (id < tn ? id : id < pBase ? a0 + id - tn : id - pBase) * 8;
        for (let e = 0; e < 8; e += 2) {
          const f = (e + 2) & 7;
          const sx = cs8[b + f] - cs8[b + e];
          const sy = cs8[b + f + 1] - cs8[b + e + 1];
          const den = rx * sy - ry * sx;
          if (den === 0) continue;
          const qx = cs8[b + e] - x;
          const qy = cs8[b + e + 1] - y;
          const t = (qx * sy - qy * sx) / den;
          const u = (qx * ry - qy * rx) / den;
          if (t >= 0 && t < best && u >= 0 && u <= 1) {
            best = t;
            bestC = -2;
          }
        }
      }
      const d = best * L;
      out[w + r] = (d - s.mu) / s.sigma; // Eq. 5
      if (dist) dist[o + r] = d;
      if (kinds) kinds[o + r] = bestC === -1 ? 0 : bestC === -2 ? 3 : world.road.segKind[cand[bestC]] === 1 ? 2 : 1;
    }
    return n * (m + 4 * near); // exact ray–segment tests done (the profiler counts them)
  }

  /** The narrow phase of a split sensor (castRays did the broad phases: m segments in
   * world.nearSegs, `near` vehicles in world.nearTraffic): per ray the nearest border and the
   * nearest obstacle or vehicle, each normalised as Eq. 5; dist and kinds get the nearest of all. */
  function castSplit(s, world, cars, i, out, o, dist, kinds, m, near) {
    const x = cars.x[i];
    const y = cars.y[i];
    const sn = cars.sin[i];
    const cs = cars.cos[i];
    const L = s.rayLengthPx;
    const n = s.rayCount;
    const rel = world.nearSegs;
    const cand = world.candidates;
    const segKind = world.road.segKind;
    const tn = world.trafficCount;
    const a0 = i * world.advPer;
    const pBase = tn + world.advPer; // a real race's other cars are listed from here (castRays)
    const nearList = world.nearTraffic;
    const w = i * s.inputs;
    for (let r = 0; r < n; r++) {
      const rx = -(sn * s.cosRel[r] + cs * s.sinRel[r]) * L;
      const ry = -(cs * s.cosRel[r] - sn * s.sinRel[r]) * L;
      let wall = 1;
      let thing = 1;
      let thingKind = 0;
      for (let c = 0, w = 0; c < m; c++, w += 4) {
        const t = rayT(rx, ry, rel[w], rel[w + 1], rel[w + 2], rel[w + 3]);
        if (t < 0) continue;
        if (segKind[cand[c]] === 1) {
          if (t < thing) {
            thing = t;
            thingKind = 2;
          }
        } else if (t < wall) wall = t;
      }
      for (let q = 0; q < near; q++) {
        const id = nearList[q];
        const cs8 = id < tn ? world.trafficCorners : id < pBase ? world.advCorners : cars.corners;
        const b = (id < tn ? id : id < pBase ? a0 + id - tn : id - pBase) * 8;
        for (let e = 0; e < 8; e += 2) {
          const f = (e + 2) & 7;
          const qx = cs8[b + e] - x;
          const qy = cs8[b + e + 1] - y;
          const t = rayT(rx, ry, qx, qy, cs8[b + f] - cs8[b + e], cs8[b + f + 1] - cs8[b + e + 1]);
          if (t >= 0 && t < thing) {
            thing = t;
            thingKind = 3;
          }
        }
      }
      out[w + r] = (wall * L - s.mu) / s.sigma; // Eq. 5, borders
      out[w + n + r] = (thing * L - s.mu) / s.sigma; // Eq. 5, obstacles and vehicles
      const nearest = thing < wall ? thing : wall;
      if (dist) dist[o + r] = nearest * L;
      if (kinds) kinds[o + r] = thing < wall ? thingKind : wall < 1 ? 1 : 0;
    }
    return n * (m + 4 * near);
  }

  /** Where along ray (rx, ry) from the car the segment q + u·v (u in 0..1, relative to the car)
   * is crossed, as a share of the ray in [0, 1), or −1 when it is not. */
  function rayT(rx, ry, qx, qy, vx, vy) {
    const den = rx * vy - ry * vx;
    if (den === 0) return -1;
    const t = (qx * vy - qy * vx) / den;
    const u = (qx * ry - qy * rx) / den;
    return t >= 0 && t < 1 && u >= 0 && u <= 1 ? t : -1;
  }

  return { DEFAULTS, ROUTE_AHEAD_PX, createSensor, forInputs, sensorSettings, settingsOf, inputNames, castRays };
});
