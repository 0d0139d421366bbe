/* eval/encounters.js — the encounters eval/metrics.js counts: which object (obstacle, traffic car,
 * adversary) a car met, that is, a ray reported it in the car's way ahead, and whether the car then
 * answered it (slowed down or moved away), passed it or hit it. Owns: finding those events each step on a
 * recorder (eval/metrics.js createRecorder) and when an encounter is over. Evaluation only;
 * DOM-free.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/encounters', [
  'simulation',
  'roadpath',
  'grid',
  'adversary',
], function (simulation, roadpath, grid, adversary) {
  'use strict';

  const S = simulation.STATUS;

  /** Route position (px from the start, first lap) of a point given by arc length on the road. */
  function routePos(rd, along) {
    const s = along - rd.startAlong;
    return rd.path.closed ? ((s % rd.path.length) + rd.path.length) % rd.path.length : s;
  }

  /** Position and size of object k as car i sees it (out: x, y, half-length, half-width). */
  function objectPos(rec, k, out, i) {
    const rd = rec.ep.road;
    const no = rd.obstacles.length;
    const t = rec.ep.traffic;
    const a = rec.ep.adversaries;
    if (k < no) {
      const ob = rd.obstacles[k];
      out[0] = ob.x;
      out[1] = ob.y;
      out[2] = ob.h / 2;
      out[3] = Math.hypot(ob.w, ob.h) / 2; // half its diagonal: it blocks at any angle
      return;
    }
    if (k < no + t.count) {
      out[0] = t.x[k - no];
      out[1] = t.y[k - no];
      out[2] = t.lengthPx / 2;
      out[3] = t.widthPx / 2;
      return;
    }
    const j = i * a.per + k - no - t.count;
    out[0] = a.x[j];
    out[1] = a.y[j];
    out[2] = a.lengthPx / 2;
    out[3] = a.widthPx / 2;
  }

  /** Is object q (a vehicle) not there for car i, having started its path again next to it (traffic.js
   * updateGhosts)? Then it is neither met nor charged with a crash. */
  const isGhost = (rec, i, q) => {
    const no = rec.ep.road.obstacles.length;
    if (q < no) return false;
    const w = rec.ep.world;
    const tn = rec.ep.traffic.count;
    return q - no < tn ? w.ghost[i * tn + q - no] === 1 : w.advGhost[i * w.advPer + q - no - tn] === 1;
  };

  /** Is object k one of the car's adversaries (not traffic that yields: adversary.js isHostile)? */
  const isAdversary = (rec, k) => {
    const first = rec.ep.road.obstacles.length + rec.ep.traffic.count;
    return k >= first && adversary.isHostile(rec.ep.adversaries, k - first);
  };

  function objectRoutePos(rec, k) {
    const rd = rec.ep.road;
    const no = rd.obstacles.length;
    if (k < no) {
      const along = rd.obstacles[k].along; // given on the route, or (city tracks) projected onto it
      return along !== undefined ? routePos(rd, along) : null;
    }
    const t = rec.ep.traffic;
    if (k - no >= t.count) return null; // an adversary: it moves with the car, so "passed" is by distance driven
    if (t.specs[k - no].path) return null; // on a route of its own (city traffic): no position on this route
    return routePos(rd, t.along[k - no]);
  }

  /** The car's frame on the route this step: rec.frame = [x, y, tx, ty] of the centre line. */
  function routeFrame(rec, i) {
    const rd = rec.ep.road;
    const along = rd.startAlong + rec.ep.progress[i];
    roadpath.pointAt(rd.path, rd.path.closed ? along % rd.path.length : along, rec.tmp, 0);
    return rec.tmp;
  }

  /** Encounters of car i this step: an object is *met* on the first step a ray of the car hits it
   * while it blocks the car's own line (the car would hit it by holding its lateral position), and
   * is then answered by the first step the car has slowed down or moved away from it. A crash is charged to
   * the nearest object. Returns whether an encounter is open (met, not yet passed or hit).
   * The objects met before are followed; of the others only those that can be met this step are
   * looked at: the obstacles in the cells around the car (rec.cells), and every vehicle. */
  function observeObjects(rec, i) {
    rec.frameCar = -1; // frameOf works the frame out again, once, for this car's step
    if (rec.o.everyObject || rec.ep.status[i] === S.CRASHED) return observeAll(rec, i);
    const met = rec.met[i];
    const m = met.length; // those met this step are not followed until the next, as observeAll does
    let open = false;
    for (let k = 0; k < m; k++) if (follow(rec, i, met[k])) open = true;
    grid.pointsNear(rec.cells, rec.ep.cars.x[i], rec.ep.cars.y[i], (q) => {
      if (rec.seenAt[i * rec.objects + q] < 0) meet(rec, i, q);
    });
    for (let q = rec.ep.road.obstacles.length; q < rec.objects; q++) {
      if (rec.seenAt[i * rec.objects + q] < 0) meet(rec, i, q);
    }
    return open;
  }

  /** observeObjects looking at every object; on the step car i crashed, the nearest is charged with it. */
  function observeAll(rec, i) {
    const ep = rec.ep;
    const pos = rec.pos;
    let open = false;
    let nearest = -1;
    let nearestD = Infinity;
    for (let q = 0; q < rec.objects; q++) {
      objectPos(rec, q, pos, i);
      const d = Math.hypot(pos[0] - ep.cars.x[i], pos[1] - ep.cars.y[i]);
      if (ep.status[i] === S.CRASHED && d < nearestD && !isGhost(rec, i, q)) {
        nearestD = d;
        nearest = q;
      }
      if (rec.seenAt[i * rec.objects + q] < 0) meet(rec, i, q);
      else if (follow(rec, i, q)) open = true;
    }
    if (nearest >= 0) rec.contact[i * rec.objects + nearest] = 1; // the crash was into the nearest object
    return open;
  }

  /** Object q, not met yet by car i: met now if a ray reports it in the car's way ahead. */
  function meet(rec, i, q) {
    const ep = rec.ep;
    const x = ep.cars.x[i];
    const y = ep.cars.y[i];
    const pos = rec.pos;
    if (isGhost(rec, i, q)) return;
    objectPos(rec, q, pos, i);
    const d = Math.hypot(pos[0] - x, pos[1] - y);
    if (d > ep.sensor.rayLengthPx + pos[2] || !rayHits(rec, i, q, d, pos[2])) return;
    const frame = frameOf(rec, i);
    const carHalf = ep.spec.widthPx / 2;
    const ahead = (pos[0] - x) * frame[2] + (pos[1] - y) * frame[3];
    const objLat = (pos[0] - frame[0]) * -frame[3] + (pos[1] - frame[1]) * frame[2];
    const carLat = (x - frame[0]) * -frame[3] + (y - frame[1]) * frame[2];
    if (ahead <= 0 || !inTheWay(rec, q, frame, carLat - carHalf, carLat + carHalf, objLat, pos[3])) return;
    const slot = i * rec.objects + q;
    rec.seenAt[slot] = ep.steps[i];
    rec.seenProgress[slot] = ep.progress[i];
    rec.v0[slot] = ep.cars.speed[i];
    rec.t0[slot] = Math.abs(objLat - carLat); // lateral separation at sight
    rec.objLat[slot] = objLat;
    rec.met[i].push(q);
  }

  /** Object q, met before by car i: is the encounter still open? Its answer is taken when it comes. */
  function follow(rec, i, q) {
    const slot = i * rec.objects + q;
    if (resolved(rec, i, q, slot)) return false;
    if (rec.respondedAt[slot] < 0) {
      const ep = rec.ep;
      const frame = frameOf(rec, i);
      const carLat = (ep.cars.x[i] - frame[0]) * -frame[3] + (ep.cars.y[i] - frame[1]) * frame[2];
      const away = Math.abs(rec.objLat[slot] - carLat) - rec.t0[slot] > rec.o.awayPx;
      const brakes = rec.v0[slot] - ep.cars.speed[i] > rec.o.brakeShare * ep.spec.maxSpeedPx;
      if (away || brakes) rec.respondedAt[slot] = ep.steps[i];
    }
    return true;
  }

  /** routeFrame of car i, worked out once in an observeObjects call. */
  function frameOf(rec, i) {
    if (rec.frameCar !== i) {
      rec.frame = routeFrame(rec, i);
      rec.frameCar = i;
    }
    return rec.frame;
  }

  /** Does object q reach across the car's lateral band [lo, hi] (+ = right of the centre line)?
   * A car by its half-width around objLat; an obstacle by its corners, measured across the route
   * where the obstacle stands (its own place on the route, when it has one: bends do not fool it). */
  function inTheWay(rec, q, frame, lo, hi, objLat, halfWidth) {
    const rd = rec.ep.road;
    const obstacles = rd.obstacles;
    if (q >= obstacles.length) return objLat + halfWidth > lo && objLat - halfWidth < hi;
    const poly = obstacles[q].poly;
    if (obstacles[q].along !== undefined) {
      const along = obstacles[q].along;
      roadpath.pointAt(rd.path, rd.path.closed ? along % rd.path.length : along, rec.tmp2, 0);
      frame = rec.tmp2;
    }
    let min = Infinity;
    let max = -Infinity;
    for (let c = 0; c < poly.length; c += 2) {
      const lat = (poly[c] - frame[0]) * -frame[3] + (poly[c + 1] - frame[1]) * frame[2];
      if (lat < min) min = lat;
      if (lat > max) max = lat;
    }
    return max > lo && min < hi;
  }

  /** Does a ray of car i report object q (its kind, at about its distance d)? */
  function rayHits(rec, i, q, d, half) {
    const ep = rec.ep;
    const nr = ep.sensor.rayCount;
    const kind = q < ep.road.obstacles.length ? 2 : 3;
    for (let r = 0; r < nr; r++) {
      const k = ep.rayKinds[i * nr + r];
      if (k === kind || (kind === 3 && k > 3)) {
        if (Math.abs(ep.dists[i * nr + r] - d) <= half + rec.o.sightSlackPx) return true;
      }
    }
    return false;
  }

  /** Has car i passed object q, or hit it? */
  function resolved(rec, i, q, slot) {
    const ep = rec.ep;
    if (rec.contact[slot]) return true;
    const rp = objectRoutePos(rec, q);
    return rp !== null
      ? ep.progress[i] > rp + rec.o.passMarginPx
      : ep.progress[i] > rec.seenProgress[slot] + ep.sensor.rayLengthPx + rec.o.passMarginPx;
  }

  return { observeObjects, resolved, isAdversary };
});
