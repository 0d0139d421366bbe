'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const stats = require('../eval/stats.js');

test('Wilson intervals match published values', () => {
  // 81 of 263 (Wilson 1927 worked example as given by Newcombe 1998): 0.2553 – 0.3662
  const w = stats.wilson(81, 263);
  assert.ok(Math.abs(w.lo - 0.2553) < 5e-4 && Math.abs(w.hi - 0.3662) < 5e-4, JSON.stringify(w));
  // 0 of 10: [0, 0.2775]; 10 of 10: [0.7225, 1]
  assert.ok(Math.abs(stats.wilson(0, 10).hi - 0.2775) < 5e-4);
  assert.ok(Math.abs(stats.wilson(10, 10).lo - 0.7225) < 5e-4);
  assert.equal(stats.wilson(0, 0).p, null);
});

test('quantiles interpolate linearly', () => {
  assert.equal(stats.quantile([1, 2, 3, 4], 0.5), 2.5);
  assert.equal(stats.quantile([4, 1, 3, 2], 0.25), 1.75);
  assert.equal(stats.quantile([7], 0.9), 7);
});

test('the bootstrap interval brackets the mean, shrinks with more data, and is reproducible', () => {
  const small = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10];
  const big = Array.from({ length: 400 }, (_, i) => (i % 10) + 1);
  const a = stats.bootstrapMean(small, 3);
  const b = stats.bootstrapMean(big, 3);
  assert.equal(a.mean, 5.5);
  assert.ok(a.lo < 5.5 && a.hi > 5.5);
  assert.ok(b.hi - b.lo < (a.hi - a.lo) / 4);
  // for n = 10 draws of sd ≈ 2.87 the 95 % interval is about ± 1.96 · 2.87 / √10 ≈ ± 1.78
  assert.ok(Math.abs((a.hi - a.lo) / 2 - 1.7) < 0.35, `${a.lo} – ${a.hi}`);
  assert.deepEqual(stats.bootstrapMean(small, 3), a);
  assert.equal(stats.bootstrapMean([], 1).mean, null);
});

test('bootstrapSeedsRoutes: the routes widen the interval that the seeds alone leave narrow', () => {
  // 10 seeds that agree on 30 routes: each finishes the same 24 (one more or less), so the seeds barely differ, and
  // a resample of the routes decides the mean
  const row = (s) => Array.from({ length: 30 }, (_, r) => (r < 24 + (s % 3) - 1 ? 1 : 0));
  const rows = Array.from({ length: 10 }, (_, s) => row(s));
  const perSeed = rows.map((row) => row.reduce((t, v) => t + v, 0) / 30);
  const seedsOnly = stats.bootstrapMean(perSeed, 3);
  const both = stats.bootstrapSeedsRoutes(rows, 3);
  assert.ok(Math.abs(both.mean - seedsOnly.mean) < 1e-12, 'the same mean');
  assert.ok(seedsOnly.hi - seedsOnly.lo < 0.04, `seeds alone: ${seedsOnly.lo}–${seedsOnly.hi}`);
  assert.ok(both.hi - both.lo > 0.2, `seeds and routes: ${both.lo}–${both.hi}`);
  assert.ok(both.lo < both.mean && both.mean < both.hi);
  assert.deepEqual(stats.bootstrapSeedsRoutes(rows, 3), both, 'seeded: the same interval again');
  // one route for every seed: nothing to resample but the seeds
  const one = stats.bootstrapSeedsRoutes([[1], [0], [1], [1]], 5);
  assert.ok(one.lo >= 0 && one.hi <= 1 && one.mean === 0.75);
  assert.throws(() => stats.bootstrapSeedsRoutes([[1, 0], [1]], 1), /a value per route/);
  assert.deepEqual(stats.bootstrapSeedsRoutes([], 1), { mean: null, lo: null, hi: null });
});
