'use strict';
// Beyond the paper: traffic that yields (adversary.js yield, a city route's -y). A car standing in its
// path is not driven into; the route, its traffic and its blocks are those of the plain route; the
// yielding cars count as traffic, not as adversaries.
const test = require('node:test');
const assert = require('node:assert/strict');
const simulation = require('../simulation.js');
const metrics = require('../eval/metrics.js');
const cityroutes = require('../city/cityroutes.js');
const nodeio = require('../cli/nodeio.js');
const diagnose = require('../eval/diagnose.js');
const { straightRoad, constantDriver } = require('./helpers.js');

test('yield: traffic coming up behind a car that stands still stops short of it; dummy traffic drives into it', () => {
  const road = (behaviour) => straightRoad({ traffic: [Object.assign({ along: 50, lane: 0, speed: 2 }, behaviour)] });
  const parked = constantDriver(0, 0);
  const dummy = diagnose.diagnoseRun(parked, road({}));
  assert.equal(dummy.status, 'crashed');
  const yielding = road({ behaviour: 'yield' });
  const r = diagnose.diagnoseRun(parked, yielding);
  assert.equal(r.cause, 'stalled', 'nothing hit the car');
  // it stopped behind the car, a little clear road between them
  const ep = simulation.createEpisode(yielding, { count: 1, net: parked.net, dropoutP: 0 });
  simulation.resetEpisode(ep, parked.genome, [0]);
  for (let s = 0; s < 200; s++) simulation.stepEpisode(ep);
  const a = ep.adversaries;
  assert.equal(a.speed[0], 0, 'stopped');
  const gap = Math.hypot(a.x[0] - ep.cars.x[0], a.y[0] - ep.cars.y[0]) - a.lengthPx;
  assert.ok(gap > 0 && gap < 30, `${gap} px of clear road`);
});

test('yield: the same route with -y has the same traffic, now yielding, and is named and parsed so', () => {
  const plain = nodeio.loadTrack('helsinki-r3000004');
  const y = nodeio.loadTrack('helsinki-r3000004-y');
  assert.equal(y.name, 'helsinki-r3000004-y');
  assert.deepEqual(cityroutes.parseName('helsinki-r3000004-t9-y-open'), {
    map: 'helsinki', seed: 3000004, level: 0, open: true, traffic: 9, yielding: true,
  });
  assert.equal(cityroutes.parseName('helsinki-r3000004-open').yielding, false);
  const strip = (v) => ({ along: v.along, speed: v.speed, n: v.path.length });
  assert.deepEqual(y.traffic.map(strip), plain.traffic.map(strip));
  assert.ok(y.traffic.every((v) => v.behaviour === 'yield') && plain.traffic.every((v) => !v.behaviour));
  assert.deepEqual(y.obstacles.map((o) => [o.x, o.y]), plain.obstacles.map((o) => [o.x, o.y]));
  assert.deepEqual(nodeio.expandTracks('helsinki:validation:2:y:open'), [
    'helsinki-r3000000-y-open', 'helsinki-r3000001-y-open',
  ]);
  const adv = nodeio.loadTrack('helsinki-r3000004-a2-y');
  const kinds = new Set(adv.traffic.map((v) => v.behaviour));
  assert.ok(kinds.has('yield') && kinds.size > 1, 'the adversaries keep their own behaviours');
});

test('yield: a yielding car met is a traffic encounter, not an adversary one', () => {
  const rd = straightRoad({ traffic: [{ along: 700, lane: 0, speed: 0.5, behaviour: 'yield' }] });
  const ep = simulation.createEpisode(rd, { count: 1, maxSteps: 3000 });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  ep.overrideIndex = 0;
  ep.override[0] = 1;
  ep.override[1] = 0; // straight on at full throttle: into the slow car ahead
  const m = metrics.runAndMeasure(ep)[0];
  assert.equal(m.status, 'crashed');
  assert.deepEqual([m.encounters, m.avoided, m.advEncounters], [1, 0, 0]);
});

test('yield: the page makes a -y route by name as Node does', () => {
  const session = require('../page/session.js');
  const s = session.createSession({ helsinki: nodeio.loadMap('helsinki').data }, { track: 'helsinki' });
  const data = session.trackData(s, 'helsinki-r3000004-y-open');
  const node = cityroutes.variant(nodeio.loadMap('helsinki').data, 3000004, 0, true, undefined, true);
  assert.deepEqual(data.traffic, node.traffic);
  assert.ok(data.traffic.every((v) => v.behaviour === 'yield'));
  assert.equal(data.route.open, true);
});
