/* episode.js — the buffers of one episode: every per-car array, the scratch the step reads and
 * writes, the world the sensor and the collision test see (road, traffic, adversaries, the other
 * cars of a real race), and the step budget. simulation.js steps what this builds; everything is
 * allocated here, nothing in the step. Must not import anything but the root and city/onstreets;
 * never touches the browser.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('episode', [
  'sensor',
  'car',
  'network',
  'traffic',
  'adversary',
  'grid',
  'city/onstreets',
], function (sensor, car, network, traffic, adversary, grid, onstreets) {
  'use strict';

  const DEFAULTS = Object.freeze({
    // steps (5 s) without a new checkpoint, or on a city route a gate spacing of progress, before a car is timed out
    stallSteps: 300,
    budgetFactor: 2.5, // step budget = budgetFactor × route length / top speed + budgetExtraSteps
    budgetExtraSteps: 300, // steps added to every budget (5 s)
    dropoutP: 0, // hidden-unit dropout while driving (training sets 0.2, Section 3.B)
    respawn: false, // a car whose episode ends starts again at once (benchmarks use it)
    // px: a step is a near miss when a ray finds an obstacle or traffic car this close to the body (Fig. 8)
    nearMissPx: 12,
    // steps: beyond the paper, a step is a tailgating one when a vehicle in the car's path is nearer
    // than this many steps at the car's speed (fitness.js headwayWeight; the paper's setting ignores it)
    headwaySteps: 20,
    // beyond the paper (opt-in, training): on a corridor's two-way streets, a step whose body crosses the centre line
    // into the oncoming half, outside a junction, is a boundary violation (simulation.js wrongHalf)
    laneRule: false,
  });

  // The lists of segments near each car (grid.createNearCache): a car keeps its list while it is
  // within marginPx of where the list was made (at 3 px a step, 8 steps or more); a list holds at
  // most its capacity, and a car with more segments near it asks the grid every step.
  // A near list holds the segments within reach + margin of where it was made, and is made again once the car is
  // margin px from there: a wide margin makes fewer lists, a narrow one shorter lists. City maps, dense with short
  // segments, run faster on 12 px (Helsinki and Kamppi 1.06–1.07×, bench --only ab, 2026-12-24); circuits and the
  // highway, a few long segments, on 24 (12 px: 0.97–1.02×). A city map's ray lists leave out what is behind the car
  // (grid.nearSegmentsAhead: Kamppi 1.10×, Helsinki 1.09×; the highway 0.97× with them: circuits keep full lists).
  const NEAR = Object.freeze({ marginPx: 24, cityMarginPx: 12, rayCapacity: 256, bodyCapacity: 64 });

  function stepBudget(rd, spec, opts) {
    return rd.maxSteps || Math.ceil((opts.budgetFactor * rd.routeLengthPx) / spec.maxSpeedPx + opts.budgetExtraSteps);
  }

  /** A reusable episode for `count` cars on road rd. options: net, sensor, car (spec), dropoutP,
   * stallSteps, maxSteps, respawn, solidCars (a real race: the cars collide with and see each other;
   * otherwise each drives alone, as the paper's population does), carSensors (a real race of racers
   * trained with different fans: a sensor per car, each with the sensor's readings but its own fan
   * cruise and emergency braking).
   * All buffers are allocated here, none in the step. */
  function createEpisode(rd, options) {
    const opts = Object.assign({}, DEFAULTS, options || {});
    const count = opts.count;
    const net = opts.net || network.createNetwork('8-10-2');
    const sens = opts.sensor || sensor.createSensor();
    if (sens.inputs !== net.nIn) {
      const rays = sens.split ? `${sens.rayCount} split rays` : `${sens.rayCount} rays`;
      const plus = (sens.route ? ' + the route' : '') + (sens.speed ? ' + the speed' : '');
      const what = sens.split || sens.route || sens.speed ? `${rays}${plus} (${sens.inputs} readings)` : rays;
      throw new Error(`the sensor has ${what} but the network takes ${net.nIn} inputs`);
    }
    const spec = opts.car || car.carSpec();
    const fans = opts.carSensors ? carSensors(opts.carSensors, sens, count) : null;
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
      dropout: new Float64Array(1), // scratch: think passes dropoutP in it (network.passSums)
      stallSteps: opts.stallSteps,
      respawn: opts.respawn,
      maxSteps: opts.maxSteps || stepBudget(rd, spec, opts),
      cars: car.createCars(count),
      status: new Uint8Array(count),
      checkpoints: new Int32Array(count),
      steps: new Int32Array(count),
      violations: new Int32Array(count),
      sinceCheckpoint: new Int32Array(count),
      stallFrom: new Float64Array(count), // route progress when the stall clock last restarted, px
      progress: new Float64Array(count), // high-water mark of route progress, px
      disciplined: new Float64Array(count), // D: route progress gained on steps without a violation, px
      odometer: new Float64Array(count), // px actually driven
      readings: new Float64Array(count * sens.inputs),
      dists: new Float64Array(count * sens.rayCount),
      rayKinds: new Uint8Array(count * sens.rayCount), // what each ray hit (raycast.castRays)
      routeHint: new Int32Array(count * sensor.ROUTE_AHEAD_PX.length), // path segment of each look-ahead
      routePoint: new Float64Array(5), // scratch: a look-ahead point (roadpath.pointAtInPlace)
      laneRule: !!opts.laneRule && rd.routeLanePx !== null && rd.nav === null, // (DEFAULTS.laneRule)
      laneHint: new Int32Array(count), // path segment at each car's route progress (simulation.js wrongHalf)
      nearMisses: new Int32Array(count), // steps with a near miss (DEFAULTS.nearMissPx)
      tailgating: new Int32Array(count), // steps too near a vehicle in the car's path (DEFAULTS.headwaySteps)
      headwaySteps: opts.headwaySteps,
      ...onstreets.fields(count), // open streets (rd.nav): each car's street, plan and wrong turns
      nearMissPx: opts.nearMissPx,
      rayExtent: rayExtents(sens, spec),
      carSensors: fans, // null: every car reads ep.sensor (sense.sensorOf)
      carExtents: fans && fans.map((f) => rayExtents(f, spec)),
      // does any car brake by itself (brakes.emergencyBrakes)?
      braking: sens.emergencyBrake || (fans !== null && fans.some((f) => f.emergencyBrake)),
      // sensor brakeMemory: each car's last spec.memoryPoints points a ray hit on a block in its way, and when
      ...brakeMemoryFields(count, sens, fans, spec),
      hazards: rd.obstacles.length + tr.count + adv.per > 0 || !!opts.solidCars,
      outputs: new Float64Array(count * 2),
      ...recallFields(count, sens),
      hidden: new Float64Array(net.nHidden),
      rng: new Uint32Array(count),
      hits: new Uint8Array(count), // hits: each car's collision this step (car.HIT)
      endHit: new Uint8Array(count), // what ended each car's episode (car.HIT; NONE: it did not crash)
      genomes: null,
      genomeStride: net.size,
      overrideIndex: -1,
      override: new Float64Array(2), // a car driven by KEYS instead of its brain
      // a learner's controller (optimizers/ppo-rollout.js) in place of the brains: called once a step,
      // after every car has sensed, it writes every running car's controls into outputs
      policy: null,
      move: new Float64Array(4), // scratch: the segment a car drove this step
      rearQuad: new Float64Array(8), // scratch (brakes.js inRearZone): a body's corners in a backing car's frame
      time: 0,
      running: 0,
      world: null,
    };
    ep.world = createWorld(rd, tr, adv, ep.status, opts, sens, spec);
    return ep;
  }

  /** Without dropout, each car's inputs and controls of the last network pass it remembers: a car at a standstill
   * that reads the same again gets the same controls without the pass (simulation.js think), while recallThoughts
   * (tests turn it off). */
  function recallFields(count, sens) {
    return {
      recallThoughts: true,
      lastInputs: new Float64Array(count * sens.inputs).fill(NaN), // NaN equals nothing: not remembered
      lastControls: new Float64Array(count * 2),
      thoughtAgain: new Uint8Array(count), // where car i's controls this step came from (simulation.js THOUGHT)
    };
  }

  /** The brakes' memory (brakes.js rememberBlocks): empty unless a car's sensor has brakeMemory; and the brakes'
   * scratch. */
  function brakeMemoryFields(count, sens, fans, spec) {
    const on = sens.brakeMemory || (fans !== null && fans.some((f) => f.brakeMemory));
    const k = on ? count * spec.memoryPoints : 0;
    const memoryAt = new Float64Array(k).fill(-Infinity); // the step each point was seen: none yet
    // rememberBlocks and inTheWay's scratch, and arcClear's (sensor brakeArc): the gap along a car's arc, and its ray
    const kept = new Float64Array(on ? spec.memoryPoints : 0); // each kept point's distance ahead, this car
    const scratch = { memoryAhead: new Float64Array(2), memoryHit: new Float64Array(4), memoryKept: kept };
    scratch.arcAhead = new Float64Array(2);
    return Object.assign({ memoryX: new Float64Array(k), memoryY: new Float64Array(k), memoryAt }, scratch);
  }

  /** What the sensor and the collision test read besides the car: the road, the traffic and the
   * adversaries, the other cars of a real race, and their scratch buffers. */
  function createWorld(rd, tr, adv, status, opts, sens, spec) {
    const m = rd.segs.length / 4;
    const body = spec.radius + spec.violationMarginPx; // what car.collideCar looks at
    const vehicles = tr.count + adv.per + (opts.solidCars ? status.length : 0); // a ray may see
    const margin = rd.city ? NEAR.cityMarginPx : NEAR.marginPx;
    return {
      road: rd,
      // each car's segments within its rays' reach, and within its body's, kept while it moves
      // less than the margin (grid.createNearCache)
      rayNear: grid.createNearCache(status.length, m, sens.rayLengthPx, margin, NEAR.rayCapacity, rd.city !== null),
      bodyNear: grid.createNearCache(status.length, m, body, margin, NEAR.bodyCapacity),
      candidates: new Int32Array(m + 4 * vehicles + 1), // the segments, then 4 edges a vehicle
      nearSegs: new Float64Array(4 * (m + 4 * vehicles + 1)),
      rayDir: new Float64Array(2 * sens.rayCount), // raycast.js: each ray's direction × reach, this car
      rayBest: new Float64Array(sens.rayCount), // and its nearest hit so far, as a share of the reach
      rayBestC: new Int32Array(sens.rayCount), // that hit's entry in nearSegs (−1: none)
      box: new Float64Array(4),
      // where each car last cast its rays in the step's sense phase (x, y, sin, cos), and 1 when no vehicle was
      // within their reach then: a car that has not moved keeps that cast (raycast.js castRays' keep)
      castAt: new Float64Array(status.length * 4),
      castClear: new Uint8Array(status.length),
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
      // vehicles that started their paths again next to a car: not there for it (traffic.js updateGhosts)
      ghost: new Uint8Array(status.length * tr.count), // car i, traffic k: i × trafficCount + k
      advGhost: new Uint8Array(status.length * adv.per), // car i, its adversary j: i × advPer + j
      ghosts: 0, // how many pairs are ghosts now
      // a real race (city/race.js): the cars are solid to each other and seen by each other's rays
      peerSolid: opts.solidCars ? 1 : 0,
      peerCount: status.length,
      peerStatus: status, // the episode's status array
    };
  }

  /** options.carSensors checked: one per car, each giving the readings of sens (only its fan, and
   * whether it reads a as a target speed, may differ). */
  function carSensors(list, sens, count) {
    if (list.length !== count) throw new Error(`carSensors: ${list.length} sensors for ${count} cars`);
    const layout = (s) => [s.rayCount, s.rayLengthPx, s.inputs, s.split, s.occlude, s.route, s.speed].join();
    list.forEach((s, i) => {
      if (layout(s) !== layout(sens)) throw new Error(`carSensors[${i}]: its readings differ from the sensor's`);
    });
    return list.slice();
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

  return { DEFAULTS, stepBudget, createEpisode };
});
