'use strict';
// Beyond the paper: the car's emergency braking (sensor.js emergencyBrake, car.js emergencyBrake). The
// shipped brains never brake (docs/generalise.md, "Brains that never slow down"); with this option the
// car brakes for what its two middle rays see ahead, whoever drives it.
const test = require('node:test');
const assert = require('node:assert/strict');
const car = require('../car.js');
const sensor = require('../sensor.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const race = require('../city/race.js');
const storage = require('../page/storage.js');
const settings = require('../page/settings.js');
const { straightRoad, constantBrain, PLUS_MAP, trainWith, refusedOptimizers } = require('./helpers.js');

const BLOCK = { along: 600, w: 80, h: 20 }; // across the whole 1-lane road, its near face 390 px ahead

/** One car on rd at full throttle, straight ahead (its brain, or the keys), until it ends or `steps`. */
function drive(rd, brake, options) {
  const o = options || {};
  const s = sensor.createSensor({ emergencyBrake: brake });
  const ep = simulation.createEpisode(rd, { count: 1, sensor: s, dropoutP: 0, stallSteps: 1e6 });
  simulation.resetEpisode(ep, constantBrain(3, 0));
  if (o.keys) ep.overrideIndex = 0;
  const speeds = [];
  for (let t = 0; t < (o.steps || 400) && ep.running > 0; t++) {
    ep.override[0] = 1;
    simulation.stepEpisode(ep);
    speeds.push(ep.cars.speed[0]);
  }
  return { ep, speeds, status: car.statusName(ep.status[0]) };
}

/** The gap between the car's front and the block's near face, px. */
const gapToBlock = (ep) => 590 - (-ep.cars.y[0] + ep.spec.lengthPx / 2);

test('emergency braking: a car at full throttle stops 5 px short of a block it would have hit', () => {
  const rd = straightRoad({ obstacles: [BLOCK] });
  assert.equal(drive(rd, false).status, 'crashed', 'without it, the car drives into the block');
  for (const keys of [false, true]) {
    const { ep, speeds, status } = drive(rd, true, { keys });
    assert.equal(status, 'running', `driven by ${keys ? 'keys' : 'its brain'}`);
    assert.ok(speeds[speeds.length - 1] < 0.01, `standing: ${speeds[speeds.length - 1]} px/step`);
    const gap = gapToBlock(ep);
    assert.ok(gap > 4 && gap < 6, `stopped ${gap} px short, driven by ${keys ? 'keys' : 'its brain'}`);
    assert.ok(speeds.every((v) => v >= 0), 'it brakes to a stop, never into reverse');
    assert.ok(Math.max(...speeds) > 2.9, 'at top speed while the way ahead is free');
  }
});

test('emergency braking: behind a slower car in its lane the car follows at its speed, without a crash', () => {
  const rd = straightRoad({ traffic: [{ along: 500, lane: 0, speed: 1.2 }] });
  assert.equal(drive(rd, false, { steps: 900 }).status, 'crashed');
  const { speeds, status } = drive(rd, true, { steps: 900 });
  assert.equal(status, 'running');
  // the car ahead falls between the middle rays beyond about 65 px, so the car closes in, brakes, falls back
  const last = speeds.slice(-300);
  const mean = last.reduce((x, v) => x + v, 0) / last.length;
  assert.ok(Math.abs(mean - 1.2) < 0.05 && Math.max(...last) < 2, `following at ${mean} on average`);
});

test('emergency braking changes nothing where the middle rays see nothing: the drive is the same to the bit', () => {
  const rd = straightRoad({ obstacles: [{ along: 1200, w: 10, h: 20, offsetPx: 40 }] }); // at the side, out of the way
  const a = drive(rd, false, { steps: 300 });
  const b = drive(rd, true, { steps: 300 });
  assert.deepEqual(b.speeds, a.speeds);
  assert.deepEqual([b.ep.cars.x[0], b.ep.cars.y[0]], [a.ep.cars.x[0], a.ep.cars.y[0]]);
});

test('car.emergencyBrake: never raises the control, brakes at most fully, and leaves a reversing car alone', () => {
  const spec = car.carSpec();
  const cars = car.createCars(1);
  car.placeCar(cars, 0, 0, 0, 0, spec);
  const c = new Float64Array(2);
  const at = (v, a, clear) => {
    cars.speed[0] = v;
    c[0] = a;
    car.emergencyBrake(cars, 0, c, 0, spec, clear, 100);
    return c[0];
  };
  assert.equal(at(2.95, 1, 100), 1, 'a free way: unchanged');
  assert.equal(at(2.95, 1, 2), -1, 'too near: full braking');
  assert.equal(at(2.95, -1, 50), -1, 'braking harder already: unchanged');
  assert.equal(at(-1, -1, 2), -1, 'reversing: unchanged');
  assert.ok(Math.abs(at(1.6, 1, 52.5) - (1.5 - 1.6 + 0.05) / 0.2) < 1e-12, 'down to the half speed 52.5 px allows');
});

test('emergency braking: a brain file says so and is checked; the page tells such a brain from its settings', () => {
  assert.throws(() => sensor.createSensor({ emergencyBrake: 1 }), /sensor\.emergencyBrake must be true or false/);
  const s = sensor.createSensor({ emergencyBrake: true });
  assert.equal(s.inputs, 8, 'no input more: the same [8-10-2]');
  assert.deepEqual(s.midRays, [3, 4]);
  assert.deepEqual(sensor.createSensor({ rayCount: 9 }).midRays, [4, 4], 'an odd fan: its middle ray');
  assert.equal(sensor.sensorSettings(sensor.createSensor()).emergencyBrake, undefined, "the paper's files are kept");
  const net = network.createNetwork('8-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  assert.equal(file.sensor.emergencyBrake, true);
  const back = network.fromJSON(file, 'eb.json');
  assert.equal(sensor.createSensor(sensor.settingsOf(back.meta.sensor, 8)).emergencyBrake, true);
  const bad = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { emergencyBrake: 'yes' }) });
  assert.throws(() => network.fromJSON(bad, 'e.json'), /e\.json: sensor\.emergencyBrake: expected true or false/);
  const paper = settings.DEFAULT_SETTINGS;
  const on = Object.assign({}, paper, { emergencyBrake: true });
  assert.match(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(paper)), /trained with emergency braking/);
  assert.equal(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(on)), '');
  assert.throws(() => settings.check(Object.assign({}, paper, { emergencyBrake: 'on' }), 'x'), /x: settings\.emerg/);
});

test('emergency braking in a race: a racer brakes as its brain file says, beside racers of the paper', () => {
  const racers = [
    { name: 'paper', genome: constantBrain(3, 0), fan: race.fanOf({}) },
    { name: 'braking', genome: constantBrain(3, 0), fan: race.fanOf({ emergencyBrake: true }) },
  ];
  const r = race.createRace(PLUS_MAP, 3, 1, racers, { countdownSteps: 0, extras: false });
  assert.deepEqual(
    r.ep.carSensors.map((x) => x.emergencyBrake),
    [false, true],
  );
  const same = race.createRace(PLUS_MAP, 3, 1, racers.slice(0, 1), { countdownSteps: 0, extras: false });
  assert.equal(same.ep.carSensors, null, 'racers of one sensor share it');
});

test('train.js --emergency-brake writes a brain file that says so; bc and ppo are refused', () => {
  const { out, brain: b } = trainWith('--emergency-brake');
  assert.deepEqual([b.net.shape, b.meta.sensor.emergencyBrake], [[8, 10, 2], true]);
  require('fs').rmSync(out);
  const refused = refusedOptimizers('--emergency-brake', out);
  for (const optimizer of ['bc', 'ppo'])
    assert.match(refused[optimizer], new RegExp(`--emergency-brake: --optimizer ${optimizer} learns from its own`));
});

test('npm run city -- --emergency-brake races its brains with the brakes they were trained with', () => {
  const city = require('../cli/city.js');
  const cli = require('../cli/flags.js');
  const brains = [{ genome: constantBrain(3, 0) }];
  const racersFor = (argv) => city.racersOf([{ seed: 1 }], brains, cli.parse(city.SPEC, argv));
  const [on] = racersFor(['--emergency-brake']);
  const [paper] = racersFor([]);
  assert.deepEqual([on.fan.emergencyBrake, paper.fan.emergencyBrake], [true, undefined]);
});

test('npm run city -- --emergency-brake drives the reference controllers with the same brakes', () => {
  const city = require('../cli/city.js');
  const cli = require('../cli/flags.js');
  const references = require('../eval/references.js');
  const rd = straightRoad({ obstacles: [BLOCK] });
  const blind = (argv) => references.measureReference('blind', [rd], city.referenceOptions(cli.parse(city.SPEC, argv)));
  assert.equal(blind([]).perTrack[0].status, 'crashed', "the paper's car: the blind follower drives into the block");
  assert.equal(blind(['--emergency-brake']).perTrack[0].status, 'timeout', 'with the brakes it stops short of it');
});

test("npm run generalise's brake-fresh trains the paper's network in a car with the brakes", () => {
  const configs = require('../cli/generaliseconfigs.js');
  const o = configs.trainerOptions(configs.CONFIGS['brake-fresh'], 1, 75);
  assert.deepEqual([o.shape, o.fresh, o.sensor.emergencyBrake], ['8-10-2', 8, true]);
  assert.equal(configs.trainerOptions(configs.CONFIGS.fresh, 1, 75).sensor, undefined, "the paper's sensor");
});

test("npm run navigate -- --route-brake: the route-aware driver's car brakes; a stored brain must agree", () => {
  const fs = require('fs');
  const os = require('os');
  const path = require('path');
  const navigate = require('../cli/navigate.js');
  const cli = require('../cli/flags.js');
  const on = cli.parse(navigate.SPEC, ['--route-brake']);
  const off = cli.parse(navigate.SPEC, []);
  assert.equal(navigate.modesOf(on).route.sensor.emergencyBrake, true);
  const corridor = navigate.modesOf(on).corridor.sensor;
  assert.equal(corridor.emergencyBrake, undefined, "the corridor driver keeps the paper's car");
  assert.equal(navigate.modesOf(off).route.sensor.emergencyBrake, undefined);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'route-brake-'));
  const net = network.createNetwork([10, 10, 2]);
  const meta = sensor.sensorSettings(sensor.createSensor(navigate.modesOf(on).route.sensor));
  fs.writeFileSync(path.join(dir, 'route-brain-1.json'), JSON.stringify(network.toJSON(net, new Float64Array(net.size),
    { sensor: meta })));
  assert.equal(navigate.storedBrain('route', dir, 1, on).length, net.size);
  const refused = /route-brain-1\.json: meta\.sensor\.emergencyBrake: expected no/;
  assert.throws(() => navigate.storedBrain('route', dir, 1, off), refused);
  fs.rmSync(dir, { recursive: true });
});
