/* bench/scene.js — the benchmark scene: `cars` AI cars with random brains (fixed seed) on a
 * track, respawning, so every car senses, thinks, moves and collides every step. Node-only.
 */
'use strict';
const nodeio = require('../cli/nodeio.js');
const utils = require('../utils.js');
const network = require('../network.js');
const simulation = require('../simulation.js');

/** skip: brains drawn and thrown away first, so a worker's cars are those of the one-thread scene. */
function createScene(track, cars, seed, skip) {
  const rd = nodeio.loadTrack(track);
  const net = network.createNetwork('8-10-2');
  const rng = utils.createRng(seed);
  const scratch = new Float64Array(net.size);
  for (let i = 0; i < (skip || 0); i++) network.initGenome(net, rng, scratch, 0);
  const genomes = new Float64Array(cars * net.size);
  for (let i = 0; i < cars; i++) network.initGenome(net, rng, genomes, i * net.size);
  const ep = simulation.createEpisode(rd, { count: cars, net, respawn: true, maxSteps: 1e9 });
  simulation.resetEpisode(ep, genomes, null);
  return { rd, net, genomes, ep, reset: () => simulation.resetEpisode(ep, genomes, null) };
}

/** Steps the scene and returns the car-steps done (running cars summed over steps). */
function run(scene, steps) {
  let carSteps = 0;
  for (let k = 0; k < steps; k++) {
    carSteps += scene.ep.running;
    simulation.stepEpisode(scene.ep);
  }
  return carSteps;
}

module.exports = { createScene, run };
