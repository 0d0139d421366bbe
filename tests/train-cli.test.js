'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn, spawnSync } = require('child_process');
const nodeio = require('../cli/nodeio.js');
const network = require('../network.js');

const TRAIN = path.join(__dirname, '..', 'cli', 'train.js');
const tmp = () => fs.mkdtempSync(path.join(os.tmpdir(), 'train-'));
const train = (args) => spawnSync(process.execPath, [TRAIN, ...args], { encoding: 'utf8' });

test('train.js --json prints one object per generation and writes a brain fromJSON reads back', () => {
  const dir = tmp();
  const out = path.join(dir, 'b.json');
  const r = train([
    '--tracks',
    'oval',
    '--generations',
    '2',
    '--population',
    '20',
    '--seed',
    '9',
    '--out',
    out,
    '--json',
  ]);
  assert.equal(r.status, 0, r.stderr);
  const lines = r.stdout
    .trim()
    .split('\n')
    .map((l) => JSON.parse(l));
  assert.deepEqual(
    lines.map((l) => l.type),
    ['generation', 'generation', 'summary'],
  );
  assert.deepEqual(lines.map((l) => l.generation).slice(0, 2), [0, 1]);
  for (const k of ['best', 'mean', 'maxCheckpoints', 'finished', 'elapsedS']) assert.ok(k in lines[0], k);
  const brain = nodeio.readBrain(out, '8-10-2');
  assert.equal(brain.genome.length, 112);
  assert.deepEqual(brain.meta.tracks, ['oval']);
  assert.equal(brain.meta.seed, 9);
  assert.equal(brain.meta.sensor.rayCount, 8);
  assert.equal(brain.meta.metrics.perTrack[0].track, 'oval');
  assert.equal(lines[2].stopReason, 'generations');
  assert.deepEqual(fs.readdirSync(dir), ['b.json']); // no temporary file left behind
});

test('train.js --help documents every option', () => {
  const r = train(['--help']);
  assert.equal(r.status, 0);
  for (const o of require('../cli/train.js').SPEC) assert.ok(r.stdout.includes(`--${o.name}`), o.name);
});

test('a malformed track file gives one clear message, a non-zero exit, and leaves the old brain alone', () => {
  const dir = tmp();
  const out = path.join(dir, 'keep.json');
  const bad = path.join(dir, 'bad.json');
  fs.writeFileSync(out, 'precious');
  fs.writeFileSync(
    bad,
    JSON.stringify({
      format: 'neuroevo-track',
      version: 1,
      name: 'bad',
      roads: [
        {
          points: [
            [0, 0],
            [0, -500],
          ],
          width: 'wide',
        },
      ],
    }),
  );
  const r = train(['--tracks', bad, '--out', out]);
  assert.equal(r.status, 1);
  assert.equal(r.stderr, `train.js: ${bad}: roads[0].width: expected a finite number, got "wide"\n`);
  assert.equal(fs.readFileSync(out, 'utf8'), 'precious');
});

test('bad options exit with status 2 and say which', () => {
  const r = train(['--population', 'many']);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /--population expects a whole number, got "many"/);
  assert.equal(train(['--crossover', 'one-point']).status, 2);
  assert.match(train(['--bogus']).stderr, /unknown option --bogus/);
});

test('Ctrl-C writes the best brain so far and exits 130', async () => {
  const dir = tmp();
  const out = path.join(dir, 'b.json');
  const child = spawn(process.execPath, [
    TRAIN,
    '--generations',
    '75',
    '--out',
    out,
    '--json',
    '--target-mean',
    '2000',
    '--stagnation',
    '75',
  ]);
  let stdout = '';
  await new Promise((resolve) => {
    child.stdout.on('data', (d) => {
      stdout += d;
      if (stdout.split('\n').length > 2 && !child.killed) child.kill('SIGINT');
    });
    child.on('exit', resolve);
  });
  assert.equal(child.exitCode, 130);
  const brain = nodeio.readBrain(out);
  assert.equal(brain.meta.stopReason, 'interrupted');
  assert.ok(brain.meta.generations >= 2 && brain.meta.generations < 75);
});

test('readBrain names the file for a missing file, bad JSON and a bad field', () => {
  const dir = tmp();
  assert.throws(() => nodeio.readBrain(path.join(dir, 'none.json')), /none\.json: \(file\): no such file/);
  fs.writeFileSync(path.join(dir, 'x.json'), '{oops');
  assert.throws(() => nodeio.readBrain(path.join(dir, 'x.json')), /x\.json: \(file\): not valid JSON/);
  const net = network.createNetwork('8-10-2');
  const b = network.toJSON(net, new Float64Array(112));
  b.genome[0] = 'NaN';
  fs.writeFileSync(path.join(dir, 'y.json'), JSON.stringify(b));
  assert.throws(() => nodeio.readBrain(path.join(dir, 'y.json')), /y\.json: genome\[0\]: expected a finite number/);
});

test('writeFileAtomic replaces a file whole and leaves no temporary file', () => {
  const dir = tmp();
  const f = path.join(dir, 'a.json');
  fs.writeFileSync(f, 'old');
  nodeio.writeFileAtomic(f, 'new contents');
  assert.equal(fs.readFileSync(f, 'utf8'), 'new contents');
  assert.deepEqual(fs.readdirSync(dir), ['a.json']);
  nodeio.writeFileAtomic(path.join(dir, 'sub', 'b.json'), 'x'); // makes the folder
  assert.equal(fs.readFileSync(path.join(dir, 'sub', 'b.json'), 'utf8'), 'x');
});

test('fresh draws, split rays: a held-out family, a shape that cannot split, a bad sensor.split are refused', () => {
  const dir = tmp();
  const out = path.join(dir, 'b.json');
  fs.writeFileSync(out, 'the old brain');
  const cases = [
    [['--fresh-from', 'dense'], /--fresh-from dense: the dense family is held out/],
    [['--fresh-from', 'nope'], /--fresh-from nope: tracks\/nope\.js: no such track .*choices: circuits, busy, three/],
    [['--fresh-from', 'oval'], /--fresh-from oval: tracks\/oval\.js is not a city map/],
    [['--split-rays', '--shape', '9-10-2'], /--split-rays needs an even number of ray inputs, --shape 9-10-2 has 9/],
    [['--split-rays', '--rays', '6', '--shape', '16-10-2'], /--rays 6 makes 12 inputs, --shape 16-10-2 takes 16/],
  ];
  for (const [args, message] of cases) {
    const r = train(['--generations', '1', '--population', '4', '--out', out, ...args]);
    assert.equal(r.status, 2, `${args.join(' ')}: ${r.stderr}`);
    assert.match(r.stderr, message);
    assert.equal(fs.readFileSync(out, 'utf8'), 'the old brain', 'nothing written');
  }
  const net = network.createNetwork('16-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: { rayCount: 8, split: 'yes' } });
  assert.throws(() => network.fromJSON(file, 'b.json'), /b\.json: sensor\.split: expected true or false, got "yes"/);
  // --split-rays alone: the paper's hidden layer on twice the rays' inputs, and the brain says so
  const r = train(['--split-rays', '--tracks', 'oval', '--fresh', '0', '--generations', '1', '--population', '4',
    '--out', out]);
  assert.equal(r.status, 0, r.stderr);
  const b = nodeio.readBrain(out);
  assert.deepEqual([b.net.shape, b.meta.sensor.split], [[16, 10, 2], true]);
});
