'use strict';
// The real race (issue 17, city/race.js options.open): open streets, racers solid to each other and
// seen by each other's rays, a starting grid, paper brains racing beside route-aware ones.
const test = require('node:test');
const assert = require('node:assert/strict');
const race = require('../city/race.js');
const road = require('../road.js');
const car = require('../car.js');
const sensor = require('../sensor.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const utils = require('../utils.js');
const raycast = require('../raycast.js');
const { PLUS_MAP: MAP, constantBrain: brain } = require('./helpers.js');

function runToEnd(r) {
  r.countdown = 0;
  r.state = 'racing';
  while (r.state !== 'done' && r.step < 20000) race.stepRace(r, null);
  return race.standings(r);
}

test('a real race: a faster racer behind a slow one runs into it and both are out; ghosts pass through', () => {
  const racers = [
    { name: 'slow', genome: brain(0.3) },
    { name: 'fast', genome: brain(3) },
  ];
  // a seed whose grid puts the fast racer behind (the grid's order is drawn from the seed, front last)
  let seed = 1;
  while (race.createRace(MAP, 3, 1, racers, { open: true, seed, extras: false }).grid[0] !== 1) seed++;
  const real = race.createRace(MAP, 3, 1, racers, { open: true, seed, extras: false });
  assert.deepEqual(real.grid, [1, 0]);
  const gap = real.ep.cars.y[1] - real.ep.cars.y[0];
  assert.ok(Math.abs(gap - race.DEFAULTS.gridGapPx) < 1e-9, `single file, ${race.DEFAULTS.gridGapPx} px apart: ${gap}`);
  const rows = runToEnd(real);
  assert.deepEqual(rows.map((x) => x.status).sort(), ['crashed', 'crashed']);
  assert.deepEqual(rows.map((x) => x.crashedInto), ['racer', 'racer']);
  assert.ok(rows.every((x) => x.progressShare < 0.5), 'early in the race');
  // the fast racer in front: both finish, the fast one first, by the time to the destination
  let front = 1;
  while (race.createRace(MAP, 3, 1, racers, { open: true, seed: front, extras: false }).grid[0] !== 0) front++;
  const clear = runToEnd(race.createRace(MAP, 3, 1, racers, { open: true, seed: front, extras: false }));
  assert.deepEqual(clear.map((x) => [x.name, x.status]), [['fast', 'finished'], ['slow', 'finished']]);
  assert.ok(clear[0].timeS < clear[1].timeS);
  const ghosts = runToEnd(race.createRace(MAP, 3, 1, racers, { seed, extras: false }));
  assert.deepEqual(ghosts.map((x) => [x.name, x.status]), [['fast', 'finished'], ['slow', 'finished']]);
});

test('solid cars see each other: a ray of the car behind meets the car ahead, only when solid', () => {
  const data = Object.assign({}, MAP, { route: { from: 3, to: 1, open: true } });
  const rd = road.buildRoad(data, 'plus.json');
  const kindsBehind = (solid) => {
    const net = network.createNetwork('8-10-2');
    const ep = simulation.createEpisode(rd, { count: 2, net, solidCars: solid });
    simulation.resetEpisode(ep, new Float64Array(2 * net.size));
    simulation.placeAt(ep, 0, 30, 1000, 0);
    simulation.placeAt(ep, 1, 30, 920, 0); // 80 px ahead (up), in the same lane
    simulation.stepEpisode(ep);
    const n = ep.sensor.rayCount;
    return { kinds: Array.from(ep.rayKinds.slice(0, n)), dists: Array.from(ep.dists.slice(0, n)), ep };
  };
  const solid = kindsBehind(true);
  const hit = solid.kinds.indexOf(3);
  assert.ok(hit >= 0, `a ray of the car behind sees the racer ahead: ${solid.kinds}`);
  assert.ok(solid.dists[hit] > 50 && solid.dists[hit] < 80, `at the racer's tail: ${solid.dists[hit]}`);
  assert.deepEqual(Array.from(solid.ep.status), [0, 0], 'seeing is not touching');
  assert.ok(!kindsBehind(false).kinds.includes(3), 'ghosts see no racer');
});

test('a paper brain in a real race drives exactly as it does alone (zero weights on the route readings)', () => {
  const rng = utils.createRng(9);
  const small = network.createNetwork('8-10-2');
  const genome = new Float64Array(small.size);
  network.initGenome(small, rng, genome, 0);
  genome[110] += 2; // b2: it drives (its rays still steer it)
  const big = network.createNetwork(race.ROUTE_SHAPE);
  const embedded = race.embedRays(genome);
  const inputs = Float64Array.from({ length: 10 }, () => rng() * 4 - 2);
  const a = new Float64Array(2);
  const b = new Float64Array(2);
  network.forward(small, genome, 0, inputs, 0, a, 0, new Float64Array(10), 0, null, 0);
  network.forward(big, embedded, 0, inputs, 0, b, 0, new Float64Array(10), 0, null, 0);
  assert.deepEqual(Array.from(b), Array.from(a));
  const r = race.createRace(MAP, 3, 1, [{ name: 'alone', genome }], { open: true, extras: false });
  const rd = road.buildRoad(Object.assign({}, MAP, { route: { from: 3, to: 1, open: true } }), 'plus.json');
  const ep = simulation.createEpisode(rd, { count: 1, net: small, dropoutP: 0, stallSteps: race.DEFAULTS.stallSteps });
  simulation.resetEpisode(ep, genome, [0]);
  r.countdown = 0;
  r.state = 'racing';
  for (let k = 0; k < 300; k++) {
    race.stepRace(r, null);
    simulation.stepEpisode(ep);
  }
  assert.ok(ep.odometer[0] > 100, `it drove: ${ep.odometer[0]} px`);
  assert.deepEqual([r.ep.cars.x[0], r.ep.cars.y[0], r.ep.status[0]], [ep.cars.x[0], ep.cars.y[0], ep.status[0]]);
});

test('who may race where: route-aware brains in a real race only; stops are refused in one', () => {
  const route = sensor.sensorSettings(sensor.createSensor({ route: true }));
  assert.equal(race.canRaceOpen([10, 10, 2], route), true);
  assert.equal(race.canRace([10, 10, 2], route), false);
  assert.equal(race.canRaceOpen([8, 10, 2], undefined), true);
  assert.equal(race.canRaceOpen([10, 10, 2], { rayCount: 10 }), false, 'ten rays are not the route sensor');
  assert.equal(race.canRaceOpen([18, 10, 2], { route: true, split: true }), false);
  const routeBrain = { name: 'nav', genome: new Float64Array(network.createNetwork([10, 10, 2]).size), route: true };
  assert.throws(() => race.createRace(MAP, 3, 1, [routeBrain]), /nav: .*real race only/);
  const r = race.createRace(MAP, 3, 1, [routeBrain, { name: 'paper', genome: brain(1) }], { open: true });
  assert.equal(r.ep.net.nIn, 10);
  assert.throws(() => race.createRace(MAP, 3, 1, [routeBrain], { open: true, via: [2] }), /no stops/);
  const many = Array.from({ length: 12 }, (_, k) => ({ name: `r${k}`, genome: brain(1) }));
  const tooShort = /12 racers .* at least \d+ m; this one is \d+ m/;
  assert.throws(() => race.createRace(MAP, 3, 1, many, { open: true }), tooShort);
  assert.equal(car.HIT.RACER, 5);
});

test('a real race of racers trained with different fans: each racer senses and drives with its own', () => {
  const rng = utils.createRng(11);
  const net = network.createNetwork(race.ROUTE_SHAPE);
  const genome = new Float64Array(net.size);
  network.initGenome(net, rng, genome, 0);
  genome[net.offsets.b2] += 2; // it drives
  const fan90 = { raySpreadRad: Math.PI / 2, rayFocus: 1 };
  const stepBoth = (a, b, steps) => {
    for (const r of [a, b]) {
      r.countdown = 0;
      r.state = 'racing';
    }
    for (let k = 0; k < steps; k++) {
      race.stepRace(a, null);
      race.stepRace(b, null);
    }
  };
  // a 90° racer alone: its own sensor in a 180° race drives as the race's sensor at 90° does
  const alone = (fan) => [{ name: 'n', genome, route: true, fan }];
  const own = race.createRace(MAP, 3, 1, alone(fan90), { open: true, extras: false });
  const all90 = race.createRace(MAP, 3, 1, alone(), { open: true, extras: false, raySpreadRad: Math.PI / 2 });
  const all180 = race.createRace(MAP, 3, 1, alone(), { open: true, extras: false });
  assert.equal(all90.ep.carSensors, null, 'one fan: no sensor per racer');
  assert.ok(Math.abs(simulation.sensorOf(own.ep, 0).raySpreadRad - Math.PI / 2) < 1e-12);
  stepBoth(own, all90, 300);
  stepBoth(all180, all180, 150);
  assert.ok(own.ep.odometer[0] > 100, `it drove: ${own.ep.odometer[0]} px`);
  const where = (r) => [r.ep.cars.x[0], r.ep.cars.y[0], r.ep.status[0]];
  assert.deepEqual(where(own), where(all90));
  assert.notDeepEqual(where(own), where(all180), 'the fan changes how it drives');
  assert.deepEqual(Array.from(own.ep.dists), Array.from(all90.ep.dists));
  // two fans in one race: each racer's rays are its own sensor's, cast where it stands
  const mixed = race.createRace(MAP, 3, 1, [
    { name: 'wide', genome, route: true },
    { name: 'narrow', genome, route: true, fan: fan90 },
  ], { open: true, extras: false });
  stepBoth(mixed, race.createRace(MAP, 3, 1, alone(), { open: true }), 40);
  const ep = mixed.ep;
  const nr = ep.sensor.rayCount;
  for (let i = 0; i < 2; i++) {
    const s = simulation.sensorOf(ep, i);
    assert.ok(Math.abs(s.raySpreadRad - [Math.PI, Math.PI / 2][i]) < 1e-12, `racer ${i}'s fan`);
    const dists = new Float64Array(nr * 2);
    const kinds = new Uint8Array(nr * 2);
    raycast.castRays(s, ep.world, ep.cars, i, new Float64Array(ep.readings.length), i * nr, dists, kinds);
    simulation.senseCar(ep, i);
    assert.deepEqual(Array.from(ep.dists.slice(i * nr, i * nr + nr)), Array.from(dists.slice(i * nr, i * nr + nr)));
  }
  assert.notDeepEqual(Array.from(ep.carExtents[0]), Array.from(ep.carExtents[1]), 'each fan its body extents');
  // a race on corridors shares one fan, and a brain of another fan is offered in a real race only
  const corridor = () => race.createRace(MAP, 3, 1, [{ name: 'p', genome: brain(1), fan: fan90 }], { extras: false });
  assert.throws(corridor, /share one fan/);
  const s90 = sensor.sensorSettings(sensor.createSensor({ route: true, raySpreadRad: Math.PI / 2 }));
  assert.equal(race.canRaceOpen([10, 10, 2], s90), true);
  assert.equal(race.canRace([8, 10, 2], Object.assign({}, s90, { route: false })), false);
  assert.deepEqual(race.fanOf(s90), fan90);
});
