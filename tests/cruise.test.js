'use strict';
// Beyond the paper: the throttle read as a target speed (sensor.js cruise, car.js holdSpeed). With
// the paper's reading any a ≥ 0.25 holds top speed; with this one, a brain's a sets how fast it goes.
const test = require('node:test');
const assert = require('node:assert/strict');
const car = require('../car.js');
const sensor = require('../sensor.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const race = require('../city/race.js');
const storage = require('../page/storage.js');
const settings = require('../page/settings.js');
const { straightRoad, constantBrain, PLUS_MAP, runCli, trainWith, refusedOptimizers } = require('./helpers.js');

/** The speeds of one car driven `steps` steps by moveCar, its control a read as a target speed. */
function holding(a, v0, steps) {
  const spec = car.carSpec();
  const cars = car.createCars(1);
  car.placeCar(cars, 0, 0, 0, 0, spec);
  cars.speed[0] = v0;
  const controls = new Float64Array(2);
  const out = [];
  for (let t = 0; t < steps; t++) {
    controls[0] = a;
    car.holdSpeed(cars, 0, controls, 0, spec);
    assert.ok(controls[0] >= -1 && controls[0] <= 1, `an acceleration in [−1, 1], got ${controls[0]}`);
    car.moveCar(cars, 0, controls, 0, spec);
    out.push(cars.speed[0]);
  }
  return out;
}

const near = (v, want) => Math.abs(v - want) < 1e-9;

test('holdSpeed: a car reaches a × top speed as fast as its acceleration allows, and holds it', () => {
  const up = holding(1 / 3, 0, 12); // a target of 1 px/step, from rest: 0.15 px/step² (accel less friction)
  assert.ok(near(up[0], 0.15) && near(up[5], 0.9), `${up.slice(0, 6)}`);
  assert.ok(up.slice(6).every((v) => near(v, 1)), `${up.slice(6)}`);
  const top = holding(1, 2.95, 5); // a = 1 keeps the paper's top speed, 2.95 px/step after friction
  assert.ok(top.every((v) => near(v, 2.95)), `${top}`);
  const stop = holding(0, 2.95, 14); // a target of 0: full brake, 0.25 px/step², then standing
  assert.ok(near(stop[0], 2.7) && near(stop[10], 0.2), `${stop}`);
  assert.deepEqual(stop.slice(12), [0, 0]);
  const back = holding(-1, 0, 20); // reversing: half the top speed less friction, as with the paper's reading
  assert.ok(near(back[19], -1.45), `${back[19]}`);
});

test("cruise: the same brain drives at the speed its a asks for, where the paper's reading gives top speed", () => {
  const half = constantBrain(Math.atanh(0.5)); // a = 0.5, straight ahead, whatever the rays read
  const speedAfter = (s, override) => {
    const ep = simulation.createEpisode(straightRoad(), { count: 1, sensor: s, dropoutP: 0 });
    simulation.resetEpisode(ep, half);
    if (override) ep.overrideIndex = 0;
    for (let t = 0; t < 100; t++) {
      ep.override[0] = 1;
      simulation.stepEpisode(ep);
    }
    return ep.cars.speed[0];
  };
  assert.ok(near(speedAfter(sensor.createSensor(), false), 2.95), "the paper's reading: top speed");
  assert.ok(near(speedAfter(sensor.createSensor({ cruise: true }), false), 1.5), 'a target speed: 0.5 × 3 px/step');
  // the person's keys are an acceleration either way: full throttle is top speed
  assert.ok(near(speedAfter(sensor.createSensor({ cruise: true }), true), 2.95));
});

test('cruise: a brain file says so and is checked; the page tells a cruise brain from its settings', () => {
  assert.throws(() => sensor.createSensor({ cruise: 1 }), /sensor\.cruise must be true or false, got 1/);
  const s = sensor.createSensor({ cruise: true });
  assert.equal(s.inputs, 8, 'no input more: the same [8-10-2]');
  assert.equal(sensor.sensorSettings(sensor.createSensor()).cruise, undefined, "the paper's brains keep their files");
  const net = network.createNetwork('8-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  assert.equal(file.sensor.cruise, true);
  const back = network.fromJSON(file, 'cruise.json');
  assert.equal(sensor.createSensor(sensor.settingsOf(back.meta.sensor, 8)).cruise, true);
  const bad = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { cruise: 'yes' }) });
  assert.throws(() => network.fromJSON(bad, 'c.json'), /c\.json: sensor\.cruise: expected true or false, got "yes"/);
  const paper = settings.DEFAULT_SETTINGS;
  const cruise = Object.assign({}, paper, { cruise: true });
  assert.match(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(paper)), /throttle is a target speed/);
  assert.equal(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(cruise)), '');
  assert.equal(settings.check(Object.assign({}, paper, { cruise: undefined }, { cruise: false })).cruise, false);
  assert.throws(() => settings.check(Object.assign({}, paper, { cruise: 'yes' }), 'x'), /x: settings\.cruise/);
});

test('cruise in a race: each racer reads its a as its brain file says, beside racers of the paper', () => {
  const half = constantBrain(Math.atanh(0.5));
  const racers = [
    { name: 'paper', genome: half, fan: race.fanOf({}) },
    { name: 'cruise', genome: half, fan: race.fanOf({ cruise: true }) },
  ];
  assert.equal(race.canRace([8, 10, 2], { cruise: true }), true);
  const r = race.createRace(PLUS_MAP, 3, 1, racers, { countdownSteps: 0, extras: false });
  assert.deepEqual(
    r.ep.carSensors.map((x) => x.cruise),
    [false, true],
  );
  for (let k = 0; k < 60; k++) race.stepRace(r, [0, 0]);
  assert.ok(near(r.ep.cars.speed[0], 2.95) && near(r.ep.cars.speed[1], 1.5), `${r.ep.cars.speed}`);
  const same = race.createRace(PLUS_MAP, 3, 1, racers.slice(0, 1), { countdownSteps: 0, extras: false });
  assert.equal(same.ep.carSensors, null, 'racers of one sensor share it');
});

test('train.js --cruise writes a brain file that says so, which evaluate.js drives with it', () => {
  const { out, brain: b } = trainWith('--cruise');
  assert.deepEqual([b.net.shape, b.meta.sensor.cruise], [[8, 10, 2], true]);
  const e = runCli(['cli/evaluate.js', '--brain', out, '--tracks', 'test:2', '--json']);
  assert.equal(e.status, 0, e.stderr);
  require('fs').rmSync(out);
  const refused = refusedOptimizers('--cruise', out);
  for (const optimizer of ['bc', 'ppo'])
    assert.match(refused[optimizer], new RegExp(`--cruise: --optimizer ${optimizer} learns the paper's throttle`));
});

test('npm run city -- --cruise races its brains with the throttle they were trained with', () => {
  const city = require('../cli/city.js');
  const cli = require('../cli/flags.js');
  const half = constantBrain(Math.atanh(0.5));
  const racersFor = (argv) => city.racersOf([{ seed: 1 }], [{ genome: half }], cli.parse(city.SPEC, argv));
  const [cruise] = racersFor(['--cruise']);
  const [paper] = racersFor([]);
  assert.deepEqual([cruise.fan.cruise, paper.fan.cruise], [true, undefined]);
  const r = race.createRace(PLUS_MAP, 3, 1, [cruise], { countdownSteps: 0, extras: false });
  for (let k = 0; k < 60; k++) race.stepRace(r, [0, 0]);
  assert.ok(near(r.ep.cars.speed[0], 1.5), `${r.ep.cars.speed[0]}`);
});
