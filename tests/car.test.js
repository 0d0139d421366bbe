'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const car = require('../car.js');
const simulation = require('../simulation.js');
const { straightRoad } = require('./helpers.js');

test('throttle accelerates by accel − friction per step up to the top speed', () => {
  const spec = car.carSpec();
  const cars = car.createCars(1);
  car.placeCar(cars, 0, 0, 0, 0, spec);
  const full = new Float64Array([1, 0]);
  car.moveCar(cars, 0, full, 0, spec);
  assert.ok(Math.abs(cars.speed[0] - 0.15) < 1e-12);
  assert.ok(Math.abs(cars.y[0] + 0.15) < 1e-12); // heading 0 moves up the screen
  for (let k = 0; k < 100; k++) car.moveCar(cars, 0, full, 0, spec);
  assert.ok(Math.abs(cars.speed[0] - (3 - 0.05)) < 1e-12); // clamped to 3, then friction
});

test('steering turns in proportion to speed, left for θ > 0, and not at all when standing', () => {
  const spec = car.carSpec();
  const cars = car.createCars(1);
  car.placeCar(cars, 0, 0, 0, 0, spec);
  car.moveCar(cars, 0, new Float64Array([0, 1]), 0, spec);
  assert.equal(cars.angle[0], 0);
  cars.speed[0] = 1.55; // after friction 1.5 = half of the top speed
  car.moveCar(cars, 0, new Float64Array([0, 1]), 0, spec);
  assert.ok(Math.abs(cars.angle[0] - 0.025) < 1e-12);
  assert.ok(cars.x[0] < 0); // turned left
});

test('touching a border is an off-road crash; coming near it is a boundary violation', () => {
  const rd = straightRoad();
  const ep = simulation.createEpisode(rd, { count: 1 });
  const spec = ep.spec;
  car.placeCar(ep.cars, 0, 0, -500, 0, spec);
  assert.equal(car.collideCar(ep.cars, 0, ep.world, spec), car.HIT.NONE);
  assert.equal(ep.cars.borderDist[0], spec.violationMarginPx); // 35 px of clearance: capped at the margin
  car.placeCar(ep.cars, 0, 28, -500, 0, spec); // side at 43, border at 50: within the 10 px margin
  assert.equal(car.collideCar(ep.cars, 0, ep.world, spec), car.HIT.NONE);
  assert.ok(Math.abs(ep.cars.borderDist[0] - 7) < 1e-9);
  car.placeCar(ep.cars, 0, 0, -500, 1.2, spec); // turned across the road: a corner comes within 10 px
  car.collideCar(ep.cars, 0, ep.world, spec);
  const cornerX = Math.max(
    ...Array.from(ep.cars.corners.subarray(0, 8))
      .filter((v, k) => k % 2 === 0)
      .map(Math.abs),
  );
  assert.ok(Math.abs(ep.cars.borderDist[0] - Math.min(10, 50 - cornerX)) < 1e-9);
  car.placeCar(ep.cars, 0, 40, -500, 0, spec); // side at 55: over the border
  assert.equal(car.collideCar(ep.cars, 0, ep.world, spec), car.HIT.BORDER);
});

test('collisions with obstacles and traffic are told apart from leaving the road', () => {
  const rd = straightRoad({ obstacles: [{ along: 600, w: 40, h: 20 }], traffic: [{ along: 1000, lane: 0, speed: 0 }] });
  const ep = simulation.createEpisode(rd, { count: 1 });
  car.placeCar(ep.cars, 0, 0, -570, 0, ep.spec); // front at −595 reaches into the obstacle (−590 … −610)
  assert.equal(car.collideCar(ep.cars, 0, ep.world, ep.spec), car.HIT.OBSTACLE);
  car.placeCar(ep.cars, 0, 0, -940, 0, ep.spec); // front at −965, traffic's back at −975: clear
  assert.equal(car.collideCar(ep.cars, 0, ep.world, ep.spec), car.HIT.NONE);
  car.placeCar(ep.cars, 0, 0, -930, 0, ep.spec); // front at −955 … still clear
  car.placeCar(ep.cars, 0, 0, -960, 0, ep.spec); // front at −985: inside the traffic car
  assert.equal(car.collideCar(ep.cars, 0, ep.world, ep.spec), car.HIT.TRAFFIC);
});

test('moveCars moves every running car as moveCar does car by car, to the bit, and leaves the others', () => {
  const spec = car.carSpec();
  const n = 40;
  const a = car.createCars(n);
  const b = car.createCars(n);
  const rng = require('../utils.js').createRng(4);
  const status = new Uint8Array(n);
  const controls = new Float64Array(2 * n);
  for (let i = 0; i < n; i++) {
    car.placeCar(a, i, rng() * 500, rng() * 500, rng() * 6, spec);
    car.placeCar(b, i, a.x[i], a.y[i], a.angle[i], spec);
    status[i] = i % 5 === 0 ? car.STATUS.CRASHED : car.STATUS.RUNNING;
  }
  for (let step = 0; step < 60; step++) {
    // full throttle, braking, no steering at all, and a standing car that steers
    for (let i = 0; i < n; i++) {
      controls[2 * i] = i % 4 === 1 ? 0 : rng() * 2 - 1;
      controls[2 * i + 1] = i % 3 === 0 ? 0 : rng() * 2 - 1;
    }
    for (let i = 0; i < n; i++) if (status[i] === car.STATUS.RUNNING) car.moveCar(a, i, controls, 2 * i, spec);
    car.moveCars(b, status, n, controls, spec);
  }
  for (const k of ['x', 'y', 'px', 'py', 'angle', 'speed', 'sin', 'cos', 'corners']) {
    assert.deepEqual(Array.from(b[k]), Array.from(a[k]), k);
  }
  assert.ok(a.angle.some((v, i) => i % 5 !== 0 && v !== b.angle[0]));
});

test("collideCar's clearance to the border is the nearest corner's distance to any border, to the bit", () => {
  // collideCar skips the division of a corner's place on a segment when the clamp decides it; over 150 random
  // brains on hairpins every clearance is still utils.pointSegmentDist2's, to the bit (a product by 1 / len2 in
  // place of the quotient fails this; where borders chain, a segment's end is its neighbour's start, so the clamp
  // at an end changes no clearance and this cannot see it)
  const utils = require('../utils.js');
  const network = require('../network.js');
  const rd = require('../cli/nodeio.js').loadTrack('hairpins');
  const net = network.createNetwork('8-10-2');
  const rng = utils.createRng(3);
  const genomes = new Float64Array(150 * net.size);
  for (let i = 0; i < 150; i++) network.initGenome(net, rng, genomes, i * net.size);
  const ep = simulation.createEpisode(rd, { count: 150, net });
  simulation.resetEpisode(ep, genomes, null);
  const spec = ep.spec;
  const m2 = spec.violationMarginPx * spec.violationMarginPx;
  let near = 0;
  for (let step = 0; step < 400; step++) {
    const running = ep.status.map((st) => (st === car.STATUS.RUNNING ? 1 : 0));
    simulation.stepEpisode(ep);
    for (let i = 0; i < ep.count; i++) {
      if (running[i] === 0) continue; // it collided this step, off the road or not
      let best = m2;
      for (let s = 0; s < rd.segs.length / 4; s++) {
        if (rd.segKind[s] === 1) continue; // obstacles are not the road's edge
        const p = s * 4;
        for (let k = 0; k < 8; k += 2) {
          const c = ep.cars.corners;
          const d2 = utils.pointSegmentDist2(c[i * 8 + k], c[i * 8 + k + 1], rd.segs[p], rd.segs[p + 1],
            rd.segs[p + 2], rd.segs[p + 3]);
          if (d2 < best) best = d2;
        }
      }
      assert.equal(ep.cars.borderDist[i], Math.sqrt(best), `car ${i} at step ${step}`);
      if (best < m2) near++;
    }
  }
  assert.ok(near > 300, `${near} car-steps within the margin of a border`);
});
