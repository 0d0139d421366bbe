'use strict';
// A car that has not moved since it last cast its rays keeps that cast's readings (raycast.js castRays' keep, which
// the step's sense phase asks for), unless a vehicle is within their reach: the same readings as casting again, bit
// for bit, step after step.
const test = require('node:test');
const assert = require('node:assert/strict');
const raycast = require('../raycast.js');
const simulation = require('../simulation.js');
const network = require('../network.js');
const utils = require('../utils.js');
const nodeio = require('../cli/nodeio.js');
const { straightRoad } = require('./helpers.js');

/** Car i's readings, dists and kinds as a cast from where it stands gives them now. */
function castAfresh(ep, i) {
  const nr = ep.sensor.rayCount;
  const out = new Float64Array(ep.readings.length);
  const dists = new Float64Array(ep.dists.length);
  const kinds = new Uint8Array(ep.rayKinds.length);
  raycast.castRays(ep.sensor, ep.world, ep.cars, i, out, i * nr, dists, kinds);
  const w = i * ep.sensor.inputs;
  return {
    readings: Array.from(out.subarray(w, w + nr)),
    dists: Array.from(dists.subarray(i * nr, (i + 1) * nr)),
    kinds: Array.from(kinds.subarray(i * nr, (i + 1) * nr)),
  };
}

function keptReadings(ep, i) {
  const nr = ep.sensor.rayCount;
  const w = i * ep.sensor.inputs;
  return {
    readings: Array.from(ep.readings.subarray(w, w + nr)),
    dists: Array.from(ep.dists.subarray(i * nr, (i + 1) * nr)),
    kinds: Array.from(ep.rayKinds.subarray(i * nr, (i + 1) * nr)),
  };
}

test('a parked car reads a traffic car driving past it, step by step, as a fresh cast does', () => {
  // two lanes 70 px wide; the car parked in the left one, a traffic car overtaking it in the right one
  const rd = straightRoad({
    roads: [{ points: [[0, 0], [0, -2000]], width: 140, lanes: 2 }],
    start: { along: 400, lane: 0 },
    traffic: [{ along: 20, lane: 1, speed: 3 }],
  });
  const net = network.createNetwork('8-10-2');
  const ep = simulation.createEpisode(rd, { count: 1, net, maxSteps: 400 });
  simulation.resetEpisode(ep, new Float64Array(net.size)); // zero weights: no throttle, it stands still
  let seen = 0;
  for (let k = 0; k < 300 && ep.running > 0; k++) {
    simulation.stepEpisode(ep);
    assert.equal(ep.cars.speed[0], 0, 'the car stands still');
    assert.deepEqual(keptReadings(ep, 0), castAfresh(ep, 0), `step ${k + 1}`);
    if (ep.rayKinds.includes(3)) seen++;
  }
  assert.equal(ep.status[0], simulation.STATUS.TIMEOUT, 'it stood until the stall clock ran out');
  assert.ok(seen > 10, `its rays met the traffic car on ${seen} steps`);
});

test('a car that has not moved, with no vehicle near, does not cast again; one that moved does', () => {
  const rd = straightRoad();
  const net = network.createNetwork('8-10-2');
  const ep = simulation.createEpisode(rd, { count: 1, net });
  simulation.resetEpisode(ep, new Float64Array(net.size));
  simulation.stepEpisode(ep);
  ep.dists[0] = -1; // a mark a cast would overwrite
  simulation.stepEpisode(ep);
  assert.equal(ep.dists[0], -1, 'kept');
  ep.cars.x[0] += 1e-9;
  simulation.stepEpisode(ep);
  assert.equal(ep.dists[0], castAfresh(ep, 0).dists[0], 'cast again after moving a hair');
  simulation.resetEpisode(ep, new Float64Array(net.size));
  simulation.stepEpisode(ep);
  ep.dists[0] = -1;
  simulation.resetEpisode(ep, new Float64Array(net.size)); // the same place, but a new episode
  simulation.stepEpisode(ep);
  assert.notEqual(ep.dists[0], -1, 'a new episode casts afresh');
  const out = new Float64Array(ep.readings.length);
  simulation.stepEpisode(ep);
  raycast.castRays(ep.sensor, ep.world, ep.cars, 0, out, 0, null, null);
  assert.deepEqual(Array.from(out), Array.from(ep.readings), 'a cast without keep casts');
});

test('a racer that stops racing beside a parked car is no longer read by its rays', () => {
  const rd = straightRoad({ roads: [{ points: [[0, 0], [0, -2000]], width: 140, lanes: 2 }] });
  const net = network.createNetwork('8-10-2');
  const ep = simulation.createEpisode(rd, { count: 2, net, solidCars: true });
  simulation.resetEpisode(ep, new Float64Array(2 * net.size));
  simulation.placeAt(ep, 0, -35, -400, 0);
  simulation.placeAt(ep, 1, 35, -400, 0); // beside it, in the other lane
  simulation.stepEpisode(ep);
  assert.ok(keptReadings(ep, 0).kinds.includes(3), 'car 0 sees car 1');
  simulation.endCar(ep, 1, simulation.STATUS.CRASHED);
  simulation.stepEpisode(ep);
  assert.deepEqual(keptReadings(ep, 0), castAfresh(ep, 0));
  assert.ok(!keptReadings(ep, 0).kinds.includes(3), 'and then no longer');
});

/** Random brains that drive (the bench's scene, respawning) on track, stepped `steps` times, with the kept
 * readings or (afresh) with every car casting every step; the cars' state and readings after each 50 steps. */
function drive(track, steps, afresh, options) {
  const rd = nodeio.loadTrack(track);
  const net = network.createNetwork('8-10-2');
  const rng = utils.createRng(5);
  const count = 40;
  const genomes = new Float64Array(count * net.size);
  for (let i = 0; i < count; i++) network.initGenome(net, rng, genomes, i * net.size);
  const ep = simulation.createEpisode(rd, Object.assign({ count, net, respawn: true, maxSteps: 1e9 }, options));
  simulation.resetEpisode(ep, genomes, null);
  const trace = [];
  for (let k = 1; k <= steps; k++) {
    if (afresh) ep.world.castClear.fill(0);
    simulation.stepEpisode(ep);
    const state = [...ep.cars.x, ...ep.cars.y, ...ep.cars.borderDist, ...ep.status, ...ep.violations];
    if (k % 50 === 0) trace.push([...state, ...ep.readings, ...ep.rayKinds]);
  }
  return trace;
}

test('whole drives are the same, bit for bit, with readings kept or cast every step', () => {
  const scenes = [
    ['highway', {}],
    ['helsinki-r1-a3', {}], // a city route with adversaries, which come up to the cars
    ['kamppi', { dropoutP: 0.2 }],
    ['obstacles', { solidCars: true }], // cars that see and hit each other
  ];
  for (const [track, options] of scenes) {
    assert.deepEqual(drive(track, 400, false, options), drive(track, 400, true, options), track);
  }
});
