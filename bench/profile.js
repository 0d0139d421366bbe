/* bench/profile.js — where a car-step's time goes, and how far the engine is from its limit.
 * Phases: the step of simulation.js run phase by phase over all cars (sense for every car, then
 * think, move, collide, score — the same functions, and the same result, since the cars do not
 * interact), each batch timed. Limit: the exact ray–segment tests and network multiply-adds a
 * car-step needs, against what this machine does per second in tight typed-array loops. Node-only.
 */
'use strict';
const raycast = require('../raycast.js');
const car = require('../car.js');
const simulation = require('../simulation.js');
const traffic = require('../traffic.js');
const adversary = require('../adversary.js');
const utils = require('../utils.js');
const { createScene, run } = require('./scene.js');

const PHASES = ['sensing', 'network', 'physics', 'collision', 'bookkeeping'];
const RECALLED = 2; // ep.thoughtAgain: the car's controls are its last pass's (simulation.js THOUGHT.AGAIN)

/** One step of ep, phase by phase; adds each phase's ns into t[0..4] and the network passes done into t[5] (a car at a
 * standstill that recalls its last controls does none: simulation.js think); returns ray–segment tests. */
function phasedStep(ep, t) {
  const n = ep.count;
  const cars = ep.cars;
  const nr = ep.sensor.rayCount;
  const st = ep.status;
  let tests = 0;
  let a = process.hrtime.bigint();
  let b;
  traffic.stepTraffic(ep.traffic, ep.road);
  if (ep.adversaries.per) adversary.stepAdversaries(ep.adversaries, cars, st);
  traffic.updateGhosts(ep.world, ep.traffic, ep.adversaries, cars, st);
  for (let i = 0; i < n; i++) {
    if (st[i] !== 0) continue;
    // keep, as the step's sense phase (sense.js senseCar): a car standing where it cast its rays keeps that cast
    tests += raycast.castRays(ep.sensor, ep.world, cars, i, ep.readings, i * nr, ep.dists, ep.rayKinds, true);
  }
  b = process.hrtime.bigint();
  t[0] += Number(b - a);
  a = b;
  simulation.think(ep); // the step's own: a car at a standstill without dropout recalls its last controls
  for (let i = 0; i < n; i++) if (st[i] === 0 && ep.thoughtAgain[i] !== RECALLED) t[5]++;
  b = process.hrtime.bigint();
  t[1] += Number(b - a);
  a = b;
  car.moveCars(cars, st, n, ep.outputs, ep.spec);
  b = process.hrtime.bigint();
  t[2] += Number(b - a);
  a = b;
  const hits = ep.hits || (ep.hits = new Uint8Array(n));
  for (let i = 0; i < n; i++) hits[i] = st[i] === 0 ? car.collideCar(cars, i, ep.world, ep.spec) : 255;
  b = process.hrtime.bigint();
  t[3] += Number(b - a);
  a = b;
  for (let i = 0; i < n; i++) {
    if (hits[i] === 255) continue;
    if (hits[i] !== car.HIT.NONE) {
      ep.steps[i]++;
      simulation.endCar(ep, i, hits[i] === car.HIT.BORDER ? simulation.STATUS.OFFROAD : simulation.STATUS.CRASHED);
    } else simulation.scoreCar(ep, i);
  }
  ep.time++;
  b = process.hrtime.bigint();
  t[4] += Number(b - a);
  return tests;
}

/** Exact ray–segment tests per second in a tight loop over typed arrays (the sensor's arithmetic). */
function machineRayTests() {
  const rng = utils.createRng(5);
  const m = 64;
  const segs = new Float64Array(m * 4);
  const rays = new Float64Array(8 * 4);
  for (let k = 0; k < segs.length; k++) segs[k] = rng() * 300;
  for (let k = 0; k < rays.length; k++) rays[k] = rng() * 300;
  let hitsum = 0;
  const once = (reps) => {
    for (let q = 0; q < reps; q++) {
      for (let r = 0; r < 32; r += 4) {
        const x = rays[r];
        const y = rays[r + 1];
        const rx = rays[r + 2] - x;
        const ry = rays[r + 3] - y;
        let best = 1;
        for (let p = 0; p < segs.length; p += 4) {
          const sx = segs[p + 2] - segs[p];
          const sy = segs[p + 3] - segs[p + 1];
          const den = rx * sy - ry * sx;
          if (den === 0) continue;
          const qx = segs[p] - x;
          const qy = segs[p + 1] - y;
          const t = (qx * sy - qy * sx) / den;
          const u = (qx * ry - qy * rx) / den;
          if (t >= 0 && t < best && u >= 0 && u <= 1) best = t;
        }
        hitsum += best;
      }
    }
  };
  once(2000);
  const reps = 40000;
  const t0 = process.hrtime.bigint();
  once(reps);
  const s = Number(process.hrtime.bigint() - t0) / 1e9;
  return { testsPerSec: (reps * 8 * m) / s, checksum: hitsum };
}

/** Multiply-adds per second of the forward pass's inner loop, over typed arrays. */
function machineMacs() {
  const w = new Float64Array(112 * 150);
  const x = new Float64Array(8 * 150);
  const h = new Float64Array(10);
  for (let k = 0; k < w.length; k++) w[k] = Math.sin(k);
  for (let k = 0; k < x.length; k++) x[k] = Math.cos(k);
  let acc = 0;
  const once = (reps) => {
    for (let q = 0; q < reps; q++) {
      for (let c = 0; c < 150; c++) {
        const g = c * 112;
        const i = c * 8;
        for (let j = 0; j < 10; j++) {
          let s = w[g + 80 + j];
          for (let k = 0; k < 8; k++) s += w[g + j * 8 + k] * x[i + k];
          h[j] = s > 0 ? s : 0;
        }
        for (let m = 0; m < 2; m++) {
          let s = w[g + 110 + m];
          for (let j = 0; j < 10; j++) s += w[g + 90 + m * 10 + j] * h[j];
          acc += s;
        }
      }
    }
  };
  once(200);
  const reps = 4000;
  const t0 = process.hrtime.bigint();
  once(reps);
  const s = Number(process.hrtime.bigint() - t0) / 1e9;
  return { macsPerSec: (reps * 150 * 100) / s, checksum: acc };
}

function profile(track, a) {
  const scene = createScene(track, a.cars, a.seed);
  run(scene, a.warmup);
  for (let k = 0; k < 200; k++) phasedStep(scene.ep, new Array(6).fill(0)); // warm the phased path too
  scene.reset();
  const t = [0, 0, 0, 0, 0, 0];
  let carSteps = 0;
  let tests = 0;
  for (let k = 0; k < a.steps; k++) {
    carSteps += scene.ep.running;
    tests += phasedStep(scene.ep, t);
  }
  const total = t.slice(0, 5).reduce((x, y) => x + y, 0);
  // the same steps unphased, right after: the engine's own rate, without the timers between phases
  scene.reset();
  const t0 = process.hrtime.bigint();
  const plainCarSteps = run(scene, a.steps);
  const plainNs = Number(process.hrtime.bigint() - t0);
  const net = scene.net;
  const macs = net.nIn * net.nHidden + net.nHidden * net.nOut;
  const phases = {};
  PHASES.forEach((p, k) => {
    phases[p] = { nsPerCarStep: +(t[k] / carSteps).toFixed(1), share: +(t[k] / total).toFixed(3) };
  });
  return {
    track,
    carSteps,
    nsPerCarStep: +(total / carSteps).toFixed(1),
    plainNsPerCarStep: +(plainNs / plainCarSteps).toFixed(1),
    phases,
    rayTestsPerCarStep: +(tests / carSteps).toFixed(1),
    macsPerCarStep: +((macs * t[5]) / carSteps).toFixed(1), // the passes done: recalled controls need none
  };
}

/** The limit: car-steps/s if a car-step cost only its ray tests and multiply-adds at the
 * machine's tight-loop rates. */
function limit(prof, machine) {
  const s = prof.rayTestsPerCarStep / machine.testsPerSec + prof.macsPerCarStep / machine.macsPerSec;
  return Math.round(1 / s);
}

module.exports = { PHASES, profile, machineRayTests, machineMacs, limit };
