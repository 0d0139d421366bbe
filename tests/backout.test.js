'use strict';
// Beyond the paper: backing out (sensor.js backOut, car.js backOut). With emergency braking a car stops 5 px
// short of what is ahead, and a standing car cannot turn: it stood there until the stall clock ended its drive
// (docs/navigate.md, "Backing out"). With backOut, a car its brakes have held at a stop for 20 steps backs out
// straight for 40.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const car = require('../car.js');
const sensor = require('../sensor.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const race = require('../city/race.js');
const storage = require('../page/storage.js');
const settings = require('../page/settings.js');
const cli = require('../cli/flags.js');
const helpers = require('./helpers.js');
const { straightRoad, constantBrain, driveIntoBrakes, brainFileOf, PLUS_MAP, trainWith, runCli, refusedCli } = helpers;

const BLOCK = { along: 600, w: 80, h: 20 }; // across the whole 1-lane road, its near face 390 px ahead

/** One car on rd driven by the keys (tests/helpers.js driveIntoBrakes), with the brakes, backing out or not. */
const drive = (rd, backOut, steer, steps) => driveIntoBrakes(rd, { emergencyBrake: true, backOut }, steer, steps);

test('backing out: a car the brakes hold short of a block backs out, then its driver has it again', () => {
  const rd = straightRoad({ obstacles: [BLOCK] });
  const stays = drive(rd, false, 0, 900);
  assert.equal(stays.status, 'running');
  const last = stays.trail.slice(-500);
  assert.ok(last.every((p) => p.v >= 0 && Math.abs(p.y - last[0].y) < 1), 'without: it stands short of the block');
  const backs = drive(rd, true, 0, 900);
  assert.equal(backs.status, 'running', 'no crash');
  const back = backs.trail.findIndex((p) => p.v < 0);
  assert.ok(back > 0 && backs.trail[back - 20].v < 0.05, 'it backs out after 20 steps at a stop');
  assert.ok(Math.min(...backs.trail.map((p) => p.v)) >= -1.5 - 1e-9, 'at most at its reverse top speed');
  assert.ok(backs.trail[back + 39].y > backs.trail[back].y + 30, 'it backs out more than 30 px');
  const forward = backs.trail.findIndex((p, k) => k > back + 39 && p.v > 0);
  assert.ok(forward > 0 && forward < back + 50, 'then its driver has it again, and drives on');
  assert.ok(backs.trail.slice(forward).some((p) => p.v < 0), 'held again, it backs out again');
});

test('backing out: straight, whatever its driver steers; then the driver turns it with the room it made', () => {
  const rd = straightRoad({ obstacles: [BLOCK] });
  for (const steer of [1, -1]) {
    const stays = drive(rd, false, steer, 600);
    const still = stays.trail[stays.trail.length - 1].angle;
    assert.ok(Math.abs(still) < 0.4, `without: a standing car does not turn: ${still} rad`);
    const backs = drive(rd, true, steer, 600);
    const back = backs.trail.findIndex((p) => p.v < 0);
    const a = backs.trail[back].angle;
    assert.ok(backs.trail.slice(back, back + 40).every((p) => p.angle === a), `steer ${steer}: straight back`);
    const last = backs.trail[backs.trail.length - 1].angle;
    assert.ok(last * steer > still * steer + 0.3, `steer ${steer}: then it turns, ${last} rad against ${still}`);
  }
});

test('backing out: not from a vehicle, which moves on, where it would from a block in the same place', () => {
  const standing = straightRoad({ traffic: [{ along: 600, lane: 0, speed: 0 }] });
  const waits = drive(standing, true, 0, 700);
  assert.equal(waits.status, 'running');
  assert.ok(waits.trail.every((p) => p.v >= 0), 'it waits behind the standing car');
  assert.ok(waits.trail[waits.trail.length - 1].v < 0.05, 'at a stop');
  const block = straightRoad({ obstacles: [{ along: 600, w: 30, h: 50 }] }); // where that car stands, its size
  assert.ok(drive(block, true, 0, 700).trail.some((p) => p.v < 0), 'from a block it backs out');
});

/** Cars standing 6 px short of BLOCK (car 0, its centre at along 559; its brakes hold it 5 px short) and, with
 * racers, each next one `gap` px behind the one before (solid to each other, as in a real race), all at full
 * throttle, brakes that back out, for `steps` steps; extra: the road's other fields (standing traffic). The trail
 * is car 0's. */
function standBefore(extra, racers, gap, steps) {
  const rd = straightRoad(Object.assign({ obstacles: [BLOCK] }, extra));
  const s = sensor.createSensor({ emergencyBrake: true, backOut: true });
  const count = racers || 1;
  const ep = simulation.createEpisode(rd, { count, sensor: s, dropoutP: 0, stallSteps: 1e6, solidCars: count > 1 });
  const genomes = new Float64Array(count * 112);
  for (let i = 0; i < count; i++) genomes.set(constantBrain(3, 0), i * 112);
  simulation.resetEpisode(ep, genomes, new Int32Array(count));
  for (let i = 0; i < count; i++) simulation.placeAt(ep, i, 0, -559 + i * (50 + gap), 0);
  const trail = [];
  for (let t = 0; t < steps && ep.running > 0; t++) {
    simulation.stepEpisode(ep);
    trail.push({ v: ep.cars.speed[0], y: ep.cars.y[0] });
  }
  const ends = Array.from(ep.status, (st, i) => `${car.statusName(st)} ${ep.endHit[i]}`);
  return { trail, ends };
}

test('backing out: not into a vehicle standing behind the car; it stops short of one it nears', () => {
  const standing = (gap) => ({ traffic: [{ along: 559 - 50 - gap, lane: 0, speed: 0 }] }); // a car's length behind
  const none = standBefore({}, 1, 0, 200);
  assert.ok(none.trail.some((p) => p.v < -1), 'nothing behind: it backs out');
  const near = standBefore(standing(10), 1, 0, 300);
  assert.deepEqual(near.ends, ['running 0'], 'no crash into the car 10 px behind');
  assert.ok(near.trail.every((p) => p.v >= 0), 'it does not back out');
  const farther = standBefore(standing(45), 1, 0, 300);
  assert.deepEqual(farther.ends, ['running 0'], 'no crash into the car 45 px behind (40 steps back are 52 px)');
  const back = Math.max(...farther.trail.map((p) => p.y)) - -559;
  assert.ok(back > 5 && back < 45 - 10, `it backs out ${back} px and stops over 10 px short of it`);
});

test('backing out in a real race: not into the racer that stopped behind it', () => {
  const queue = standBefore({}, 2, 60, 400); // the second drives up to the first and stops behind it
  assert.deepEqual(queue.ends, ['running 0', 'running 0'], 'neither is out');
  assert.ok(queue.trail.slice(100).every((p) => p.v >= 0), 'the first does not back out into the second');
});

test('car.backOut: 20 held steps in a row, then 40 steps at full reverse with the wheel straight (or turned)', () => {
  const spec = car.carSpec();
  const cars = car.createCars(1);
  car.placeCar(cars, 0, 0, 0, 0, spec);
  const c = new Float64Array(2);
  const step = (held, turn = 0) => {
    c[0] = 0.8;
    c[1] = 0.3;
    car.backOut(cars, 0, c, 0, spec, held, 0, turn);
    return [c[0], c[1]];
  };
  for (let k = 0; k < 19; k++) assert.deepEqual(step(1), [0.8, 0.3], 'held, not yet 20 steps');
  assert.deepEqual(step(0), [0.8, 0.3], 'a free step starts the count again');
  for (let k = 0; k < 20; k++) assert.deepEqual(step(1), [0.8, 0.3]);
  for (let k = 0; k < 40; k++) assert.deepEqual(step(0), [-1, 0], `backing out, step ${k + 1}`);
  assert.deepEqual(step(0), [0.8, 0.3], 'then the driver again');
  // backing out turning (sensor.backOutTurn, tests/backoutturn.test.js): the wheel against the driver's
  for (let k = 0; k < 20; k++) step(1, 1);
  for (let k = 0; k < 40; k++) assert.deepEqual(step(0, 1), [-1, -0.3], `backing out turning, step ${k + 1}`);
  assert.deepEqual(step(0, 1), [0.8, 0.3], 'then the driver again');
  car.placeCar(cars, 0, 0, 0, 0, spec);
  assert.deepEqual([cars.heldSteps[0], cars.backingSteps[0]], [0, 0], 'placing the car starts it afresh');
  // a vehicle behind it (blocked): no backing out, and a car backing brakes what speed backwards it has
  for (let k = 0; k < 20; k++) step(1);
  assert.equal(cars.backingSteps[0], 40, 'about to back out');
  cars.speed[0] = -1;
  c[0] = -1;
  c[1] = 0.3;
  car.backOut(cars, 0, c, 0, spec, 1, 1);
  assert.deepEqual([c[0], c[1], cars.backingSteps[0], cars.heldSteps[0]], [1, 0.3, 0, 0], 'full brake, no backing');
  cars.speed[0] = -0.1;
  c[0] = -1;
  car.backOut(cars, 0, c, 0, spec, 1, 1);
  assert.ok(Math.abs(c[0] - 0.5) < 1e-12, `to a stop and no further: a = ${c[0]}`);
  cars.speed[0] = 0;
  c[0] = 0.8;
  car.backOut(cars, 0, c, 0, spec, 1, 1);
  assert.equal(c[0], 0.8, 'standing, its driver may go on');
});

test('car.emergencyBrake says when it holds the car at a stop: nothing ahead free and its driver asking to go', () => {
  const spec = car.carSpec();
  const cars = car.createCars(1);
  car.placeCar(cars, 0, 0, 0, 0, spec);
  const c = new Float64Array(2);
  const held = (a, clear) => {
    c[0] = a;
    return car.emergencyBrake(cars, 0, c, 0, spec, clear, 100);
  };
  assert.equal(held(1, 5), 1, 'at the gap, asked to go');
  assert.equal(held(1, 5.01), 1, 'a hair past it: the limit is below a step of friction');
  assert.equal(held(1, 7), 0, 'room to roll');
  assert.equal(held(-0.5, 5), 0, 'its driver reverses by itself');
  assert.equal(held(0, 5), 0, 'its driver does not ask to go');
});

test('backing out: the sensor, the brain file and the page check it and keep it; it needs emergency braking', () => {
  assert.throws(() => sensor.createSensor({ backOut: 1 }), /sensor\.backOut must be true or false, got 1/);
  assert.throws(() => sensor.createSensor({ backOut: true }), /sensor\.backOut needs sensor\.emergencyBrake/);
  const s = sensor.createSensor({ emergencyBrake: true, backOut: true });
  assert.equal(s.inputs, 8, 'no input more: the same [8-10-2]');
  const brakesOnly = sensor.sensorSettings(sensor.createSensor({ emergencyBrake: true }));
  assert.equal(brakesOnly.backOut, undefined, 'the brakes\' files are kept');
  const { file, back, with: withSensor } = brainFileOf(s, 'bo.json');
  assert.equal(file.sensor.backOut, true);
  assert.equal(sensor.createSensor(sensor.settingsOf(back.meta.sensor, 8)).backOut, true);
  assert.throws(() => network.fromJSON(withSensor({ backOut: 'yes' }), 'b.json'), /b\.json: sensor\.backOut: expected/);
  assert.throws(
    () => network.fromJSON(withSensor({ emergencyBrake: false }), 'c.json'),
    /c\.json: sensor\.backOut: backs out when the brakes hold the car: it needs "emergencyBrake": true/,
  );
  const paper = settings.DEFAULT_SETTINGS;
  const brakes = Object.assign({}, paper, { emergencyBrake: true });
  const both = Object.assign({}, brakes, { backOut: true });
  assert.match(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(brakes)), /backs out when its brakes/);
  assert.equal(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(both)), '');
  assert.throws(() => settings.check(Object.assign({}, paper, { backOut: true }), 'x'), /x: settings: sensor\.backOut/);
  assert.equal(settings.check(both).backOut, true);
});

test('backing out in a race: a racer backs out as its brain file says, beside racers that do not', () => {
  const racers = [
    { name: 'brakes', genome: constantBrain(3, 0), fan: race.fanOf({ emergencyBrake: true }) },
    { name: 'backs out', genome: constantBrain(3, 0), fan: race.fanOf({ emergencyBrake: true, backOut: true }) },
  ];
  const r = race.createRace(PLUS_MAP, 3, 1, racers, { countdownSteps: 0, extras: false });
  assert.deepEqual(
    r.ep.carSensors.map((x) => x.backOut),
    [false, true],
  );
});

test('train.js --back-out writes a brain file that says so; without --emergency-brake it is refused', () => {
  const { out, brain: b } = trainWith('--emergency-brake', '--back-out');
  assert.deepEqual([b.net.shape, b.meta.sensor.emergencyBrake, b.meta.sensor.backOut], [[8, 10, 2], true, true]);
  fs.rmSync(out);
  refusedCli(
    ['cli/train.js', '--back-out', '--generations', '1', '--out', out],
    /--back-out needs --emergency-brake/,
    out,
  );
});

test('npm run city -- --back-out: its brains and the reference controllers drive a car that backs out', () => {
  const city = require('../cli/city.js');
  const options = require('../cli/cityoptions.js');
  const on = cli.parse(city.SPEC, ['--emergency-brake', '--back-out']);
  assert.equal(options.sensorOf(on).backOut, true);
  assert.deepEqual(city.referenceOptions(on).sensor, { emergencyBrake: true, backOut: true });
  assert.deepEqual(city.referenceOptions(cli.parse(city.SPEC, ['--emergency-brake'])).sensor, { emergencyBrake: true });
  assert.throws(() => options.checkOptions(cli.parse(city.SPEC, ['--back-out'])), /--back-out needs --emergency-brake/);
});

test("npm run navigate -- --route-back-out: the route-aware driver's car backs out; --route-from must agree", () => {
  const navigate = require('../cli/navigate.js');
  const on = cli.parse(navigate.SPEC, ['--route-brake', '--route-back-out']);
  const brakes = cli.parse(navigate.SPEC, ['--route-brake']);
  assert.equal(navigate.modesOf(on).route.sensor.backOut, true);
  assert.equal(navigate.modesOf(on).corridor.sensor.backOut, undefined, "the corridor driver keeps the paper's car");
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'back-out-'));
  const net = network.createNetwork([10, 10, 2]);
  const write = (name, a) => {
    const meta = sensor.sensorSettings(sensor.createSensor(navigate.modesOf(a).route.sensor));
    const brain = network.toJSON(net, new Float64Array(net.size), { sensor: meta });
    fs.writeFileSync(path.join(dir, name), JSON.stringify(brain));
  };
  write('route-brain-1.json', brakes);
  write('city-brain-1.json', brakes);
  const refused = /route-brain-1\.json: meta\.sensor\.backOut: expected a car that backs out/;
  assert.throws(() => navigate.storedBrain('route', dir, 1, on), refused);
  assert.equal(navigate.storedBrain('route', dir, 1, on, 'city').length, net.size, 'a --route-init start may differ');
  fs.rmSync(dir, { recursive: true });
  const r = runCli(['cli/navigate.js', '--route-back-out', '--out', path.join(dir, 'never')]);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /--route-back-out needs --route-brake/);
});
