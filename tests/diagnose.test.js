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

test('diagnose: a crash into a vehicle says which way it went and who drove into whom', () => {
  const slow = straightRoad({ traffic: [{ along: 600, lane: 0, speed: 1 }] });
  const rear = diagnose.diagnoseRun(constantBrain(3, 0), slow);
  assert.equal(rear.hit.object, 'vehicle');
  assert.deepEqual([rear.hit.heading, rear.hit.struck], ['same way', 'the car drove into it']);
  // a car that stands still is run into by the traffic coming up behind it
  const behind = straightRoad({ traffic: [{ along: 50, lane: 0, speed: 2 }] });
  const hit = diagnose.diagnoseRun(constantBrain(0, 0), behind);
  assert.equal(hit.status, 'crashed');
  assert.deepEqual([hit.hit.heading, hit.hit.struck], ['same way', 'the vehicle drove into the car']);
  assert.equal(diagnose.diagnoseRun(constantBrain(0, 0), straightRoad()).cause, 'stalled', 'no traffic, no crash');
  assert.equal(rear.hit.vehicle, 'traffic');
  assert.equal(hit.hit.vehicle, 'traffic');
});

test('diagnose: a crash into an adversary names its behaviour; traffic beside it stays traffic', () => {
  // the adversary brakes in the car's lane ahead; a traffic car far behind in the other lane never meets it
  const rd = straightRoad({
    roads: [{ points: [[0, 0], [0, -2000]], width: 120, lanes: 2 }],
    start: { along: 100, lane: 0 },
    traffic: [
      { along: 400, lane: 0, speed: 1, behaviour: 'brake', level: 3 },
      { along: 0, lane: 1, speed: 0.5 },
    ],
  });
  const r = diagnose.diagnoseRun(constantBrain(3, 0), rd);
  assert.equal(r.hit.object, 'vehicle');
  assert.equal(r.hit.vehicle, 'brake adversary');
  assert.deepEqual([r.hit.heading, r.hit.struck], ['same way', 'the car drove into it']);
});

test('diagnose.js --traffic none: the same routes without their traffic, and the vehicle crashes counted', () => {
  const { spawnSync } = require('child_process');
  const path = require('path');
  const root = path.join(__dirname, '..');
  const brain = path.join(root, 'reports', 'city', 'city-brain-1.json');
  const args = ['cli/diagnose.js', '--brain', brain, '--tracks', 'helsinki:validation:10', '--rows', 'yes'];
  const run = (extra) => spawnSync(process.execPath, args.concat(extra), { cwd: root, encoding: 'utf8' });
  const kept = run([]);
  assert.equal(kept.status, 0, kept.stderr);
  const vehicle = /crashes into a vehicle: \d+\n {2}(same way|crossing|oncoming), the (car drove into|vehicle drove)/;
  assert.match(kept.stdout, vehicle);
  assert.match(kept.stdout, /crash: vehicle .*; traffic, (same way|crossing|oncoming), the /, 'each row says it too');
  assert.match(kept.stdout, /the vehicle hit:\n {2}traffic +\d+/, 'and what it was');
  const none = run(['--traffic', 'none']);
  assert.equal(none.status, 0, none.stderr);
  assert.match(none.stdout, /helsinki:validation:10, without their traffic\): 10 episodes/);
  assert.doesNotMatch(none.stdout, /vehicle/, 'no traffic to crash into');
  // npm run evaluate gives the same verdict on the same routes without their traffic
  const evaluate = (extra) => {
    const e = ['cli/evaluate.js', '--brain', brain, '--tracks', 'helsinki:validation:10', '--episodes', '1',
      '--references', 'no', '--json'].concat(extra);
    const r = spawnSync(process.execPath, e, { cwd: root, encoding: 'utf8' });
    assert.equal(r.status, 0, r.stderr);
    return JSON.parse(r.stdout).summary;
  };
  const finished = Number(/finished +(\d+) +/.exec(none.stdout)[1]);
  assert.equal(evaluate(['--traffic', 'none']).finishRate, 10 * finished);
  assert.equal(evaluate(['--traffic', 'none']).outcomes.crashed, 0);
  assert.ok(evaluate([]).outcomes.crashed > 0, 'with its traffic, the same brain crashes into some');
});

test('diagnose: a traffic car that drives out through a barrier closing a side street is told, and its hiding', () => {
  const { PLUS_MAP } = require('./helpers.js');
  // the route runs south to north through the plus; the traffic crosses it from the closed east arm to the west
  const crossing = (along, route) =>
    road.buildRoad(Object.assign({}, PLUS_MAP, { route, traffic: [{ from: 2, to: 4, along, speed: 2 }] }), 'p.json');
  const crashAlong = [];
  for (let along = 0; along < 1500; along += 50) {
    const r = diagnose.diagnoseRun(constantBrain(3, 0), crossing(along, PLUS_MAP.route));
    if (r.status === 'crashed') crashAlong.push([along, r]);
  }
  assert.ok(crashAlong.length > 0, 'some start of the crossing car meets the car in the junction');
  for (const [along, r] of crashAlong) {
    assert.equal(r.hit.object, 'vehicle');
    assert.equal(r.hit.heading, 'crossing');
    assert.ok(r.hit.barrier, `along ${along}: the vehicle came through the barrier of the east arm`);
    assert.ok(r.hit.barrier.hiddenSteps > 0, `along ${along}: the barrier hid it within reach first`);
    assert.ok(r.hit.barrier.stepsSince >= 0 && r.hit.barrier.stepsSince < 120, JSON.stringify(r.hit.barrier));
    // the same crossing on open streets, where no barrier closes the east arm, is a vehicle in plain sight
    const openRoute = Object.assign({}, PLUS_MAP.route, { open: true });
    const open = diagnose.diagnoseRun(constantBrain(3, 0), crossing(along, openRoute));
    if (open.hit && open.hit.object === 'vehicle') assert.equal(open.hit.barrier, null, `along ${along}, open`);
  }
  // traffic on the route itself goes through no barrier
  const onRoute = [{ from: 3, to: 1, along: 600, speed: 1 }];
  const ahead = road.buildRoad(Object.assign({}, PLUS_MAP, { traffic: onRoute }), 'p.json');
  const rear = diagnose.diagnoseRun(constantBrain(3, 0), ahead);
  assert.equal(rear.hit.object, 'vehicle');
  assert.equal(rear.hit.barrier, null);
});

test('diagnose: a car that times out says what its middle rays face, and how far off', () => {
  const parked = diagnose.diagnoseRun(constantBrain(0, 0), straightRoad());
  assert.deepEqual([parked.cause, parked.facing], ['stalled', { object: 'nothing', clearPx: null }]);
  // emergency braking (beyond the paper) stops a car at full throttle short of a block across the road
  const braking = Object.assign(constantBrain(3, 0), { meta: { sensor: { emergencyBrake: true } } });
  const blocked = () => straightRoad({ obstacles: [{ along: 600, w: 100, h: 20 }] });
  const r = diagnose.diagnoseRun(braking, blocked());
  assert.equal(r.cause, 'stalled');
  assert.equal(r.facing.object, 'an obstacle');
  assert.ok(Math.abs(r.facing.clearPx - 5) < 1, `stopped ${r.facing.clearPx} px short (the brakes' gap: 5 px)`);
  const crashed = diagnose.diagnoseRun(constantBrain(3, 0), blocked());
  assert.equal(crashed.facing, undefined, 'only a car that timed out has it');
});

test('diagnose: on open streets, a car that timed out on a one-way street leading nowhere has no way on', () => {
  const { plusTrack } = require('./helpers.js');
  // from the west arm to the north one; straight on at the centre is the east arm, one-way out to its dead end
  const east = { width: 120, lanes: 2, oneway: true };
  const map = (open) => Object.assign(plusTrack(900, east), { route: { from: 4, to: 1, open } });
  const braking = Object.assign(constantBrain(3, 0), { meta: { sensor: { emergencyBrake: true } } });
  const r = diagnose.diagnoseRun(braking, road.buildRoad(map(true), 'plus.json'));
  assert.equal(r.status, 'timeout', 'it drove straight on, into the east arm, and its brakes stopped it at the end');
  assert.equal(r.noWayOn, true);
  assert.equal(r.cause, 'timed out: no way on from its street');
  const corridor = diagnose.diagnoseRun(braking, road.buildRoad(map(false), 'plus.json'));
  assert.deepEqual([corridor.noWayOn, corridor.cause === 'timed out: no way on from its street'], [false, false]);
  const parked = diagnose.diagnoseRun(constantBrain(0, 0), road.buildRoad(map(true), 'plus.json'));
  assert.deepEqual([parked.cause, parked.noWayOn], ['stalled', false], 'standing where a way on is: stalled');
});
