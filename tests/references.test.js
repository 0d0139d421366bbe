'use strict';
// Issue 15, item 1 (first part): the reference controllers every result is shown beside.
const test = require('node:test');
const assert = require('node:assert/strict');
const path = require('path');
const { spawnSync } = require('child_process');
const references = require('../eval/references.js');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const measure = require('../eval/measure.js');
const network = require('../network.js');
const nodeio = require('../cli/nodeio.js');

const ROADS = () => ['oval', 'scurves', 'obstacles', 'highway'].map((n) => nodeio.loadTrack(n));

test('the references on fixed tracks: parked never moves, the blind follower hits what the expert avoids', () => {
  const all = references.measureAll(ROADS(), { seed: 1 });
  const s = (n) => all[n].summary;
  assert.equal(s('parked').successRate, 0);
  assert.ok(all.parked.perTrack.every((t) => t.status === 'timeout' && t.checkpoints === 0));
  assert.ok(all.expert.perTrack.find((t) => t.track === 'oval').status === 'finished');
  const blindObstacles = all.blind.perTrack.find((t) => t.track === 'obstacles');
  const expertObstacles = all.expert.perTrack.find((t) => t.track === 'obstacles');
  assert.equal(blindObstacles.status, 'crashed', 'blind to the block in its lane');
  assert.ok(expertObstacles.checkpoints > blindObstacles.checkpoints, 'the expert gets further past the blocks');
  assert.ok(s('expert').successRate >= s('blind').successRate);
  assert.ok(s('blind').successRate > s('random').successRate);
  assert.ok(s('random').successRate >= s('parked').successRate);
  // the same seed, the same random brains
  const again = references.measureReference('random', ROADS(), { seed: 1 });
  assert.deepEqual(again.perTrack, all.random.perTrack);
});

test('on its training circuits a trained brain ranks above the blind follower and the parked car', () => {
  // npm run train's run (the paper's settings on the four circuits), here on one thread
  const roads = nodeio.DEFAULT_CURRICULUM.map((n) => nodeio.loadTrack(n));
  const tr = trainer.createTrainer(roads, { seed: 1 });
  while (!tr.stopped) trainer.step(tr);
  const best = finalchoice.finalBest(tr);
  const brain = { net: tr.net, genome: best.genome, meta: {} };
  const trained = measure.measureBrain(brain, roads).summary.successRate;
  const all = references.measureAll(roads, { seed: 1 });
  // (the expert, a lane follower, crashes on the blocks of the obstacles circuit that the trained
  // brain has learned: ceiling and floor are measured, not assumed — docs/results.md)
  assert.ok(trained > all.blind.summary.successRate, `trained ${trained} > blind ${all.blind.summary.successRate}`);
  assert.ok(all.blind.summary.successRate >= all.parked.summary.successRate);
  assert.throws(() => references.measureReference('ghost', roads), /unknown reference controller "ghost"/);
});

test('evaluate.js prints the reference rows beside the brain, and --json has them', () => {
  const net = network.createNetwork('8-10-2');
  const file = path.join(require('os').tmpdir(), `refs-${process.pid}.json`);
  require('fs').writeFileSync(file, JSON.stringify(network.toJSON(net, new Float64Array(net.size).fill(0.3))));
  const run = (args) => spawnSync(process.execPath, [path.join(__dirname, '..', 'cli', 'evaluate.js'), ...args], {
    encoding: 'utf8',
  });
  const text = run(['--brain', file, '--episodes', '3']);
  assert.equal(text.status, 0, text.stderr);
  for (const n of references.NAMES) assert.ok(text.stdout.includes(references.TITLES[n]), n);
  const json = JSON.parse(run(['--brain', file, '--episodes', '3', '--json']).stdout);
  assert.deepEqual(Object.keys(json.references), references.NAMES);
  assert.equal(json.references.parked.successRate, 0);
  const none = JSON.parse(run(['--brain', file, '--episodes', '3', '--json', '--references', 'no']).stdout);
  assert.equal(none.references, undefined);
});
