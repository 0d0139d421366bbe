/* eval/metrics.js — what the paper measures (Section 3.F, Table 3), computed by watching episodes.
 * Owns: a recorder that observes an episode after every step (lane deviation, encounters with
 * obstacles and traffic, control changes) and the per-car metrics at the end. Evaluation only:
 * the training step never calls it. DOM-free; definitions are repeated in docs/results.md.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/metrics', [
  'simulation',
  'car',
], function (simulation, car) {
  'use strict';

  const DEFAULTS = Object.freeze({
    stepSeconds: 1 / 60, // one simulation step
    responseThreshold: 0.2, // a control (a or θ) that moves this far from its value at first sight is a response
    passMarginPx: 40, // an object is passed once the car's route progress is this far beyond it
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
    return {
      ep,
      o,
      objects,
      n,
      lateralSum: new Float64Array(n),
      lateralSteps: new Int32Array(n),
      stepsSeen: new Int32Array(n),
      seenAt: new Int32Array(n * objects).fill(-1), // step an object first came within sensor range
      a0: new Float64Array(n * objects),
      t0: new Float64Array(n * objects), // controls at first sight
      respondedAt: new Int32Array(n * objects).fill(-1),
      contact: new Uint8Array(n * objects),
      seenProgress: new Float64Array(n * objects), // the car's route progress when it first saw the object
    };
  }

  /** Position and half-length of object k as car i sees it (out: x, y, half-length). */
  function objectPos(rec, k, out, i) {
    const rd = rec.ep.road;
    const no = rd.obstacles.length;
    const t = rec.ep.traffic;
    const a = rec.ep.adversaries;
    if (k < no) {
      out[0] = rd.obstacles[k].x;
      out[1] = rd.obstacles[k].y;
      out[2] = rd.obstacles[k].h / 2;
      return;
    }
    if (k < no + t.count) {
      out[0] = t.x[k - no];
      out[1] = t.y[k - no];
      out[2] = t.lengthPx / 2;
      return;
    }
    const j = i * a.per + k - no - t.count;
    out[0] = a.x[j];
    out[1] = a.y[j];
    out[2] = a.lengthPx / 2;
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
    const rd = ep.road;
    const cars = ep.cars;
    const reach = ep.sensor.rayLengthPx;
    const pos = new Float64Array(3);
    for (let i = 0; i < rec.n; i++) {
      if (ep.steps[i] === rec.stepsSeen[i]) continue; // did not drive this step
      rec.stepsSeen[i] = ep.steps[i];
      const x = cars.x[i];
      const y = cars.y[i];
      // lateral distance to the nearest lane centre, from the chord between the car's gates
      const G = rd.gateCount;
      const k = ep.checkpoints[i] % G;
      const nx = (k + 1) % G;
      const ax = rd.gateX[k];
      const ay = rd.gateY[k];
      const vx = rd.gateX[nx] - ax;
      const vy = rd.gateY[nx] - ay;
      const len = Math.hypot(vx, vy) || 1;
      const lateral = ((x - ax) * -vy + (y - ay) * vx) / len; // + = right of the centre line, as lane offsets
      const w = Math.hypot(rd.gates[k * 4 + 2] - rd.gates[k * 4], rd.gates[k * 4 + 3] - rd.gates[k * 4 + 1]);
      let best = Infinity;
      for (let lane = 0; lane < rd.lanes; lane++) best = Math.min(best, Math.abs(lateral - rd.laneOffset(lane, w)));
      rec.lateralSum[i] += best / (w / 2);
      rec.lateralSteps[i]++;
      const hitObject = ep.status[i] === S.CRASHED;
      let nearest = -1;
      let nearestD = Infinity;
      for (let q = 0; q < rec.objects; q++) {
        objectPos(rec, q, pos, i);
        const d = Math.hypot(pos[0] - x, pos[1] - y);
        const slot = i * rec.objects + q;
        if (d <= reach + pos[2] && rec.seenAt[slot] < 0) {
          rec.seenAt[slot] = ep.steps[i];
          rec.seenProgress[slot] = ep.progress[i];
          rec.a0[slot] = ep.outputs[i * 2];
          rec.t0[slot] = ep.outputs[i * 2 + 1];
        } else if (rec.seenAt[slot] >= 0 && rec.respondedAt[slot] < 0) {
          if (
            Math.abs(ep.outputs[i * 2] - rec.a0[slot]) > rec.o.responseThreshold ||
            Math.abs(ep.outputs[i * 2 + 1] - rec.t0[slot]) > rec.o.responseThreshold
          )
            rec.respondedAt[slot] = ep.steps[i];
        }
        if (hitObject && d < nearestD) {
          nearestD = d;
          nearest = q;
        }
      }
      if (nearest >= 0) rec.contact[i * rec.objects + nearest] = 1; // the crash was into the nearest object
    }
  }

  /** The metrics of car i at the end of the episode (Section 3.F, Table 3). */
  function carMetrics(rec, i) {
    const ep = rec.ep;
    const rd = ep.road;
    const o = rec.o;
    const status = car.statusName(ep.status[i]);
    let encounters = 0;
    let avoided = 0;
    let responses = 0;
    let responseSum = 0;
    let advEncounters = 0;
    let advAvoided = 0;
    for (let q = 0; q < rec.objects; q++) {
      const slot = i * rec.objects + q;
      if (rec.seenAt[slot] < 0) continue;
      const rp = objectRoutePos(rec, q);
      // an object without a route position (city traffic, or an obstacle off the route) counts as
      // passed once the car drove a ray's reach and the margin beyond where it first saw it
      const passed =
        rp !== null
          ? ep.progress[i] > rp + o.passMarginPx
          : ep.progress[i] > rec.seenProgress[slot] + ep.sensor.rayLengthPx + o.passMarginPx;
      const adv = isAdversary(rec, q);
      if (rec.contact[slot]) {
        if (adv) advEncounters++;
        else encounters++;
      } else if (passed) {
        if (adv) {
          advEncounters++;
          advAvoided++;
        } else {
          encounters++;
          avoided++;
        }
      }
      if (rec.respondedAt[slot] >= 0) {
        responses++;
        responseSum += (rec.respondedAt[slot] - rec.seenAt[slot]) * o.stepSeconds;
      }
    }
    return {
      status,
      successRate: (100 * ep.checkpoints[i]) / rd.totalCheckpoints, // Eq. 16
      navigationScore: ep.steps[i] > 0 ? 1 - ep.violations[i] / ep.steps[i] : 1, // Eq. 17, as a fraction
      // Eq. 18: optimal / actual
      efficiency: ep.odometer[i] > 0 ? 100 * Math.min(1, ep.progress[i] / ep.odometer[i]) : 0,
      completionTimeS: ep.status[i] === S.FINISHED ? ep.steps[i] * o.stepSeconds : null,
      // % of half road width
      pathDeviation: rec.lateralSteps[i] > 0 ? (100 * rec.lateralSum[i]) / rec.lateralSteps[i] : 0,
      encounters,
      avoided, // collision avoidance = avoided / encounters (obstacles and passive traffic)
      advEncounters,
      advAvoided, // the same against adversarial vehicles (adversary.js), kept apart
      obstacleResponseS: responses > 0 ? responseSum / responses : null,
      steps: ep.steps[i],
      checkpoints: ep.checkpoints[i],
      totalCheckpoints: rd.totalCheckpoints,
      violations: ep.violations[i],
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
      completionTimeS: mean((m) => m.completionTimeS),
      pathDeviation: mean((m) => m.pathDeviation),
      collisionAvoidance: enc > 0 ? (100 * av) / enc : null,
      encounters: enc,
      avoided: av,
      adversaryAvoidance: aenc > 0 ? (100 * aav) / aenc : null,
      adversaryEncounters: aenc,
      adversaryAvoided: aav,
      obstacleResponseS: mean((m) => m.obstacleResponseS),
      checkpoints: list.reduce((s, m) => s + m.checkpoints, 0),
      totalCheckpoints: list.reduce((s, m) => s + m.totalCheckpoints, 0),
      outcomes,
    };
  }

  return { DEFAULTS, createRecorder, observe, carMetrics, runAndMeasure, summarize };
});
