/* bench/scene.js — the benchmark scene: `cars` AI cars with random brains (fixed seed) on a
 * track, respawning, so every car senses, thinks, moves and collides every step. Node-only.
 */
'use strict';
const nodeio = require('../cli/nodeio.js');
const utils = require('../utils.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const DEMO_BRAINS = require('../demos/city-brains.js');

/** skip: brains drawn and thrown away first, so a worker's cars are those of the one-thread scene. driving: instead
 * of random brains, every car the page's first evolved city brain (demos/city-brains.js) with training's dropout
 * (0.2, a stream of its own per car): cars that drive, as a population does after its first generations. */
function createScene(track, cars, seed, skip, driving) {
  const rd = nodeio.loadTrack(track);
  const net = network.createNetwork('8-10-2');
  const rng = utils.createRng(seed);
  const scratch = new Float64Array(net.size);
  for (let i = 0; i < (skip || 0); i++) network.initGenome(net, rng, scratch, 0);
  const genomes = new Float64Array(cars * net.size);
  for (let i = 0; i < cars; i++) network.initGenome(net, rng, genomes, i * net.size);
  if (driving) for (let i = 0; i < cars; i++) genomes.set(DEMO_BRAINS[0].genome, i * net.size);
  const dropoutP = driving ? 0.2 : 0;
  const ep = simulation.createEpisode(rd, { count: cars, net, respawn: true, maxSteps: 1e9, dropoutP });
  const seeds = driving ? Array.from({ length: cars }, (_, i) => seed + (skip || 0) + i) : null;
  const reset = () => simulation.resetEpisode(ep, genomes, seeds);
  reset();
  return { rd, net, genomes, ep, reset };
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

/** The share of the car-steps of `steps` steps from the scene's start in which the car stands where it stood at
 * the step before (the same x, y and heading: random brains too weak to pull away wait for the stall clock), which
 * the engine does not sense again unless a vehicle is near (raycast.js castRays' keep). Untimed: it compares every
 * car's pose every step. */
function standingShare(scene, steps) {
  scene.reset();
  const cars = scene.ep.cars;
  const n = scene.ep.count;
  const was = new Float64Array(4 * n);
  let carSteps = 0;
  let standing = 0;
  for (let k = 0; k < steps; k++) {
    for (let i = 0; i < n; i++) {
      if (scene.ep.status[i] !== 0) continue;
      carSteps++;
      const pose = [cars.x[i], cars.y[i], cars.sin[i], cars.cos[i]];
      if (k > 0 && pose.every((v, c) => v === was[4 * i + c])) standing++;
      was.set(pose, 4 * i);
    }
    simulation.stepEpisode(scene.ep);
  }
  return standing / carSteps;
}

module.exports = { createScene, run, standingShare };
