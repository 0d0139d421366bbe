'use strict';
// Issue 16: what a run keeps and chooses. Under fresh draws every generation's best is a final candidate; the saved
// brain is the fittest candidate or, beyond the paper, the one that finished most (finalchoice.js); and, beyond the
// paper, selection on each car's worst share of the tracks (trainer.js worstShare). The draws themselves are
// tests/generalise.test.js's.
const test = require('node:test');
const assert = require('node:assert/strict');
const road = require('../road.js');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const simulation = require('../simulation.js');
const trackgen = require('../eval/trackgen.js');
const curriculum = require('../eval/curriculum.js');
const { straightRoad } = require('./helpers.js');

test('fresh draws turn the stagnation rule off and make every generation\'s best a final candidate', () => {
  assert.deepEqual(curriculum.trainerOptions(0), {}, 'the paper protocol is unchanged');
  const o = curriculum.trainerOptions(8);
  assert.equal(o.stagnationLimit, Infinity);
  assert.equal(o.keepGenerationBests, true);
  const rd = road.buildRoad(trackgen.generate(21), 'gen-21');
  const tr = trainer.createTrainer([rd], Object.assign({ seed: 4, populationSize: 10, maxGenerations: 3 }, o));
  while (!tr.stopped) trainer.step(tr);
  assert.equal(tr.stopped, 'generations');
  assert.equal(tr.generationBests.length, 3);
  const size = tr.net.size;
  const cands = finalchoice.finalCandidates(tr);
  assert.equal(cands.length, (10 + 3 + 1) * size);
  assert.deepEqual(Array.from(cands.subarray(10 * size, 11 * size)), Array.from(tr.generationBests[0]));
  // a choice among them says which generation's best it was
  const pick = (k) => {
    const scores = new Float64Array(14);
    scores[k] = 1;
    return finalchoice.chooseFinal(tr, cands, [{ fitness: scores, status: new Uint8Array(14) }]);
  };
  assert.deepEqual([pick(2).fromPopulation, pick(2).bestOf], [true, null]);
  assert.deepEqual([pick(11).fromPopulation, pick(11).bestOf], [false, 1]);
  assert.deepEqual([pick(13).fromPopulation, pick(13).bestOf], [false, tr.best.generation]);
  const plain = trainer.createTrainer([rd], { seed: 4, populationSize: 10, maxGenerations: 2 });
  while (!plain.stopped) trainer.step(plain);
  assert.equal(plain.generationBests.length, 0, 'off by default');
});

test('the final choice by tracks finished takes the candidate that finished most, a tie to the fitness', () => {
  const rd = road.buildRoad(trackgen.generate(21), 'gen-21');
  const make = (finalChoice) => {
    const tr = trainer.createTrainer([rd], { seed: 4, populationSize: 4, maxGenerations: 1, finalChoice });
    trainer.step(tr);
    return tr;
  };
  const F = simulation.STATUS.FINISHED;
  const C = simulation.STATUS.CRASHED;
  // five candidates (4 cars and the best seen) on three tracks: 1 is the fittest, 3 and 4 finish all three
  const tracks = [
    { fitness: [1, 9, 2, 3, 2], status: [C, F, F, F, F] },
    { fitness: [1, 9, 2, 3, 2], status: [C, C, F, F, F] },
    { fitness: [1, 9, 2, 2, 5], status: [C, F, C, F, F] },
  ].map((t) => ({ fitness: Float64Array.from(t.fitness), status: Uint8Array.from(t.status) }));
  const byFit = make('fitness');
  const cands = finalchoice.finalCandidates(byFit);
  assert.equal(cands.length / byFit.net.size, 5);
  assert.equal(finalchoice.chooseFinal(byFit, cands, tracks).fitness, 9, "the paper's best: the highest fitness");
  const byDone = make('finished');
  const pick = finalchoice.chooseFinal(byDone, cands, tracks);
  assert.equal(pick.fitness, 3, 'of the two that finished all three, the fitter');
  const size = byDone.net.size;
  assert.deepEqual(Array.from(pick.genome), Array.from(cands.subarray(4 * size, 5 * size)));
  // and finalBest itself: the brain it saves finished as many of its tracks as the best candidate did
  const roads = [straightRoad(), road.buildRoad(trackgen.generate(40), 'gen-40')];
  const tr = trainer.createTrainer(roads, { seed: 6, populationSize: 30, maxGenerations: 10, finalChoice: 'finished' });
  while (!tr.stopped) trainer.step(tr);
  const all = finalchoice.finalCandidates(tr);
  const count = all.length / tr.net.size;
  const finished = (genomes, n) => {
    const done = new Int32Array(n);
    for (const r of roads) {
      const ep = simulation.createEpisode(r, { count: n, net: tr.net, dropoutP: 0 });
      simulation.resetEpisode(ep, genomes, null);
      simulation.runEpisode(ep);
      for (let i = 0; i < n; i++) if (ep.status[i] === F) done[i]++;
    }
    return done;
  };
  const most = Math.max(...finished(all, count));
  assert.ok(most > 0, 'some candidate finishes a track');
  assert.equal(finished(finalchoice.finalBest(tr).genome, 1)[0], most);
});

test("worstShare: a car's fitness is its mean over its worst share of the tracks; the stop reads the mean", () => {
  const roads = [straightRoad()].concat([21, 40, 41].map((k) => road.buildRoad(trackgen.generate(k), `gen-${k}`)));
  const run = (worstShare) => {
    const tr = trainer.createTrainer(roads, { seed: 3, populationSize: 12, maxGenerations: 1, worstShare });
    trainer.evaluate(tr);
    const perTrack = tr.results.map((r) => Array.from(r.fitness));
    const record = trainer.finishGeneration(tr);
    return { tr, perTrack, record };
  };
  const plain = run(1);
  const half = run(0.5);
  assert.deepEqual(half.perTrack, plain.perTrack, 'the same cars, the same episodes');
  for (let i = 0; i < 12; i++) {
    const own = plain.perTrack.map((f) => f[i]).sort((a, b) => a - b);
    const mean = own.reduce((s, f) => s + f / 4, 0);
    assert.ok(Math.abs(plain.tr.fitness[i] - mean) < 1e-9, `car ${i}: the mean over the 4 tracks`);
    assert.ok(Math.abs(half.tr.fitness[i] - (own[0] + own[1]) / 2) < 1e-9, `car ${i}: the mean of its worse 2`);
  }
  assert.ok(half.tr.fitness.some((f, i) => f < plain.tr.fitness[i]), 'some car does better on some tracks');
  assert.equal(half.record.mean, plain.record.mean, "the mean-fitness target reads the paper's mean");
  const least = run(0.01);
  for (let i = 0; i < 12; i++) assert.equal(least.tr.fitness[i], Math.min(...plain.perTrack.map((f) => f[i])));
});
