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
