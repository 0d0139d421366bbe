'use strict';
// Driving a city route: traffic on the graph, near misses and tailgating, collision feedback, the
// urban evaluation and the curriculum from the oval. The routes themselves: cityroutes.test.js.
const test = require('node:test');
const assert = require('node:assert/strict');
const path = require('path');
const { execFileSync } = require('child_process');
const road = require('../road.js');
const simulation = require('../simulation.js');
const fitness = require('../fitness.js');
const network = require('../network.js');
const nodeio = require('../cli/nodeio.js');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const metrics = require('../eval/metrics.js');
const utils = require('../utils.js');
const car = require('../car.js');
const { straightRoad, cityPlus, constantBrain } = require('./helpers.js');

test('traffic on a city map follows a route of its own on the right half and starts it again at the end', () => {
  const rd = road.buildRoad(cityPlus({ traffic: [{ from: 4, to: 1, along: 0, speed: 10 }] }), 'plus.json');
  const ep = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  const t = ep.traffic;
  assert.deepEqual([t.x[0], t.y[0]], [-900, 30], 'eastbound on the west arm: right is south (+y)');
  for (let s = 0; s < 100; s++) simulation.stepEpisode(ep); // 1000 px: past the centre, heading north
  assert.ok(Math.abs(t.x[0] - 30) < 1e-9 && t.y[0] < 0, `at ${t.x[0]}, ${t.y[0]}`);
  for (let s = 0; s < 90; s++) simulation.stepEpisode(ep); // 1800 px is the end: started again
  assert.ok(t.x[0] < -800, `started again at ${t.x[0]}`);
});

/** A car of brain genome g on the plus (the route north from the south arm, its start at 30, 860) with one
 * vehicle on the south arm's northbound lane from node 3 (30, 900) to the centre: 900 px, looping. */
function restartOnPlus(g, along, extra) {
  const traffic = [Object.assign({ from: 3, to: 0, along, speed: 10 }, extra)];
  const rd = road.buildRoad(cityPlus({ traffic }), 'plus.json');
  const ep = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(ep, g, [0]);
  return ep;
}

test('a vehicle that starts its path again next to a car is not there for it until they are 100 px apart', () => {
  for (const extra of [{}, { behaviour: 'yield' }]) {
    // parked at the start, 40 px ahead of where the vehicle's path starts; it starts again on step 1
    const ep = restartOnPlus(constantBrain(0, 0), 895, extra);
    const per = extra.behaviour ? 'advGhost' : 'ghost';
    simulation.stepEpisode(ep);
    assert.equal(ep.status[0], simulation.STATUS.RUNNING, `${per}: the car was hit (${ep.endHit[0]})`);
    assert.equal(ep.world[per][0], 1, `${per}: a ghost to the car`);
    assert.ok(!ep.rayKinds.includes(3), 'no ray sees it');
    const changes = []; // [step, ghost or not] whenever it changes
    for (let was = 1; ep.time < 200 && ep.status[0] === simulation.STATUS.RUNNING; ) {
      simulation.stepEpisode(ep);
      if (ep.world[per][0] !== was) changes.push([ep.time, (was = ep.world[per][0])]);
    }
    assert.equal(ep.status[0], simulation.STATUS.RUNNING, `${per}: still driving after 200 steps`);
    if (extra.behaviour) continue; // traffic that yields stops behind the parked car: the pair stays near
    // 100 px apart after 14 steps at 10 px a step; it starts again once past 900 px, every 91 steps
    const want = [[15, 0], [92, 1], [106, 0], [183, 1], [197, 0]];
    assert.deepEqual(changes, want, 'a ghost from each restart until 100 px away');
  }
});

test('a vehicle that starts its path again away from the car, or is placed on it, is solid', () => {
  // full throttle north: 110 px up the road when the vehicle starts again behind it at 10 px a step
  const far = restartOnPlus(constantBrain(5, 0), 500, {});
  while (far.status[0] === simulation.STATUS.RUNNING && far.time < 120) simulation.stepEpisode(far);
  assert.equal(far.endHit[0], car.HIT.TRAFFIC, `ended ${far.status[0]} at step ${far.time}`);
  assert.ok(far.time > 45 && far.time < 80, `hit from behind after its restart on step 41, at step ${far.time}`);
  const placed = restartOnPlus(constantBrain(0, 0), 0, {}); // placed 40 px behind the car at the start
  simulation.stepEpisode(placed);
  assert.equal(placed.endHit[0], car.HIT.TRAFFIC, 'a vehicle placed on the car is hit: only a restart makes a ghost');
});

test('near misses count steps with an obstacle or traffic car within nearMissPx of the body along a ray', () => {
  const run = (offsetPx) => {
    const rd = straightRoad({
      roads: [
        {
          points: [
            [0, 0],
            [0, -2000],
          ],
          width: 200,
          lanes: 1,
        },
      ],
      obstacles: [{ along: 500, offsetPx, w: 30, h: 30 }],
    });
    const ep = simulation.createEpisode(rd, { count: 1, maxSteps: 200 });
    simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
    ep.overrideIndex = 0;
    ep.override[0] = 1;
    ep.override[1] = 0; // straight ahead at full throttle
    simulation.runEpisode(ep);
    return ep;
  };
  const close = run(38);
  const far = run(80);
  assert.equal(close.status[0], simulation.STATUS.TIMEOUT, 'it passes without touching');
  assert.ok(close.nearMisses[0] > 0, 'passing 8 px from an obstacle is a near miss');
  assert.equal(far.nearMisses[0], 0, 'passing 50 px away is not');
  assert.ok(close.violations[0] === far.violations[0], 'obstacles are not boundary violations');
});

test('tailgating (beyond the paper): steps with a vehicle in the path nearer than headwaySteps at the speed', () => {
  // one stopped car 300 px ahead, in the driven lane or in the next one (2 lanes of 50 px)
  const run = (lane, throttle) => {
    const points = [
      [0, 0],
      [0, -2000],
    ];
    const roads = [{ points, width: 100, lanes: 2 }];
    const rd = straightRoad({ roads, traffic: [{ along: 500, lane, speed: 0 }], start: { along: 200, lane: 0 } });
    const ep = simulation.createEpisode(rd, { count: 1, maxSteps: 400 });
    simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
    ep.overrideIndex = 0;
    ep.override[0] = throttle;
    ep.override[1] = 0; // straight ahead
    const seen = [];
    while (ep.running > 0 && ep.time < ep.maxSteps) {
      simulation.stepEpisode(ep);
      seen.push(ep.tailgating[0]);
    }
    return { ep, seen };
  };
  const ahead = run(0, 1);
  assert.equal(ahead.ep.status[0], simulation.STATUS.CRASHED, 'it drives into the stopped car');
  const n = ahead.ep.tailgating[0];
  assert.ok(n > 0 && n < 40, `a few steps before the crash are tailgating (${n})`);
  assert.equal(ahead.seen.indexOf(1), ahead.seen.length - n - 1, 'on every step from the first to the crash');
  const beside = run(1, 1);
  assert.equal(beside.ep.tailgating[0], 0, 'passing a car in the next lane is not tailgating');
  const parked = run(0, 0);
  assert.equal(parked.ep.tailgating[0], 0, 'standing still behind it is not');
});

test('collision feedback takes crashPenalty from a crash and weighs near-miss steps per mille of the budget', () => {
  const T = simulation.STATUS.TIMEOUT;
  const ep = {
    count: 4,
    road: { totalCheckpoints: 10, routeLengthPx: 1000 },
    maxSteps: 1000,
    stallSteps: 300,
    checkpoints: [5, 5, 5, 5],
    disciplined: [500, 500, 500, 500],
    steps: [200, 200, 200, 200],
    violations: [0, 0, 0, 0],
    status: [T, simulation.STATUS.CRASHED, T, T],
    nearMisses: [0, 0, 50, 0],
    sinceCheckpoint: [20, 0, 20, 300],
  };
  const plain = fitness.scoreEpisode(ep, new Float64Array(4), 0);
  const fb = fitness.scoreEpisode(ep, new Float64Array(4), 0, { collisionFeedback: true });
  assert.equal(plain[0], plain[1], 'Eq. 7 alone does not see the crash');
  assert.equal(fb[0], plain[0], 'a car that ran out of budget while still scoring pays nothing');
  assert.ok(Math.abs(plain[1] - fb[1] - fitness.DEFAULTS.crashPenalty) < 1e-9);
  assert.ok(Math.abs(plain[2] - fb[2] - (fitness.DEFAULTS.nearMissWeight * 1000 * 50) / 1000) < 1e-9);
  assert.ok(
    Math.abs(plain[3] - fb[3] - fitness.DEFAULTS.crashPenalty) < 1e-9,
    'a stalled car pays as a crash (stallIsCrash)',
  );
  ep.tailgating = [0, 0, 0, 40];
  const weight0 = fitness.scoreEpisode(ep, new Float64Array(4), 0, { collisionFeedback: true });
  assert.deepEqual(weight0, fb, 'weight 0: no term');
  const tail = fitness.scoreEpisode(ep, new Float64Array(4), 0, { collisionFeedback: true, headwayWeight: 2 });
  assert.ok(Math.abs(fb[3] - tail[3] - (2 * 1000 * 40) / 1000) < 1e-9, 'headwayWeight · 1000 · steps / budget');
  assert.deepEqual(tail.slice(0, 3), fb.slice(0, 3));
  const noStall = fitness.scoreEpisode(ep, new Float64Array(4), 0, { collisionFeedback: true, stallIsCrash: false });
  assert.equal(noStall[3], plain[3]);
  const rd = road.buildRoad(cityPlus(), 'plus.json');
  assert.equal(trainer.feedbackOn(trainer.DEFAULTS, rd), true, 'on for city tracks by default');
  assert.equal(trainer.feedbackOn(trainer.DEFAULTS, straightRoad()), false, 'off on circuits (Eq. 7 as written)');
});

test('an urban evaluation: the metrics of Table 3 on held-out Helsinki routes, through evaluate.js', () => {
  const dir = require('fs').mkdtempSync(path.join(require('os').tmpdir(), 'city-'));
  const net = network.createNetwork('8-10-2');
  const genome = network.initGenome(net, utils.createRng(5));
  const file = path.join(dir, 'brain.json');
  require('fs').writeFileSync(file, JSON.stringify(network.toJSON(net, genome, {})));
  const out = JSON.parse(
    execFileSync(
      process.execPath,
      [
        path.join(__dirname, '..', 'cli', 'evaluate.js'),
        '--brain',
        file,
        '--tracks',
        'helsinki:test:2,helsinki:heldout:1',
        '--json',
      ],
      { encoding: 'utf8' },
    ),
  );
  assert.deepEqual(
    out.perTrack.map((t) => t.track),
    ['helsinki-r1000000', 'helsinki-r1000001', 'helsinki-r2000000'],
  );
  for (const t of out.perTrack) {
    assert.ok(t.totalCheckpoints > 10);
    assert.ok(t.successRate >= 0 && t.successRate <= 100);
    assert.ok(t.navigationScore >= 0 && t.navigationScore <= 1);
  }
  assert.equal(out.summary.episodes, 3);
});

test('cars learn to drive a Helsinki route from a brain evolved on the oval (curriculum)', () => {
  const oval = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 3, maxGenerations: 10 });
  while (!oval.stopped) trainer.step(oval);
  const rd = nodeio.loadTrack('helsinki-r1');
  const city = trainer.createTrainer([rd], { seed: 3, maxGenerations: 12, initGenome: oval.best.genome });
  const first = trainer.step(city);
  let last = first;
  while (!city.stopped) last = trainer.step(city);
  assert.ok(
    first.maxCheckpoints < rd.totalCheckpoints / 2,
    `the oval brain alone gets ${first.maxCheckpoints} of ${rd.totalCheckpoints} checkpoints`,
  );
  assert.equal(last.maxCheckpoints, rd.totalCheckpoints);
  assert.ok(last.finished >= 10, `${last.finished} cars finish the route in generation 12`);
  const ep = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(ep, finalchoice.finalBest(city).genome, [0]);
  const m = metrics.runAndMeasure(ep)[0];
  assert.equal(m.status, 'finished', 'the saved brain drives the route to its destination');
});
