'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const trackgen = require('../eval/trackgen.js');
const road = require('../road.js');
const nodeio = require('../cli/nodeio.js');

test('train and test seed ranges never overlap', () => {
  const [a0, a1] = trackgen.RANGES.train;
  const [b0, b1] = trackgen.RANGES.test;
  assert.ok(a1 <= b0 || b1 <= a0);
  const train = new Set(trackgen.seeds('train', 50));
  const testSeeds = trackgen.seeds('test', 50);
  assert.ok(testSeeds.every((s) => !train.has(s) && trackgen.splitOf(s) === 'test'));
  assert.equal(trackgen.splitOf(5), 'train');
  assert.throws(() => trackgen.seeds('holdout', 1), /split/);
});

test('the same seed gives the same track, another seed another', () => {
  assert.deepEqual(trackgen.generate(1000003), trackgen.generate(1000003));
  assert.notDeepEqual(trackgen.generate(1000003).roads, trackgen.generate(1000004).roads);
});

test('generated circuits are valid, drivable and vary in length, width and obstacles', () => {
  const lengths = new Set();
  const obstacles = new Set();
  for (const s of [...trackgen.seeds('train', 10), ...trackgen.seeds('test', 10)]) {
    const t = trackgen.generate(s);
    const rd = road.buildRoad(t, `gen-${s}`); // validated, borders do not cross
    assert.ok(trackgen.tightestBend(rd.path) >= trackgen.DEFAULTS.minBendRadiusPx);
    lengths.add(Math.round(rd.path.length / 200));
    obstacles.add(t.obstacles.length);
    const widths = t.roads[0].widths;
    assert.ok(Math.min(...widths) >= 105 && Math.max(...widths) <= 165);
  }
  assert.ok(lengths.size >= 4 && obstacles.size >= 3);
});

test('gen-SEED names and train:N / test:N lists resolve to generated tracks', () => {
  assert.deepEqual(nodeio.expandTracks('oval,train:2,test:1'), ['oval', 'gen-0', 'gen-1', 'gen-1000000']);
  assert.equal(nodeio.loadTrack('gen-1000000').name, 'gen-1000000');
});
