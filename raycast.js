/* raycast.js — casting a sensor's rays (sensor.js) for one car of an episode: the broad phases (the
 * car's near list of segments or the grid's cells under its fan, traffic and adversaries within
 * reach) and the narrow phase that finds each ray's nearest hit, for the paper's sensor and for the
 * split one. The hottest code of the step: it allocates nothing and takes indices, not doubles.
 * Must not import anything but grid; never touches the browser.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('raycast', ['grid'], function (grid) {
  'use strict';

  /** Casts the fan of car i (pose from the cars arrays: x, y and the heading's sin / cos).
   * Writes normalised readings (Eq. 5) into out[o ..], and the raw hit distances into
   * dist[o ..] when dist is given, and what each ray hit into kinds[o ..] when kinds is given
   * (0 nothing, 1 a border or barrier, 2 an obstacle, 3 a vehicle: traffic, an adversary, or in a
   * real race another racer). world supplies the road (segs + grid), traffic corners and scratch
   * (candidate list, box). Takes indices, not doubles:
   * a double passed to a call that is not inlined is boxed on the heap, and this loop must not
   * allocate. Returns the number of exact ray–segment tests it did. o is car i's first ray (i ×
   * rayCount); its readings go to out[i × inputs ..] (the same place for the paper's sensor; a split
   * sensor writes rayCount border readings, then rayCount obstacle-and-vehicle readings). It is
   * long on purpose: with its narrow phase moved out into a function of its own, the step measured
   * 0.97–0.98 of this one (bench --only ab, 2026-12-18).
   * keep (the step's sense phase, sense.js senseCar, passes true; out, dist and kinds are then the episode's own):
   * a car that stands where it last cast its rays this way (the same x, y and heading, to the bit), with no vehicle
   * within their reach then or now, keeps what that cast wrote, and this returns 0 without casting. The road does
   * not move, so casting again would write the same, bit for bit (tests/sensecache.test.js). */
  function castRays(s, world, cars, i, out, o, dist, kinds, keep) {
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
    // First the vehicles within reach of the rays (they decide whether a car that has not moved keeps its last cast:
    // keep): traffic, but for the ghosts of this car (a vehicle that started its path again next to it:
    // traffic.js updateGhosts).
    const tn = world.trafficCount;
    const tx = world.trafficX;
    const ty = world.trafficY;
    const reach = L + world.trafficRadius;
    const reach2 = reach * reach;
    let near = 0;
    const nearList = world.nearTraffic;
    const ghost = world.ghost;
    const g0 = i * tn;
    for (let k = 0; k < tn; k++) {
      const dx = tx[k] - x;
      const dy = ty[k] - y;
      if (dx * dx + dy * dy <= reach2 && ghost[g0 + k] === 0) nearList[near++] = k;
    }
    // This car's own adversaries (adversary.js), listed after the shared traffic as tn + j.
    const per = world.advPer;
    const ax = world.advX;
    const ay = world.advY;
    const advGhost = world.advGhost;
    const a0 = i * per;
    for (let j = 0; j < per; j++) {
      const dx = ax[a0 + j] - x;
      const dy = ay[a0 + j] - y;
      if (dx * dx + dy * dy <= reach2 && advGhost[a0 + j] === 0) nearList[near++] = tn + j;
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
    if (keep === true) {
      if (cars.speed[i] !== 0) world.castClear[i] = 0; // a car on the move keeps nothing
      else if (keptCast(world, cars, i, near)) return 0;
    }
    // Broad phase 1: the segments within a ray's reach — the car's list of the segments near it
    // (kept while it moves a few px, grid.nearSegments), or for a car with more segments near it
    // than a list holds, those in the grid's cells under the fan's bounding box.
    const nc = world.rayNear;
    // (a list of what is not behind the car for a fan that sees nothing behind it: grid.nearSegmentsAhead)
    let found = -1;
    if (nc.radiusPx >= L) {
      found = nc.ahead && s.raySpreadRad <= Math.PI
        ? grid.nearSegmentsAhead(nc, world.road.grid, cars.x, cars.y, cars.sin, cars.cos, i)
        : grid.nearSegments(nc, world.road.grid, cars.x, cars.y, i);
    }
    let list = nc.items;
    let base = i * nc.cap;
    if (found < 0) {
      found = fanCandidates(s, world, cars, i);
      list = cand;
      base = 0;
    }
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
      const seg = list[base + c];
      const p = seg * 4;
      const ax = segs[p] - x;
      const ay = segs[p + 1] - y;
      const vx = segs[p + 2] - segs[p];
      const vy = segs[p + 3] - segs[p + 1];
      if (cullBehind && ax * fx + ay * fy < 0 && (ax + vx) * fx + (ay + vy) * fy < 0) continue;
      // within reach when an end is (no division), else when its nearest point is
      if (ax * ax + ay * ay > L2) {
        const bx = ax + vx;
        const by = ay + vy;
        if (bx * bx + by * by > L2) {
          const len2 = vx * vx + vy * vy;
          let t = len2 > 0 ? -(ax * vx + ay * vy) / len2 : 0;
          t = t < 0 ? 0 : t > 1 ? 1 : t;
          const ox = ax + t * vx;
          const oy = ay + t * vy;
          if (ox * ox + oy * oy > L2) continue;
        }
      }
      const w = m * 4;
      rel[w] = ax;
      rel[w + 1] = ay;
      rel[w + 2] = vx;
      rel[w + 3] = vy;
      cand[m++] = seg;
    }
    // The vehicles' edges join the segments in near, relative to the car, marked −1 in cand.
    const e = m + 4 * near;
    for (let q = 0; q < near; q++) vehicleEdges(world, cars, i, nearList[q], rel, cand, m + 4 * q);
    if (s.split) return castSplit(s, world, cars, i, out, o, dist, kinds, e);
    const dir = world.rayDir;
    const best = world.rayBest;
    const bestC = world.rayBestC;
    for (let r = 0; r < n; r++) {
      // Ray direction: heading + relative angle, by the angle-sum identities (no trig here)
      // (through the end point, as the readings have always been computed, to the last bit)
      dir[2 * r] = x - (sn * cosRel[r] + cs * sinRel[r]) * L - x;
      dir[2 * r + 1] = y - (cs * cosRel[r] - sn * sinRel[r]) * L - y;
      best[r] = 1;
      bestC[r] = -1; // the nearest hit's entry in near (−1: nothing within reach)
    }
    // Narrow phase: utils.segmentHit written out here, because a call that returns a double boxes
    // it on the heap when V8 does not inline it, and this is the hottest loop. Entry by entry, the
    // rays in turn: neighbouring rays mostly agree on which side of an entry they pass, so the
    // branches below are well predicted, and q × v, the same for every ray, is worked out once.
    const left = s.leftRays;
    const right = s.rightFrom;
    const ls = s.leftSplit;
    const rs = s.rightSplit;
    // the lines that split each side's rays in two, as directions (a ray's formula); a side with fewer than 2 rays
    // is not split: its line is (0, 0), so no entry is ever found wholly to one side of it
    const lcx = -(sn * s.leftCos + cs * s.leftSin);
    const lcy = -(cs * s.leftCos - sn * s.leftSin);
    const rcx = -(sn * s.rightCos + cs * s.rightSin);
    const rcy = -(cs * s.rightCos - sn * s.rightSin);
    let tests = 0;
    for (let c = 0, w = 0; c < e; c++, w += 4) {
      const qx = rel[w];
      const qy = rel[w + 1];
      const sx = rel[w + 2];
      const sy = rel[w + 3];
      const tn = qx * sy - qy * sx;
      // An entry wholly to one side of the heading line (its ends more than SIDE_PX off it) cannot meet a ray that
      // points to the other side (a ray is a half-line from the car), so only the rays r0 .. r1 − 1 on its side are
      // tested; the same again against the line between that side's two halves. Their tests would find nothing, so
      // every result is the same (tests/raysides.test.js: every ray against every entry, bit for bit).
      const h0 = cs * qx - sn * qy; // > 0: right of the heading
      const h1 = cs * (qx + sx) - sn * (qy + sy);
      let r0 = 0;
      let r1 = n;
      if (h0 < -SIDE_PX && h1 < -SIDE_PX) {
        r1 = right;
        // and wholly to one side of the line between the left rays' two halves
        const k0 = lcx * qy - lcy * qx; // < 0: on the side of rays 0 .. leftSplit − 1
        const k1 = lcx * (qy + sy) - lcy * (qx + sx);
        if (k0 < -SIDE_PX && k1 < -SIDE_PX) r1 = ls;
        else if (k0 > SIDE_PX && k1 > SIDE_PX) r0 = ls;
      } else if (h0 > SIDE_PX && h1 > SIDE_PX) {
        r0 = left;
        const k0 = rcx * qy - rcy * qx;
        const k1 = rcx * (qy + sy) - rcy * (qx + sx);
        if (k0 < -SIDE_PX && k1 < -SIDE_PX) r1 = rs;
        else if (k0 > SIDE_PX && k1 > SIDE_PX) r0 = rs;
      }
      tests += r1 - r0;
      for (let r = r0; r < r1; r++) {
        const rx = dir[2 * r];
        const ry = dir[2 * r + 1];
        const den = rx * sy - ry * sx;
        const un = qx * ry - qy * rx;
        // Out without a division when t < 0, u < 0, u > 1 or t past the ray's nearest hit so far: the signs are
        // exact; u = un / den > 1 exactly when |un| > |den| (UNDER_ONE); t past b is judged past a margin wider
        // than the rounding of den × b. What is left gets t, the one division, and is a hit.
        const b = best[r];
        if (den > 0) {
          if (tn < 0 || un < 0 || un > den || tn > den * b * PAST_ONE) continue;
        } else if (den < 0) {
          if (tn > 0 || un > 0 || un < den || tn < den * b * PAST_ONE) continue;
        } else continue;
        const t = tn / den;
        const bc = bestC[r];
        if (t < b || (t === b && bc >= 0 && cand[c] < cand[bc])) {
          best[r] = t; // a tie between segments goes to the lowest index, whatever the broad phase's order
          bestC[r] = c;
        }
      }
    }
    const w = i * s.inputs;
    const segKind = world.road.segKind;
    for (let r = 0; r < n; r++) {
      const d = best[r] * L;
      const bc = bestC[r];
      out[w + r] = (d - s.mu) / s.sigma; // Eq. 5
      if (dist) dist[o + r] = d;
      if (kinds) kinds[o + r] = bc === -1 ? 0 : cand[bc] < 0 ? 3 : segKind[cand[bc]] === 1 ? 2 : 1;
    }
    return tests; // exact ray–segment tests done (the profiler counts them)
  }

  /** castRays' keep, for a car at a standstill: does car i stand where it last cast its rays with keep, with no
   * vehicle near (near) then or now? If not, remember where it casts now, and whether a vehicle is near. */
  function keptCast(world, cars, i, near) {
    const at = world.castAt;
    const b = i * 4;
    const here = cars.x[i] === at[b] && cars.y[i] === at[b + 1];
    const still = here && cars.sin[i] === at[b + 2] && cars.cos[i] === at[b + 3];
    if (still && near === 0 && world.castClear[i] === 1) return true;
    at[b] = cars.x[i];
    at[b + 1] = cars.y[i];
    at[b + 2] = cars.sin[i];
    at[b + 3] = cars.cos[i];
    world.castClear[i] = near === 0 ? 1 : 0;
    return false;
  }

  // px: an entry's ends this far to one side of the heading line are on that side, past any rounding
  const SIDE_PX = 1e-6;

  /** The 4 edges of vehicle id (castRays' numbering: traffic, then car i's adversaries, then a real
   * race's other cars) relative to car i, into rel from entry k, each marked −1 in cand. The same
   * arithmetic as a ray test on the corners: q = corner − car, v = next corner − corner. */
  function vehicleEdges(world, cars, i, id, rel, cand, k) {
    const tn = world.trafficCount;
    const pBase = tn + world.advPer;
    const c8 = id < tn ? world.trafficCorners : id < pBase ? world.advCorners : cars.corners;
    const b = (id < tn ? id : id < pBase ? i * world.advPer + id - tn : id - pBase) * 8;
    const x = cars.x[i];
    const y = cars.y[i];
    for (let e = 0; e < 8; e += 2) {
      const f = (e + 2) & 7;
      const w = (k + (e >> 1)) * 4;
      rel[w] = c8[b + e] - x;
      rel[w + 1] = c8[b + e + 1] - y;
      rel[w + 2] = c8[b + f] - c8[b + e];
      rel[w + 3] = c8[b + f + 1] - c8[b + e + 1];
      cand[k + (e >> 1)] = -1;
    }
  }

  // t = tn / den > b for certain when |tn| > |den × b| × PAST_ONE: the product's rounding cannot hide it.
  const PAST_ONE = 1 + Math.pow(2, -50);
  // UNDER_ONE, why |un| ≤ |den| is u ≤ 1 (utils.edgesCross too): for doubles 0 < d < n, n / d rounds to more
  // than 1 (n is at least d + ulp(d), so n / d is past 1 + 2^-53, the half-way point to the next double above
  // 1), and n ≤ d gives at most 1. So |un| ≤ |den| is u ≤ 1, exactly, with no division, and tn, un of the
  // signs above give t, u ≥ 0 (but a quotient below 2^-1075, which rounds to 0 and would count: not from
  // coordinates in px).

  /** The segments in the grid's cells under car i's fan's bounding box, into world.candidates
   * (a car with more segments within reach than its near list holds). Returns how many. */
  function fanCandidates(s, world, cars, i) {
    const x = cars.x[i];
    const y = cars.y[i];
    const sn = cars.sin[i];
    const cs = cars.cos[i];
    const L = s.rayLengthPx;
    let x0 = x;
    let x1 = x;
    let y0 = y;
    let y1 = y;
    for (let r = 0; r < s.rayCount; r++) {
      const ex = x - (sn * s.cosRel[r] + cs * s.sinRel[r]) * L;
      const ey = y - (cs * s.cosRel[r] - sn * s.sinRel[r]) * L;
      if (ex < x0) x0 = ex;
      if (ex > x1) x1 = ex;
      if (ey < y0) y0 = ey;
      if (ey > y1) y1 = ey;
    }
    const box = world.box;
    box[0] = x0;
    box[1] = y0;
    box[2] = x1;
    box[3] = y1;
    return grid.collectSegments(world.road.grid, box, world.candidates);
  }

  /** The narrow phase of a split sensor (castRays did the broad phases: e entries in
   * world.nearSegs, segments and then vehicles' edges, marked −1 in world.candidates): per ray the
   * nearest border and the nearest obstacle or vehicle, each normalised as Eq. 5; dist and kinds
   * get the nearest of all. */
  function castSplit(s, world, cars, i, out, o, dist, kinds, e) {
    const sn = cars.sin[i];
    const cs = cars.cos[i];
    const L = s.rayLengthPx;
    const n = s.rayCount;
    const rel = world.nearSegs;
    const cand = world.candidates;
    const segKind = world.road.segKind;
    const w = i * s.inputs;
    for (let r = 0; r < n; r++) {
      const rx = -(sn * s.cosRel[r] + cs * s.sinRel[r]) * L;
      const ry = -(cs * s.cosRel[r] - sn * s.sinRel[r]) * L;
      let wall = 1;
      let border = 1; // the nearest border proper (not a barrier): what hides the things behind it
      let thing = 1;
      let thingKind = 0;
      for (let c = 0, w = 0; c < e; c++, w += 4) {
        const t = rayT(rx, ry, rel[w], rel[w + 1], rel[w + 2], rel[w + 3]);
        if (t < 0) continue;
        const seg = cand[c];
        if (seg < 0 || segKind[seg] === 1) {
          if (t < thing) {
            thing = t;
            thingKind = seg < 0 ? 3 : 2;
          }
        } else {
          if (t < wall) wall = t;
          if (segKind[seg] === 0 && t < border) border = t;
        }
      }
      if (s.occlude && thing > border) {
        thing = 1; // behind a wall: not seen (a barrier hides nothing: it closes a street, it is no wall)
        thingKind = 0;
      }
      out[w + r] = (wall * L - s.mu) / s.sigma; // Eq. 5, borders
      out[w + n + r] = (thing * L - s.mu) / s.sigma; // Eq. 5, obstacles and vehicles
      const nearest = thing < wall ? thing : wall;
      if (dist) dist[o + r] = nearest * L;
      if (kinds) kinds[o + r] = thing < wall ? thingKind : wall < 1 ? 1 : 0;
    }
    return n * e;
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

  return { castRays };
});
