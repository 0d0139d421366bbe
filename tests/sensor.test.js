'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const sensor = require('../sensor.js');
const simulation = require('../simulation.js');
const car = require('../car.js');
const { straightRoad } = require('./helpers.js');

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
  sensor.castRays(s, ep.world, ep.cars, 0, out, 0, dist);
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
