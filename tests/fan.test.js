'use strict';
// Issue 16: the rays' fan (sensor.js): what the middle rays of an even fan miss dead ahead, and the
// focused fan (rayFocus) that crowds them to the heading, in the sensor, the brain file and races.
const test = require('node:test');
const assert = require('node:assert/strict');
const network = require('../network.js');
const sensor = require('../sensor.js');
const raycast = require('../raycast.js');
const simulation = require('../simulation.js');
const car = require('../car.js');
const race = require('../city/race.js');
const { straightRoad } = require('./helpers.js');

test('a car dead ahead in its lane hides between the middle rays until 40 px behind it; a ninth ray sees it', () => {
  // the 30 px wide car's tail is seen by the ±12.9° rays only once it is 15 / tan(12.9°) = 65.7 px from the
  // sensing car's centre: 90.7 px centre to centre (its half-length 25 px), a gap of 40.7 px between them
  const firstSeen = (rays, spreadDeg, focus) => {
    for (let gap = 200; gap >= 0; gap--) {
      const rd = straightRoad({ traffic: [{ along: 500 + gap, lane: 0, speed: 0 }] });
      const spread = ((spreadDeg || 180) * Math.PI) / 180;
      const s = sensor.createSensor({ rayCount: rays, raySpreadRad: spread, rayFocus: focus });
      const net = network.createNetwork([rays, 4, 2]);
      const ep = simulation.createEpisode(rd, { count: 1, sensor: s, net });
      car.placeCar(ep.cars, 0, ep.world.trafficX[0], -500, 0, ep.spec);
      const kinds = new Uint8Array(rays);
      raycast.castRays(s, ep.world, ep.cars, 0, new Float64Array(rays), 0, new Float64Array(rays), kinds);
      if (kinds.includes(3)) return gap;
    }
    return null;
  };
  assert.equal(firstSeen(8), 90);
  assert.equal(firstSeen(9), 174, 'a ray straight ahead sees its tail at the full 150 px reach');
  // the classic course's 90° fan: the middle rays ±6.4°, the tail seen from 15 / tan(6.4°) = 133 px
  assert.equal(firstSeen(8, 90), 158);
  // a focused 180° fan (rayFocus 1.5): the middle rays ±4.9°, the tail seen at the full reach, as by a ninth ray
  assert.equal(firstSeen(8, 180, 1.5), 174);
});

test('a focused fan keeps its outermost rays sideways and crowds the middle ones; an even fan is the old one', () => {
  const deg = (s) => Array.from(s.sinRel, (v, r) => Math.round((Math.atan2(v, s.cosRel[r]) * 1800) / Math.PI) / 10);
  assert.deepEqual(deg(sensor.createSensor({ rayFocus: 1.5 })), [90, 54.3, 25.3, 4.9, -4.9, -25.3, -54.3, -90]);
  const even = sensor.createSensor({});
  const old = Array.from({ length: 8 }, (_, r) => Math.sin(Math.PI / 2 - (Math.PI * r) / 7));
  assert.deepEqual(Array.from(even.sinRel), old, 'focus 1: the same angles bit for bit');
  assert.equal(sensor.sensorSettings(even).rayFocus, undefined, "the paper's brain files are unchanged");
  assert.equal(sensor.sensorSettings(sensor.createSensor({ rayFocus: 2 })).rayFocus, 2);
  assert.throws(() => sensor.createSensor({ rayFocus: 0.5 }), /sensor\.rayFocus must be within 1\.\.4/);
  const file = (focus) => ({
    format: 'neuroevo-brain',
    version: 1,
    shape: [8, 10, 2],
    sensor: { rayCount: 8, rayFocus: focus },
    genome: new Array(network.createNetwork([8, 10, 2]).size).fill(0),
  });
  assert.equal(network.fromJSON(file(1.5), 'b.json').meta.sensor.rayFocus, 1.5);
  const why = /b\.json: sensor\.rayFocus: expected a number within 1\.\.4/;
  assert.throws(() => network.fromJSON(file('1.5'), 'b.json'), why);
  assert.equal(race.canRace([8, 10, 2], { rayFocus: 1.5 }), false, 'a focused brain cannot race an even fan');
  assert.equal(race.canRace([8, 10, 2], { rayFocus: 1.5 }, Math.PI, 1.5), true);
});
