'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const genetic = require('../genetic.js');
const utils = require('../utils.js');
const network = require('../network.js');

const net = network.createNetwork('8-10-2');
const L = net.size;

function population(n, rng) {
  const pop = new Float64Array(n * L);
  for (let i = 0; i < n; i++) network.initGenome(net, rng, pop, i * L);
  return pop;
}

test('Table 2 and Section 3.C are the defaults', () => {
  const d = genetic.DEFAULTS;
  assert.equal(d.populationSize, 150);
  assert.equal(d.maxGenerations, 75);
  assert.equal(d.tournamentSize, 5);
  assert.equal(d.crossoverProbability, 0.7);
  assert.equal(d.mutationRate, 0.04);
  assert.equal(genetic.eliteCount(150, d.eliteFraction), 3);
  assert.equal(d.targetMeanFitness, 850);
  assert.equal(d.stagnationLimit, 15);
});

test('two-point crossover cuts only on matrix boundaries and takes one block run from each parent', () => {
  const pop = new Float64Array(2 * L);
  pop.fill(1, 0, L);
  pop.fill(2, L, 2 * L); // parent a is all 1, parent b all 2
  const child = new Float64Array(L);
  const r = utils.createRng(3);
  const seen = new Set();
  for (let k = 0; k < 500; k++) {
    const packed = genetic.crossoverTwoPoint(pop, 0, L, child, 0, L, net.boundaries, r);
    const c1 = Math.floor(packed / 65536);
    const c2 = packed % 65536;
    seen.add(`${c1}-${c2}`);
    assert.ok(net.boundaries.includes(c1) && net.boundaries.includes(c2) && c1 < c2);
    for (let g = 0; g < L; g++) assert.equal(child[g], g >= c1 && g < c2 ? 2 : 1);
    // every change of parent along the genome happens on a block boundary
    for (let g = 1; g < L; g++) if (child[g] !== child[g - 1]) assert.ok(net.boundaries.includes(g), `switch at ${g}`);
  }
  assert.equal(seen.size, 9); // C(5, 2) = 10 pairs, less (0, 112), the plain copy
});

test('uniform crossover mixes genes about half and half', () => {
  const pop = new Float64Array(2 * L);
  pop.fill(1, 0, L);
  pop.fill(2, L, 2 * L);
  const child = new Float64Array(L);
  const r = utils.createRng(4);
  let fromB = 0;
  for (let k = 0; k < 200; k++) {
    genetic.crossoverUniform(pop, 0, L, child, 0, L, r);
    for (const v of child) if (v === 2) fromB++;
  }
  assert.ok(Math.abs(fromB / (200 * L) - 0.5) < 0.02);
});

test('tournament selection of size 5 picks the top individuals with the expected pressure', () => {
  const n = 150;
  const fitness = Float64Array.from({ length: n }, (_, i) => i); // rank = fitness
  const r = utils.createRng(6);
  const draws = 30000;
  let top10 = 0;
  let sumRank = 0;
  for (let k = 0; k < draws; k++) {
    const w = genetic.tournamentSelect(fitness, 5, r);
    sumRank += w;
    if (w >= 135) top10++;
  }
  // P(the winner is in the top 10 %) = 1 − 0.9^5 ≈ 0.41; E[winner's quantile] = 5/6
  assert.ok(Math.abs(top10 / draws - (1 - 0.9 ** 5)) < 0.015, `top 10 %: ${top10 / draws}`);
  assert.ok(Math.abs(sumRank / draws / n - 5 / 6) < 0.01);
  let top10k1 = 0;
  for (let k = 0; k < draws; k++) if (genetic.tournamentSelect(fitness, 1, r) >= 135) top10k1++;
  assert.ok(Math.abs(top10k1 / draws - 0.1) < 0.01); // k = 1 is no pressure at all
});

test('roulette selection is proportional to fitness above the worst', () => {
  const fitness = Float64Array.from([-10, -10, 10, 30]); // shifted: 0, 0, 20, 40
  const r = utils.createRng(7);
  const counts = [0, 0, 0, 0];
  const draws = 20000;
  for (let k = 0; k < draws; k++) counts[genetic.rouletteSelect(fitness, r, -10, 60 + 4e-5)]++;
  assert.ok(counts[0] + counts[1] < draws * 0.001);
  assert.ok(Math.abs(counts[3] / counts[2] - 2) < 0.1);
});

test('adaptive mutation (Eq. 11) falls to zero as fitness nears the best', () => {
  assert.equal(genetic.adaptiveRate(0.04, 0, 0, 100), 0.04);
  assert.equal(genetic.adaptiveRate(0.04, 50, 0, 100), 0.02);
  assert.equal(genetic.adaptiveRate(0.04, 100, 0, 100), 0);
  assert.equal(genetic.adaptiveRate(0.04, -50, -100, 100), 0.03); // negative fitness, shifted by the worst
  // and in effect: mutating a genome with the rates of weaker and stronger parents
  const r = utils.createRng(8);
  const opts = genetic.options();
  const changed = (f) => {
    let c = 0;
    for (let k = 0; k < 300; k++)
      c += genetic.mutate(new Float64Array(L), 0, L, genetic.adaptiveRate(0.04, f, 0, 100), opts, r);
    return c;
  };
  const weak = changed(10);
  const strong = changed(90);
  const best = changed(100);
  assert.ok(weak > 4 * strong && strong > 0 && best === 0, `${weak} ${strong} ${best}`);
});

test('mutation keeps genes within [−1, 1] (Eq. 6), even with heavy-tailed jumps', () => {
  const r = utils.createRng(9);
  const opts = genetic.options({ heavyTailProbability: 1, heavyTailScale: 5 });
  const g = Float64Array.from({ length: L }, () => 0.99);
  for (let k = 0; k < 50; k++) genetic.mutate(g, 0, L, 1, opts, r);
  assert.ok(g.every((v) => v >= -1 && v <= 1));
  assert.ok(g.some((v) => v === 1) && g.some((v) => v === -1));
});

test('heavy-tailed jumps are larger than Gaussian steps', () => {
  const r = utils.createRng(10);
  const big = (p) => {
    let n = 0;
    for (let k = 0; k < 200; k++) {
      const g = new Float64Array(L);
      genetic.mutate(g, 0, L, 1, genetic.options({ heavyTailProbability: p, geneMin: -1e9, geneMax: 1e9 }), r);
      for (const v of g) if (Math.abs(v) > 1) n++;
    }
    return n;
  };
  assert.ok(big(1) > 50 * Math.max(1, big(0)));
});

test('the elites survive unchanged and the next population has the same size', () => {
  const r = utils.createRng(11);
  const n = 150;
  const pop = population(n, r);
  const fitness = Float64Array.from({ length: n }, () => r() * 1000);
  const next = genetic.nextGeneration(pop, fitness, L, { boundaries: net.boundaries }, utils.createRng(12));
  assert.equal(next.population.length, n * L);
  const order = Array.from(fitness, (f, i) => i).sort((a, b) => fitness[b] - fitness[a]);
  assert.deepEqual(next.elites, order.slice(0, 3));
  for (let k = 0; k < 3; k++)
    assert.deepEqual(
      Array.from(next.population.subarray(k * L, (k + 1) * L)),
      Array.from(pop.subarray(order[k] * L, (order[k] + 1) * L)),
    );
  assert.ok(next.population.every((v) => v >= -1 && v <= 1));
  // about 70 % of the offspring came from crossover
  assert.ok(Math.abs(next.stats.crossovers / (n - 3) - 0.7) < 0.12, `${next.stats.crossovers}`);
});

test('the fitness-scaled update (Eq. 14–15) moves weak controllers to the mean and leaves the best still', () => {
  const opts = genetic.options();
  const g = new Float64Array(L).fill(0.5);
  const r = utils.createRng(13);
  genetic.fitnessScaledUpdate(g, 0, L, 100, 40, 0, 100, 0.02, opts, r); // the best: f(x) = 1 > p = 0.4
  assert.ok(g.every((v) => v <= 0.5) && g.some((v) => v < 0.5)); // Δw = α·1·r·(0.4 − 1) ≤ 0
  assert.ok(g.every((v) => v >= 0.5 - 0.02 * 0.6)); // |Δw| ≤ α·f·(f − p)
  const h = new Float64Array(L).fill(0.5);
  genetic.fitnessScaledUpdate(h, 0, L, 0, 40, 0, 100, 0.02, opts, r); // f(x) = 0: no change
  assert.ok(h.every((v) => v === 0.5));
});

test('Algorithm 1 stops on the generation cap, the mean target or stagnation', () => {
  assert.equal(genetic.stopReason({ generation: 75, lastMean: 0, stagnant: 0 }), 'generations');
  assert.equal(genetic.stopReason({ generation: 10, lastMean: 851, stagnant: 0 }), 'target');
  assert.equal(genetic.stopReason({ generation: 10, lastMean: 849, stagnant: 15 }), 'stagnation');
  assert.equal(genetic.stopReason({ generation: 10, lastMean: 849, stagnant: 14 }), '');
});

test('bad GA options are refused by name', () => {
  assert.throws(() => genetic.options({ selection: 'rank' }), /selection/);
  assert.throws(() => genetic.options({ crossover: 'one-point' }), /crossover/);
  assert.throws(() => genetic.options({ mutationRate: 2 }), /mutationRate/);
});
