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
