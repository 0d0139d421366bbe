'use strict';
// bench/cores.js, the line `npm run bench` starts with: the highway scene pinned to each core in turn, and whether
// the cores differ (they did on this VM for an hour or more, docs/speed.md). No timing is asserted.
const test = require('node:test');
const assert = require('node:assert/strict');
const { spawnSync } = require('child_process');
const cores = require('../bench/cores.js');

test('the cores line says when the cores differ by more than 10 %, and when they could not be measured', () => {
  assert.match(cores.coreLine([4.02e6, 4.11e6]), /core 0 4\.02 M · core 1 4\.11 M: equal within 10 %$/);
  const unequal = cores.coreLine([2.7e6, 4.0e6]);
  assert.match(unequal, /unequal: the slowest at 68 % of the fastest/);
  assert.match(unequal, /taskset -c K/);
  assert.match(cores.coreLine([3.61e6, 4.0e6]), /equal within 10 %$/, '90 % and over is equal');
  assert.match(cores.coreLine([3.55e6, 4.0e6]), /unequal: the slowest at 89 %/);
  assert.equal(cores.coreLine(null), 'cores: not measured (taskset is missing)');
});

test('each core is measured pinned, with the scene driving (or null without taskset)', () => {
  const speeds = cores.coreSpeeds(1);
  const hasTaskset = !spawnSync('taskset', ['-c', '0', 'true']).error;
  if (!hasTaskset) {
    assert.equal(speeds, null);
    return;
  }
  assert.equal(speeds.length, 1);
  assert.ok(speeds[0] > 1e4, `core 0: ${speeds[0]} car-steps/s, not a rate of cars that drive`);
});
