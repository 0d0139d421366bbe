'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fitness = require('../fitness.js');

const close = (a, b, msg) => assert.ok(Math.abs(a - b) < 1e-9, `${msg || ''} ${a} ≠ ${b}`);

test('the terms of Eq. 7 are per-mille of the route and of the step budget', () => {
  const t = fitness.terms(10, 20, 500, 2000, 300, 30, 3000);
  close(t.C, fitness.K * 0.5);
  close(t.D, fitness.K * 0.25);
  close(t.T, 100);
  close(t.V, 10);
});

test('Eq. 7: F = 0.4C + 0.3D − 0.2T − 0.1V', () => {
  const t = { C: 100, D: 200, T: 50, V: 30 };
  close(fitness.weighted(t), 40 + 60 - 10 - 3);
});

test('a clean finish scores 1000 less its time; the bounds are [−300, 1000]', () => {
  close(fitness.weighted(fitness.terms(20, 20, 2000, 2000, 0, 0, 3000)), 1000);
  close(fitness.weighted(fitness.terms(20, 20, 2000, 2000, 1200, 0, 3000)), 1000 - 0.2 * 400);
  close(fitness.weighted(fitness.terms(0, 20, 0, 2000, 3000, 3000, 3000)), -300);
  // D never exceeds the route, however far the car drove
  close(fitness.terms(20, 20, 9999, 2000, 0, 0, 1).D, fitness.K);
});

test('violations and slowness lower the score; checkpoints raise it', () => {
  const f = (cp, d, steps, v) => fitness.weighted(fitness.terms(cp, 20, d, 2000, steps, v, 3000));
  assert.ok(f(10, 1000, 600, 0) > f(9, 1000, 600, 0));
  assert.ok(f(10, 1000, 600, 0) > f(10, 1000, 600, 100));
  assert.ok(f(10, 1000, 600, 0) > f(10, 1000, 900, 0));
  assert.ok(f(10, 1000, 600, 0) > f(10, 800, 600, 0));
});

test('the points form (Eq. 12–13): 100 per checkpoint plus a finish bonus, over a time factor', () => {
  const o = fitness.DEFAULTS;
  close(fitness.points(5, false, false, 0, 0, 1000, o), 500);
  close(fitness.points(20, true, false, 500, 0, 1000, o), (2000 + 500) / 1.5);
  close(fitness.points(5, false, true, 500, 100, 1000, o), 500 / (1 + 0.6 + 0.5));
});
