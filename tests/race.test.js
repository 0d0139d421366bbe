'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const race = require('../city/race.js');
const { PLUS_MAP: MAP, constantBrain: brain } = require('./helpers.js');

test('race ordering and finish detection: faster first, then by progress; the record replays step for step', () => {
  const racers = [
    { name: 'slow', genome: brain(0.3) },
    { name: 'fast', genome: brain(3) },
    { name: 'wall', genome: brain(3, 1) },
    { name: 'you', genome: null },
  ];
  // no traffic or blocks: the brains ignore their rays
  const r = race.createRace(MAP, 3, 1, racers, { countdownSteps: 30, extras: false });
  assert.equal(r.rd.routeLengthPx, 3000 - 80);
  for (let k = 0; k < 30; k++) race.stepRace(r, [1, 0]);
  assert.equal(r.state, 'racing');
  assert.equal(r.ep.time, 0, 'nobody moves during the countdown');
  let k = 0;
  // the person drives 400 steps, then stops
  while (r.state !== 'done' && k++ < 20000) race.stepRace(r, k < 400 ? [1, 0] : [0, 0]);
  const st = race.standings(r);
  assert.deepEqual(
    st.map((x) => x.name),
    ['fast', 'slow', 'you', 'wall'],
  );
  assert.deepEqual(
    st.map((x) => x.status),
    ['finished', 'finished', 'timeout', 'offroad'],
  );
  assert.ok(st[0].timeS < st[1].timeS);
  assert.equal(st[0].timeS, r.finishStep[1] / 60);
  assert.ok(st[2].progressPx > st[3].progressPx);
  // a finish is the last gate: a racer that finished has passed every checkpoint
  assert.equal(r.ep.checkpoints[1], r.rd.totalCheckpoints);
  const again = race.replay(r);
  let j = 0;
  while (again.state !== 'done' && j++ < 20000) race.stepRace(again, [0, 1]); // live controls are ignored in a replay
  assert.deepEqual(
    race.standings(again).map((x) => [x.name, x.status, x.timeS, x.progressPx]),
    st.map((x) => [x.name, x.status, x.timeS, x.progressPx]),
  );
});

test("a race goes through its stops in order along Dijkstra's route, and refuses two people", () => {
  // south → east → back → north
  const r = race.createRace(MAP, 3, 1, [{ name: 'a', genome: brain(3) }], { via: [2], extras: false });
  assert.equal(r.rd.routeLengthPx, 1500 + 1500 + 1500 + 1500 - 80);
  assert.deepEqual(r.rd.city.route.nodes, [3, 0, 2, 0, 1]);
  assert.throws(
    () =>
      race.createRace(MAP, 3, 1, [
        { name: 'x', genome: null },
        { name: 'y', genome: null },
      ]),
    /only one person/,
  );
  assert.throws(
    () => race.createRace(MAP, 3, 1, [{ name: 'x', genome: new Float64Array(10) }]),
    /x: a racer's brain must be \[8-10-2\]/,
  );
});

test('a racer that crashed is placed behind a racer still driving, even with more progress', () => {
  const racers = [
    { name: 'crawler', genome: brain(0.05) },
    { name: 'wall', genome: brain(3, 1) },
  ];
  const r = race.createRace(MAP, 3, 1, racers, { countdownSteps: 0, extras: false });
  let k = 0;
  while (r.ep.status[1] === 0 && k++ < 2000) race.stepRace(r, [0, 0]);
  for (let j = 0; j < 5; j++) race.stepRace(r, [0, 0]);
  assert.equal(r.ep.status[0], 0, 'the crawler is still driving');
  assert.ok(r.ep.progress[1] > r.ep.progress[0], 'the crashed racer got further first');
  assert.deepEqual(
    race.standings(r).map((x) => [x.name, x.status]),
    [
      ['crawler', 'running'],
      ['wall', 'offroad'],
    ],
  );
  assert.equal(race.headline(r), 'race');
});

test('a race that every racer crashed ends with "nobody reached the finish", not "finished"', () => {
  const r = race.createRace(MAP, 3, 1, [{ name: 'wall', genome: brain(3, 1) }], { countdownSteps: 0, extras: false });
  let k = 0;
  while (r.state !== 'done' && k++ < 5000) race.stepRace(r, [0, 0]);
  assert.equal(r.state, 'done');
  assert.equal(race.headline(r), 'race over: nobody reached the finish');
  const won = race.createRace(MAP, 3, 1, [{ name: 'fast', genome: brain(3) }], { countdownSteps: 0, extras: false });
  k = 0;
  while (won.state !== 'done' && k++ < 20000) race.stepRace(won, [0, 0]);
  assert.equal(race.headline(won), 'race over');
});

test('only brains of the paper\'s network and sensor can race: split rays, route inputs, other rays cannot', () => {
  const sensor = require('../sensor.js');
  const paper = sensor.sensorSettings(sensor.createSensor());
  assert.equal(race.canRace([8, 10, 2], paper), true);
  assert.equal(race.canRace([8, 10, 2], undefined), true, 'a file without sensor settings is the paper\'s');
  assert.equal(race.canRace([10, 10, 2], sensor.sensorSettings(sensor.createSensor({ route: true }))), false);
  // the same [8-10-2] shape from 6 rays + the route, or 8 rays of another reach: not the car a race drives
  assert.equal(race.canRace([8, 10, 2], sensor.createSensor({ rayCount: 6, route: true })), false);
  assert.equal(race.canRace([8, 10, 2], Object.assign({}, paper, { rayLengthPx: 200 })), false);
  assert.equal(race.canRace([16, 10, 2], sensor.createSensor({ split: true })), false);
  // a fan of another angle races only in a race of that fan (cli/city.js --ray-spread), all racers alike
  const narrow = Object.assign({}, paper, { raySpreadRad: Math.PI / 2 });
  assert.equal(race.canRace([8, 10, 2], narrow), false, "not in the page's race");
  assert.equal(race.canRace([8, 10, 2], narrow, Math.PI / 2), true);
  assert.equal(race.canRace([8, 10, 2], paper, Math.PI / 2), false);
  assert.equal(race.canRace([8, 10, 2], undefined, Math.PI / 2), false, "a file without settings has the paper's fan");
});

test("a race's fan: its racers sense with the race's spread, and the default race is the page's", () => {
  const sensor = require('../sensor.js');
  const r = race.createRace(MAP, 3, 1, [{ name: 'a', genome: brain(3) }], { raySpreadRad: Math.PI / 2 });
  assert.equal(r.ep.sensor.raySpreadRad, Math.PI / 2);
  const plain = race.createRace(MAP, 3, 1, [{ name: 'a', genome: brain(3) }]);
  assert.equal(plain.ep.sensor.raySpreadRad, sensor.DEFAULTS.raySpreadRad);
});

test('race check: every racer of every race counts, a parked racer never finishes, races repeat', () => {
  const races = require('../eval/races.js');
  const nodeio = require('../cli/nodeio.js');
  const data = nodeio.loadMap('kamppi').data;
  const parked = { name: 'parked', genome: brain(0, 0) };
  const racers = [parked, { name: 'straight', genome: brain(3, 0) }];
  const r = races.raceCheck(data, racers, { races: 2, maxSteps: 3000 });
  assert.equal(r.runs, 4);
  assert.equal(r.races.length, 2);
  assert.equal(r.byRacer.parked, 0);
  assert.equal(r.finished, r.byRacer.parked + r.byRacer.straight);
  for (const one of r.races) assert.equal(one.rows.length, 2);
  const again = races.raceCheck(data, racers, { races: 2, maxSteps: 3000 });
  assert.deepEqual(again.races.map((x) => [x.from, x.to]), r.races.map((x) => [x.from, x.to]));
});
