/* eval/metrics.js — what the paper measures (Section 3.F, Table 3), computed by watching episodes.
 * Owns: a recorder that observes an episode after every step (lane deviation, encounters with
 * obstacles and traffic, control changes) and the per-car metrics at the end. Evaluation only:
 * the training step never calls it. DOM-free; definitions are repeated in docs/results.md.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/metrics', [
  'simulation',
  'car',
  'roadpath',
  'road',
  'grid',
  'city/navigate',
], function (simulation, car, roadpath, road, grid, navigate) {
  'use strict';

  const DEFAULTS = Object.freeze({
    stepSeconds: 1 / 60, // one simulation step
    responseThreshold: 0.2, // throttle eased this far below its value at sight: a response (braking)
    awayPx: 5, // px: the lateral gap to the object grown this much since sight: a response (turning away)
    sightSlackPx: 30, // px: a ray's hit within this of an object's distance (± its half-length) is that object
    passMarginPx: 40, // an object is passed once the car's route progress is this far beyond it
    // true: look at every object on every step (the way the tests check the cells by); false: at
    // the obstacles in the cells around the car, every vehicle and those met before (observeObjects)
    everyObject: false,
  });

  const S = simulation.STATUS;

  /** Route position (px from the start, first lap) of a point given by arc length on the road. */
  function routePos(rd, along) {
    const s = along - rd.startAlong;
    return rd.path.closed ? ((s % rd.path.length) + rd.path.length) % rd.path.length : s;
  }

  /** A recorder for episode ep. Objects: the track's obstacles, then its traffic cars. */
  function createRecorder(ep, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const rd = ep.road;
    const n = ep.count;
    // obstacles, shared traffic, then each car's own adversaries
    const objects = rd.obstacles.length + ep.traffic.count + ep.adversaries.per;
    const longest = rd.obstacles.reduce((h, ob) => Math.max(h, ob.h / 2), 0); // objectPos's half-length
    const cellPx = ep.sensor.rayLengthPx + longest + 1;
    return {
      ep,
      cellPx,
      // the obstacles by cell of cellPx, at least the farthest one is met from (a ray's reach plus its
      // half-length): those in the car's cell and the eight around it are all it can meet
      cells: grid.bucketPoints(rd.obstacles, cellPx),
      met: Array.from({ length: n }, () => []), // per car, the objects it has met, in the order met
      frame: null, // frameOf's: the route frame of car frameCar in this observeObjects call
      frameCar: -1,
      o,
      objects,
      n,
      lateralSum: new Float64Array(n),
      lateralSteps: new Int32Array(n),
      stepsSeen: new Int32Array(n),
      seenAt: new Int32Array(n * objects).fill(-1), // step a ray first saw the object in the car's way
      a0: new Float64Array(n * objects), // throttle at sight
      t0: new Float64Array(n * objects), // lateral separation from the object at sight, px
      respondedAt: new Int32Array(n * objects).fill(-1),
      contact: new Uint8Array(n * objects),
      seenProgress: new Float64Array(n * objects), // the car's route progress when it first saw the object
      objLat: new Float64Array(n * objects), // the object's lateral position at sight (+ = right)
      pos: new Float64Array(4), // scratch: an object's x, y, half-length, half-width
      tmp: new Float64Array(5), // scratch: a point of the route
      tmp2: new Float64Array(5),
    };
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

  const isAdversary = (rec, k) => k >= rec.ep.road.obstacles.length + rec.ep.traffic.count;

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

  /** Call after every stepEpisode: updates each car that drove this step. */
  function observe(rec) {
    const ep = rec.ep;
    for (let i = 0; i < rec.n; i++) {
      if (ep.steps[i] === rec.stepsSeen[i]) continue; // did not drive this step
      rec.stepsSeen[i] = ep.steps[i];
      const busy = observeObjects(rec, i);
      if (!busy) deviation(rec, i); // a lane change around a blocking object is no deviation
    }
  }

  /** Path deviation this step: distance to the nearest lane centre, from the chord between the
   * car's gates, as a fraction of half the road width. On open streets, where the way is the car's
   * to choose, from the centre line of the street it is on (city/onstreets.js). */
  function deviation(rec, i) {
    const ep = rec.ep;
    const rd = ep.road;
    if (rd.nav !== null) return streetDeviation(rec, i);
    const G = rd.gateCount;
    const k = ep.checkpoints[i] % G;
    const nx = (k + 1) % G;
    const ax = rd.gateX[k];
    const ay = rd.gateY[k];
    const vx = rd.gateX[nx] - ax;
    const vy = rd.gateY[nx] - ay;
    const len = Math.hypot(vx, vy) || 1;
    const lateral = ((ep.cars.x[i] - ax) * -vy + (ep.cars.y[i] - ay) * vx) / len; // + = right of the centre
    const w = Math.hypot(rd.gates[k * 4 + 2] - rd.gates[k * 4], rd.gates[k * 4 + 3] - rd.gates[k * 4 + 1]);
    let best = Infinity;
    for (let lane = 0; lane < rd.lanes; lane++) best = Math.min(best, Math.abs(lateral - rd.laneOffset(lane, w)));
    rec.lateralSum[i] += best / (w / 2);
    rec.lateralSteps[i]++;
  }

  /** deviation on open streets: the lanes of the street car i is on, spaced as a route's. */
  function streetDeviation(rec, i) {
    const ep = rec.ep;
    const nav = ep.road.nav;
    const e = ep.navCur[i];
    const lateral = navigate.lateralOf(nav, e, ep.navAlong[i], ep.cars.x[i], ep.cars.y[i]);
    const w = 2 * nav.edgeHalf[e];
    const lanes = nav.edgeLanes[e];
    let best = Infinity;
    for (let lane = 0; lane < lanes; lane++) best = Math.min(best, Math.abs(lateral - road.laneCentre(lane, w, lanes)));
    rec.lateralSum[i] += best / (w / 2);
    rec.lateralSteps[i]++;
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
   * is then answered by the first step the car brakes or moves away from it. A crash is charged to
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
      if (ep.status[i] === S.CRASHED && d < nearestD) {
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
    rec.a0[slot] = ep.outputs[i * 2];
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
      const brakes = rec.a0[slot] - ep.outputs[i * 2] > rec.o.responseThreshold;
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

  /** The metrics of car i at the end of the episode (Section 3.F, Table 3; docs/results.md). */
  function carMetrics(rec, i) {
    const ep = rec.ep;
    const rd = ep.road;
    const o = rec.o;
    const status = car.statusName(ep.status[i]);
    const e = { encounters: 0, avoided: 0, responses: 0, responseSum: 0, unanswered: 0, adv: 0, advAvoided: 0 };
    for (let q = 0; q < rec.objects; q++) {
      const slot = i * rec.objects + q;
      if (rec.seenAt[slot] < 0 || !resolved(rec, i, q, slot)) continue; // never met, or never reached
      const adv = isAdversary(rec, q);
      if (adv) e.adv++;
      else e.encounters++;
      if (!rec.contact[slot]) {
        if (adv) e.advAvoided++;
        else e.avoided++;
      }
      if (adv) continue;
      if (rec.respondedAt[slot] >= 0) {
        e.responses++;
        e.responseSum += (rec.respondedAt[slot] - rec.seenAt[slot]) * o.stepSeconds;
      } else e.unanswered++;
    }
    const share = Math.min(1, Math.max(0, ep.progress[i]) / rd.routeLengthPx); // of the route driven
    const clean = ep.steps[i] > 0 ? 1 - ep.violations[i] / ep.steps[i] : 0;
    const finished = ep.status[i] === S.FINISHED;
    const optimalSteps = rd.routeLengthPx / ep.spec.maxSpeedPx;
    const open = rd.nav !== null; // open streets: the way is the car's choice
    const ppm = (rd.source.osm && rd.source.osm.pxPerMetre) || 16; // cityroutes.DEFAULTS.pxPerMetre
    return {
      status,
      successRate: (100 * ep.checkpoints[i]) / rd.totalCheckpoints, // Eq. 16
      // Eq. 17 with teeth: the clean share of the steps driven, times the share of the route driven
      // (what a parked car or an early crash did not drive counts against it)
      navigationScore: share * clean,
      // Eq. 18 with teeth: the quickest possible time over the time taken, for a finished route
      efficiency: finished ? 100 * Math.min(1, optimalSteps / ep.steps[i]) : 0,
      // Eq. 18 as the paper writes it, actual / optimal distance, for a finished route
      distanceRatio: finished && ep.progress[i] > 0 ? ep.odometer[i] / ep.progress[i] : null,
      completionTimeS: finished ? ep.steps[i] * o.stepSeconds : null,
      // % of half the road width, steps around a blocking object left out
      pathDeviation: rec.lateralSteps[i] > 0 ? (100 * rec.lateralSum[i]) / rec.lateralSteps[i] : 0,
      encounters: e.encounters,
      avoided: e.avoided, // collision avoidance = avoided / encounters (obstacles and passive traffic)
      unanswered: e.unanswered, // encounters without a response
      advEncounters: e.adv,
      advAvoided: e.advAvoided, // the same against adversarial vehicles (adversary.js), kept apart
      obstacleResponseS: e.responses > 0 ? e.responseSum / e.responses : null,
      steps: ep.steps[i],
      checkpoints: ep.checkpoints[i],
      totalCheckpoints: rd.totalCheckpoints,
      violations: ep.violations[i],
      // open streets (rd.nav): wrong turns, metres driven, and on a reached destination the metres
      // driven beyond the shortest way from the start (lane keeping and cut corners included)
      wrongTurns: open ? ep.wrongTurns[i] : null,
      drivenM: open ? ep.odometer[i] / ppm : null,
      detourM: open && finished ? (ep.odometer[i] - rd.routeLengthPx) / ppm : null,
    };
  }

  /** Runs a prepared (reset) episode to the end under a recorder; returns every car's metrics. */
  function runAndMeasure(ep, options) {
    const rec = createRecorder(ep, options);
    while (ep.running > 0 && ep.time < ep.maxSteps) {
      simulation.stepEpisode(ep);
      observe(rec);
    }
    return Array.from({ length: ep.count }, (_, i) => carMetrics(rec, i));
  }

  /** Summary over episodes (one car's metrics each): Table 3's rows and the outcome shares. */
  function summarize(list) {
    const mean = (f) => {
      const v = list.map(f).filter((x) => x !== null);
      return v.length ? v.reduce((s, x) => s + x, 0) / v.length : null;
    };
    const enc = list.reduce((s, m) => s + m.encounters, 0);
    const av = list.reduce((s, m) => s + m.avoided, 0);
    const aenc = list.reduce((s, m) => s + (m.advEncounters || 0), 0);
    const aav = list.reduce((s, m) => s + (m.advAvoided || 0), 0);
    const outcomes = {};
    for (const k of ['finished', 'crashed', 'offroad', 'timeout'])
      outcomes[k] = list.filter((m) => m.status === k).length / list.length;
    return {
      episodes: list.length,
      successRate: mean((m) => m.successRate),
      finishRate: 100 * outcomes.finished,
      navigationScore: mean((m) => m.navigationScore),
      efficiency: mean((m) => m.efficiency),
      distanceRatio: mean((m) => (m.distanceRatio === undefined ? null : m.distanceRatio)),
      completionTimeS: mean((m) => m.completionTimeS),
      pathDeviation: mean((m) => m.pathDeviation),
      collisionAvoidance: enc > 0 ? (100 * av) / enc : null,
      encounters: enc,
      avoided: av,
      unanswered: list.reduce((s, m) => s + (m.unanswered || 0), 0),
      adversaryAvoidance: aenc > 0 ? (100 * aav) / aenc : null,
      adversaryEncounters: aenc,
      adversaryAvoided: aav,
      obstacleResponseS: mean((m) => m.obstacleResponseS),
      checkpoints: list.reduce((s, m) => s + m.checkpoints, 0),
      totalCheckpoints: list.reduce((s, m) => s + m.totalCheckpoints, 0),
      outcomes,
      ...streets(list, mean),
    };
  }

  /** Open streets: wrong turns per km driven and the mean detour of a reached destination (null
   * when no episode was on open streets). */
  function streets(list, mean) {
    const open = list.filter((m) => m.wrongTurns !== null && m.wrongTurns !== undefined);
    const km = open.reduce((s, m) => s + m.drivenM, 0) / 1000;
    return {
      wrongTurns: open.length ? open.reduce((s, m) => s + m.wrongTurns, 0) : null,
      wrongTurnsPerKm: open.length && km > 0 ? open.reduce((s, m) => s + m.wrongTurns, 0) / km : null,
      detourM: open.length ? mean((m) => (m.detourM === undefined ? null : m.detourM)) : null,
    };
  }

  return { DEFAULTS, createRecorder, observe, carMetrics, runAndMeasure, summarize };
});
