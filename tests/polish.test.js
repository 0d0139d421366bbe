'use strict';
// Issue 14, item 25: the small things a new user met in the CLI's words.
const test = require('node:test');
const assert = require('node:assert/strict');
const path = require('path');
const { spawnSync } = require('child_process');
const cli = require('../cli/flags.js');
const measure = require('../eval/measure.js');
const nodeio = require('../cli/nodeio.js');
const network = require('../network.js');

const ROOT = path.join(__dirname, '..');
const node = (script, args) => spawnSync(process.execPath, [path.join(ROOT, script), ...args], { encoding: 'utf8' });

test('--help aligns every option\'s help, even after a long list of choices', () => {
  const { SPEC } = require('../cli/trainoptions.js');
  const text = cli.help('t', 'u', SPEC);
  const rows = text.split('\n').filter((l) => /^ {2}--| {34}\S/.test(l));
  for (const l of rows) {
    if (/^ {2}--\S+( \S+)?$/.test(l)) continue; // an option whose help is on the next line
    assert.match(l.slice(34), /^ \S/, `help not at column 35: ${l}`);
  }
  assert.match(text, /--optimizer ga\|simple-ga\|[^\n]*\n {35}the paper's GA/);
});

test('evaluate.js marks --brain as optional (it has a default)', () => {
  const r = node('cli/evaluate.js', ['--help']);
  assert.match(r.stdout, /Usage: node cli\/evaluate\.js \[--brain FILE\]/);
});

test('tables say off-road, files keep "offroad"', () => {
  const net = network.createNetwork('8-10-2');
  const brain = network.fromJSON(network.toJSON(net, new Float64Array(net.size).fill(0.9)), 'b.json');
  const r = measure.measureBrain(brain, [nodeio.loadTrack('oval')]);
  const status = r.perTrack[0].status;
  const text = measure.table(r);
  if (status === 'offroad') assert.match(text, /^oval +off-road /m);
  assert.match(text, /outcomes: .*off-road \d/);
  assert.doesNotMatch(text, /offroad/);
});

test('train.js says which rule stopped it in words', () => {
  const r = node('cli/train.js', ['--tracks', 'oval', '--population', '6', '--generations', '2', '--workers', '1',
    '--out', path.join(require('os').tmpdir(), `polish-${process.pid}.json`)]);
  assert.equal(r.status, 0, r.stderr);
  assert.match(r.stdout, /^stopped after 2 generations: the generation limit \(2\)/m);
});

test('city.js writes its progress as lines when its output is a file', { timeout: 120000 }, () => {
  const out = require('fs').mkdtempSync(path.join(require('os').tmpdir(), 'city-'));
  const args = ['--seeds', '1', '--routes', '1', '--test', '1', '--generations', '1', '--workers', '1', '--out', out];
  const r = node('cli/city.js', args);
  assert.equal(r.status, 0, r.stderr);
  assert.doesNotMatch(r.stdout, /\r/, 'no carriage returns in a log');
  const progress = r.stdout.split('\n').filter((l) => /^seed 1\/1 /.test(l));
  assert.ok(progress.length >= 2, `one line per generation report: ${progress.length}`);
});
