'use strict';
// tools/demo-brains.js writes the brains the page races (demos/): seeds 1–3, or the seeds --seeds names; a seed it
// cannot find is refused, naming the file, and the shipped file is left as it was.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const path = require('path');
const { spawnSync } = require('child_process');

const TOOL = path.join(__dirname, '..', 'tools', 'demo-brains.js');
const SHIPPED = path.join(__dirname, '..', 'demos', 'route-brains.js');

test('demo-brains.js --seeds: a seed the folder lacks is refused and demos/ keeps its file', () => {
  const before = fs.readFileSync(SHIPPED, 'utf8');
  for (const [seeds, why] of [['4,11', /has no route-brain-11\.json/], ['4,x', /has no route-brain-x\.json/]]) {
    const r = spawnSync(process.execPath, [TOOL, '--route', '--seeds', seeds], { encoding: 'utf8' });
    assert.equal(r.status, 1, seeds);
    assert.match(r.stderr, why);
  }
  const none = spawnSync(process.execPath, [TOOL, '--route', '--seeds'], { encoding: 'utf8' });
  assert.equal(none.status, 1);
  assert.match(none.stderr, /give the seeds/);
  assert.equal(fs.readFileSync(SHIPPED, 'utf8'), before);
});

test('the shipped route-aware racers are the seeds their file says, genome for genome those of their folder', () => {
  const shipped = require(SHIPPED);
  const head = fs.readFileSync(SHIPPED, 'utf8').split('\n')[2];
  const seeds = shipped.map((b) => b.seed);
  const named = /\(seeds ([\d, –]+)\)/.exec(fs.readFileSync(SHIPPED, 'utf8'));
  assert.ok(named, head);
  const listed = named[1].includes('–') ? [1, 2, 3] : named[1].split(', ').map(Number);
  assert.deepEqual(seeds, listed);
  for (const b of shipped) {
    const file = path.join(__dirname, '..', 'reports', 'navigate-arc', `route-brain-${b.seed}.json`);
    assert.deepEqual(b.genome, JSON.parse(fs.readFileSync(file, 'utf8')).genome, `seed ${b.seed}`);
  }
});
