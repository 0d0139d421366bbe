'use strict';
// Beyond the paper: the speed input (sensor.js speed, sense.js speedReading) — the car's own
// speed over its top speed, the last input; the brain file, train.js and city.js carry it.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');
const sensor = require('../sensor.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const nodeio = require('../cli/nodeio.js');
const { straightRoad, quietMain, bothWays } = require('./helpers.js');

test('speed input: the last reading is the speed the car had when it sensed, over the top speed', () => {
  const s = sensor.createSensor({ speed: true, route: true });
  assert.deepEqual([s.inputs, s.routeBase, s.speedBase], [11, 8, 10]);
  assert.deepEqual(s.names.slice(-3), ['route 60', 'route 180', 'speed']);
  const net = network.createNetwork([s.inputs, 4, 2]);
  const ep = simulation.createEpisode(straightRoad(), { count: 1, sensor: s, net, dropoutP: 0 });
  ep.overrideIndex = 0; // full throttle, straight: speed 0.15, 0.30, … (accel 0.2 less friction 0.05)
  simulation.resetEpisode(ep, new Float64Array(net.size));
  const seen = [];
  for (let t = 0; t < 4; t++) {
    ep.override[0] = 1;
    ep.override[1] = 0;
    simulation.stepEpisode(ep);
    seen.push(ep.readings[10]);
  }
  const want = [0, 0.15, 0.3, 0.45].map((v) => v / ep.spec.maxSpeedPx);
  seen.forEach((v, k) => assert.ok(Math.abs(v - want[k]) < 1e-12, `step ${k}: ${v} against ${want[k]}`));
  simulation.senseCar(ep, 0);
  assert.ok(Math.abs(ep.readings[10] - 0.6 / ep.spec.maxSpeedPx) < 1e-12, 'senseCar reads the speed too');
});

test("speed input: a brain file says so and is checked; the paper's sensor writes no speed", () => {
  const s = sensor.createSensor({ speed: true });
  assert.equal(s.inputs, 9);
  assert.equal(sensor.forInputs(9, { speed: true }).rayCount, 8);
  assert.throws(() => sensor.createSensor({ speed: 1 }), /sensor\.speed must be true or false/);
  assert.throws(
    () => simulation.createEpisode(straightRoad(), { count: 1, sensor: s, net: network.createNetwork('8-10-2') }),
    /8 rays \+ the speed \(9 readings\) but the network takes 8 inputs/,
  );
  const net = network.createNetwork('9-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  assert.equal(file.sensor.speed, true);
  assert.equal(sensor.sensorSettings(sensor.createSensor()).speed, undefined);
  const back = network.fromJSON(file, 'speed.json');
  assert.equal(sensor.settingsOf(back.meta.sensor, 9).speed, true);
  const noSpeed = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { speed: false }) });
  assert.throws(() => network.fromJSON(noSpeed, 'b.json'), /b\.json: sensor\.rayCount: 8 rays cannot feed .* 9 inputs/);
  const bad = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { speed: 'yes' }) });
  assert.throws(() => network.fromJSON(bad, 'c.json'), /c\.json: sensor\.speed: expected true or false, got "yes"/);
});

test('the speed input trains the same genome with one thread and with two workers', async () => {
  const roads = [nodeio.loadTrack('oval'), nodeio.loadTrack('helsinki-r1')];
  const opts = { seed: 5, populationSize: 12, maxGenerations: 2, shape: [9, 10, 2], sensor: { speed: true } };
  const r = await bothWays(roads, opts);
  assert.deepEqual(r.two, r.one);
});

test('train.js --speed-input writes a [9-10-2] brain evaluate.js drives', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'speed-'));
  const out = path.join(dir, 'b.json');
  const root = path.join(__dirname, '..');
  const run = (args) => spawnSync(process.execPath, args, { cwd: root, encoding: 'utf8' });
  const r = run(['cli/train.js', '--speed-input', '--route-inputs', '--tracks', 'oval', '--fresh', '0',
    '--generations', '1', '--population', '4', '--workers', '1', '--out', out]);
  assert.equal(r.status, 0, r.stderr);
  const b = nodeio.readBrain(out);
  assert.deepEqual([b.net.shape, b.meta.sensor.speed, b.meta.sensor.route], [[11, 10, 2], true, true]);
  const e = run(['cli/evaluate.js', '--brain', out, '--tracks', 'test:2', '--json']);
  assert.equal(e.status, 0, e.stderr);
});

test('city.js --speed-input --adversaries-from city: [9-10-2] city brains; the report names both', async () => {
  const city = require('../cli/city.js');
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'city-speed-'));
  const code = await quietMain(city.main, ['--seeds', '1', '--test', '2', '--generations', '1', '--workers', '1',
    '--races', '1', '--fresh', '2', '--speed-input', '--adversaries-from', 'city', '--pool', 'validation',
    '--out', out]);
  assert.equal(code, 0);
  const b = nodeio.readBrain(path.join(out, 'city-brain-1.json'));
  assert.deepEqual([b.net.shape, b.meta.sensor.speed], [[9, 10, 2], true]);
  const md = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
  assert.match(md, /--speed-input --adversary-levels 1,2 --rise 0\.5/);
  assert.match(md, /circuits → city → city with adversaries/);
});
