'use strict';
// A multi-seed command split over machines (cli/shards.js, issue 18): --shard i/n runs a share of
// the runs and writes their results; --merge makes the report one process would make, bit for bit
// (the date, the wall time, the machine and the command line aside), and refuses shards that do
// not belong together.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');
const shards = require('../cli/shards.js');

const run = (script, args) =>
  spawnSync(process.execPath, [path.join(__dirname, '..', 'cli', script), ...args], { encoding: 'utf8' });
const tmp = (name) => fs.mkdtempSync(path.join(os.tmpdir(), name));

/** A report with what describes the run rather than its results taken out (at any depth). */
function results(file) {
  const when = (k) => ['date', 'machine', 'command', 'wallS', 'shardWallS'].includes(k) || /^(s|.*S)econds$/.test(k);
  return JSON.parse(fs.readFileSync(file, 'utf8'), (k, v) => (when(k) ? undefined : v));
}

test('shard files keep every number bit for bit: −0, NaN, ±Infinity and typed arrays', () => {
  const value = { a: -0, b: NaN, c: [Infinity, -Infinity, 1e-320], d: Float64Array.from([0.1, -0]), e: 'x' };
  const back = JSON.parse(JSON.stringify(value, shards.encode), shards.decode);
  assert.ok(Object.is(back.a, -0));
  assert.ok(Number.isNaN(back.b));
  assert.deepEqual(back.c, [Infinity, -Infinity, 1e-320]);
  assert.ok(back.d instanceof Float64Array);
  assert.ok(Object.is(back.d[1], -0));
  assert.equal(back.e, 'x');
  assert.deepEqual(shards.parseShard('2/3'), { index: 2, count: 3 });
  for (const bad of ['0/3', '4/3', '1', 'a/b', '1/0'])
    assert.throws(() => shards.parseShard(bad), /--shard expects i\/n/, bad);
});

test('reproduce.js in 2 shards merges into the report of one run, and refuses shards that do not match', () => {
  const args = ['--seeds', '3', '--test', '2', '--generations', '2', '--population', '20', '--workers', '1'];
  args.push('--train', 'oval');
  const whole = tmp('whole-');
  assert.equal(run('reproduce.js', [...args, '--out', whole]).status, 0);
  const parts = tmp('parts-');
  for (const s of ['1/2', '2/2']) {
    const r = run('reproduce.js', [...args, '--out', parts, '--shard', s]);
    assert.equal(r.status, 0, r.stderr);
    assert.ok(!fs.existsSync(path.join(parts, 'report.json')), 'a shard writes no report');
  }
  const one = JSON.parse(fs.readFileSync(path.join(parts, 'shard-1-of-2.json'), 'utf8'));
  assert.deepEqual(one.runs.map((r) => r.k), [0, 2], 'shard 1 of 2 ran seeds 1 and 3');
  const merged = tmp('merged-');
  const m = run('reproduce.js', [...args, '--out', merged, '--merge', parts]);
  assert.equal(m.status, 0, m.stderr);
  assert.deepEqual(results(path.join(merged, 'report.json')), results(path.join(whole, 'report.json')));
  const svg = (dir) => fs.readFileSync(path.join(dir, 'convergence.svg'), 'utf8');
  assert.equal(svg(merged), svg(whole));
  // refusals: another option, a shard missing, a shard twice, both flags, another command's shard
  const other = run('reproduce.js', [...args.slice(0, 5), '3', ...args.slice(6), '--out', merged, '--merge', parts]);
  assert.equal(other.status, 2);
  assert.match(other.stderr, /shard-1-of-2\.json: options: .*--generations 2 in the shard, 3 here/);
  const lone = path.join(parts, 'shard-1-of-2.json');
  const missing = run('reproduce.js', [...args, '--out', merged, '--merge', lone]);
  assert.equal(missing.stderr, 'reproduce.js: --merge: shard 2/2 missing\n');
  const twice = run('reproduce.js', [...args, '--out', merged, '--merge', `${lone},${lone}`]);
  assert.match(twice.stderr, /shard-1-of-2\.json: shard: shard 1 is also .*shard-1-of-2\.json/);
  const both = run('reproduce.js', [...args, '--out', merged, '--merge', parts, '--shard', '1/2']);
  assert.equal(both.stderr, 'reproduce.js: --shard and --merge cannot go together\n');
  const cmpArgs = ['--seeds', '3', '--steps', '10000', '--optimizers', 'random', '--workers', '1', '--merge', parts];
  const foreign = run('compare.js', [...cmpArgs, '--out', merged]);
  assert.match(foreign.stderr, /shard-1-of-2\.json: command: a shard of reproduce\.js, not of compare\.js/);
});

test('compare.js in 3 shards (optimizers × seeds) merges into the report of one run', () => {
  const args = ['--seeds', '2', '--steps', '60000', '--seconds', '0', '--test', '2', '--optimizers', 'ga,random'];
  args.push('--workers', '1', '--tracks', 'oval');
  const whole = tmp('cwhole-');
  assert.equal(run('compare.js', [...args, '--out', whole]).status, 0);
  const parts = tmp('cparts-');
  for (const s of ['1/3', '2/3', '3/3'])
    assert.equal(run('compare.js', [...args, '--out', parts, '--shard', s]).status, 0, s);
  const merged = tmp('cmerged-');
  const files = ['3', '1', '2'].map((i) => path.join(parts, `shard-${i}-of-3.json`)).join(',');
  const m = run('compare.js', [...args, '--out', merged, '--merge', files]);
  assert.equal(m.status, 0, m.stderr);
  const rep = results(path.join(merged, 'report.json'));
  assert.deepEqual(rep, results(path.join(whole, 'report.json')));
  assert.equal(rep.budgets[0].runs.ga.length, 2);
});
