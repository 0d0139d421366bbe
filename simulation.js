/* simulation.js — one episode: a population of cars on one road, stepped with a fixed timestep.
 * Owns: the step sense → think → act → move → collide → score, per-car episode bookkeeping
 * (checkpoints, route progress, violations, outcome) and the step budget. Knows nothing of
 * frames or drawing: a page calls stepEpisode once per frame (or many times to fast-forward),
 * Node calls runEpisode. Must not touch the browser.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('simulation', [
  'utils',
  'roadpath',
  'sensor',
  'car',
  'network',
  'traffic',
  'adversary',
  'city/navigate',
  'city/onstreets',
], function (utils, roadpath, sensor, car, network, traffic, adversary, navigate, onstreets) {
  'use strict';

  const DEFAULTS = Object.freeze({
    stallSteps: 300, // steps (5 s) without a new checkpoint before a car is timed out
    budgetFactor: 2.5, // step budget = budgetFactor × route length / top speed + budgetExtraSteps
    budgetExtraSteps: 300, // steps added to every budget (5 s)
    dropoutP: 0, // hidden-unit dropout while driving (training sets 0.2, Section 3.B)
    respawn: false, // a car whose episode ends starts again at once (benchmarks use it)
    // px: a step is a near miss when a ray finds an obstacle or traffic car this close to the body (Fig. 8)
    nearMissPx: 12,
  });

  /** Episode outcomes: terminated (finished, crashed, off-road) vs truncated (timed out). */
  const STATUS = car.STATUS;
  const NOT_RUNNING = 255; // in ep.hits: the car was not driving this step

  function stepBudget(rd, spec, opts) {
    return rd.maxSteps || Math.ceil((opts.budgetFactor * rd.routeLengthPx) / spec.maxSpeedPx + opts.budgetExtraSteps);
  }

  /** A reusable episode for `count` cars on road rd. options: net, sensor, car (spec), dropoutP,
   * stallSteps, maxSteps, respawn, solidCars (a real race: the cars collide with and see each other;
   * otherwise each drives alone, as the paper's population does). All buffers are allocated here,
   * none in the step. */
  function createEpisode(rd, options) {
    const opts = Object.assign({}, DEFAULTS, options || {});
    const count = opts.count;
    const net = opts.net || network.createNetwork('8-10-2');
    const sens = opts.sensor || sensor.createSensor();
    if (sens.inputs !== net.nIn) {
      const rays = sens.split ? `${sens.rayCount} split rays` : `${sens.rayCount} rays`;
      const plus = sens.route ? ' + the route' : '';
      const what = sens.split || sens.route ? `${rays}${plus} (${sens.inputs} readings)` : rays;
      throw new Error(`the sensor has ${what} but the network takes ${net.nIn} inputs`);
    }
    const spec = opts.car || car.carSpec();
    const tr = traffic.createTraffic(rd, spec);
    const adv = adversary.createAdversaries(rd, spec, count);
    const ep = {
      road: rd,
      count,
      net,
      sensor: sens,
      spec,
      traffic: tr,
      adversaries: adv,
      dropoutP: opts.dropoutP,
      stallSteps: opts.stallSteps,
      respawn: opts.respawn,
      maxSteps: opts.maxSteps || stepBudget(rd, spec, opts),
      cars: car.createCars(count),
      status: new Uint8Array(count),
      checkpoints: new Int32Array(count),
      steps: new Int32Array(count),
      violations: new Int32Array(count),
      sinceCheckpoint: new Int32Array(count),
      progress: new Float64Array(count), // high-water mark of route progress, px
      disciplined: new Float64Array(count), // D: route progress gained on steps without a violation, px
      odometer: new Float64Array(count), // px actually driven
      readings: new Float64Array(count * sens.inputs),
      dists: new Float64Array(count * sens.rayCount),
      rayKinds: new Uint8Array(count * sens.rayCount), // what each ray hit (sensor.castRays)
      routeHint: new Int32Array(count * sensor.ROUTE_AHEAD_PX.length), // path segment of each look-ahead
      routePoint: new Float64Array(5), // scratch: a look-ahead point (roadpath.pointAtInPlace)
      nearMisses: new Int32Array(count), // steps with a near miss (DEFAULTS.nearMissPx)
      ...onstreets.fields(count), // open streets (rd.nav): each car's street, plan and wrong turns
      nearMissPx: opts.nearMissPx,
      rayExtent: rayExtents(sens, spec),
      hazards: rd.obstacles.length + tr.count + adv.per > 0 || !!opts.solidCars,
      outputs: new Float64Array(count * 2),
      hidden: new Float64Array(net.nHidden),
      rng: new Uint32Array(count),
      hits: new Uint8Array(count), // hits: each car's collision this step (car.HIT)
      endHit: new Uint8Array(count), // what ended each car's episode (car.HIT; NONE: it did not crash)
      genomes: null,
      genomeStride: net.size,
      overrideIndex: -1,
      override: new Float64Array(2), // a car driven by KEYS instead of its brain
      move: new Float64Array(4), // scratch: the segment a car drove this step
      time: 0,
      running: 0,
      world: null,
    };
    ep.world = createWorld(rd, tr, adv, ep.status, opts);
    return ep;
  }

  /** What the sensor and the collision test read besides the car: the road, the traffic and the
   * adversaries, the other cars of a real race, and their scratch buffers. */
  function createWorld(rd, tr, adv, status, opts) {
    return {
      road: rd,
      candidates: new Int32Array(rd.segs.length / 4 + 1),
      nearSegs: new Float64Array(rd.segs.length + 4),
      box: new Float64Array(4),
      nearTraffic: new Int32Array(tr.count + adv.per + (opts.solidCars ? status.length : 0) + 1),
      trafficCount: tr.count,
      trafficX: tr.x,
      trafficY: tr.y,
      trafficCorners: tr.corners,
      trafficRadius: tr.radius,
      advPer: adv.per,
      advX: adv.x,
      advY: adv.y,
      advCorners: adv.corners, // car i meets adversaries i·advPer …
      // a real race (city/race.js): the cars are solid to each other and seen by each other's rays
      peerSolid: opts.solidCars ? 1 : 0,
      peerCount: status.length,
      peerStatus: status, // the episode's status array
    };
  }

  /** Distance from the car's centre to its body's edge along each ray (a ray's reading minus
   * this is the clearance it sees). */
  function rayExtents(sens, spec) {
    const out = new Float64Array(sens.rayCount);
    const hw = spec.widthPx / 2;
    const hl = spec.lengthPx / 2;
    for (let r = 0; r < sens.rayCount; r++) {
      const c = Math.abs(sens.cosRel[r]);
      const sn = Math.abs(sens.sinRel[r]);
      out[r] = Math.min(c > 1e-12 ? hl / c : Infinity, sn > 1e-12 ? hw / sn : Infinity);
    }
    return out;
  }

  function resetCar(ep, i) {
    const s = ep.road.start;
    car.placeCar(ep.cars, i, s.x, s.y, s.angleRad, ep.spec);
    ep.status[i] = STATUS.RUNNING;
    ep.checkpoints[i] = 0;
    ep.steps[i] = 0;
    ep.violations[i] = 0;
    ep.sinceCheckpoint[i] = 0;
    ep.progress[i] = 0;
    for (let k = 0; k < sensor.ROUTE_AHEAD_PX.length; k++) ep.routeHint[i * sensor.ROUTE_AHEAD_PX.length + k] = 0;
    ep.disciplined[i] = 0;
    ep.odometer[i] = 0;
    ep.nearMisses[i] = 0;
    ep.endHit[i] = car.HIT.NONE;
    onstreets.resetCar(ep, i);
  }

  /** Puts car i, at rest, at (x, y) heading angleRad before the episode's first step (a race's
   * grid): on open streets the street it is on is its settled one. */
  function placeAt(ep, i, x, y, angleRad) {
    car.placeCar(ep.cars, i, x, y, angleRad, ep.spec);
    if (ep.road.nav !== null) onstreets.settleAtStart(ep, i);
  }

  /** Starts the episode over with genomes (a Float64Array of count × net.size) and one seed per
   * car for its dropout stream (seeds: array-like of count integers). */
  function resetEpisode(ep, genomes, seeds) {
    if (genomes.length < ep.count * ep.net.size)
      throw new Error(`expected ${ep.count} genomes of ${ep.net.size} numbers, got ${genomes.length} numbers`);
    ep.genomes = genomes;
    for (let i = 0; i < ep.count; i++) {
      resetCar(ep, i);
      ep.rng[i] = seeds ? seeds[i] >>> 0 : i;
    }
    traffic.resetTraffic(ep.traffic, ep.road);
    adversary.resetAdversaries(ep.adversaries);
    ep.time = 0;
    ep.running = ep.count;
  }

  function endCar(ep, i, status) {
    ep.status[i] = status;
    if (ep.respawn) resetCar(ep, i);
    else ep.running--;
  }

  /** Score bookkeeping after car i moved (from cars.px/py to cars.x/y): V, near misses, then
   * checkpoints, progress, D and the stall clock — from the gates, or on open streets from the
   * drive still to go. */
  function scoreCar(ep, i) {
    const cars = ep.cars;
    ep.steps[i]++;
    ep.odometer[i] += Math.abs(cars.speed[i]);
    const violating = cars.borderDist[i] < ep.spec.violationMarginPx;
    if (violating) ep.violations[i]++;
    if (ep.hazards) {
      // near miss: a ray sees an obstacle or traffic car within nearMissPx of the body
      const nr = ep.sensor.rayCount;
      const o = i * nr;
      const kinds = ep.rayKinds;
      const dists = ep.dists;
      const ext = ep.rayExtent;
      for (let r = 0; r < nr; r++)
        if (kinds[o + r] >= 2 && dists[o + r] - ext[r] < ep.nearMissPx) {
          ep.nearMisses[i]++;
          break;
        }
    }
    if (ep.road.nav === null) scoreGates(ep, i, violating);
    else {
      const end = onstreets.scoreCar(ep, i, violating);
      if (end !== STATUS.RUNNING) endCar(ep, i, end);
    }
  }

  /** Gate crossing (a city car may cut past one), progress on the chord to the next gate. */
  function scoreGates(ep, i, violating) {
    const rd = ep.road;
    const cars = ep.cars;
    const x = cars.x[i];
    const y = cars.y[i];
    const mv = ep.move;
    mv[0] = cars.px[i];
    mv[1] = cars.py[i];
    mv[2] = x;
    mv[3] = y;
    const G = rd.gateCount;
    const k = ep.checkpoints[i];
    const next = (k + 1) % G;
    const g = rd.gates;
    const q = next * 4;
    let passed = utils.edgesCross(mv, 0, 2, g, q, q + 2) ? 1 : 0;
    if (!passed && rd.gateSkip && k + 2 <= rd.totalCheckpoints) {
      // a city car that cut past a gate
      const q2 = ((k + 2) % G) * 4;
      if (utils.edgesCross(mv, 0, 2, g, q2, q2 + 2)) passed = 2;
    }
    if (passed) {
      ep.checkpoints[i] = k + passed;
      ep.sinceCheckpoint[i] = 0;
      if (k + passed >= rd.totalCheckpoints) {
        const gain = rd.routeLengthPx - ep.progress[i];
        if (!violating && gain > 0) ep.disciplined[i] += gain;
        ep.progress[i] = rd.routeLengthPx;
        endCar(ep, i, STATUS.FINISHED);
        return;
      }
    } else if (++ep.sinceCheckpoint[i] >= ep.stallSteps) {
      endCar(ep, i, STATUS.TIMEOUT);
      return;
    }
    // Route progress: checkpoints passed plus the projection on the chord to the next gate.
    const kk = ep.checkpoints[i];
    const last = kk % G;
    const nx = (kk + 1) % G;
    const ax = rd.gateX[last];
    const ay = rd.gateY[last];
    const vx = rd.gateX[nx] - ax;
    const vy = rd.gateY[nx] - ay;
    let t = ((x - ax) * vx + (y - ay) * vy) / (vx * vx + vy * vy);
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    // gateAt: uneven gates (city routes, one lap)
    const s = rd.gateAt === null ? (kk + t) * rd.gateLen[last] : rd.gateAt[kk] + t * rd.gateLen[kk];
    if (s > ep.progress[i]) {
      if (!violating) ep.disciplined[i] += s - ep.progress[i];
      ep.progress[i] = s;
    }
  }

  /** Beyond the paper (sensor.route): car i's route readings, after its rays — per look-ahead
   * distance D of sensor.ROUTE_AHEAD_PX, the bearing of the route's centre line D px beyond the
   * car's route progress, relative to its heading, over π: 0 straight ahead, +0.5 a right angle
   * to the side of ray 0 (the left), ±1 behind. On a city route the centre line is the planned
   * (Dijkstra) route, so the readings say which way it turns at the coming junction; on open
   * streets it is the plan from where the car is (city/navigate.js), re-planned after a wrong turn. */
  function routeReadings(ep, i) {
    const rd = ep.road;
    const cars = ep.cars;
    const p = ep.routePoint;
    const ahead = sensor.ROUTE_AHEAD_PX;
    const x = cars.x[i];
    const y = cars.y[i];
    const fx = -cars.sin[i]; // the heading (0 = up, as car.js)
    const fy = -cars.cos[i];
    const o = i * ep.sensor.inputs + ep.sensor.routeBase;
    for (let k = 0; k < ahead.length; k++) {
      const h = i * ahead.length + k;
      if (rd.nav !== null) navigate.pointAhead(rd.nav, ep.navCur[i], ep.navAlong[i], ep.navFwd[i] === 1, ahead[k], p);
      else {
        p[0] = rd.startAlong + ep.progress[i] + ahead[k];
        ep.routeHint[h] = roadpath.pointAtInPlace(rd.path, p, ep.routeHint[h]);
      }
      const dx = p[0] - x;
      const dy = p[1] - y;
      ep.readings[o + k] = Math.atan2(dx * fy - dy * fx, dx * fx + dy * fy) / Math.PI;
    }
  }

  /** One fixed timestep for every running car. Returns how many are still running.
   * The phases run one after another over all cars — sense every car, then think, move,
   * collide, score — which gives the same result as car by car (the cars do not interact, and
   * no car's status changes before the last phase) and runs faster: each loop stays small and
   * monomorphic (bench.js, profile section). Solid cars (a real race) do interact: every car senses
   * the others where the last step left them, and collides with them where this step moved them,
   * so the order of the cars still changes nothing. */
  function stepEpisode(ep) {
    const rd = ep.road;
    const cars = ep.cars;
    const sens = ep.sensor;
    const net = ep.net;
    const spec = ep.spec;
    const world = ep.world;
    const n = ep.count;
    const nr = sens.rayCount;
    const nIn = sens.inputs;
    const readings = ep.readings;
    const dists = ep.dists;
    const outputs = ep.outputs;
    const genomes = ep.genomes;
    const status = ep.status;
    const hits = ep.hits;
    traffic.stepTraffic(ep.traffic, rd);
    if (ep.adversaries.per) adversary.stepAdversaries(ep.adversaries, cars, status);
    for (let i = 0; i < n; i++)
      // sense
      if (status[i] === STATUS.RUNNING) {
        sensor.castRays(sens, world, cars, i, readings, i * nr, dists, ep.rayKinds);
        if (sens.route) routeReadings(ep, i);
      }
    for (let i = 0; i < n; i++) {
      if (status[i] !== STATUS.RUNNING) continue;
      if (i === ep.overrideIndex) {
        outputs[i * 2] = ep.override[0];
        outputs[i * 2 + 1] = ep.override[1];
      } else
        network.forward(
          net,
          genomes,
          i * ep.genomeStride,
          readings,
          i * nIn,
          outputs,
          i * 2,
          ep.hidden,
          ep.dropoutP,
          ep.rng,
          i,
        ); // think
    }
    // act + move
    for (let i = 0; i < n; i++) if (status[i] === STATUS.RUNNING) car.moveCar(cars, i, outputs, i * 2, spec);
    for (let i = 0; i < n; i++)
      hits[i] = status[i] === STATUS.RUNNING ? car.collideCar(cars, i, world, spec) : NOT_RUNNING; // collide
    for (let i = 0; i < n; i++) {
      // score
      const hit = hits[i];
      if (hit === NOT_RUNNING) continue;
      if (hit !== car.HIT.NONE) {
        ep.steps[i]++;
        ep.endHit[i] = hit;
        endCar(ep, i, hit === car.HIT.BORDER ? STATUS.OFFROAD : STATUS.CRASHED);
      } else scoreCar(ep, i);
    }
    ep.time++;
    if (ep.time >= ep.maxSteps) {
      for (let i = 0; i < n; i++)
        if (status[i] === STATUS.RUNNING) {
          status[i] = STATUS.TIMEOUT;
          ep.running--;
        }
    }
    return ep.running;
  }

  /** Steps until every car has finished, crashed or timed out (or maxSteps). */
  function runEpisode(ep) {
    while (ep.running > 0 && ep.time < ep.maxSteps) stepEpisode(ep);
    return ep;
  }

  /** Index of the car to follow: the running car with the most route progress; when none is
   * running, the car that got furthest (finished cars first). */
  function leader(ep) {
    let best = 0;
    let bestScore = -Infinity;
    for (let i = 0; i < ep.count; i++) {
      const st = ep.status[i];
      const sc = ep.progress[i] + (st === STATUS.RUNNING ? 2e9 : st === STATUS.FINISHED ? 1e9 : 0);
      if (sc > bestScore) {
        bestScore = sc;
        best = i;
      }
    }
    return best;
  }

  return {
    DEFAULTS,
    STATUS,
    stepBudget,
    createEpisode,
    resetEpisode,
    stepEpisode,
    runEpisode,
    leader,
    placeAt,
    scoreCar,
    endCar,
  }; // scoreCar, endCar: for bench/profile.js
});
