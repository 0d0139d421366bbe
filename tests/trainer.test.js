'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const measure = require('../eval/measure.js');
const nodeio = require('../cli/nodeio.js');

const small = (seed) => ({ seed, populationSize: 30, maxGenerations: 3 });

function run(roads, opts) {
  const tr = trainer.createTrainer(roads, opts);
  while (!tr.stopped) trainer.step(tr);
  return tr;
}

test('the same seed gives the same best fitness and population, bit for bit; another seed does not', () => {
  const roads = [nodeio.loadTrack('oval'), nodeio.loadTrack('obstacles')];
  const a = run(roads, small(42));
  const b = run(roads, small(42));
  const c = run(roads, small(43));
  assert.ok(Object.is(a.best.fitness, b.best.fitness));
  assert.deepEqual(a.history, b.history);
  assert.deepEqual(Array.from(a.population), Array.from(b.population));
  assert.notDeepEqual(Array.from(a.population), Array.from(c.population));
});

test('a generation never calls Math.random', () => {
  const saved = Math.random;
  Math.random = () => {
    throw new Error('Math.random was called');
  };
  try {
    const tr = trainer.createTrainer([nodeio.loadTrack('highway')], small(1));
    trainer.step(tr);
    trainer.step(tr);
    assert.equal(tr.generation, 2);
    finalchoice.finalBest(tr);
  } finally {
    Math.random = saved;
  }
});

test('training on the oval with seed 1 gets 100 of 150 cars round the lap within 12 generations', () => {
  const oval = nodeio.loadTrack('oval');
  const tr = trainer.createTrainer([oval], { seed: 1, maxGenerations: 12, targetMeanFitness: Infinity });
  let firstLapping = -1;
  while (!tr.stopped) {
    const r = trainer.step(tr);
    if (firstLapping < 0 && r.finished >= 100) firstLapping = r.generation;
  }
  assert.ok(firstLapping >= 0, `no generation had 100 finishers: ${tr.history.map((h) => h.finished).join(', ')}`);
  assert.ok(tr.history[0].finished === 0, 'random brains do not lap the oval'); // the test measures learning
  const best = finalchoice.finalBest(tr);
  const ev = measure.scoreBrain(tr.net, best.genome, [oval]);
  assert.equal(ev.perTrack[0].status, 'finished');
  assert.ok(ev.meanFitness > 850, `${ev.meanFitness}`);
});

test('fitness across several tracks is the mean of the per-track fitness', () => {
  const roads = [nodeio.loadTrack('oval'), nodeio.loadTrack('scurves')];
  const both = trainer.createTrainer(roads, small(5));
  trainer.evaluate(both);
  trainer.collect(both);
  const per = roads.map((rd) => {
    const one = trainer.createTrainer([rd], small(5));
    one.results[0] = both.results[roads.indexOf(rd)]; // the same scored episode
    trainer.collect(one);
    return one.fitness;
  });
  for (let i = 0; i < 30; i++) assert.ok(Math.abs(both.fitness[i] - (per[0][i] + per[1][i]) / 2) < 1e-9);
});

test('the stagnation rule stops a run that cannot improve', () => {
  // A population of 2 with no mutation and no crossover can never beat its first best.
  const tr = run([nodeio.loadTrack('oval')], {
    seed: 3,
    populationSize: 2,
    mutationRate: 0,
    crossoverProbability: 0,
    eliteFraction: 1,
    stagnationLimit: 4,
    dropoutP: 0,
  });
  assert.equal(tr.stopped, 'stagnation');
  assert.equal(tr.generation, 5);
});

test('a run resumed past the mean-fitness target does not stop at the next generation again', () => {
  const options = { seed: 3, populationSize: 10, targetMeanFitness: -1e9 };
  const tr = trainer.createTrainer([nodeio.loadTrack('oval')], options);
  trainer.step(tr);
  assert.equal(tr.stopped, 'target');
  trainer.evolvePastStop(tr); // the page's Resume
  for (let k = 0; k < 3; k++) trainer.step(tr);
  assert.equal(tr.stopped, '', 'resumed runs go on until Pause, not one generation at a time');
  assert.equal(tr.generation, 4);
});
