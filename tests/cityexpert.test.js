'use strict';
// The city route's privileged expert (eval/cityexpert.js): the ceiling that the learners are shown
// beside must get through what the blind lane follower cannot.
const test = require('node:test');
const assert = require('node:assert/strict');
const road = require('../road.js');
const network = require('../network.js');
const sensor = require('../sensor.js');
const simulation = require('../simulation.js');
const bc = require('../optimizers/bc.js');
const cityexpert = require('../eval/cityexpert.js');
const references = require('../eval/references.js');
const { PLUS_MAP, straightRoad } = require('./helpers.js');

/** How a scripted driver ends the plus map's route (south to north) with these extras. */
function drive(extra, script) {
  const rd = road.buildRoad(Object.assign({}, PLUS_MAP, extra), 'plus.json');
  const net = network.createNetwork([8, 10, 2]);
  const ep = simulation.createEpisode(rd, { count: 1, net, sensor: sensor.createSensor({}), dropoutP: 0 });
  simulation.resetEpisode(ep, new Float64Array(net.size), [0]);
  ep.overrideIndex = 0;
  while (ep.running > 0 && ep.time < ep.maxSteps) {
    script(ep);
    simulation.stepEpisode(ep);
  }
  return ep.status[0];
}
const expert = (ep) => cityexpert.expertControls(ep, 0, ep.override, 0);
const blind = (ep) => bc.expertControls(ep, 0, ep.override, 0, { blind: true });
const { FINISHED, CRASHED } = simulation.STATUS;

test('city expert: it lets a crossing car by at the junction, where the blind follower is hit', () => {
  for (const along of [400, 500]) {
    const extra = { traffic: [{ from: 2, to: 4, along, speed: 2 }] }; // east to west, at the junction as the car is
    assert.equal(drive(extra, blind), CRASHED, `along ${along}: the blind follower meets it`);
    assert.equal(drive(extra, expert), FINISHED, `along ${along}`);
  }
});

test('city expert: it gets past a slow car ahead in its lane and a road-works block, which the follower hits', () => {
  const slow = { traffic: [{ from: 3, to: 1, along: 500, speed: 1 }] };
  const block = { obstacles: [{ x: 30, y: 700, w: 40, h: 30 }] }; // in the right half, where the car drives
  for (const extra of [slow, block]) {
    assert.equal(drive(extra, blind), CRASHED, JSON.stringify(extra));
    assert.equal(drive(extra, expert), FINISHED, JSON.stringify(extra));
  }
});

test('city expert: its lanes are its own first, then offsets across the road a car fits in', () => {
  const rd = road.buildRoad(PLUS_MAP, 'plus.json');
  const lanes = cityexpert.lanesAt(rd, rd.startAlong, 120, 15, cityexpert.DEFAULTS);
  assert.equal(lanes[0], 30, 'the right half of a two-way street');
  for (const off of lanes) assert.ok(Math.abs(off) <= 60 - 15 - cityexpert.DEFAULTS.edgePx, `${off}`);
  assert.ok(lanes.some((off) => off < 0), 'it may pass in the other half');
});

test('the expert reference drives the city planner on a city route and bc.js\'s follower elsewhere', () => {
  const slow = { traffic: [{ from: 3, to: 1, along: 500, speed: 1 }] };
  const city = road.buildRoad(Object.assign({}, PLUS_MAP, slow), 'plus.json');
  const r = references.measureAll([city]);
  assert.equal(r.expert.perTrack[0].status, 'finished');
  assert.equal(r.blind.perTrack[0].status, 'crashed');
  // on a circuit nothing changed: the expert is bc.js's, move for move
  const rd = straightRoad({ obstacles: [{ along: 700, w: 40, h: 20 }] });
  const controls = (script) => {
    const net = network.createNetwork([8, 10, 2]);
    const ep = simulation.createEpisode(rd, { count: 1, net, sensor: sensor.createSensor({}), dropoutP: 0 });
    simulation.resetEpisode(ep, new Float64Array(net.size), [0]);
    ep.overrideIndex = 0;
    const out = [];
    while (ep.running > 0 && ep.time < 300) {
      script(ep);
      out.push(ep.override[0], ep.override[1]);
      simulation.stepEpisode(ep);
    }
    return out;
  };
  assert.deepEqual(controls(expert), controls((ep) => bc.expertControls(ep, 0, ep.override, 0)));
});

test("the planner as the circuits' expert (evaluate --expert planner) passes a block and a slow car", () => {
  const wide = { roads: [{ points: [[0, 0], [0, -2000]], width: 140, lanes: 1 }] };
  const block = { obstacles: [{ along: 700, w: 40, h: 20 }] };
  const slow = { traffic: [{ along: 500, lane: 0, speed: 1 }] };
  for (const extra of [block, slow]) {
    const rd = straightRoad(Object.assign(extra, wide));
    const follower = references.measureAll([rd]).expert.perTrack[0].status;
    assert.equal(follower, 'crashed', "bc.js's follower keeps its lane");
    assert.equal(references.measureAll([rd], { expert: 'planner' }).expert.perTrack[0].status, 'finished');
  }
  // too narrow to pass (a 40 px block in the middle of 100 px): it waits rather than hit it
  const narrow = straightRoad({ obstacles: [{ along: 700, w: 40, h: 20 }] });
  assert.equal(references.measureAll([narrow], { expert: 'planner' }).expert.perTrack[0].status, 'timeout');
});

test('city expert: each step it reads the places of the blocks near the car only, not of every obstacle', () => {
  const nodeio = require('../cli/nodeio.js');
  const rd = nodeio.loadTrack('helsinki-r2000000');
  const net = network.createNetwork([8, 10, 2]);
  const ep = simulation.createEpisode(rd, { count: 1, net, sensor: sensor.createSensor({}), dropoutP: 0 });
  simulation.resetEpisode(ep, new Float64Array(net.size), [0]);
  ep.overrideIndex = 0;
  expert(ep); // the road's obstacles are bucketed on the first call
  const plain = rd.obstacles.slice();
  let far = 0;
  plain.forEach((ob, k) => {
    rd.obstacles[k] = new Proxy(ob, {
      get(target, key) {
        const d = Math.hypot(target.x - ep.cars.x[0], target.y - ep.cars.y[0]);
        if ((key === 'x' || key === 'y') && d > 800) far++; // two of its 400 px cells
        return target[key];
      },
    });
  });
  for (let k = 0; k < 200 && ep.running > 0; k++) {
    expert(ep);
    simulation.stepEpisode(ep);
  }
  plain.forEach((ob, k) => (rd.obstacles[k] = ob));
  assert.ok(plain.length > 50 && ep.odometer[0] > 300, `${plain.length} obstacles, ${ep.odometer[0]} px driven`);
  assert.equal(far, 0, 'places of far obstacles read');
});

test('city expert: traffic that yields is traffic to it, so the two do not wait for each other', () => {
  // on these held-out routes the planner, keeping an adversary's wider margin from cars that stop
  // for it, stood until it timed out (before 2026-12-18)
  const nodeio = require('../cli/nodeio.js');
  for (const name of ['helsinki-r1000007-y', 'helsinki-r1000015-y']) {
    const run = references.measureAll([nodeio.loadTrack(name)], { seed: 1, expert: 'planner' }).expert.perTrack[0];
    assert.equal(run.status, 'finished', name);
  }
});
