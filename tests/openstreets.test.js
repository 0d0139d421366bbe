'use strict';
// Open streets (issue 17, route.open; city/navigate.js): no barriers, progress measured against the
// shortest drive to the destination from wherever the car is, wrong turns counted, the plan
// re-made after one, and the route readings following that plan.
const test = require('node:test');
const assert = require('node:assert/strict');
const road = require('../road.js');
const car = require('../car.js');
const sensor = require('../sensor.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const navigate = require('../city/navigate.js');
const onstreets = require('../city/onstreets.js');
const graphlib = require('../city/graph.js');
const nodeio = require('../cli/nodeio.js');
const metrics = require('../eval/metrics.js');
const { TrackError } = require('../formats/trackformat.js');
const { bothWays } = require('./helpers.js');

/** A ladder: start 0 (0, 0) up to junction 1 (0, −600), straight on to the destination 2
 * (0, −1200); at 1 a one-way street east to 3 (300, −600), then up to 4 (300, −1200) and west to 2. */
function ladder(route) {
  return {
    format: 'neuroevo-track',
    version: 1,
    name: 'ladder',
    graph: {
      nodes: [[0, 0], [0, -600], [0, -1200], [300, -600], [300, -1200]],
      edges: [
        { a: 0, b: 1, width: 80, lanes: 1 },
        { a: 1, b: 2, width: 80, lanes: 1 },
        { a: 1, b: 3, width: 80, lanes: 1, oneway: true },
        { a: 3, b: 4, width: 80, lanes: 1 },
        { a: 4, b: 2, width: 80, lanes: 1 },
      ],
    },
    route: Object.assign({ from: 0, to: 2 }, route),
  };
}

const UP = 0; // car.js: heading 0 is up (−y)
const EAST = -Math.PI / 2;

/** An episode of one parked car with route inputs, and a way to put the car at (x, y, heading)
 * and run steps there (the parked brain does not move it): enough for it to settle on the street
 * (navigate.DEFAULTS.settleSteps), and a step senses where the last one left the car, so the
 * readings are those of the new place. `progress` sets a
 * corridor car's route progress, which its readings follow (a teleported car crosses no gate). */
function teleportEpisode(rd) {
  const s = sensor.createSensor({ route: true });
  const net = network.createNetwork([s.inputs, 4, 2]);
  const ep = simulation.createEpisode(rd, { count: 1, sensor: s, net, stallSteps: 1000 });
  simulation.resetEpisode(ep, new Float64Array(net.size));
  const at = (x, y, heading, progress, steps) => {
    car.placeCar(ep.cars, 0, x, y, heading, ep.spec);
    if (progress !== undefined) ep.progress[0] = progress;
    const n = steps === undefined ? navigate.DEFAULTS.settleSteps + 1 : steps;
    for (let k = 0; k < n; k++) simulation.stepEpisode(ep);
    return Array.from(ep.readings.slice(s.routeBase, s.routeBase + 2));
  };
  return { ep, at };
}

test('the plan: shortest drive from every node to the destination, and its first street', () => {
  const rd = road.buildRoad(ladder({ open: true }), 'ladder.json');
  const nav = rd.nav;
  assert.deepEqual(Array.from(nav.toGo), [1200, 600, 0, 900, 300]);
  assert.deepEqual(Array.from(nav.nextEdge), [0, 1, -1, 3, 4]);
  assert.equal(navigate.toGoAt(nav, 2, 100), 200 + 900, 'on the one-way street: only on, not back');
  assert.equal(navigate.toGoAt(nav, 3, 100), 500 + 300, 'on a two-way street: the nearer way');
  assert.equal(navigate.toGoAt(nav, 3, 500), 100 + 300);
  assert.equal(navigate.offPlan(nav, 2, 1), true, 'east at the junction leaves the shortest way');
  assert.equal(navigate.offPlan(nav, 1, 1), false, 'straight on is the plan');
  assert.equal(navigate.offPlan(nav, 3, 3), false, 'from 3, up is the new plan');
  assert.equal(navigate.offPlan(nav, 2, 3), true, 'a one-way street driven against it');
  assert.equal(rd.navStartToGo - rd.routeLengthPx, 40, 'the destination is reached 40 px before its node');
  // the satnav's plan never turns round at a junction with another way out
  const arc = navigate.arcOf;
  assert.equal(nav.arcToGo[arc(0, true)], 600, 'arriving at 1 from the start: straight on');
  assert.equal(nav.arcToGo[arc(3, false)], 600 + 300, 'down 4 → 3: 3 has no other way out (one-way in), so back');
  assert.equal(nav.arcToGo[arc(4, false)], 600 + 900, 'east 2 → 4: not straight back, but down to 3 and round');
  const g = graphlib.createGraph(ladder().graph);
  assert.deepEqual(Array.from(graphlib.distancesTo(g, 4).toGo), [1500, 900, 300, 600, 0]);
});

test('open streets have no barriers; the corridor closes the side street', () => {
  const corridor = road.buildRoad(ladder(), 'ladder.json');
  const open = road.buildRoad(ladder({ open: true }), 'ladder.json');
  assert.ok(corridor.segKind.some((k) => k === 2), 'the corridor has barriers');
  assert.ok(!open.segKind.some((k) => k === 2), 'open streets have none');
  assert.equal(corridor.nav, null);
  assert.equal(open.routeLengthPx, corridor.routeLengthPx, 'the same route length, the same checkpoints');
  assert.equal(open.totalCheckpoints, corridor.totalCheckpoints);
});

test('a wrong turn is counted once, the plan is re-made from there, and the destination is reached', () => {
  const rd = road.buildRoad(ladder({ open: true }), 'ladder.json');
  const { ep, at } = teleportEpisode(rd);
  at(0, -300, UP);
  assert.equal(ep.progress[0], rd.navStartToGo - 900, 'progress: the drive to go, less');
  at(0, -600, UP); // the junction
  const atJunction = ep.progress[0];
  assert.equal(ep.wrongTurns[0], 0);
  // east into the one-way street: a wrong turn; from there the plan goes on east, then up
  const r = at(150, -600, EAST);
  assert.equal(ep.wrongTurns[0], 1);
  assert.equal(ep.progress[0], atJunction, 'driving away from the destination gains nothing');
  assert.ok(Math.abs(r[0]) < 1e-9, `60 px on along the street: straight ahead, got ${r[0]}`);
  const far = Math.atan2(30, 150) / Math.PI; // 180 px on: 30 px up the next street, to the left
  assert.ok(Math.abs(r[1] - far) < 1e-9, `the far reading: ${r[1]} against ${far}`);
  at(250, -600, EAST);
  assert.equal(ep.wrongTurns[0], 1, 'counted once per street');
  at(300, -900, UP); // the new plan's street: no wrong turn
  assert.equal(ep.wrongTurns[0], 1);
  assert.equal(ep.progress[0], rd.navStartToGo - 600, 'on the detour the drive to go falls again');
  at(150, -1200, -EAST); // west to the destination
  at(30, -1200, -EAST);
  assert.equal(ep.status[0], car.STATUS.FINISHED);
  assert.equal(ep.checkpoints[0], rd.totalCheckpoints);
  const m = metrics.carMetrics(metrics.createRecorder(ep), 0);
  assert.equal(m.wrongTurns, 1);
  assert.equal(metrics.summarize([m]).wrongTurns, 1);
});

test('a moment on another street is no wrong turn; the expert following the plan makes none', () => {
  const { ep, at } = teleportEpisode(road.buildRoad(ladder({ open: true }), 'ladder.json'));
  at(0, -300, UP);
  at(150, -600, EAST, undefined, navigate.DEFAULTS.settleSteps - 2); // not long enough to settle
  at(0, -900, UP);
  assert.equal(ep.wrongTurns[0], 0);
  const bc = require('../optimizers/bc.js');
  let wrong = 0;
  for (const name of nodeio.expandTracks('helsinki:validation:16:open')) {
    const rd = nodeio.loadTrack(name);
    const net = network.createNetwork('8-10-2');
    const e = simulation.createEpisode(rd, { count: 1, net, dropoutP: 0 });
    simulation.resetEpisode(e, new Float64Array(net.size), [0]);
    e.overrideIndex = 0;
    while (e.running > 0) {
      bc.expertControls(e, 0, e.override, 0, { blind: false });
      simulation.stepEpisode(e);
    }
    wrong += e.wrongTurns[0];
  }
  assert.equal(wrong, 0, 'forks at shallow angles and dual carriageways are not wrong turns');
});

test('a car that drifts off the plan without settling reads the plan it left; settled there, it re-plans', () => {
  const { ep, at } = teleportEpisode(road.buildRoad(ladder({ open: true }), 'ladder.json'));
  at(0, -300, UP);
  at(0, -600, UP); // the junction: the plan goes on up
  // 100 px into the one-way street east, heading east, not yet settled: the plan is still up from the
  // junction, 60 and 180 px up it, to the car's left and behind it (it was the street's own way on before)
  const r = at(100, -600, EAST, undefined, navigate.DEFAULTS.settleSteps - 2);
  const near = Math.atan2(60, -100) / Math.PI;
  const far = Math.atan2(180, -100) / Math.PI;
  assert.ok(Math.abs(r[0] - near) < 1e-9, `the near reading: ${r[0]} against ${near}`);
  assert.ok(Math.abs(r[1] - far) < 1e-9, `the far reading: ${r[1]} against ${far}`);
  assert.equal(ep.wrongTurns[0], 0);
  const placed = onstreets.planPlace(ep, 0);
  assert.deepEqual([placed[1] === 0 ? 1 : 0, placed[2]], [1, 1], 'the plan drawn from the junction, up the street');
  // settled on it (a wrong turn): the plan is re-made from there, on along the street
  const s = at(100, -600, EAST);
  assert.equal(ep.wrongTurns[0], 1);
  assert.ok(Math.abs(s[0]) < 1e-9, `re-planned, 60 px on along the street: straight ahead, got ${s[0]}`);
});

test('on the plan the route readings match the corridor\'s; turned round, the plan goes on to the dead end', () => {
  const open = teleportEpisode(road.buildRoad(ladder({ open: true }), 'ladder.json'));
  const corridor = teleportEpisode(road.buildRoad(ladder(), 'ladder.json'));
  for (const y of [-100, -400, -500]) {
    const a = open.at(0, y, UP);
    const b = corridor.at(0, y, UP, -y - corridor.ep.road.startAlong);
    for (let k = 0; k < 2; k++) assert.ok(Math.abs(a[k] - b[k]) < 1e-9, `y ${y}, reading ${k}: ${a[k]} / ${b[k]}`);
  }
  // turned round on the first street: the satnav plans on to its dead end and back, not a turn on
  // the spot, so the readings look ahead
  const back = open.at(0, -300, Math.PI);
  assert.ok(Math.abs(back[0]) < 1e-9 && Math.abs(back[1]) < 1e-9, `on to the dead end: ${back}`);
  const nav = open.ep.road.nav;
  assert.equal(navigate.planToGo(nav, 0, 300, false), 300 + 600 + 600);
  assert.equal(navigate.planToGo(nav, 0, 300, true), 300 + 600);
  assert.equal(open.ep.wrongTurns[0], 0, 'turning round on the same street is no wrong turn');
});

test('evaluate.js\'s table gives the wrong turns and the detour on open streets, none on a corridor', () => {
  const measure = require('../eval/measure.js');
  const brain = { net: network.createNetwork('8-10-2'), genome: new Float64Array(112), meta: { sensor: {} } };
  brain.genome[110] = 3; // straight on at full throttle: up the ladder to the destination
  const open = measure.measureBrain(brain, [road.buildRoad(ladder({ open: true }), 'ladder.json')]);
  assert.equal(open.perTrack[0].status, 'finished');
  assert.match(measure.table(open), /open streets: 0 wrong turns, 0\.00 per km driven; detour -?\d+\.\d m/);
  const corridor = measure.measureBrain(brain, [road.buildRoad(ladder(), 'ladder.json')]);
  assert.doesNotMatch(measure.table(corridor), /open streets/);
});

test('route.open is checked: a bad value, via stops, or closed side streets are refused naming the field', () => {
  const refused = (route, re) => {
    assert.throws(
      () => road.buildRoad(ladder(route), 'ladder.json'),
      (e) => e instanceof TrackError && /ladder\.json/.test(e.message) && re.test(e.message),
    );
  };
  refused({ open: 'yes' }, /route\.open.*expected true or false/);
  refused({ open: true, via: [3] }, /route\.open.*one destination/);
  refused({ open: true, closeSideStreets: true }, /route\.open.*closeSideStreets is true/);
});

test('open routes by name (MAP-rSEED-open, MAP:POOL:N:open) train alike on one thread and two workers', async () => {
  assert.deepEqual(nodeio.expandTracks('helsinki:test:2:open'), ['helsinki-r1000000-open', 'helsinki-r1000001-open']);
  assert.deepEqual(nodeio.expandTracks('helsinki:test:1:a2:open'), ['helsinki-r1000000-a2-open']);
  assert.ok(nodeio.isDrawnName('helsinki-r5-a1-open'));
  const roads = [nodeio.loadTrack('helsinki-r1-open')];
  assert.ok(roads[0].nav !== null && /open streets/.test(roads[0].title));
  const opts = { seed: 5, populationSize: 12, maxGenerations: 2, shape: [10, 10, 2], sensor: { route: true } };
  const r = await bothWays(roads, opts);
  assert.deepEqual(r.two, r.one);
});

test('path deviation on open streets is from the lanes of the street the car is on, not the first route', () => {
  // the car drives east along the one-way street 1 → 3 (80 px wide, 1 lane), off the first route
  // (straight up from 0): 20 px right of that street's centre is half of its half-width
  for (const [offset, want] of [
    [0, 0],
    [20, 50],
  ]) {
    const rd = road.buildRoad(ladder({ open: true }), 'ladder.json');
    const ep = simulation.createEpisode(rd, { count: 1, stallSteps: 1000 });
    simulation.resetEpisode(ep, new Float64Array(ep.net.size));
    car.placeCar(ep.cars, 0, 60, -600 + offset, EAST, ep.spec);
    ep.overrideIndex = 0;
    ep.override[0] = 1;
    ep.override[1] = 0;
    const rec = metrics.createRecorder(ep);
    for (let k = 0; k < 60; k++) {
      simulation.stepEpisode(ep);
      metrics.observe(rec);
    }
    assert.equal(ep.status[0], car.STATUS.RUNNING);
    assert.ok(ep.cars.x[0] > 150, `the car drove east: x ${ep.cars.x[0]}`);
    const m = metrics.carMetrics(rec, 0);
    assert.ok(Math.abs(m.pathDeviation - want) < 1e-6, `offset ${offset}: ${m.pathDeviation} against ${want}`);
  }
});
