'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const path = require('path');
const fs = require('fs');
const os = require('os');
const { spawnSync } = require('child_process');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const parallel = require('../cli/parallel.js');
const nodeio = require('../cli/nodeio.js');

test('the same seed gives identical populations with 1 thread, 2 workers and 3 workers', async () => {
  const roads = [nodeio.loadTrack('oval'), nodeio.loadTrack('obstacles')];
  const opts = { seed: 11, populationSize: 40 };
  const inline = trainer.createTrainer(roads, opts);
  for (let g = 0; g < 4; g++) trainer.step(inline);
  for (const workers of [2, 3]) {
    const tr = trainer.createTrainer(roads, opts);
    const pool = parallel.createPool(roads, opts, workers);
    try {
      for (let g = 0; g < 4; g++) await pool.step(tr);
      assert.deepEqual(tr.history, inline.history, `${workers} workers`);
      assert.deepEqual(Array.from(tr.population), Array.from(inline.population), `${workers} workers`);
      const a = await pool.finalBest(tr);
      const b = finalchoice.finalBest(inline);
      assert.deepEqual(Array.from(a.genome), Array.from(b.genome));
      assert.ok(Object.is(a.fitness, b.fitness));
    } finally {
      await pool.close();
    }
  }
});

test('a worker that throws ends train.js with its error, and the best brain so far is still written', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'worker-fail-'));
  const out = path.join(dir, 'b.json');
  const r = spawnSync(
    process.execPath,
    [
      path.join(__dirname, '..', 'cli', 'train.js'),
      '--tracks',
      'oval',
      '--population',
      '20',
      '--workers',
      '2',
      '--out',
      out,
    ],
    { encoding: 'utf8', env: Object.assign({}, process.env, { NEUROEVO_TEST_WORKER_THROW: '2' }) },
  );
  assert.equal(r.status, 1);
  assert.match(r.stderr, /^train\.js: worker: Error: test failure requested at generation 2/);
  assert.match(r.stderr, /the best brain so far \(generation \d+\) was written to /);
  const brain = nodeio.readBrain(out);
  assert.equal(brain.meta.stopReason, 'failed');
  assert.equal(brain.meta.generations, 2);
});

test('fresh draws are built in the workers alone, about once a generation, with one thread\'s results', async () => {
  const road = require('../road.js');
  const trackgen = require('../eval/trackgen.js');
  const curriculum = require('../eval/curriculum.js');
  const fixed = [road.buildRoad(trackgen.generate(3), 'gen-3')];
  const opts = { seed: 5, populationSize: 16, maxGenerations: 3 };
  const schedule = curriculum.createSchedule(fixed, { seed: 5, fresh: 6, select: 2 });
  const one = trainer.createTrainer(fixed, opts);
  while (!one.stopped) {
    await parallel.useRoads(one, null, schedule.roadsFor(one.generation));
    trainer.step(one);
  }
  for (const workers of [2, 3]) {
    const tr = trainer.createTrainer(fixed, opts);
    const pool = parallel.createPool(fixed, opts, workers);
    try {
      let standIns = 0;
      while (!tr.stopped) {
        await parallel.useDraws(tr, pool, schedule); // the drawn roads are not built in this thread
        standIns += tr.roads.filter((rd) => rd.standIn === true).length;
        await pool.step(tr);
        const built = schedule.roadsFor(tr.generation - 1).map((rd) => rd.totalCheckpoints);
        assert.deepEqual(tr.roads.map((rd) => rd.totalCheckpoints), built, 'a stand-in learns its checkpoints');
      }
      assert.equal(standIns, 18, 'every draw a stand-in in this thread');
      assert.deepEqual(Array.from(tr.population), Array.from(one.population), `${workers} workers`);
      assert.deepEqual(tr.history, one.history, `${workers} workers`);
      // 3 generations of 6 draws and the fixed road: 19 roads. Every worker building every road of its
      // generation (as workers that split only the cars must) would make 21 × workers. A worker with no road
      // of its own left takes a slice of another's at a generation's end: 1–3 more were seen, 2 a worker a
      // generation allowed.
      const built = pool.roadsBuilt();
      assert.ok(built >= 19, `${built} roads built, fewer than there are`);
      assert.ok(built <= 19 + 2 * 3 * (workers - 1), `${workers} workers built ${built} roads`);
    } finally {
      await pool.close();
    }
  }
});
