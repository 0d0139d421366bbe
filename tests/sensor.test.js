'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const sensor = require('../sensor.js');
const raycast = require('../raycast.js');
const simulation = require('../simulation.js');
const car = require('../car.js');
const road = require('../road.js');
const { straightRoad, PLUS_MAP } = require('./helpers.js');

function readingsAt(rd, x, y, angleRad, sensorOptions) {
  const s = sensor.createSensor(sensorOptions);
  const ep = simulation.createEpisode(rd, {
    count: 1,
    sensor: s,
    net: require('../network.js').createNetwork([s.rayCount, 4, 2]),
  });
  car.placeCar(ep.cars, 0, x, y, angleRad, ep.spec);
  const out = new Float64Array(s.rayCount);
  const dist = new Float64Array(s.rayCount);
  raycast.castRays(s, ep.world, ep.cars, 0, out, 0, dist);
  return { out, dist, s };
}

test('the default sensor is 8 rays of 150 px over 180°, leftmost first', () => {
  const s = sensor.createSensor();
  assert.equal(s.rayCount, 8);
  assert.equal(s.rayLengthPx, 150);
  assert.ok(Math.abs(Math.atan2(s.sinRel[0], s.cosRel[0]) - Math.PI / 2) < 1e-12);
  assert.ok(Math.abs(Math.atan2(s.sinRel[7], s.cosRel[7]) + Math.PI / 2) < 1e-12);
});

test('rays measure the distance to the borders, hand-computed', () => {
  // Car at x = 10 on a road whose borders are at x = −50 and x = +50, heading up.
  const { dist, out } = readingsAt(straightRoad(), 10, -500, 0, { rayCount: 3, raySpreadRad: Math.PI });
  assert.ok(Math.abs(dist[0] - 60) < 1e-9, `left ray ${dist[0]}`); // 90° left: the left border
  assert.equal(dist[1], 150); // straight ahead: nothing within reach
  assert.ok(Math.abs(dist[2] - 40) < 1e-9, `right ray ${dist[2]}`);
  // Eq. 5 with μ = σ = 75: (60 − 75) / 75 = −0.2, clear = +1, (40 − 75) / 75 = −0.4667
  assert.ok(Math.abs(out[0] + 0.2) < 1e-12);
  assert.equal(out[1], 1);
  assert.ok(Math.abs(out[2] + 35 / 75) < 1e-12);
});

test('a diagonal ray reads the border at its slant distance', () => {
  const { dist } = readingsAt(straightRoad(), 0, -500, 0, { rayCount: 2, raySpreadRad: Math.PI / 2 });
  assert.ok(Math.abs(dist[0] - 50 * Math.SQRT2) < 1e-9);
  assert.ok(Math.abs(dist[1] - 50 * Math.SQRT2) < 1e-9);
});

test('rays see obstacles and traffic, nearest hit first', () => {
  // centre y = −600, near face at −590
  const withObstacle = straightRoad({ obstacles: [{ along: 600, w: 40, h: 20 }] });
  const a = readingsAt(withObstacle, 0, -500, 0, { rayCount: 1 });
  assert.ok(Math.abs(a.dist[0] - 90) < 1e-9, `obstacle at ${a.dist[0]}`);
  // a 50 px car centred at y = −620
  const withTraffic = straightRoad({ traffic: [{ along: 620, lane: 0, speed: 0 }] });
  const b = readingsAt(withTraffic, 0, -500, 0, { rayCount: 1 });
  assert.ok(Math.abs(b.dist[0] - 95) < 1e-9, `traffic at ${b.dist[0]}`);
  const beyond = readingsAt(straightRoad({ traffic: [{ along: 900, lane: 0, speed: 0 }] }), 0, -500, 0, {
    rayCount: 1,
  });
  assert.equal(beyond.dist[0], 150);
});

test('bad sensor settings are refused with the setting named', () => {
  assert.throws(() => sensor.createSensor({ rayCount: 0 }), /sensor\.rayCount/);
  assert.throws(() => sensor.createSensor({ rayLengthPx: -1 }), /sensor\.rayLengthPx/);
});

test('a split sensor reads borders and obstacles apart: the nearest of the two is the plain reading', () => {
  // a block 40 px wide straight ahead, 100 px from the car's centre; borders 50 px either side
  const rd = straightRoad({ obstacles: [{ along: 610, w: 40, h: 20 }] });
  const plain = readingsAt(rd, 0, -500, 0, { rayCount: 3 });
  const s = sensor.createSensor({ rayCount: 3, split: true });
  assert.equal(s.inputs, 6);
  const net = require('../network.js').createNetwork([6, 4, 2]);
  const ep = simulation.createEpisode(rd, { count: 1, sensor: s, net });
  car.placeCar(ep.cars, 0, 0, -500, 0, ep.spec);
  const out = new Float64Array(6);
  const dist = new Float64Array(3);
  const kinds = new Uint8Array(3);
  raycast.castRays(s, ep.world, ep.cars, 0, out, 0, dist, kinds);
  const toPx = (v) => v * 75 + 75; // Eq. 5 undone
  // left and right rays: the borders at 50 px; they see no obstacle
  for (const r of [0, 2]) {
    assert.ok(Math.abs(toPx(out[r]) - 50) < 1e-9, `ray ${r} border ${toPx(out[r])}`);
    assert.equal(out[3 + r], 1, `ray ${r} sees no obstacle`);
  }
  // the middle ray: no border within reach, the block's near face at 100 px
  assert.equal(out[1], 1);
  assert.ok(Math.abs(toPx(out[4]) - 100) < 1e-9, `${toPx(out[4])}`);
  assert.deepEqual(Array.from(kinds), [1, 2, 1]);
  for (let r = 0; r < 3; r++) assert.ok(Math.abs(dist[r] - plain.dist[r]) < 1e-9, `ray ${r}: the nearest of the two`);
});

/** Split readings of a 3-ray fan (left, ahead, right) at (x, y) heading up, in px: [walls…, objects…]. */
function splitPx(rd, x, y, options) {
  const s = sensor.createSensor(Object.assign({ rayCount: 3, split: true }, options));
  const net = require('../network.js').createNetwork([6, 4, 2]);
  const ep = simulation.createEpisode(rd, { count: 1, sensor: s, net });
  car.placeCar(ep.cars, 0, x, y, 0, ep.spec);
  const out = new Float64Array(6);
  raycast.castRays(s, ep.world, ep.cars, 0, out, 0);
  return Array.from(out, (v) => Math.round((v * 75 + 75) * 10) / 10); // Eq. 5 undone
}

test('occlude: a split sensor no longer sees objects through a wall, and still sees them past a barrier', () => {
  // a block 110 px left of the centre line, behind the left border at 50 px (off the road: placed by x, y)
  const rd = straightRoad({ obstacles: [{ x: -110, y: -500, w: 20, h: 20 }] });
  assert.deepEqual(splitPx(rd, 0, -500), [50, 150, 50, 100, 150, 150], 'without occlude: seen through the wall');
  assert.deepEqual(splitPx(rd, 0, -500, { occlude: true }), [50, 150, 50, 150, 150, 150], 'with it: hidden');
  // the plus junction, side streets closed by barriers 60 px right; a traffic car standing in the east street
  const data = Object.assign({}, PLUS_MAP, { traffic: [{ from: 2, to: 4, along: 1400, speed: 0 }] });
  const plus = road.buildRoad(data, 'plus.json');
  assert.deepEqual(splitPx(plus, 0, -30, { occlude: true }), [60, 150, 60, 150, 150, 75], 'seen past the barrier');
  assert.throws(() => sensor.createSensor({ occlude: true }), /sensor\.occlude needs sensor\.split/);
  assert.equal(sensor.sensorSettings(sensor.createSensor({ split: true, occlude: true })).occlude, true);
  assert.equal(sensor.sensorSettings(sensor.createSensor({ split: true })).occlude, undefined, 'written only when on');
});

test('a split sensor needs a network of two inputs per ray, and a brain file says so', () => {
  const network = require('../network.js');
  const rd = straightRoad();
  const s = sensor.createSensor({ split: true });
  assert.throws(() => simulation.createEpisode(rd, { count: 1, sensor: s, net: network.createNetwork('8-10-2') }),
    /8 split rays \(16 readings\)/);
  assert.deepEqual(sensor.sensorSettings(s).split, true);
  assert.equal(sensor.sensorSettings(sensor.createSensor()).split, undefined, "the paper's sensor writes no split");
  const net = network.createNetwork('16-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  assert.equal(network.fromJSON(file, 'split.json').meta.sensor.split, true);
  const wrong = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { split: false }) });
  assert.throws(() => network.fromJSON(wrong, 'wrong.json'), /sensor\.rayCount/);
  assert.throws(() => sensor.createSensor({ split: 'yes' }), /split must be true or false/);
  const occluded = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { occlude: true }) });
  assert.equal(network.fromJSON(occluded, 'occluded.json').meta.sensor.occlude, true);
  const bad = (sensorPatch, re) => {
    const f = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, sensorPatch) });
    assert.throws(() => network.fromJSON(f, 'bad.json'), re);
  };
  bad({ occlude: 'yes' }, /bad\.json: sensor\.occlude: expected true or false, got "yes"/);
  bad({ occlude: true, split: false, rayCount: 16 }, /bad\.json: sensor\.occlude: .*needs "split": true/);
});
