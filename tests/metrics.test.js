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

test('a car that drives the route straight and clean: 100 % success, navigation 1, efficiency 100 %', () => {
  const rd = straightRoad();
  const { ep, m } = drive(rd, () => [1, 0]);
  assert.equal(m.status, 'finished');
  assert.equal(m.successRate, 100); // Eq. 16
  assert.equal(m.navigationScore, 1); // Eq. 17: no violation
  // Eq. 18: every px driven advanced the route (the last step overshoots the finish)
  assert.ok(Math.abs(m.efficiency - 100) < 0.05, `${m.efficiency}`);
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
  // full throttle; at step 120 (the block in sight since about step 90) steer left, too late to clear it
  const { ep, m } = drive(rd, (t) => (t < 120 ? [1, 0] : [1, 0.3]));
  assert.equal(m.status, 'crashed');
  assert.equal(m.successRate, (100 * ep.checkpoints[0]) / rd.totalCheckpoints);
  assert.ok(m.successRate > 0 && m.successRate < 100);
  assert.equal(m.encounters, 1);
  assert.equal(m.avoided, 0);
  // the block came within 150 px + half its length at step s; θ changed on the car's 121st step
  const seenStep = rec2SeenStep(rd);
  assert.ok(seenStep > 60 && seenStep < 120, `seen at ${seenStep}`);
  assert.ok(
    Math.abs(m.obstacleResponseS - (121 - seenStep) / 60) < 1e-9,
    `${m.obstacleResponseS} vs ${(121 - seenStep) / 60}`,
  );
});

/** The step at which the block first came within range, replayed the same way. */
function rec2SeenStep(rd) {
  const ep = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  ep.overrideIndex = 0;
  ep.override[0] = 1;
  for (;;) {
    simulation.stepEpisode(ep);
    if (Math.abs(ep.cars.y[0] - -600) <= 150 + 10) return ep.steps[0];
  }
}

test('driving past an obstacle in the other lane counts as an avoided encounter', () => {
  const { m } = drive(road2(), () => [1, 0]);
  assert.equal(m.status, 'finished');
  assert.equal(m.encounters, 1, JSON.stringify(m));
  assert.equal(m.avoided, 1);
});

function road2() {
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
      obstacles: [{ along: 700, offsetPx: 50, w: 40, h: 20 }], // the block in the other lane
    },
    'wide.json',
  );
}

test('brushing the border k steps in a row: navigation score 1 − k / steps (Eq. 17)', () => {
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
  assert.equal(m.navigationScore, 1 - 50 / 100);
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
