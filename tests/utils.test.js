'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const u = require('../utils.js');

test('createRng reproduces the published mulberry32 sequence for seed 1', () => {
  const r = u.createRng(1);
  assert.equal(r(), 0.6270739405881613);
  assert.equal(r(), 0.002735721180215478);
});

test('the same seed gives the same stream and another seed another', () => {
  const a = u.createRng(7);
  const b = u.createRng(7);
  const c = u.createRng(8);
  const xa = Array.from({ length: 5 }, a);
  const xb = Array.from({ length: 5 }, b);
  const xc = Array.from({ length: 5 }, c);
  assert.deepEqual(xa, xb);
  assert.notDeepEqual(xa, xc);
});

test('uniform draws stay in [0, 1) and have mean 1/2', () => {
  const r = u.createRng(3);
  let sum = 0;
  for (let i = 0; i < 20000; i++) {
    const v = r();
    assert.ok(v >= 0 && v < 1);
    sum += v;
  }
  assert.ok(Math.abs(sum / 20000 - 0.5) < 0.01);
});

test('gaussian draws have mean 0 and variance 1', () => {
  const r = u.createRng(4);
  let s = 0;
  let s2 = 0;
  const n = 40000;
  for (let i = 0; i < n; i++) {
    const v = u.gaussian(r);
    s += v;
    s2 += v * v;
  }
  assert.ok(Math.abs(s / n) < 0.02, `mean ${s / n}`);
  assert.ok(Math.abs(s2 / n - 1) < 0.03, `variance ${s2 / n}`);
});

test('cauchy draws are heavy-tailed: median 0, quartiles ±1, far more extremes than a gaussian', () => {
  const r = u.createRng(5);
  const v = Array.from({ length: 20001 }, () => u.cauchy(r)).sort((a, b) => a - b);
  assert.ok(Math.abs(v[10000]) < 0.05);
  assert.ok(Math.abs(v[5000] + 1) < 0.06 && Math.abs(v[15000] - 1) < 0.06);
  assert.ok(v.filter((x) => Math.abs(x) > 10).length > 500); // P(|X| > 10) ≈ 6.3 %; a gaussian: ~0
});

test('deriveSeed depends on every argument and on their order', () => {
  const seen = new Set([
    u.deriveSeed(1, 2, 3),
    u.deriveSeed(1, 3, 2),
    u.deriveSeed(2, 2, 3),
    u.deriveSeed(1, 2, 4),
    u.deriveSeed(1, 2),
  ]);
  assert.equal(seen.size, 5);
  assert.equal(u.deriveSeed(1, 2, 3), u.deriveSeed(1, 2, 3));
});

test('segmentHit gives the fraction along the first segment, or −1', () => {
  assert.equal(u.segmentHit(0, 0, 10, 0, 4, -1, 4, 1), 0.4); // crossing at x = 4
  assert.equal(u.segmentHit(0, 0, 10, 0, 12, -1, 12, 1), -1); // beyond the end
  assert.equal(u.segmentHit(0, 0, 10, 0, 0, 1, 10, 1), -1); // parallel
  assert.equal(u.segmentHit(0, 0, 0, -100, -50, -25, 50, -25), 0.25); // a ray up, a wall 25 px away
  assert.equal(u.segmentHit(0, 0, 10, 10, 0, 10, 10, 0), 0.5);
});

test('edgesCross agrees with segmentHit', () => {
  const r = u.createRng(9);
  const p = new Float64Array(8);
  for (let k = 0; k < 2000; k++) {
    for (let j = 0; j < 8; j++) p[j] = r() * 10;
    assert.equal(u.edgesCross(p, 0, 2, p, 4, 6), u.segmentHit(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]) >= 0);
  }
});

test('edgesCross, which skips the division when the signs decide, agrees with segmentHit at the ends too', () => {
  // ends on a small whole-number grid touch, cross at an end and lie on each other's lines, so t and u are often
  // exactly 0 or 1; then the same a hair off, and far from the origin, where rounding is coarse
  const r = u.createRng(11);
  const p = new Float64Array(8);
  const shifts = [0, 1e-12, -1e-12, 1e-9, 1e5, -3e6];
  let crossings = 0;
  let atEnds = 0;
  for (let k = 0; k < 60000; k++) {
    const shift = shifts[k % shifts.length];
    for (let j = 0; j < 8; j++) p[j] = Math.floor(r() * 5) + (k % 7 === 0 ? shift * r() : shift);
    const hit = u.segmentHit(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]);
    assert.equal(u.edgesCross(p, 0, 2, p, 4, 6), hit >= 0, `segments ${Array.from(p).join(', ')}`);
    if (hit >= 0) crossings++;
    if (hit === 0 || hit === 1) atEnds++;
  }
  assert.ok(crossings > 5000 && atEnds > 1000, `${crossings} crossings, ${atEnds} of them at an end`);
});

test('polysIntersect finds overlapping squares and not separate ones', () => {
  const a = [0, 0, 10, 0, 10, 10, 0, 10];
  const b = [5, 5, 15, 5, 15, 15, 5, 15];
  const c = [20, 0, 30, 0, 30, 10, 20, 10];
  assert.equal(u.polysIntersect(a, 0, 8, b, 0, 8), true);
  assert.equal(u.polysIntersect(a, 0, 8, c, 0, 8), false);
  const both = a.concat(c);
  assert.equal(u.polysIntersect(both, 8, 8, b, 0, 8), false); // offsets are honoured
});

test('point-to-segment distance, hand-computed', () => {
  assert.equal(u.pointSegmentDistance(5, 3, 0, 0, 10, 0), 3); // foot inside
  assert.equal(u.pointSegmentDistance(13, 4, 0, 0, 10, 0), 5); // nearest is the end (3-4-5)
  assert.equal(u.pointSegmentDist2(-1, 0, 0, 0, 0, 0), 1); // degenerate segment
});

test('rectCorners of an upright 30 × 50 car, and of one turned 90° left', () => {
  const out = new Float64Array(8);
  u.rectCorners(100, 200, 0, 30, 50, out, 0);
  assert.deepEqual(Array.from(out), [85, 175, 115, 175, 115, 225, 85, 225]);
  u.rectCorners(0, 0, Math.PI / 2, 30, 50, out, 0); // heading left (−x)
  const r = Array.from(out, (v) => Math.round(v * 1e9) / 1e9 + 0);
  assert.deepEqual(r, [-25, 15, -25, -15, 25, -15, 25, 15]);
});
