'use strict';
// Without dropout a car at a standstill that reads what it read at its last remembered network pass gets that pass's
// controls again without the pass (simulation.js think's recall): the same drive as passing the network every step,
// bit for bit; never across a new genome, and never with dropout.
const test = require('node:test');
const assert = require('node:assert/strict');
const simulation = require('../simulation.js');
const network = require('../network.js');
const utils = require('../utils.js');
const nodeio = require('../cli/nodeio.js');

const AGAIN = 2; // simulation.js THOUGHT.AGAIN

/** An episode of `cars` random [8-10-2] brains (seed) on track: many stand, too weak to pull away (bench/scene.js). */
function scene(track, cars, seed, opts) {
  const net = network.createNetwork('8-10-2');
  const rng = utils.createRng(seed);
  const genomes = new Float64Array(cars * net.size);
  for (let i = 0; i < cars; i++) network.initGenome(net, rng, genomes, i * net.size);
  const ep = simulation.createEpisode(nodeio.loadTrack(track), Object.assign({ count: cars, net }, opts));
  simulation.resetEpisode(ep, genomes, null);
  return { ep, genomes, net };
}

/** Everything of the cars a step decides: pose, speed, status and controls. */
function state(ep) {
  const c = ep.cars;
  return [c.x, c.y, c.angle, c.speed, ep.status, ep.outputs, ep.progress].map((a) => Array.from(a));
}

/** Steps a and b (recall on in a, off in b) side by side, asserting the same state every step; returns how many
 * car-steps a's cars got their controls again. */
function sideBySide(a, b, steps) {
  let again = 0;
  for (let k = 0; k < steps; k++) {
    simulation.stepEpisode(a.ep);
    simulation.stepEpisode(b.ep);
    assert.deepEqual(state(a.ep), state(b.ep), `step ${k}`);
    for (let i = 0; i < a.ep.count; i++) if (a.ep.thoughtAgain[i] === AGAIN) again++;
    assert.ok(b.ep.thoughtAgain.every((t) => t !== AGAIN), 'recall off: every car passes its network');
  }
  return again;
}

test('recalled controls drive as the network passed every step does, on highway and a city map', () => {
  for (const track of ['highway', 'kamppi']) {
    const opts = { respawn: true, maxSteps: 1e9 };
    const a = scene(track, 60, 3, opts);
    const b = scene(track, 60, 3, opts);
    b.ep.recallThoughts = false;
    const again = sideBySide(a, b, 400);
    // random brains: most stand for the stall clock (bench/scene.js standingShare), so most of their steps recall
    assert.ok(again > 60 * 400 * 0.3, `${track}: ${again} car-steps of ${60 * 400} recalled`);
  }
});

test('a new genome at a reset is passed afresh, though the car reads at the start what the last one read there', () => {
  const a = scene('highway', 40, 5, {});
  const b = scene('highway', 40, 5, {});
  b.ep.recallThoughts = false;
  sideBySide(a, b, 50); // cars that stand at the start remember their pass there
  const other = new Float64Array(a.genomes.length);
  const rng = utils.createRng(99);
  for (let i = 0; i < 40; i++) network.initGenome(a.net, rng, other, i * a.net.size);
  simulation.resetEpisode(a.ep, other, null);
  simulation.resetEpisode(b.ep, other, null);
  const again = sideBySide(a, b, 200);
  assert.ok(again > 0, 'the new brains recall too, once they have passed');
});

test('with dropout no car recalls: each step draws its own dropped units', () => {
  const a = scene('highway', 30, 2, { dropoutP: 0.2 });
  for (let k = 0; k < 100; k++) {
    simulation.stepEpisode(a.ep);
    assert.ok(a.ep.thoughtAgain.every((t) => t !== AGAIN), `step ${k}`);
  }
});
