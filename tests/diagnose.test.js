'use strict';
// Issue 16: why a run failed (eval/diagnose.js): what it hit, whether and when a ray saw it, how it
// left the road, and the bend radius it was on.
const test = require('node:test');
const assert = require('node:assert/strict');
const road = require('../road.js');
const diagnose = require('../eval/diagnose.js');
const { straightRoad, constantDriver: constantBrain } = require('./helpers.js');

test('diagnose: a car that holds full throttle into a block in its lane crashes into an obstacle it saw', () => {
  const rd = straightRoad({ obstacles: [{ along: 600, w: 80, h: 20 }] });
  const r = diagnose.diagnoseRun(constantBrain(3, 0), rd);
  assert.equal(r.status, 'crashed');
  assert.equal(r.cause, 'crash: obstacle seen, not answered');
  assert.equal(r.hit.object, 'obstacle');
  assert.ok(r.hit.seen && r.hit.seenDistPx > 0 && r.hit.seenDistPx <= 150, JSON.stringify(r.hit));
  assert.ok(r.hit.stepsFromSight > 0);
  assert.ok(r.endSpeed > 0.9, `at ${r.endSpeed} of top speed`);
  assert.ok(r.routeShare > 0 && r.routeShare < 0.5);
  assert.equal(r.bendPx, Infinity, 'a straight road has no bend');
});

test('diagnose: a narrow block dead ahead falls between the two middle rays and is seen late', () => {
  // 8 rays over 180°: the middle two are ±12.9° off the heading, 40 px apart 89 px ahead
  const rd = straightRoad({ obstacles: [{ along: 600, w: 40, h: 20 }] });
  const r = diagnose.diagnoseRun(constantBrain(3, 0), rd);
  assert.equal(r.cause, 'crash: obstacle seen late');
  assert.ok([3, 4].includes(r.hit.ray), `ray ${r.hit.ray}`);
  assert.ok(Math.abs(r.hit.seenDistPx - 20 / Math.tan((Math.PI / 7) / 2)) < 5, `${r.hit.seenDistPx}`);
});

test('diagnose: a parked car stalls; one steering hard leaves the road on that side', () => {
  const rd = straightRoad();
  assert.equal(diagnose.diagnoseRun(constantBrain(0, 0), rd).cause, 'stalled');
  const right = diagnose.diagnoseRun(constantBrain(3, 3), rd);
  const left = diagnose.diagnoseRun(constantBrain(3, -3), rd);
  assert.equal(right.cause, 'off-road: on a straight');
  assert.equal(left.cause, 'off-road: on a straight');
  assert.notEqual(right.side, left.side);
  const d = diagnose.diagnoseBrain(constantBrain(0, 0), [rd, rd]);
  assert.deepEqual(d.counts, { stalled: 2 });
});

test('diagnose: the bend radius of a circle is its radius', () => {
  const R = 400;
  const pts = [];
  for (let k = 0; k < 64; k++) pts.push([R * Math.cos((2 * Math.PI * k) / 64), R * Math.sin((2 * Math.PI * k) / 64)]);
  const rd = road.buildRoad(
    {
      format: 'neuroevo-track',
      version: 1,
      name: 'circle',
      roads: [{ points: pts, closed: true, smooth: 4, width: 120 }],
    },
    'circle.json',
  );
  const r = diagnose.bendRadius(rd.path, 300, 60);
  assert.ok(Math.abs(r - R) < 5, `${r}`);
});
