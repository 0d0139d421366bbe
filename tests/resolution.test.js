'use strict';
// The 3D view's dynamic resolution (resolution.js): down when frames are slow, up when there is
// room, no see-saw around a scale the renderer cannot hold, pauses ignored, off means full size.
const test = require('node:test');
const assert = require('node:assert/strict');
const resolution = require('../draw/resolution.js');

/** Feeds frames of frameMs(scale) ms each for ms milliseconds of clock; returns the scales seen. */
function drive(r, ms, frameMs, clock) {
  const seen = [];
  for (const end = clock.now + ms; clock.now < end;) {
    const f = frameMs(r.scale);
    clock.now += f;
    seen.push(resolution.frame(r, f, clock.now));
  }
  return seen;
}

// a renderer whose frame time is pixels-bound: full size takes fullMs, a scale s takes fullMs·s²
const pixelsBound = (fullMs) => (s) => Math.max(1000 / 60, fullMs * s * s);

test('frames at 60 fps keep full resolution', () => {
  const r = resolution.createResolution();
  const clock = { now: 0 };
  const seen = drive(r, 10000, () => 1000 / 60, clock);
  assert.ok(seen.every((s) => s === 1));
});

test('a renderer at 30 fps full size is lowered until it reaches 60 fps, and stays there', () => {
  const r = resolution.createResolution();
  const clock = { now: 0 };
  drive(r, 10000, pixelsBound(1000 / 30), clock); // 33 ms at full size: 0.7² · 33 = 16.3 ms fits
  assert.equal(r.scale, 0.7);
  const later = drive(r, 30000, pixelsBound(1000 / 30), clock);
  const changes = later.filter((s, k) => k > 0 && s !== later[k - 1]).length;
  assert.ok(
    later.every((s) => s >= 0.6 && s <= 0.8),
    `stays near 0.7: ${[...new Set(later)]}`,
  );
  assert.ok(changes <= 6, `${changes} changes in 30 s: a failed climb is held off for 8 s, then 16 s, …`);
  assert.ok(later.filter((s) => s === 0.7).length / later.length > 0.8);
});

test('never below the minimum, and back to full size when the load goes', () => {
  const r = resolution.createResolution();
  const clock = { now: 0 };
  drive(r, 20000, () => 100, clock); // 10 fps whatever the scale
  assert.equal(r.scale, resolution.DEFAULTS.minScale);
  drive(r, 20000, () => 1000 / 60, clock);
  assert.equal(r.scale, 1);
});

test('pauses are not frames: one long gap does not lower the scale', () => {
  const r = resolution.createResolution();
  const clock = { now: 0 };
  for (let k = 0; k < 100; k++) {
    clock.now += k % 10 === 0 ? 2000 : 1000 / 60;
    resolution.frame(r, k % 10 === 0 ? 2000 : 1000 / 60, clock.now);
  }
  assert.equal(r.scale, 1);
});

test('switched off, it draws full size at once and stays there', () => {
  const r = resolution.createResolution();
  const clock = { now: 0 };
  drive(r, 5000, () => 40, clock);
  assert.ok(r.scale < 1);
  resolution.setEnabled(r, false);
  assert.equal(r.scale, 1);
  drive(r, 5000, () => 40, clock);
  assert.equal(r.scale, 1);
  resolution.setEnabled(r, true);
  drive(r, 5000, () => 40, clock);
  assert.ok(r.scale < 1);
});
