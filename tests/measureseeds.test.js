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

test('measure-seeds --back-out-turn: each brain in a car that backs out turning; one without brakes refused', () => {
  const prefix = path.join(ROOT, 'reports', 'city-brake-route-sliver', 'adv-brain');
  // routes of the held-out north where this brain stands at a junction turn taken wide until its clock runs out
  const places = 'helsinki-r4000060,helsinki-r4000096,helsinki-r4000157';
  const result = (extra) => {
    const r = run(['--brains', prefix, '--seeds', '1', '--places', places, '--json', ...extra]);
    assert.equal(r.status, 0, r.stderr);
    return JSON.parse(r.stdout).places[0].perSeed[0];
  };
  const roads = places.split(',').map(nodeio.loadTrack);
  const b = nodeio.readBrain(`${prefix}-1.json`);
  const turning = Object.assign({}, b.meta.sensor, { backOut: true, backOutTurn: true });
  b.meta = Object.assign({}, b.meta, { sensor: turning });
  assert.equal(result(['--back-out-turn']), measureBrain(b, roads).summary.finishRate, 'as evaluate.js drives it so');
  assert.deepEqual([result([]), result(['--back-out-turn'])], [0, 100], 'it stood on all three; backing, it finishes');
  const paper = path.join(ROOT, 'reports', 'city-sliver', 'adv-brain');
  const no = run(['--brains', paper, '--seeds', '1', '--places', places, '--back-out-turn']);
  assert.equal(no.status, 2);
  assert.match(no.stderr, /--back-out-turn: .*city-sliver\/adv-brain-1\.json has no emergency braking/);
});
