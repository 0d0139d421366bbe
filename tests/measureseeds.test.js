'use strict';
// npm run measure-seeds (cli/measureseeds.js): a run's seeds on held-out places, each brain alone as evaluate.js
// drives it; the mean with its interval across seeds and across seeds and routes; refused clearly without brains.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');
const nodeio = require('../cli/nodeio.js');
const { measureBrain } = require('../eval/measure.js');

const ROOT = path.join(__dirname, '..');
const run = (args) => spawnSync(process.execPath, ['cli/measureseeds.js', ...args], { cwd: ROOT, encoding: 'utf8' });

test('measure-seeds: per seed what each brain finishes alone; two intervals, the wider across routes too', () => {
  const prefix = path.join(ROOT, 'reports', 'city-brake-route-sliver', 'adv-brain');
  const r = run(['--brains', prefix, '--seeds', '2', '--places', 'helsinki:test:4,helsinki:heldout:3', '--json']);
  assert.equal(r.status, 0, r.stderr);
  const out = JSON.parse(r.stdout);
  assert.deepEqual(out.places.map((p) => [p.place, p.routes]), [['helsinki:test:4', 4], ['helsinki:heldout:3', 3]]);
  const roads = nodeio.expandTracks('helsinki:test:4').map(nodeio.loadTrack);
  for (const seed of [1, 2]) {
    const done = measureBrain(nodeio.readBrain(`${prefix}-${seed}.json`), roads).summary.finishRate;
    assert.equal(out.places[0].perSeed[seed - 1], done, `seed ${seed} as evaluate.js drives it`);
  }
  for (const p of out.places) {
    const mean = p.perSeed.reduce((s, v) => s + v, 0) / p.perSeed.length;
    assert.ok(Math.abs(p.seeds.mean - mean) < 1e-12 && Math.abs(p.seedsAndRoutes.mean - mean) < 1e-12);
    assert.ok(p.seedsAndRoutes.lo <= mean && mean <= p.seedsAndRoutes.hi);
    assert.deepEqual([p.references.parked, p.references.random], [0, 0], 'the floor');
  }
  const md = run(['--brains', prefix, '--seeds', '2', '--places', 'helsinki:test:2']);
  assert.match(md.stdout, /\| helsinki:test:2 \| 2 \| [\d.]+ \| \[[\d.]+, [\d.]+\] \| \[[\d.]+, [\d.]+\] \|/);
  assert.match(md.stdout, /privileged expert [\d.]+/);
});

test('measure-seeds refuses a missing brain, naming it, and a command without brains or places', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'measureseeds-'));
  const prefix = path.join(ROOT, 'reports', 'city-brake-route-sliver', 'adv-brain');
  const r = run(['--brains', prefix, '--seeds', '11', '--places', 'helsinki:test:2']);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /^measureseeds\.js: --brains .* --seeds 11: there is no .*adv-brain-11\.json\n$/);
  assert.equal(run(['--places', 'helsinki:test:2']).status, 2);
  assert.match(run(['--brains', path.join(dir, 'x')]).stderr, /--places: give the held-out tracks/);
});
