'use strict';
// Beyond the paper: route inputs (sensor.js route, sense.js routeReadings) — the bearings of
// the route 60 and 180 px ahead, after the rays; the brain file, the CLI and city.js carry them.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');
const road = require('../road.js');
const car = require('../car.js');
const sensor = require('../sensor.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const nodeio = require('../cli/nodeio.js');
const { straightRoad, quietMain, bothWays, PLUS_MAP, cityPlus } = require('./helpers.js');

/** A road up from (0, 0) for 400 px, then a right angle to the right (+x) for 600 px. */
function cornerRoad() {
  const data = {
    format: 'neuroevo-track',
    version: 1,
    name: 'corner',
    roads: [{ points: [[0, 0], [0, -400], [600, -400]], width: 100, lanes: 1 }],
    start: { along: 100 },
  };
  return road.buildRoad(data, 'corner.json');
}

/** The two route readings of one car placed at (x, y) heading angleRad, after its route
 * progress was set to `progress` px (the step's sense phase reads it); options: more sensor settings. */
function routeAt(rd, x, y, angleRad, progress, options) {
  const s = sensor.createSensor(Object.assign({ route: true }, options));
  const net = network.createNetwork([s.inputs, 4, 2]);
  const ep = simulation.createEpisode(rd, { count: 1, sensor: s, net });
  simulation.resetEpisode(ep, new Float64Array(net.size)); // a parked brain: outputs 0
  car.placeCar(ep.cars, 0, x, y, angleRad, ep.spec);
  ep.progress[0] = progress;
  simulation.stepEpisode(ep);
  return Array.from(ep.readings.slice(s.routeBase, s.routeBase + 2));
}

const close = (a, b, what) => assert.ok(Math.abs(a - b) < 1e-9, `${what}: ${a} against ${b}`);

test('route readings: 0 along a straight route, ±0.5 across it, the left of the heading positive', () => {
  const rd = straightRoad();
  const along = routeAt(rd, 0, -200, 0, 0); // on the centre line, heading up the road
  close(along[0], 0, 'near, heading along');
  close(along[1], 0, 'far, heading along');
  const right = routeAt(rd, 0, -200, -Math.PI / 2, 0); // heading right (+x): the route is to its left
  close(right[0], 0.5, 'heading right');
  const left = routeAt(rd, 0, -200, Math.PI / 2, 0);
  close(left[0], -0.5, 'heading left');
  // 20 px right of the centre line, heading up: the point 60 px ahead is atan(20 / 60) to the left
  const off = routeAt(rd, 20, -200, 0, 0);
  close(off[0], Math.atan2(20, 60) / Math.PI, 'near, off the line');
  close(off[1], Math.atan2(20, 180) / Math.PI, 'far, off the line');
});

/** The two route readings of a car at the start of city road rd (in its lane, heading along the route),
 * with the route inputs pointing at the centre line or (routeLane) at the car's lane. */
function startReadings(rd, routeLane) {
  const s = sensor.createSensor({ route: true, routeLane });
  const net = network.createNetwork([s.inputs, 4, 2]);
  const ep = simulation.createEpisode(rd, { count: 1, sensor: s, net });
  simulation.resetEpisode(ep, new Float64Array(net.size));
  simulation.senseCar(ep, 0);
  return Array.from(ep.readings.slice(s.routeBase, s.routeBase + 2));
}

test('route readings of the lane: in its lane on a two-way street a car reads 0, from the centre line the lane', () => {
  const rd = road.buildRoad(PLUS_MAP, 'plus.json'); // the route runs north up two-way arms 120 px wide
  assert.equal(rd.routeLanePx[0], 30, 'a quarter of the width right of the centre line');
  const centre = startReadings(rd, false);
  close(centre[0], Math.atan2(30, 60) / Math.PI, 'the centre line, 60 px ahead, is to the left');
  close(centre[1], Math.atan2(30, 180) / Math.PI, 'and 180 px ahead');
  const lane = startReadings(rd, true);
  close(lane[0], 0, 'the lane straight ahead');
  close(lane[1], 0, 'the lane straight ahead, far');
  // on open streets the satnav's plan points at the lane the same way
  const open = road.buildRoad(Object.assign({}, PLUS_MAP, { route: { from: 3, to: 1, open: true } }), 'open.json');
  const openLane = startReadings(open, true);
  close(openLane[0], 0, 'open streets: the lane straight ahead');
  close(openLane[1], 0, 'open streets: the lane straight ahead, far');
  close(startReadings(open, false)[0], centre[0], 'open streets: the centre line as on the corridor');
  // a one-way street has its lane on the centre line: both read the same
  const oneway = cityPlus({ route: { from: 0, to: 2 } }); // east along the one-way east arm
  const ow = road.buildRoad(oneway, 'oneway.json');
  assert.equal(ow.routeLanePx[0], 0);
  assert.deepEqual(startReadings(ow, true), startReadings(ow, false));
  // on a circuit there are no lanes of a street to point at: the readings are the centre line's
  assert.equal(straightRoad().routeLanePx, null);
  assert.throws(() => sensor.createSensor({ routeLane: true }), /routeLane needs sensor.route/);
  // the brain file keeps it, and is checked
  const s = sensor.createSensor({ route: true, routeLane: true });
  const net = network.createNetwork('10-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  assert.equal(file.sensor.routeLane, true);
  const centreOnly = sensor.sensorSettings(sensor.createSensor({ route: true }));
  assert.equal(centreOnly.routeLane, undefined, 'written only when on');
  assert.equal(sensor.settingsOf(network.fromJSON(file, 'lane.json').meta.sensor, 10).routeLane, true);
  const without = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { route: false }) });
  assert.throws(() => network.fromJSON(without, 'd.json'), /d\.json: sensor\.routeLane: .* it needs "route": true/);
  const bad = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { routeLane: 1 }) });
  assert.throws(() => network.fromJSON(bad, 'e.json'), /e\.json: sensor\.routeLane: expected true or false, got 1/);
});

test('route readings: before a right-angle turn the far reading turns first, hand-computed', () => {
  const rd = cornerRoad();
  assert.equal(rd.startAlong, 100);
  // the car at (0, −250) heading up, progress 150: near point 310 px along the road (0, −310),
  // far point 430 px along — 30 px into the right-hand leg, at (30, −400)
  const r = routeAt(rd, 0, -250, 0, 150);
  close(r[0], 0, 'near point still straight ahead');
  close(r[1], -Math.atan2(30, 150) / Math.PI, 'far point to the right');
});

/** routeAt with sensor.routeGain `gain`. */
const routeAtGain = (rd, x, y, angleRad, progress, gain) => routeAt(rd, x, y, angleRad, progress, { routeGain: gain });

test('route gain: G × the bearing over π, clamped to ±1; gain 1 is the old reading; the brain file keeps it', () => {
  const rd = cornerRoad();
  // before the right-angle turn (as the test above): the far point is atan(30 / 150) to the right
  const far = -Math.atan2(30, 150) / Math.PI;
  const g4 = routeAtGain(rd, 0, -250, 0, 150, 4);
  close(g4[0], 0, 'straight ahead stays 0');
  close(g4[1], 4 * far, 'the far point: 4 × as strong');
  // 20 px off a straight route: atan(20 / 60) = 18.4° left near, atan(20 / 180) far
  const st = straightRoad();
  const off = routeAtGain(st, 20, -200, 0, 0, 4);
  close(off[0], Math.min(1, (4 * Math.atan2(20, 60)) / Math.PI), 'near, off the line');
  close(off[1], (4 * Math.atan2(20, 180)) / Math.PI, 'far, off the line');
  // heading across the road (90°): clamped to ±1, with the side kept
  assert.deepEqual(routeAtGain(st, 0, -200, -Math.PI / 2, 0, 4), [1, 1]);
  assert.deepEqual(routeAtGain(st, 0, -200, Math.PI / 2, 0, 4), [-1, -1]);
  // gain 1 reads the bearing over π, bit for bit as the sensor without the setting
  const one = routeAtGain(rd, 5, -250, 0.3, 150, 1);
  const plain = routeAt(rd, 5, -250, 0.3, 150);
  assert.ok(one.every((v, k) => Object.is(v, plain[k])), `${one} against ${plain}`);
  assert.throws(() => sensor.createSensor({ routeGain: 4 }), /routeGain needs sensor.route/);
  assert.throws(() => sensor.createSensor({ route: true, routeGain: 0.5 }), /routeGain must be a number within 1\.\.8/);
  const s = sensor.createSensor({ route: true, routeGain: 4 });
  const net = network.createNetwork('10-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  assert.equal(file.sensor.routeGain, 4);
  const plainFile = sensor.sensorSettings(sensor.createSensor({ route: true }));
  assert.equal(plainFile.routeGain, undefined, 'written only if not 1');
  assert.equal(sensor.settingsOf(network.fromJSON(file, 'g.json').meta.sensor, 10).routeGain, 4);
  assert.equal(sensor.settingsOf({ route: true }, 10).routeGain, 1, 'an older route brain reads gain 1');
  const noRoute = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { route: false, rayCount: 10 }) });
  assert.throws(() => network.fromJSON(noRoute, 'h.json'), /h\.json: sensor\.routeGain: .* it needs "route": true/);
  const bad = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { routeGain: '4' }) });
  assert.throws(() => network.fromJSON(bad, 'i.json'), /i\.json: sensor\.routeGain: expected a number within 1\.\.8/);
});

/** routeAt with sensor.routeAheadPx `ahead`. */
const routeAtAhead = (rd, x, y, angleRad, progress, ahead) =>
  routeAt(rd, x, y, angleRad, progress, { routeAheadPx: ahead });

test('route look-ahead: readings of the points NEAR and FAR px on; 60, 180 the old reading; the file keeps it', () => {
  const rd = cornerRoad();
  // the car at (0, −330) heading up, progress 230 (route progress 330): at [30, 120] the near point is
  // 360 px along the road, (0, −360), straight ahead; the far point 450 px along, 50 px into the
  // right-hand leg, (50, −400)
  const r = routeAtAhead(rd, 0, -330, 0, 230, [30, 120]);
  close(r[0], 0, 'near point straight ahead');
  close(r[1], -Math.atan2(50, 70) / Math.PI, 'far point to the right');
  // at the default the near point, 390 px along, is still straight ahead, the far one 110 px into the leg
  const d = routeAtAhead(rd, 0, -330, 0, 230, [60, 180]);
  close(d[1], -Math.atan2(110, 70) / Math.PI, 'the default far point');
  const plain = routeAt(rd, 5, -250, 0.3, 150);
  const same = routeAtAhead(rd, 5, -250, 0.3, 150, [60, 180]);
  assert.ok(same.every((v, k) => Object.is(v, plain[k])), `${same} against ${plain}`);
  // 20 px off a straight route, heading up it: the near point 30 px on reads atan(20 / 30)
  const off = routeAtAhead(straightRoad(), 20, -200, 0, 0, [30, 120]);
  close(off[0], Math.atan2(20, 30) / Math.PI, 'near, off the line');
  close(off[1], Math.atan2(20, 120) / Math.PI, 'far, off the line');
  const s = sensor.createSensor({ route: true, routeAheadPx: [30, 120] });
  assert.deepEqual(sensor.inputNames(s).slice(8), ['route 30', 'route 120']);
  assert.throws(() => sensor.createSensor({ routeAheadPx: [30, 120] }), /routeAheadPx needs sensor\.route/);
  assert.throws(() => sensor.createSensor({ route: true, routeAheadPx: [30] }), /routeAheadPx must be 2 whole/);
  assert.throws(() => sensor.createSensor({ route: true, routeAheadPx: [30.5, 120] }), /routeAheadPx must be 2 whole/);
  const net = network.createNetwork('10-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  assert.deepEqual(file.sensor.routeAheadPx, [30, 120]);
  assert.equal(sensor.sensorSettings(sensor.createSensor({ route: true })).routeAheadPx, undefined, 'not the default');
  const back = sensor.settingsOf(network.fromJSON(JSON.parse(JSON.stringify(file)), 'a.json').meta.sensor, 10);
  assert.deepEqual(sensor.createSensor(back).routeAheadPx, [30, 120]);
  assert.deepEqual(sensor.settingsOf({ route: true }, 10).routeAheadPx, [60, 180], 'an older route brain: 60, 180');
  const withSensor = (o) => Object.assign({}, file, { sensor: Object.assign({}, file.sensor, o) });
  const noRoute = withSensor({ route: false, rayCount: 10 });
  assert.throws(() => network.fromJSON(noRoute, 'h.json'), /h\.json: sensor\.routeAheadPx: .* it needs "route": true/);
  const plainRays = withSensor({ route: false, rayCount: 10, routeAheadPx: [60, 180] }); // the default, written out
  assert.deepEqual(network.fromJSON(plainRays, 'p.json').meta.sensor.routeAheadPx, [60, 180]);
  // the readings may look in any order (the inputs are named by their px); the message claims none
  const farFirst = network.fromJSON(withSensor({ routeAheadPx: [120, 30] }), 'f.json').meta.sensor;
  const names = sensor.inputNames(sensor.createSensor(sensor.settingsOf(farFirst, 10)));
  assert.deepEqual(names.slice(8), ['route 120', 'route 30']);
  const huge = withSensor({ routeAheadPx: [30, 1e308] });
  const says = /g\.json: sensor\.routeAheadPx: expected 2 whole numbers of px within 1\.\.1000, got \[30,1e\+308\]$/;
  assert.throws(() => network.fromJSON(huge, 'g.json'), says);
  // the page, whose route sensor looks 60 and 180 px ahead, says why it cannot drive such a brain
  const settings = require('../page/settings.js');
  const storage = require('../page/storage.js');
  const page = settings.sensorOf(Object.assign({}, settings.DEFAULT_SETTINGS, { sensorKind: 'route' }));
  const why = storage.incompatibility(network.fromJSON(file, 'a.json'), [10, 10, 2], page);
  assert.equal(why, "the brain's route readings look 30 and 120 px ahead, the current sensor's 60 and 180 px");
  const stated = network.fromJSON(withSensor({ routeAheadPx: [60, 180] }), 'a.json');
  assert.equal(storage.incompatibility(stated, [10, 10, 2], page), '', 'the default, written out, is the default');
  for (const bad of [[30], [0, 120], [30, 1e4], ['30', 120], 30]) {
    const want = /i\.json: sensor\.routeAheadPx: expected 2 whole numbers of px within 1\.\.1000/;
    assert.throws(() => network.fromJSON(withSensor({ routeAheadPx: bad }), 'i.json'), want, JSON.stringify(bad));
  }
});

test('route look-ahead in a real race: each route racer reads the points its brain file says', () => {
  const race = require('../city/race.js');
  const genome = new Float64Array(network.createNetwork('10-10-2').size);
  const racers = [
    { name: 'at 60, 180', genome, route: true, fan: race.fanOf({ route: true }) },
    { name: 'at 30, 120', genome, route: true, fan: race.fanOf({ route: true, routeAheadPx: [30, 120] }) },
  ];
  const r = race.createRace(PLUS_MAP, 3, 1, racers, { countdownSteps: 0, extras: false, open: true });
  assert.deepEqual(
    r.ep.carSensors.map((x) => Array.from(x.routeAheadPx)),
    [
      [60, 180],
      [30, 120],
    ],
  );
  const same = race.createRace(PLUS_MAP, 3, 1, racers.slice(0, 1), { countdownSteps: 0, extras: false, open: true });
  assert.equal(same.ep.carSensors, null, 'racers of one sensor share it');
  const statedFan = race.fanOf({ route: true, routeAheadPx: [60, 180] });
  const stated = [{ name: 'says 60, 180', genome, route: true, fan: statedFan }];
  const plain = race.createRace(PLUS_MAP, 3, 1, racers.slice(0, 1).concat(stated), { extras: false, open: true });
  assert.equal(plain.ep.carSensors, null, 'a file that states the default points reads the shared sensor');
});

test('the route sensor: 8 rays + 2 readings into [10-…]; a brain file says so and is checked', () => {
  const s = sensor.createSensor({ route: true });
  assert.deepEqual([s.inputs, s.routeBase], [10, 8]);
  assert.deepEqual([sensor.createSensor({ route: true, split: true }).inputs], [18]);
  assert.equal(sensor.forInputs(10, { route: true }).rayCount, 8);
  assert.throws(() => sensor.createSensor({ route: 1 }), /sensor\.route must be true or false/);
  assert.throws(
    () => simulation.createEpisode(straightRoad(), { count: 1, sensor: s, net: network.createNetwork('8-10-2') }),
    /8 rays \+ the route \(10 readings\) but the network takes 8 inputs/,
  );
  const net = network.createNetwork('10-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  assert.equal(file.sensor.route, true);
  assert.equal(sensor.sensorSettings(sensor.createSensor()).route, undefined, "the paper's sensor writes no route");
  const back = network.fromJSON(file, 'route.json');
  assert.deepEqual(sensor.settingsOf(back.meta.sensor, 10).route, true);
  const noRoute = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { route: false }) });
  const refused = /b\.json: sensor\.rayCount: 8 rays cannot feed .* 10 inputs/;
  assert.throws(() => network.fromJSON(noRoute, 'b.json'), refused);
  const bad = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { route: 'yes' }) });
  assert.throws(() => network.fromJSON(bad, 'c.json'), /c\.json: sensor\.route: expected true or false, got "yes"/);
});

test('route inputs train the same genome with one thread and with two workers', async () => {
  const roads = [nodeio.loadTrack('oval'), nodeio.loadTrack('helsinki-r1')];
  const opts = { seed: 4, populationSize: 12, maxGenerations: 2, shape: [10, 10, 2], sensor: { route: true } };
  const r = await bothWays(roads, opts);
  assert.deepEqual(r.two, r.one);
  // nearer look-ahead points: the workers read them too, and the cars drive otherwise
  const nearOpts = Object.assign({}, opts, { sensor: { route: true, routeAheadPx: [30, 120] } });
  const trainer = require('../trainer.js');
  const parallel = require('../cli/parallel.js');
  const fitness = async (o, workers) => {
    const tr = trainer.createTrainer(roads, Object.assign({}, o, { maxGenerations: 1 }));
    if (workers === 1) trainer.step(tr);
    const pool = workers === 1 ? null : parallel.createPool(roads, o, workers);
    try {
      if (pool) await pool.step(tr);
    } finally {
      if (pool) await pool.close();
    }
    return Array.from(tr.fitness);
  };
  const nearOne = await fitness(nearOpts, 1);
  assert.deepEqual(await fitness(nearOpts, 2), nearOne, 'two workers score the cars as one thread');
  assert.notDeepEqual(nearOne, await fitness(opts, 1), 'and otherwise than at 60, 180 px');
});

test('train.js --route-inputs writes a [10-10-2] brain evaluate.js drives; a shape too small is refused', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'route-'));
  const out = path.join(dir, 'b.json');
  const root = path.join(__dirname, '..');
  const run = (args) => spawnSync(process.execPath, args, { cwd: root, encoding: 'utf8' });
  const r = run(['cli/train.js', '--route-inputs', '--tracks', 'oval', '--fresh', '0', '--generations', '1',
    '--population', '4', '--workers', '1', '--out', out]);
  assert.equal(r.status, 0, r.stderr);
  const b = nodeio.readBrain(out);
  assert.deepEqual([b.net.shape, b.meta.sensor.route, b.meta.sensor.rayCount], [[10, 10, 2], true, 8]);
  const e = run(['cli/evaluate.js', '--brain', out, '--tracks', 'test:2', '--json']);
  assert.equal(e.status, 0, e.stderr);
  fs.writeFileSync(out, 'the old brain');
  const bad = run(['cli/train.js', '--route-inputs', '--shape', '2-10-2', '--generations', '1', '--out', out]);
  assert.equal(bad.status, 2);
  assert.match(bad.stderr, /--route-inputs needs at least one ray input, --shape 2-10-2 has 0/);
  assert.equal(fs.readFileSync(out, 'utf8'), 'the old brain', 'nothing written');
  const lane = run(['cli/train.js', '--route-lane', '--generations', '1', '--out', out]);
  assert.equal(lane.status, 2);
  assert.match(lane.stderr, /--route-lane needs --route-inputs/);
  assert.equal(fs.readFileSync(out, 'utf8'), 'the old brain', 'nothing written');
  const laneOut = path.join(dir, 'lane.json');
  const ok = run(['cli/train.js', '--route-inputs', '--route-lane', '--tracks', 'oval', '--fresh', '0', '--generations',
    '1', '--population', '4', '--workers', '1', '--out', laneOut]);
  assert.equal(ok.status, 0, ok.stderr);
  assert.equal(nodeio.readBrain(laneOut).meta.sensor.routeLane, true);
  const gain = run(['cli/train.js', '--route-gain', '4', '--generations', '1', '--out', out]);
  assert.equal(gain.status, 2);
  assert.match(gain.stderr, /--route-gain needs --route-inputs/);
  assert.equal(fs.readFileSync(out, 'utf8'), 'the old brain', 'nothing written');
  const gainOut = path.join(dir, 'gain.json');
  const g = run(['cli/train.js', '--route-inputs', '--route-gain', '4', '--tracks', 'oval', '--fresh', '0',
    '--generations', '1', '--population', '4', '--workers', '1', '--out', gainOut]);
  assert.equal(g.status, 0, g.stderr);
  assert.equal(nodeio.readBrain(gainOut).meta.sensor.routeGain, 4);
  const ahead = run(['cli/train.js', '--route-ahead', '30,120', '--generations', '1', '--out', out]);
  assert.equal(ahead.status, 2);
  assert.match(ahead.stderr, /--route-ahead needs --route-inputs/);
  const badAhead = run(['cli/train.js', '--route-inputs', '--route-ahead', '30', '--generations', '1', '--out', out]);
  assert.equal(badAhead.status, 2);
  assert.match(badAhead.stderr, /--route-ahead: expected 2 whole numbers of px 1\.\.1000 \(NEAR,FAR\), got 30/);
  assert.equal(fs.readFileSync(out, 'utf8'), 'the old brain', 'nothing written');
  const aheadOut = path.join(dir, 'ahead.json');
  const a = run(['cli/train.js', '--route-inputs', '--route-ahead', '30,120', '--tracks', 'oval', '--fresh', '0',
    '--generations', '1', '--population', '4', '--workers', '1', '--out', aheadOut]);
  assert.equal(a.status, 0, a.stderr);
  assert.deepEqual(nodeio.readBrain(aheadOut).meta.sensor.routeAheadPx, [30, 120]);
});

test('city.js --route-inputs --pool validation: [10-10-2] route brains, measured on validation routes', async () => {
  const city = require('../cli/city.js');
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'city-route-'));
  const code = await quietMain(city.main, ['--seeds', '1', '--test', '2', '--generations', '1', '--workers', '1',
    '--races', '1', '--fresh', '2', '--route-inputs', '--pool', 'validation', '--circuits-from', 'following',
    '--init-sigma', '0.1', '--out', out]);
  assert.equal(code, 0);
  const json = JSON.parse(fs.readFileSync(path.join(out, 'report.json'), 'utf8'));
  assert.deepEqual(json.testRoutes.test, ['helsinki-r3000000', 'helsinki-r3000001']);
  assert.deepEqual(json.testRoutes.heldout, ['helsinki-r4000000', 'helsinki-r4000001']);
  assert.equal(json.races, null, 'race mode races [8-10-2] brains only');
  const b = nodeio.readBrain(path.join(out, 'city-brain-1.json'));
  assert.deepEqual([b.net.shape, b.meta.sensor.route], [[10, 10, 2], true]);
  const md = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
  assert.match(md, /--pool validation --circuits-from following --route-inputs .*--init-sigma 0\.1/);
  assert.match(md, /validation routes, north of the map/);
});
