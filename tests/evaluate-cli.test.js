'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');
const network = require('../network.js');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const nodeio = require('../cli/nodeio.js');

// Table 3's eight metrics, as evaluate --json and reproduce's report give them
const TABLE3 = [
  'successRate',
  'navigationScore',
  'efficiency',
  'completionTimeS',
  'pathDeviation',
  'collisionAvoidance',
  'trackAdaptation',
  'obstacleResponseS',
];

const run = (script, args) =>
  spawnSync(process.execPath, [path.join(__dirname, '..', 'cli', script), ...args], { encoding: 'utf8' });

test('evaluate.js prints the metrics of a brain on held-out circuits, as a table and as JSON', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'eval-'));
  const tr = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 1, populationSize: 40 });
  for (let g = 0; g < 5; g++) trainer.step(tr);
  const file = path.join(dir, 'b.json');
  fs.writeFileSync(
    file,
    JSON.stringify(
      network.toJSON(tr.net, finalchoice.finalBest(tr).genome, {
        sensor: { rayCount: 8, rayLengthPx: 150, raySpreadRad: Math.PI },
      }),
    ),
  );
  const t = run('evaluate.js', ['--brain', file, '--episodes', '3']);
  assert.equal(t.status, 0, t.stderr);
  assert.match(t.stdout, /gen-1000000 .*\ngen-1000001 .*\ngen-1000002 /);
  assert.match(t.stdout, /over 3 episodes: success rate [\d.]+ %/);
  const j = JSON.parse(run('evaluate.js', ['--brain', file, '--tracks', 'oval,gen-1000005', '--json']).stdout);
  assert.deepEqual(
    j.perTrack.map((p) => p.track),
    ['oval', 'gen-1000005'],
  );
  for (const k of [...TABLE3, 'outcomes']) assert.ok(k in j.summary, k);
  assert.equal(typeof j.summary.trackAdaptation, 'number', 'measured, on the obstacle-dense circuits');
  for (const ref of ['parked', 'random', 'blind', 'expert']) {
    for (const k of TABLE3) assert.ok(k in j.references[ref], `${ref}.${k}`);
  }
  assert.equal(j.perTrack[0].status, 'finished'); // trained on the oval
});

test('evaluate.js refuses a bad brain file with the file and the field named', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'eval-bad-'));
  const file = path.join(dir, 'bad.json');
  fs.writeFileSync(file, JSON.stringify({ format: 'neuroevo-brain', version: 1, shape: [8, 10, 2], genome: [1] }));
  const r = run('evaluate.js', ['--brain', file]);
  assert.equal(r.status, 1);
  assert.equal(r.stderr, `evaluate.js: ${file}: genome: expected 112 numbers for [8-10-2], got 1\n`);
});

test('reproduce.js writes a report of Table 3 with intervals, the convergence SVG and per-seed curves', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'repro-'));
  const r = run('reproduce.js', [
    '--seeds',
    '2',
    '--test',
    '3',
    '--generations',
    '3',
    '--population',
    '20',
    '--workers',
    '1',
    '--train',
    'oval,train:1',
    '--out',
    dir,
  ]);
  assert.equal(r.status, 0, r.stderr);
  const rep = JSON.parse(fs.readFileSync(path.join(dir, 'report.json'), 'utf8'));
  assert.deepEqual(rep.testTracks, ['gen-1000000', 'gen-1000001', 'gen-1000002']);
  assert.deepEqual(rep.trainTracks, ['oval', 'gen-0']);
  for (const k of TABLE3) {
    assert.ok(k in rep.final && k in rep.initial, k);
  }
  const f = rep.final.successRate;
  assert.ok(f.lo <= f.value && f.value <= f.hi);
  assert.match(f.method, /^bootstrap over 2 seeds$/, 'the headline interval is across seeds');
  assert.match(f.pooled.method, /^Wilson, \d+\/\d+ checkpoints$/, 'pooled counts as a second figure');
  // track adaptation is measured on another family of circuits, not copied from the success rate
  const perSeed = rep.seeds.map((s) => s.final.summary.trackAdaptation);
  assert.ok(perSeed.every((v) => typeof v === 'number'));
  assert.equal(rep.final.trackAdaptation.value, (perSeed[0] + perSeed[1]) / 2);
  assert.deepEqual(Object.keys(rep.references), ['parked', 'random', 'blind', 'expert']);
  assert.equal(rep.references.parked.successRate, 0);
  assert.ok(rep.references.parked.navigationScore < 0.001, 'a parked car drives no part of the route');
  assert.equal(rep.seeds.length, 2);
  assert.equal(rep.seeds[0].history.length, 3);
  const md = fs.readFileSync(path.join(dir, 'report.md'), 'utf8');
  assert.match(md, /\| Success rate \(Eq\. 16\) \(%\) \| 34\.2 \| [\d.]+ \[[\d.]+, [\d.]+\] \| 91\.7 \|/);
  const head = /\| metric \| paper initial \| ours initial \| paper final \| ours final \| parked \| random \| blind/;
  assert.match(md, head);
  assert.match(
    fs.readFileSync(path.join(dir, 'convergence.svg'), 'utf8'),
    /^<svg [^>]*>[\s\S]*<polyline[\s\S]*<\/svg>\n$/,
  );
});

test('compare.js and ablate.js run end to end on a small budget and write their reports', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cmp-'));
  const c = run('compare.js', [
    '--seeds',
    '2',
    '--steps',
    '200000',
    '--seconds',
    '0',
    '--test',
    '2',
    '--optimizers',
    'ga,cma-es,random,bc',
    '--workers',
    '1',
    '--tracks',
    'oval',
    '--out',
    dir,
  ]);
  assert.equal(c.status, 0, c.stderr);
  const rep = JSON.parse(fs.readFileSync(path.join(dir, 'report.json'), 'utf8'));
  assert.deepEqual(Object.keys(rep.budgets[0].groups), ['ga', 'cma-es', 'random', 'bc']);
  for (const k of ['cma-es', 'random', 'bc']) {
    const p = rep.budgets[0].pGaBeats[k];
    assert.ok(p >= 0 && p <= 1);
  }
  assert.ok(rep.budgets[0].runs['cma-es'].every((r) => r.envSteps >= 200000));
  assert.match(fs.readFileSync(path.join(dir, 'report.md'), 'utf8'), /\| cma-es \| [\d.]+ \[/);
  assert.deepEqual(Object.keys(rep.references), ['parked', 'random', 'blind', 'expert']);
  const blindRow = /\| \*lane follower blind to obstacles\* \| [\d.]+ \|/;
  assert.match(fs.readFileSync(path.join(dir, 'report.md'), 'utf8'), blindRow);
  assert.match(fs.readFileSync(path.join(dir, 'curves.svg'), 'utf8'), /<polyline/);
  const dir2 = fs.mkdtempSync(path.join(os.tmpdir(), 'abl-'));
  const b = run('ablate.js', [
    '--seeds',
    '2',
    '--steps',
    '100000',
    '--only',
    '2',
    '--test',
    '2',
    '--workers',
    '1',
    '--tracks',
    'oval',
    '--out',
    dir2,
  ]);
  assert.equal(b.status, 0, b.stderr);
  const ab = JSON.parse(fs.readFileSync(path.join(dir2, 'report.json'), 'utf8'));
  assert.deepEqual(
    ab.results.map((r) => r.label.split(' (')[0]),
    ['default', 'uniform crossover'],
  );
  assert.ok(
    ab.results[1].effect.lo <= ab.results[1].effect.diff && ab.results[1].effect.diff <= ab.results[1].effect.hi,
  );
});
