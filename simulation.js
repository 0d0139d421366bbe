/* simulation.js — one episode: a population of cars on one road, stepped with a fixed timestep. Owns: the step
 * sense → think → act → move → collide → score, and per-car episode bookkeeping (checkpoints, route progress,
 * violations, outcome); the episode's buffers and the step budget are episode.js's (createEpisode, re-exported
 * here, is where callers get one), what a car reads where it stands is sense.js's, the brakes of a car that brakes
 * by itself brakes.js's. Knows nothing of frames or drawing: a page calls stepEpisode once per frame (or many times
 * to fast-forward), Node calls runEpisode. Must not touch the browser.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('simulation', [
  'utils',
  'roadpath',
  'sensor',
  'car',
  'network',
  'traffic',
  'adversary',
  'city/onstreets',
  'episode',
  'sense',
  'brakes',
], function (utils, roadpath, sensor, car, network, traffic, adversary, onstreets, episode, sense, brakes) {
  'use strict';

  const sensorOf = sense.sensorOf;

  /** Episode outcomes: terminated (finished, crashed, off-road) vs truncated (timed out). */
  const STATUS = car.STATUS;
  const NOT_RUNNING = 255; // in ep.hits: the car was not driving this step

  function resetCar(ep, i) {
    const s = ep.road.start;
    car.placeCar(ep.cars, i, s.x, s.y, s.angleRad, ep.spec);
    ep.status[i] = STATUS.RUNNING;
    ep.checkpoints[i] = 0;
    ep.steps[i] = 0;
    ep.violations[i] = 0;
    ep.sinceCheckpoint[i] = 0;
    ep.stallFrom[i] = 0;
    ep.progress[i] = 0;
    for (let k = 0; k < sensor.ROUTE_AHEAD_PX.length; k++) ep.routeHint[i * sensor.ROUTE_AHEAD_PX.length + k] = 0;
    ep.laneHint[i] = 0;
    ep.disciplined[i] = 0;
    ep.odometer[i] = 0;
    ep.nearMisses[i] = 0;
    ep.tailgating[i] = 0;
    ep.endHit[i] = car.HIT.NONE;
    ep.lastInputs.fill(NaN, i * ep.sensor.inputs, (i + 1) * ep.sensor.inputs); // think passes its network afresh
    const mk = ep.spec.memoryPoints;
    if (ep.memoryAt.length > 0) ep.memoryAt.fill(-Infinity, i * mk, (i + 1) * mk); // sensor brakeMemory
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
    traffic.clearGhosts(ep.world);
    ep.world.castClear.fill(0); // every car casts its rays afresh (raycast.js castRays' keep)
    ep.time = 0;
    ep.running = ep.count;
  }

  function endCar(ep, i, status) {
    ep.status[i] = status;
    if (ep.respawn) {
      resetCar(ep, i);
      traffic.clearGhosts(ep.world, i);
    } else ep.running--;
  }

  /** After car i moved, on a road with obstacles or vehicles: a near miss is a step in which a ray
   * meets an obstacle or vehicle within nearMissPx of the body (Fig. 8). Beyond the paper, a step
   * is a tailgating one when a ray meets a vehicle in the car's path (its hit no farther to the
   * side than the body's half-width) nearer to the body than headwaySteps at the car's speed: the
   * gap a car keeps behind a slower one, in time. One pass over the rays for both. */
  function countHazards(ep, i) {
    const nr = ep.sensor.rayCount;
    const o = i * nr;
    const kinds = ep.rayKinds;
    const dists = ep.dists;
    const ext = ep.carSensors === null ? ep.rayExtent : ep.carExtents[i];
    const sinRel = sensorOf(ep, i).sinRel;
    const gap = ep.cars.speed[i] * ep.headwaySteps;
    const half = ep.spec.widthPx / 2;
    let near = 0;
    let tail = 0;
    for (let r = 0; r < nr; r++) {
      const k = kinds[o + r];
      if (k < 2) continue; // nothing, or a border
      const d = dists[o + r] - ext[r];
      if (d < ep.nearMissPx) near = 1;
      if (k === 3 && gap > 0 && d < gap && Math.abs(dists[o + r] * sinRel[r]) < half) tail = 1;
    }
    ep.nearMisses[i] += near;
    ep.tailgating[i] += tail;
  }

  /** Score bookkeeping after car i moved (from cars.px/py to cars.x/y): V, near misses, then
   * checkpoints, progress, D and the stall clock — from the gates, or on open streets from the
   * drive still to go. */
  function scoreCar(ep, i) {
    const cars = ep.cars;
    ep.steps[i]++;
    ep.odometer[i] += Math.abs(cars.speed[i]);
    const violating = cars.borderDist[i] < ep.spec.violationMarginPx || (ep.laneRule && wrongHalf(ep, i));
    if (violating) ep.violations[i]++;
    if (ep.hazards) countHazards(ep, i);
    if (ep.road.nav === null) scoreGates(ep, i, violating);
    else {
      const end = onstreets.scoreCar(ep, i, violating);
      if (end !== STATUS.RUNNING) endCar(ep, i, end);
    }
  }

  /** Beyond the paper (episode.js laneRule): is car i's body over the centre line of a two-way street, into the
   * oncoming half, at its route progress and outside the route's junction zones? */
  function wrongHalf(ep, i) {
    const rd = ep.road;
    const p = ep.routePoint;
    const s = rd.startAlong + ep.progress[i];
    p[0] = s;
    const seg = roadpath.pointAtInPlace(rd.path, p, ep.laneHint[i]);
    ep.laneHint[i] = seg;
    if (rd.routeLanePx[seg] === 0) return false; // a one-way street: its lane is the whole street
    const zones = rd.city.zones;
    for (let z = 0; z < zones.length; z++) if (s >= zones[z][0] && s <= zones[z][1]) return false;
    const lat = (ep.cars.x[i] - p[0]) * -p[3] + (ep.cars.y[i] - p[1]) * p[2]; // right of the centre line, px
    return lat < ep.spec.widthPx / 2;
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
    const at = k % G; // a step's one integer division, unless the car passes a gate: each costs as much as a gate test
    const next = at + 1 === G ? 0 : at + 1;
    const g = rd.gates;
    const q = next * 4;
    let passed = utils.edgesCross(mv, 0, 2, g, q, q + 2) ? 1 : 0;
    if (!passed && rd.gateSkip && k + 2 <= rd.totalCheckpoints) {
      // a city car that cut past a gate
      const q2 = (next + 1 === G ? 0 : next + 1) * 4;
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
    const last = passed ? kk % G : at;
    const nx = passed ? (kk + 1) % G : next;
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
    // The stall clock restarts at a checkpoint. A city route has no gate in a junction zone, so two checkpoints
    // can lie up to 6 spacings apart there: the clock also restarts once the car has gained a gate spacing of
    // progress, so that a car following a slow one through a junction is not timed out as stalled.
    if (passed) ep.stallFrom[i] = ep.progress[i];
    else if (rd.gateAt !== null && ep.progress[i] - ep.stallFrom[i] >= rd.gateSpacing) {
      ep.sinceCheckpoint[i] = 0;
      ep.stallFrom[i] = ep.progress[i];
    }
  }

  /** Think: every running car's network (Eq. 2–4) turns its readings into controls, but a car
   * driven by keys (overrideIndex). With sensor.cruise (beyond the paper) the network's a is a
   * target speed, turned into the acceleration that reaches it (car.holdSpeed). Eq. 4's tanh runs in a
   * second loop over all the cars (network.forwardSums says why): the same controls, to the bit. */
  function think(ep) {
    const n = ep.count;
    const net = ep.net;
    const nIn = ep.sensor.inputs;
    const readings = ep.readings;
    const outputs = ep.outputs;
    const genomes = ep.genomes;
    const status = ep.status;
    const keys = ep.overrideIndex;
    const drop = ep.dropout;
    drop[0] = ep.dropoutP; // passed in an array, not as a number: that boxed it (network.passSums)
    // Without dropout a network is a function of its inputs. A car at a standstill remembers the inputs and controls
    // of its pass, and while it reads the same, to the bit, it gets those controls again without the pass (the same
    // numbers: tests/thinkcache.test.js). Cars on the move are not compared: their readings change.
    const recall = ep.dropoutP === 0 && ep.recallThoughts;
    const speed = ep.cars.speed;
    const lastIn = ep.lastInputs;
    const again = ep.thoughtAgain;
    for (let i = 0; i < n; i++) {
      if (status[i] !== STATUS.RUNNING || i === keys) continue;
      const b = i * nIn;
      again[i] = THOUGHT.NEW;
      if (recall && speed[i] === 0) {
        let k = 0;
        while (k < nIn && readings[b + k] === lastIn[b + k]) k++;
        if (k === nIn) {
          again[i] = THOUGHT.AGAIN;
          continue;
        }
        for (k = 0; k < nIn; k++) lastIn[b + k] = readings[b + k];
        again[i] = THOUGHT.KEPT;
      }
      network.passSums(net, genomes, i * ep.genomeStride, readings, b, outputs, i * 2, ep.hidden, drop, ep.rng, i);
    }
    squash(ep);
  }

  // ep.thoughtAgain: car i's controls this step are from a new pass, from a new pass think remembers, or its last
  // remembered pass's again
  const THOUGHT = Object.freeze({ NEW: 0, KEPT: 1, AGAIN: 2 });

  /** think's second loop: Eq. 4's tanh over every running car's sums, or the controls of its last pass (think's
   * recall); a car driven by keys gets the keys' controls. */
  function squash(ep) {
    const n = ep.count;
    const cruise = ep.sensor.cruise;
    const own = ep.carSensors; // a real race's racers each have their own (episode.js carSensors)
    const outputs = ep.outputs;
    const status = ep.status;
    const keys = ep.overrideIndex;
    const again = ep.thoughtAgain;
    const lastOut = ep.lastControls;
    for (let i = 0; i < n; i++) {
      if (status[i] !== STATUS.RUNNING) continue;
      const o = i * 2;
      if (i === keys) {
        outputs[o] = ep.override[0];
        outputs[o + 1] = ep.override[1];
        continue;
      }
      if (again[i] === THOUGHT.AGAIN) {
        outputs[o] = lastOut[o];
        outputs[o + 1] = lastOut[o + 1];
      } else {
        outputs[o] = Math.tanh(outputs[o]); // Eq. 4
        outputs[o + 1] = Math.tanh(outputs[o + 1]);
        if (again[i] === THOUGHT.KEPT) {
          lastOut[o] = outputs[o];
          lastOut[o + 1] = outputs[o + 1];
        }
      }
      if (own === null ? cruise : own[i].cruise) car.holdSpeed(ep.cars, i, outputs, o, ep.spec);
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
    const spec = ep.spec;
    const world = ep.world;
    const n = ep.count;
    const outputs = ep.outputs;
    const status = ep.status;
    const hits = ep.hits;
    traffic.stepTraffic(ep.traffic, rd);
    if (ep.adversaries.per) adversary.stepAdversaries(ep.adversaries, cars, status);
    traffic.updateGhosts(world, ep.traffic, ep.adversaries, cars, status);
    for (let i = 0; i < n; i++) if (status[i] === STATUS.RUNNING) sense.senseCar(ep, i); // sense
    if (ep.policy !== null) ep.policy(ep); // a learner drives (optimizers/ppo-rollout.js)
    else think(ep);
    if (ep.braking) brakes.emergencyBrakes(ep);
    // act + move
    car.moveCars(cars, status, n, outputs, spec);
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
    DEFAULTS: episode.DEFAULTS,
    STATUS,
    stepBudget: episode.stepBudget,
    createEpisode: episode.createEpisode,
    resetEpisode,
    stepEpisode,
    runEpisode,
    leader,
    placeAt,
    senseCar: sense.senseCar,
    sensorOf,
    scoreCar,
    endCar,
    think,
  }; // scoreCar, endCar, think: for bench/profile.js
});
