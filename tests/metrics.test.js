'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const simulation = require('../simulation.js');
const metrics = require('../eval/metrics.js');
const { straightRoad } = require('./helpers.js');

/** One car on rd driven by a control function of the step (the KEYS override path). */
function drive(rd, controlAt, options) {
  const ep = simulation.createEpisode(rd, Object.assign({ count: 1 }, options || {}));
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  ep.overrideIndex = 0;
  const rec = metrics.createRecorder(ep);
  while (ep.running > 0) {
    const c = controlAt(ep.time, ep);
    ep.override[0] = c[0];
    ep.override[1] = c[1];
    simulation.stepEpisode(ep);
    metrics.observe(rec);
  }
  return { ep, m: metrics.carMetrics(rec, 0) };
}

test('a car that drives the route straight and clean: 100 % success, navigation 1, efficiency near 100 %', () => {
  const rd = straightRoad();
  const { ep, m } = drive(rd, () => [1, 0]);
  assert.equal(m.status, 'finished');
  assert.equal(m.successRate, 100); // Eq. 16
  assert.equal(m.navigationScore, 1); // Eq. 17 with teeth: the whole route, no violation
  // Eq. 18 with teeth: the quickest possible time (route / top speed) over the time taken; only
  // the start from standstill costs anything
  const optimal = rd.routeLengthPx / ep.spec.maxSpeedPx;
  assert.ok(Math.abs(m.efficiency - (100 * optimal) / ep.steps[0]) < 1e-9, `${m.efficiency}`);
  assert.ok(m.efficiency > 95 && m.efficiency < 100, `${m.efficiency}`);
  // the paper's actual / optimal distance: 1 when every px driven advanced the route
  assert.ok(Math.abs(m.distanceRatio - 1) < 0.01, `${m.distanceRatio}`);
  assert.ok(Math.abs(m.completionTimeS - ep.steps[0] / 60) < 1e-12);
  assert.ok(m.pathDeviation < 1e-9, `${m.pathDeviation}`); // on the lane centre (1 lane: the centre line)
  assert.equal(m.encounters, 0);
});

test('a car that drives 25 px right of the centre deviates by half of the half-width', () => {
  const rd = straightRoad({ start: { along: 200 } });
  const ep = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  ep.cars.x[0] = 25;
  ep.cars.px[0] = 25; // road width 100, half-width 50
  ep.overrideIndex = 0;
  ep.override[0] = 1;
  ep.override[1] = 0;
  const rec = metrics.createRecorder(ep);
  for (let k = 0; k < 100; k++) {
    simulation.stepEpisode(ep);
    metrics.observe(rec);
  }
  const m = metrics.carMetrics(rec, 0);
  assert.ok(Math.abs(m.pathDeviation - 50) < 1e-9, `${m.pathDeviation}`);
});

test(
  'a car that crashes into an obstacle at a known step: partial success, a failed encounter, its ' +
    'response time',
  () => {
  const rd = straightRoad({ obstacles: [{ along: 600, w: 40, h: 20 }] }); // near face 390 px ahead of the start
  // full throttle; at step 120 (a ray has seen the block since about step 113) brake for 5 steps: too little
  const { ep, m } = drive(rd, (t) => (t < 120 || t >= 125 ? [1, 0] : [-1, 0]));
  assert.equal(m.status, 'crashed');
  assert.equal(m.successRate, (100 * ep.checkpoints[0]) / rd.totalCheckpoints);
  assert.ok(m.successRate > 0 && m.successRate < 100);
  assert.equal(m.encounters, 1);
  assert.equal(m.avoided, 0);
  // the crash step and the steps not driven count against navigation: it drove part of the route
  assert.ok(m.navigationScore > 0 && m.navigationScore < 0.5, `${m.navigationScore}`);
  assert.equal(m.efficiency, 0, 'an unfinished route is not efficient');
  // a ray saw the block in the car's lane at step s; the car's 121st step took 0.25 px/step off its
  // speed: the response (braking)
  const seenStep = rec2SeenStep(rd);
  assert.ok(seenStep > 60 && seenStep < 120, `seen at ${seenStep}`);
  assert.ok(Math.abs(m.obstacleResponseS - (121 - seenStep) / 60) < 1e-9, `${m.obstacleResponseS}`);
  assert.equal(m.unanswered, 0);
});

test('easing the throttle from 1 to 0.5 holds top speed: no answer to the block ahead', () => {
  // the paper's throttle is an acceleration: 0.5 · 0.2 px/step² outweighs the 0.05 of friction
  const rd = straightRoad({ obstacles: [{ along: 600, w: 40, h: 20 }] });
  const { ep, m } = drive(rd, (t) => (t < 120 ? [1, 0] : [0.5, 0])); // seen at about step 113
  assert.equal(m.status, 'crashed');
  assert.equal(ep.cars.speed[0], ep.spec.maxSpeedPx - ep.spec.frictionPerStep, 'the speed never fell');
  assert.deepEqual([m.encounters, m.avoided, m.unanswered], [1, 0, 1]);
  assert.equal(m.obstacleResponseS, null);
});

test('holding the lane into a block: a failed encounter without a response; braking for it: a response', () => {
  const rd = straightRoad({ obstacles: [{ along: 600, w: 40, h: 20 }] });
  const blind = drive(rd, () => [1, 0]).m;
  assert.equal(blind.status, 'crashed');
  assert.deepEqual([blind.encounters, blind.avoided, blind.unanswered], [1, 0, 1]);
  assert.equal(blind.obstacleResponseS, null);
  // brake once the block is close, and stop short of it: met, answered, never passed (left out)
  const careful = drive(rd, (t, ep) => (ep.cars.y[0] < -380 ? [-1, 0] : [1, 0]), { maxSteps: 600 });
  assert.notEqual(careful.m.status, 'crashed');
  assert.equal(careful.m.encounters, 0, 'stopped short: not passed, so not counted');
});

test('parked for the whole budget: no progress, navigation 0, efficiency 0', () => {
  const rd = straightRoad();
  const { m } = drive(rd, () => [0, 0]);
  assert.equal(m.status, 'timeout');
  assert.deepEqual([m.successRate, m.navigationScore, m.efficiency, m.distanceRatio], [0, 0, 0, null]);
});

/** The step at which the block first came within range, replayed the same way. */
function rec2SeenStep(rd) {
  const ep = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  ep.overrideIndex = 0;
  ep.override[0] = 1;
  const rec = metrics.createRecorder(ep);
  for (;;) {
    simulation.stepEpisode(ep);
    metrics.observe(rec);
    if (rec.seenAt[0] >= 0) return rec.seenAt[0];
  }
}

test('driving past an obstacle in the other lane is no encounter: it never blocked the car', () => {
  const { m } = drive(road2(), () => [1, 0]);
  assert.equal(m.status, 'finished');
  assert.equal(m.encounters, 0, JSON.stringify(m));
  assert.equal(m.avoided, 0);
});

test('changing lane around a block in its own lane: an avoided encounter, answered, and no deviation', () => {
  const rd = road2({ offsetPx: -50 }); // the block in the car's own lane
  // hold the left lane (x = −50) until a ray has seen the block ahead (180 px before it), then the right one
  const { m } = drive(rd, (t, ep) => {
    const target = ep.cars.y[0] > -520 ? -50 : 50;
    return [1, Math.max(-1, Math.min(1, 0.03 * (ep.cars.x[0] - target) - 2 * ep.cars.angle[0]))];
  });
  assert.equal(m.status, 'finished', JSON.stringify(m));
  assert.deepEqual([m.encounters, m.avoided], [1, 1]);
  assert.ok(m.obstacleResponseS !== null && m.obstacleResponseS < 1, `${m.obstacleResponseS}`);
  assert.ok(m.pathDeviation < 25, `the lane change is not counted as deviation: ${m.pathDeviation}`);
});

function road2(block) {
  return require('../road.js').buildRoad(
    {
      format: 'neuroevo-track',
      version: 1,
      name: 'wide',
      roads: [
        {
          points: [
            [0, 0],
            [0, -3000],
          ],
          width: 200,
          lanes: 2,
        },
      ],
      start: { along: 200, lane: 0 },
      obstacles: [Object.assign({ along: 700, offsetPx: 50, w: 40, h: 20 }, block)], // the other lane by default
    },
    'wide.json',
  );
}

test('brushing the border k steps in a row: (1 − k / steps) × the share of the route driven (Eq. 17)', () => {
  const rd = straightRoad();
  const ep = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  ep.cars.x[0] = 28;
  ep.cars.px[0] = 28; // side at 43: 7 px from the border, inside the 10 px margin
  ep.overrideIndex = 0;
  ep.override[0] = 1;
  const rec = metrics.createRecorder(ep);
  for (let k = 0; k < 50; k++) {
    simulation.stepEpisode(ep);
    metrics.observe(rec);
  }
  ep.cars.x[0] = 0; // back to the centre for 50 more steps
  for (let k = 0; k < 50; k++) {
    simulation.stepEpisode(ep);
    metrics.observe(rec);
  }
  const m = metrics.carMetrics(rec, 0);
  assert.equal(m.violations, 50);
  const share = ep.progress[0] / rd.routeLengthPx;
  assert.ok(share > 0 && share < 1);
  assert.ok(Math.abs(m.navigationScore - (1 - 50 / 100) * share) < 1e-12, `${m.navigationScore}`);
});

test('summaries: rates over episodes and outcome shares that sum to 1', () => {
  const list = [
    {
      status: 'finished',
      successRate: 100,
      navigationScore: 1,
      efficiency: 98,
      completionTimeS: 20,
      pathDeviation: 10,
      encounters: 2,
      avoided: 2,
      obstacleResponseS: 0.5,
      checkpoints: 10,
      totalCheckpoints: 10,
    },
    {
      status: 'crashed',
      successRate: 50,
      navigationScore: 0.9,
      efficiency: 90,
      completionTimeS: null,
      pathDeviation: 20,
      encounters: 2,
      avoided: 1,
      obstacleResponseS: null,
      checkpoints: 5,
      totalCheckpoints: 10,
    },
  ];
  const s = metrics.summarize(list);
  assert.equal(s.successRate, 75);
  assert.equal(s.completionTimeS, 20); // only finishers have a time
  assert.equal(s.collisionAvoidance, 75);
  assert.equal(s.obstacleResponseS, 0.5);
  assert.equal(
    Object.values(s.outcomes).reduce((x, y) => x + y, 0),
    1,
  );
});

test('the recorder looks at the obstacles near the car only, and measures as if it looked at every object', () => {
  const nodeio = require('../cli/nodeio.js');
  const sensor = require('../sensor.js');
  const path = require('path');
  const brain = nodeio.readBrain(path.join(__dirname, '..', 'reports', 'city', 'city-brain-1.json'));
  const sens = sensor.createSensor(sensor.settingsOf(brain.meta.sensor, brain.net.nIn));
  const roads = nodeio.expandTracks('helsinki:validation:5:a2,kamppi:validation:3').map(nodeio.loadTrack);
  let met = 0;
  let crashed = 0;
  for (const rd of roads) {
    const ep = simulation.createEpisode(rd, { count: 1, net: brain.net, sensor: sens, dropoutP: 0 });
    simulation.resetEpisode(ep, brain.genome, [0]);
    const near = metrics.createRecorder(ep);
    const all = metrics.createRecorder(ep, { everyObject: true });
    while (ep.running > 0 && ep.time < ep.maxSteps) {
      simulation.stepEpisode(ep);
      metrics.observe(near);
      metrics.observe(all);
    }
    assert.deepEqual(metrics.carMetrics(near, 0), metrics.carMetrics(all, 0), rd.name);
    assert.deepEqual(near.contact, all.contact, `${rd.name}: the crash charged to the same object`);
    met += near.met[0].length;
    if (ep.status[0] === simulation.STATUS.CRASHED) crashed++;
  }
  assert.ok(met >= 5 && crashed >= 1, `objects met ${met}, crashes ${crashed}: the comparison saw both`);
  // a car on a Helsinki route with its 87 parked cars and blocks: on a step the recorder reads the
  // place of none farther than two of its cells (it read all of them on every step before)
  const rd = nodeio.loadTrack('helsinki-r2000000');
  const ep = simulation.createEpisode(rd, { count: 1, net: brain.net, sensor: sens, dropoutP: 0 });
  simulation.resetEpisode(ep, brain.genome, [0]);
  const rec = metrics.createRecorder(ep);
  let observing = false;
  let far = 0;
  const plain = rd.obstacles.slice();
  const cell = sens.rayLengthPx + Math.max(...plain.map((ob) => ob.h / 2)) + 1; // the farthest one is met from
  rd.obstacles.forEach((ob, k) => {
    rd.obstacles[k] = new Proxy(ob, {
      get(target, key) {
        const d = Math.hypot(target.x - ep.cars.x[0], target.y - ep.cars.y[0]);
        if (observing && (key === 'x' || key === 'y') && d > 2 * cell) far++;
        return target[key];
      },
    });
  });
  for (let k = 0; k < 120 && ep.running > 0; k++) {
    simulation.stepEpisode(ep);
    observing = ep.status[0] !== simulation.STATUS.CRASHED; // a crash step looks at all (the nearest)
    metrics.observe(rec);
    observing = false;
  }
  assert.ok(rd.obstacles.length > 50, `${rd.obstacles.length} obstacles`);
  plain.forEach((ob, k) => (rd.obstacles[k] = ob));
  assert.equal(far, 0, 'places of far obstacles read while observing');
});
