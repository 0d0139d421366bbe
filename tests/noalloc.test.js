'use strict';
// The step allocates nothing (the design card: "the per-step loop allocates nothing"): a double boxed on the heap
// (passed to a call V8 does not inline, or merged with a constant it keeps tagged) costs 16 bytes a car-step and
// the collector's time. tests/allocprobe.js steps each scene in a process of its own (--expose-gc) until its code
// is optimised, then measures the heap's growth over six windows of 300 steps of 150 cars. Not a timing: the bytes
// do not depend on the machine's speed. One boxed double a car-step grows every window by 720,000 bytes; the
// least growth of the six must stay under 4 bytes a car-step (the odd window in which V8 compiles something, or a
// car starts again, may grow more).
const test = require('node:test');
const assert = require('node:assert/strict');
const path = require('path');
const { execFileSync } = require('child_process');

const MAX_BYTES_PER_CAR_STEP = 4;

const TITLE =
  "a step allocates nothing: circuits, training's dropout, city maps, adversaries, yielding traffic, open " +
  'streets, brakes';

test(TITLE, () => {
  const out = execFileSync(process.execPath, ['--expose-gc', path.join(__dirname, 'allocprobe.js')], {
    encoding: 'utf8',
    timeout: 120000,
  });
  const scenes = out.trim().split('\n').map((line) => JSON.parse(line));
  assert.equal(scenes.length, 12);
  for (const s of scenes) {
    const least = Math.min(...s.windows) / s.carSteps;
    assert.ok(
      least <= MAX_BYTES_PER_CAR_STEP,
      `${s.scene}: the heap grew by ${least.toFixed(1)} bytes a car-step at least (windows: ${s.windows.join(', ')})`,
    );
  }
});
