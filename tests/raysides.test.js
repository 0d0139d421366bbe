'use strict';
// The narrow phase tests an entry (a segment, or a vehicle's edge) only against the rays on its side of the heading
// line, and of the line between each side's two halves of the fan (raycast.js, sensor.js raySides): issue 18, a
// faster step that must not change a result. Every reading and what each ray hit must be, bit for bit, what a test of
// every ray against every segment of the map and every vehicle's edge gives — also for entries whose ends lie on
// those lines, or a hair off them, and for fans of every shape the sensor takes.
const test = require('node:test');
const assert = require('node:assert/strict');
const nodeio = require('../cli/nodeio.js');
const car = require('../car.js');
const sensor = require('../sensor.js');
const raycast = require('../raycast.js');
const simulation = require('../simulation.js');
const traffic = require('../traffic.js');
const network = require('../network.js');
const utils = require('../utils.js');

const N = 40;

/** Car i's nearest hit per ray over every segment of the map and every traffic car's edge, the same arithmetic as
 * castRays (relative coordinates, the ray through its end point), ties to the lowest segment index and vehicles
 * before segments; returns [distances, kinds]. */
function brute(s, ep, i) {
  const { x, y, sin: sn, cos: cs } = { x: ep.cars.x[i], y: ep.cars.y[i], sin: ep.cars.sin[i], cos: ep.cars.cos[i] };
  const L = s.rayLengthPx;
  const segs = ep.road.segs;
  const entries = [];
  for (let k = 0; k < segs.length; k += 4) {
    entries.push([segs[k] - x, segs[k + 1] - y, segs[k + 2] - segs[k], segs[k + 3] - segs[k + 1], k / 4]);
  }
  const c8 = ep.world.trafficCorners;
  for (let v = 0; v < ep.world.trafficCount; v++) {
    for (let e = 0; e < 8; e += 2) {
      const b = v * 8;
      const f = (e + 2) & 7;
      entries.push([c8[b + e] - x, c8[b + e + 1] - y, c8[b + f] - c8[b + e], c8[b + f + 1] - c8[b + e + 1], -1]);
    }
  }
  const dist = [];
  const kinds = [];
  for (let r = 0; r < s.rayCount; r++) {
    const rx = x - (sn * s.cosRel[r] + cs * s.sinRel[r]) * L - x;
    const ry = y - (cs * s.cosRel[r] - sn * s.sinRel[r]) * L - y;
    let best = 1;
    let id = null;
    for (const [qx, qy, sx, sy, seg] of entries) {
      const den = rx * sy - ry * sx;
      if (den === 0) continue;
      const t = (qx * sy - qy * sx) / den;
      const u = (qx * ry - qy * rx) / den;
      if (t >= 0 && u >= 0 && u <= 1 && (t < best || (t === best && id !== null && seg < id))) {
        best = t;
        id = seg;
      }
    }
    dist.push(best * L);
    kinds.push(id === null ? 0 : id < 0 ? 3 : ep.road.segKind[id] === 1 ? 2 : 1);
  }
  return [dist, kinds];
}

function compare(s, ep, what) {
  const nr = s.rayCount;
  const out = new Float64Array(N * s.inputs);
  const dists = new Float64Array(N * nr);
  const kinds = new Uint8Array(N * nr);
  let hits = 0;
  for (let i = 0; i < N; i++) {
    raycast.castRays(s, ep.world, ep.cars, i, out, i * nr, dists, kinds);
    const [d, k] = brute(s, ep, i);
    for (let r = 0; r < nr; r++) {
      assert.ok(Object.is(dists[i * nr + r], d[r]), `${what}: car ${i} ray ${r}: ${dists[i * nr + r]} against ${d[r]}`);
      assert.equal(kinds[i * nr + r], k[r], `${what}: car ${i} ray ${r}: what it hit`);
      if (k[r] !== 0) hits++;
    }
  }
  return hits;
}

const FANS = {
  'the paper\'s 8 over 180°': {},
  '8 over 90°': { raySpreadRad: Math.PI / 2 },
  '7 over 120°, one along the heading': { rayCount: 7, raySpreadRad: (2 * Math.PI) / 3 },
  '8 over 300°': { raySpreadRad: (5 * Math.PI) / 3 },
  '9 over 360°, one straight back': { rayCount: 9, raySpreadRad: 2 * Math.PI },
  '8 over 180°, crowded to the heading': { rayFocus: 2 },
  '3 over 60°': { rayCount: 3, raySpreadRad: Math.PI / 3 },
  '1 ray': { rayCount: 1 },
};

test('the sides of a fan: rays left of the heading, along it, right of it, and each side split in two', () => {
  const s = sensor.createSensor();
  assert.deepEqual([s.leftRays, s.rightFrom, s.leftSplit, s.rightSplit], [4, 4, 2, 6]);
  const odd = sensor.createSensor({ rayCount: 7, raySpreadRad: Math.PI });
  assert.deepEqual([odd.leftRays, odd.rightFrom, odd.leftSplit, odd.rightSplit], [3, 4, 1, 5]);
  const one = sensor.createSensor({ rayCount: 1 });
  assert.deepEqual([one.leftRays, one.rightFrom], [0, 1]);
  // the line between rays 1 and 2 of the paper's fan: half way between 64.3° and 38.6°
  assert.ok(Math.abs(Math.atan2(s.leftSin, s.leftCos) - (51.43 * Math.PI) / 180) < 1e-3);
  assert.ok(Math.abs(Math.atan2(s.rightSin, s.rightCos) + (51.43 * Math.PI) / 180) < 1e-3);
});

for (const track of ['kamppi', 'hairpins', 'highway']) {
  test(`${track}: every reading and what each ray hit are those of every ray against every entry`, () => {
    const rd = nodeio.loadTrack(track);
    const m = rd.segs.length / 4;
    let hits = 0;
    for (const [name, fan] of Object.entries(FANS)) {
      const s = sensor.createSensor(fan);
      const net = network.createNetwork([s.inputs, 10, 2]);
      const ep = simulation.createEpisode(rd, { count: N, sensor: s, net });
      const rng = utils.createRng(11);
      for (let step = 0; step < 6; step++) {
        for (let i = 0; i < N; i++) {
          const k = Math.floor(rng() * m) * 4;
          const a = rng() * 2 * Math.PI;
          // a car near a border point, or with that point a hair off its heading line, or off a split line
          const off = [0, 1e-9, 1e-7, 1e-6, 1e-5, 1e-3, 0.5][Math.floor(rng() * 7)] * (rng() < 0.5 ? -1 : 1);
          const along = 5 + rng() * 140;
          const tilt = [0, 0, Math.atan2(s.leftSin, s.leftCos), Math.atan2(s.rightSin, s.rightCos)][step % 4];
          const dx = -Math.sin(a + tilt);
          const dy = -Math.cos(a + tilt);
          const near = step === 5;
          const x = near ? rd.segs[k] + (rng() - 0.5) * 80 : rd.segs[k] - dx * along - dy * off;
          const y = near ? rd.segs[k + 1] + (rng() - 0.5) * 80 : rd.segs[k + 1] - dy * along + dx * off;
          car.placeCar(ep.cars, i, x, y, a, ep.spec);
        }
        hits += compare(s, ep, `${name}, round ${step}`);
        for (let t = 0; t < 25; t++) traffic.stepTraffic(ep.traffic, rd); // the traffic moves on (no ghosts)
      }
    }
    assert.ok(hits > 1000, `only ${hits} rays hit something: the test would not see a wrong one`);
  });
}

test('rays through a segment end, and through the corner two segments share: every reading as every ray has it', () => {
  // the narrow phase decides u ≤ 1 with no division (|un| ≤ |den|), and skips t past the ray's nearest hit so far
  // by a margin: a ray along the heading straight through a corner of the map meets one segment at u = 1 and the
  // next at u = 0, at the same t but for rounding, and must keep what the division of each gives
  const rd = nodeio.loadTrack('kamppi');
  const m = rd.segs.length / 4;
  let hits = 0;
  for (const fan of [{ rayCount: 1 }, { rayCount: 7, raySpreadRad: (2 * Math.PI) / 3 }]) {
    const s = sensor.createSensor(fan);
    const net = network.createNetwork([s.inputs, 10, 2]);
    const ep = simulation.createEpisode(rd, { count: N, sensor: s, net });
    const rng = utils.createRng(12);
    for (let round = 0; round < 40; round++) {
      for (let i = 0; i < N; i++) {
        const k = (Math.floor(rng() * m) * 4) + (rng() < 0.5 ? 0 : 2); // a segment's start or end
        const hair = [0, 0, 0, 1e-13, -1e-13, 1e-10][Math.floor(rng() * 6)];
        const angle = [0, Math.PI][round % 2]; // heading up or down the screen: the middle ray's x is the car's
        const along = Math.round(5 + rng() * 140) * (angle === 0 ? 1 : -1);
        car.placeCar(ep.cars, i, rd.segs[k] + hair, rd.segs[k + 1] + along, angle, ep.spec);
      }
      hits += compare(s, ep, `${s.rayCount} rays, round ${round}`);
    }
  }
  assert.ok(hits > 1500, `only ${hits} rays hit something`);
});
