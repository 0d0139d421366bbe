'use strict';
// bench/ab.js, the in-process comparison of two copies of the engine (`npm run bench -- --only ab
// --against REV`): it must drive both copies through the same scene, so the cars of two copies of
// one engine end every round in the same places, and a copy that drives differently is told apart. No
// timing is asserted (speed lives in the benchmarks).
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const ab = require('../bench/ab.js');

const ROOT = path.join(__dirname, '..');
const SMALL = { cars: 12, steps: 40, warmup: 20, rounds: 2, seed: 1 };

/** A copy of this working tree's engine (not .git, not the reports) in a fresh temporary folder. */
function copyOfEngine() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'ab-test-'));
  const skip = new Set(['.git', 'reports', 'node_modules']);
  fs.cpSync(ROOT, dir, { recursive: true, filter: (src) => !skip.has(path.relative(ROOT, src).split(path.sep)[0]) });
  return dir;
}

test('two copies of one engine drive the same in every round, and both rates are reported', () => {
  const dir = copyOfEngine();
  try {
    const { dir: same, done } = ab.checkout(dir);
    assert.equal(same, dir);
    const r = ab.compare(same, 'oval', SMALL);
    done();
    assert.equal(r.sameDrive, true);
    assert.ok(r.old > 0 && r.new > 0 && r.low <= r.ratio && r.ratio <= r.high, JSON.stringify(r));
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

test('a copy whose cars drive differently is told apart', () => {
  const dir = copyOfEngine();
  try {
    const file = path.join(dir, 'car.js');
    const src = fs.readFileSync(file, 'utf8');
    const slower = src.replace(/maxSpeedPx: 3,/, 'maxSpeedPx: 2,');
    assert.notEqual(slower, src, 'car.js has the top speed the test changes');
    fs.writeFileSync(file, slower);
    const r = ab.compare(dir, 'obstacles', SMALL);
    assert.equal(r.sameDrive, false);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

test('a git revision is checked out into a temporary folder that done() removes; nonsense is refused', () => {
  const { dir, done } = ab.checkout('HEAD');
  assert.ok(fs.existsSync(path.join(dir, 'bench', 'scene.js')));
  done();
  assert.equal(fs.existsSync(dir), false);
  assert.throws(() => ab.checkout('no-such-revision-or-folder'), /neither a folder nor a git revision/);
});

test("the bench's share of standing car-steps: parked cars stand but on their first step, drivers never", () => {
  const { createScene, standingShare } = require('../bench/scene.js');
  const { constantBrain } = require('./helpers.js');
  const scene = createScene('oval', 6, 1);
  scene.genomes.fill(0); // zero weights: no throttle
  assert.equal(standingShare(scene, 50), 49 / 50);
  for (let i = 0; i < 6; i++) scene.genomes.set(constantBrain(3, 0), i * scene.net.size); // full throttle, straight
  assert.equal(standingShare(scene, 50), 0);
});
