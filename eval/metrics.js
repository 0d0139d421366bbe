/* eval/metrics.js — what the paper measures (Section 3.F, Table 3), computed by watching episodes.
 * Owns: a recorder that observes an episode after every step (lane deviation; the encounters with
 * obstacles and traffic are eval/encounters.js) and the per-car metrics at the end. Evaluation only:
 * the training step never calls it. DOM-free; definitions are repeated in docs/results.md.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/metrics', [
  'simulation',
  'car',
  'road',
  'grid',
  'city/streets',
  'eval/encounters',
], function (simulation, car, road, grid, streets, encounters) {
  'use strict';

  const DEFAULTS = Object.freeze({
    stepSeconds: 1 / 60, // one simulation step
    // speed fallen this far below its speed at sight, as a share of top speed: a response (braking). The
    // speed, not the throttle: under the paper's throttle any a >= 0.25 holds top speed, so easing from 1
    // to 0.3 changes nothing, and under --cruise the output is a target speed (docs/results.md)
    brakeShare: 0.05,
    awayPx: 5, // px: the lateral gap to the object grown this much since sight: a response (turning away)
    sightSlackPx: 30, // px: a ray's hit within this of an object's distance (± its half-length) is that object
    passMarginPx: 40, // an object is passed once the car's route progress is this far beyond it
    // true: look at every object on every step (the way the tests check the cells by); false: at
    // the obstacles in the cells around the car, every vehicle and those met before (eval/encounters.js)
    everyObject: false,
  });

  const S = simulation.STATUS;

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
      v0: new Float64Array(n * objects), // speed at sight, px/step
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

  /** Call after every stepEpisode: updates each car that drove this step. */
  function observe(rec) {
    const ep = rec.ep;
    for (let i = 0; i < rec.n; i++) {
      if (ep.steps[i] === rec.stepsSeen[i]) continue; // did not drive this step
      rec.stepsSeen[i] = ep.steps[i];
      const busy = encounters.observeObjects(rec, i);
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
    const lateral = streets.lateralOf(nav, e, ep.navAlong[i], ep.cars.x[i], ep.cars.y[i]);
    const w = 2 * nav.edgeHalf[e];
    const lanes = nav.edgeLanes[e];
    let best = Infinity;
    for (let lane = 0; lane < lanes; lane++) best = Math.min(best, Math.abs(lateral - road.laneCentre(lane, w, lanes)));
    rec.lateralSum[i] += best / (w / 2);
    rec.lateralSteps[i]++;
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
      if (rec.seenAt[slot] < 0 || !encounters.resolved(rec, i, q, slot)) continue; // never met, or never reached
      const adv = encounters.isAdversary(rec, q);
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
      ...openStreets(list, mean),
    };
  }

  /** Open streets: wrong turns per km driven and the mean detour of a reached destination (null
   * when no episode was on open streets). */
  function openStreets(list, mean) {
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
