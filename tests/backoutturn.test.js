'use strict';
// Beyond the paper: backing out turning (sensor.js backOutTurn, car.js backOut). A car its brakes hold at a stop
// backs out (sensor.js backOut, tests/backout.test.js) straight, and its driver then takes the same way again; at a
// junction turn taken too wide it stood there, or backed and came back, until its clock ran out (docs/city.md,
// "Backing out, turning"). With backOutTurn the wheel is turned against its driver's steering while it backs, so
// that its nose swings the way the driver steers, as in a three-point turn. The flags: tests/brakeflags.test.js;
// car.backOut's wheel: tests/backout.test.js.
const test = require('node:test');
const assert = require('node:assert/strict');
const car = require('../car.js');
const sensor = require('../sensor.js');
const network = require('../network.js');
const race = require('../city/race.js');
const storage = require('../page/storage.js');
const settings = require('../page/settings.js');
const { straightRoad, constantBrain, driveIntoBrakes, brainFileOf, PLUS_MAP } = require('./helpers.js');

const BLOCK = { along: 600, w: 240, h: 20 }; // across the whole road, its near face 390 px ahead
// a street 240 px wide: in one 100 px wide, backing out turning swings the car's tail into the kerb
const WIDE = [{ points: [[0, 0], [0, -2000]], width: 240, lanes: 1 }];
const TURN = { emergencyBrake: true, backOut: true, backOutTurn: true };

const drive = driveIntoBrakes; // one car driven by the keys into its brakes (tests/helpers.js)

test('backing out turning: its nose swings the way its driver steers while it backs, and it drives on', () => {
  const rd = straightRoad({ roads: WIDE, obstacles: [BLOCK] });
  for (const steer of [1, -1]) {
    const straight = drive(rd, { emergencyBrake: true, backOut: true }, steer, 700);
    const turning = drive(rd, TURN, steer, 700);
    assert.equal(turning.status, 'running', `steer ${steer}: no crash`);
    const back = turning.trail.findIndex((p) => p.v < 0);
    assert.equal(back, straight.trail.findIndex((p) => p.v < 0), 'it backs out when the straight one does');
    const before = turning.trail[back - 1].angle;
    const after = turning.trail[back + 39].angle;
    assert.ok((after - before) * steer > 0.3, `steer ${steer}: turned ${after - before} rad while backing`);
    assert.equal(straight.trail[back + 39].angle, straight.trail[back - 1].angle, 'the straight one: none');
    const moves = turning.trail.slice(back + 40);
    assert.ok(moves.some((p) => p.v > 0.5), 'then its driver has it again and drives on');
  }
  // in a street 100 px wide, while it backs out: straight, it stays on the road; turning, its tail leaves it
  const narrow = straightRoad({ obstacles: [{ along: 600, w: 80, h: 20 }] });
  const backing = (t) => t.trail.slice(0, t.trail.findIndex((p) => p.v < 0) + 40);
  const running = (t) => backing(t).every((p) => p.status === car.STATUS.RUNNING);
  assert.equal(running(drive(narrow, { emergencyBrake: true, backOut: true }, 1, 700)), true, 'straight: room');
  assert.equal(running(drive(narrow, TURN, 1, 700)), false, "turning: its tail swings into a narrow street's kerb");
});

test('backing out turning: a car that never backs out drives as before, to the bit', () => {
  const rd = straightRoad({ obstacles: [] });
  const plain = drive(rd, { emergencyBrake: true, backOut: true }, 0.5, 300);
  const turning = drive(rd, TURN, 0.5, 300);
  assert.ok(plain.trail.every((p) => p.v >= 0), 'nothing holds it');
  assert.deepEqual(turning.trail, plain.trail);
});

test('backing out turning: the sensor, the brain file, the page and a race check it and keep it', () => {
  assert.throws(() => sensor.createSensor({ backOutTurn: 1 }), /sensor\.backOutTurn must be true or false, got 1/);
  const noBack = { emergencyBrake: true, backOutTurn: true };
  assert.throws(() => sensor.createSensor(noBack), /sensor\.backOutTurn needs sensor\.backOut/);
  const s = sensor.createSensor(TURN);
  assert.equal(s.inputs, 8, 'no input more: the same [8-10-2]');
  const straight = sensor.sensorSettings(sensor.createSensor({ emergencyBrake: true, backOut: true }));
  assert.equal(straight.backOutTurn, undefined, "the straight ones' files are kept");
  const { file, back, with: withSensor } = brainFileOf(s, 't.json');
  assert.equal(file.sensor.backOutTurn, true);
  assert.equal(sensor.createSensor(sensor.settingsOf(back.meta.sensor, 8)).backOutTurn, true);
  const bad = /b\.json: sensor\.backOutTurn: expected true or false, got "yes"/;
  assert.throws(() => network.fromJSON(withSensor({ backOutTurn: 'yes' }), 'b.json'), bad);
  const needs = /c\.json: sensor\.backOutTurn: turns as the car backs out: it needs "backOut": true/;
  assert.throws(() => network.fromJSON(withSensor({ backOut: false }), 'c.json'), needs);
  const backs = Object.assign({}, settings.DEFAULT_SETTINGS, { emergencyBrake: true, backOut: true });
  const turns = Object.assign({}, backs, { backOutTurn: true });
  assert.match(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(backs)), /backs out \(Backing out: turning/);
  assert.equal(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(turns)), '');
  const noBackOut = Object.assign({}, turns, { backOut: false });
  assert.throws(() => settings.check(noBackOut, 'x'), /x: settings: sensor\.backOutTurn needs sensor\.backOut/);
  assert.equal(settings.sensorOf(settings.check(turns)).backOutTurn, true, "the page's setting");
  const racers = [
    { name: 'straight', genome: constantBrain(3, 0), fan: race.fanOf({ emergencyBrake: true, backOut: true }) },
    { name: 'turning', genome: constantBrain(3, 0), fan: race.fanOf(TURN) },
  ];
  const r = race.createRace(PLUS_MAP, 3, 1, racers, { countdownSteps: 0, extras: false });
  assert.deepEqual(
    r.ep.carSensors.map((x) => x.backOutTurn),
    [false, true],
    'each racer backs out as its brain file says',
  );
});

test('backing out turning: one thread and two workers train the same genomes; the GA scores other drives', async () => {
  const nodeio = require('../cli/nodeio.js');
  const { optionTrainsAlike } = require('./helpers.js');
  const roads = [nodeio.loadTrack('obstacles'), nodeio.loadTrack('helsinki-r5')];
  await optionTrainsAlike(roads, { route: true, emergencyBrake: true, backOut: true }, { backOutTurn: true });
});
