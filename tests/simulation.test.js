'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const simulation = require('../simulation.js');
const network = require('../network.js');
const fitness = require('../fitness.js');
const nodeio = require('../cli/nodeio.js');
const utils = require('../utils.js');
const { straightRoad } = require('./helpers.js');

const S = simulation.STATUS;

/** An episode of one car driven by fixed controls (the KEYS override path). */
function drive(rd, controls, options) {
  const ep = simulation.createEpisode(rd, Object.assign({ count: 1 }, options || {}));
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [1]);
  ep.overrideIndex = 0;
  ep.override[0] = controls[0];
  ep.override[1] = controls[1];
  simulation.runEpisode(ep);
  return ep;
}

test('full throttle straight up a clear road passes every checkpoint in order and finishes', () => {
  const rd = straightRoad();
  const ep = drive(rd, [1, 0]);
  assert.equal(ep.status[0], S.FINISHED);
  assert.equal(ep.checkpoints[0], rd.totalCheckpoints);
  assert.equal(ep.violations[0], 0);
  assert.ok(Math.abs(ep.disciplined[0] - rd.routeLengthPx) < 1e-6);
  // 1760 px at 2.95 px/step after a short run-up
  assert.ok(ep.steps[0] > 1760 / 2.95 && ep.steps[0] < 1760 / 2.95 + 30, `${ep.steps[0]} steps`);
  const f = fitness.scoreEpisode(ep, new Float64Array(1), 0)[0];
  assert.ok(Math.abs(f - (1000 - (0.2 * 1000 * ep.steps[0]) / ep.maxSteps)) < 1e-9);
});

test('a car standing still is timed out after the stall limit, with nothing earned', () => {
  const ep = drive(straightRoad(), [0, 0], { stallSteps: 120 });
  assert.equal(ep.status[0], S.TIMEOUT);
  assert.equal(ep.steps[0], 120);
  assert.equal(ep.checkpoints[0], 0);
});

test('steering hard into the border ends in an off-road crash after some violation steps', () => {
  const ep = drive(straightRoad(), [1, 1]);
  assert.equal(ep.status[0], S.OFFROAD);
  assert.ok(ep.violations[0] > 0);
  assert.ok(ep.steps[0] < 200);
});

test('driving into slow traffic is a crash, and the traffic moves at its speed', () => {
  const rd = straightRoad({ traffic: [{ along: 400, lane: 0, speed: 1 }] });
  const ep = drive(rd, [1, 0]);
  assert.equal(ep.status[0], S.CRASHED);
  const travelled = -(ep.traffic.y[0] + 400);
  assert.equal(travelled, ep.time); // 1 px per step
});

test('driving backwards earns no progress and no checkpoints', () => {
  const ep = drive(straightRoad(), [-1, 0], { stallSteps: 100 });
  assert.equal(ep.checkpoints[0], 0);
  assert.equal(ep.progress[0], 0);
  assert.equal(ep.disciplined[0], 0);
});

test('a 2-lap route needs twice the checkpoints', () => {
  const t = require('../tracks/oval.js');
  const rd1 = require('../road.js').buildRoad(t);
  const rd2 = require('../road.js').buildRoad(Object.assign({}, t, { route: Object.assign({}, t.route, { laps: 2 }) }));
  assert.equal(rd2.totalCheckpoints, 2 * rd1.totalCheckpoints);
});

test('the sensor count must match the network inputs', () => {
  assert.throws(
    () => simulation.createEpisode(straightRoad(), { count: 1, net: network.createNetwork('6-8-2') }),
    /8 rays but the network takes 6 inputs/,
  );
});

test('an episode is deterministic, and each car only depends on its own brain and seed', () => {
  const rd = nodeio.loadTrack('obstacles');
  const net = network.createNetwork('8-10-2');
  const r = utils.createRng(21);
  const genomes = new Float64Array(20 * net.size);
  for (let i = 0; i < 20; i++) network.initGenome(net, r, genomes, i * net.size);
  const seeds = Array.from({ length: 20 }, (_, i) => utils.deriveSeed(5, i));
  const run = (g, s, count) => {
    const ep = simulation.createEpisode(rd, { count, net, dropoutP: 0.2 });
    simulation.resetEpisode(ep, g, s);
    simulation.runEpisode(ep);
    return Array.from({ length: count }, (_, i) => [ep.status[i], ep.steps[i], ep.progress[i], ep.cars.x[i]]);
  };
  const a = run(genomes, seeds, 20);
  const b = run(genomes, seeds, 20);
  assert.deepEqual(a, b);
  // car 7 alone gives the same result as car 7 among 20 (what parallel workers will rely on)
  const alone = run(genomes.slice(7 * net.size, 8 * net.size), [seeds[7]], 1);
  assert.deepEqual(alone[0], a[7]);
});

test("the step's controls are network.forward's for every car its network drives, the keys' for theirs", () => {
  // think squashes the network's sums with tanh in a loop of its own: once, for every car but the keys' car
  const rd = nodeio.loadTrack('oval');
  const net = network.createNetwork('8-10-2');
  const rng = utils.createRng(21);
  const n = 30;
  const genomes = new Float64Array(n * net.size);
  for (let i = 0; i < n; i++) network.initGenome(net, rng, genomes, i * net.size);
  const ep = simulation.createEpisode(rd, { count: n, net });
  simulation.resetEpisode(ep, genomes, null);
  ep.overrideIndex = 4;
  ep.override[0] = 0.5;
  ep.override[1] = -0.25;
  const out = new Float64Array(2);
  const hidden = new Float64Array(net.nHidden);
  let checked = 0;
  for (let step = 0; step < 40; step++) {
    const running = ep.status.map((s) => (s === simulation.STATUS.RUNNING ? 1 : 0));
    simulation.stepEpisode(ep);
    for (let i = 0; i < n; i++) {
      if (!running[i]) continue;
      if (i === 4) {
        assert.deepEqual([ep.outputs[8], ep.outputs[9]], [0.5, -0.25]);
        continue;
      }
      network.forward(net, genomes, i * net.size, ep.readings, i * net.nIn, out, 0, hidden, 0, null, 0);
      assert.equal(ep.outputs[2 * i], out[0]);
      assert.equal(ep.outputs[2 * i + 1], out[1]);
      checked++;
    }
  }
  assert.ok(checked > 300, `${checked} car-steps checked`);
});
