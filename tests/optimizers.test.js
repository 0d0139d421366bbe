'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const optimizers = require('../optimizers/index.js');
const utils = require('../utils.js');
const network = require('../network.js');
const bc = require('../optimizers/bc.js');
const nodeio = require('../cli/nodeio.js');

/** Maximises −|g − target|² in dim dimensions for `gens` generations; returns [first, last] best. */
function run(name, dim, gens, seed) {
  const target = Float64Array.from({ length: dim }, (_, i) => 0.5 * Math.sin(i + 1));
  const popSize = optimizers.defaultPopSize(name, dim, 60);
  const rng = utils.createRng(seed);
  const init = Float64Array.from({ length: popSize * dim }, () => (rng() * 2 - 1) * 0.35);
  const opt = optimizers.create(name, { dim, popSize, seed, init, options: { boundaries: [0, dim] } });
  let first = null;
  let best = -Infinity;
  for (let g = 0; g < gens; g++) {
    const P = opt.ask();
    const f = new Float64Array(opt.popSize);
    for (let k = 0; k < opt.popSize; k++) {
      let s = 0;
      for (let i = 0; i < dim; i++) {
        const d = P[k * dim + i] - target[i];
        s -= d * d;
      }
      f[k] = s;
      best = Math.max(best, s);
    }
    if (first === null) first = best;
    opt.tell(f);
  }
  return [first, best];
}

for (const [name, factor] of [
  ['ga', 4],
  ['simple-ga', 1.5],
  ['openai-es', 50],
  ['cma-es', 50],
]) {
  test(`${name} improves a quadratic in 112 dimensions from a fixed seed`, () => {
    const [first, last] = run(name, 112, name === 'cma-es' ? 120 : 150, 1);
    assert.ok(last > first / factor, `${name}: best ${first.toFixed(3)} → ${last.toFixed(3)}`);
  });
}

test('random search improves a quadratic in 2 dimensions (in 112 it cannot, which is the point of the others)', () => {
  const [first, last] = run('random', 2, 100, 1);
  assert.ok(last > first / 5 && last > -0.01, `${first} → ${last}`);
});

test('CMA-ES uses the standard population λ = 4 + ⌊3 ln n⌋ = 18 for n = 112', () => {
  assert.equal(optimizers.defaultPopSize('cma-es', 112, 150), 18);
  assert.equal(optimizers.defaultPopSize('ga', 112, 150), 150);
});

test('the same seed gives the same search for every optimizer', () => {
  for (const name of ['ga', 'simple-ga', 'openai-es', 'cma-es', 'random'])
    assert.deepEqual(run(name, 20, 10, 5), run(name, 20, 10, 5), name);
});

test('the Jacobi eigen-decomposition reconstructs a symmetric matrix', () => {
  const cma = require('../optimizers/cma-es.js');
  const n = 6;
  const r = utils.createRng(2);
  const A = new Float64Array(n * n);
  for (let i = 0; i < n; i++)
    for (let j = 0; j <= i; j++) {
      const v = r() - 0.5;
      A[i * n + j] = v;
      A[j * n + i] = v;
    }
  const W = A.slice();
  const d = new Float64Array(n);
  const V = new Float64Array(n * n);
  cma.jacobiEigen(W, n, d, V);
  for (let i = 0; i < n; i++)
    for (let j = 0; j < n; j++) {
      let s = 0;
      for (let k = 0; k < n; k++) s += V[i * n + k] * d[k] * V[j * n + k];
      assert.ok(Math.abs(s - A[i * n + j]) < 1e-9);
    }
});

test('backpropagation matches a numeric gradient of Eq. 1 (with and without a dropout mask)', () => {
  const net = network.createNetwork('8-10-2');
  const g = network.initGenome(net, utils.createRng(3));
  const r = utils.createRng(4);
  const x = Float64Array.from({ length: 8 }, () => r() * 2 - 1);
  const y = Float64Array.of(0.3, -0.7);
  const w = [1, 0.5];
  for (const mask of [null, Float64Array.from({ length: 10 }, (_, j) => (j % 3 === 0 ? 0 : 1.25))]) {
    const analytic = new Float64Array(net.size);
    bc.accumulateGradient(net, g, x, 0, y, 0, analytic, mask, w);
    const lossAt = (genome) => {
      const h = new Float64Array(10);
      const out = new Float64Array(2);
      for (let j = 0; j < 10; j++) {
        let s = genome[80 + j];
        for (let i = 0; i < 8; i++) s += genome[j * 8 + i] * x[i];
        h[j] = (s > 0 ? s : 0) * (mask ? mask[j] : 1);
      }
      let e = 0;
      for (let m = 0; m < 2; m++) {
        let s = genome[110 + m];
        for (let j = 0; j < 10; j++) s += genome[90 + m * 10 + j] * h[j];
        const d = y[m] - Math.tanh(s);
        e += w[m] * d * d;
      }
      return e;
    };
    for (let k = 0; k < net.size; k++) {
      const gp = g.slice();
      const gm = g.slice();
      const eps = 1e-6;
      gp[k] += eps;
      gm[k] -= eps;
      const numeric = (lossAt(gp) - lossAt(gm)) / (2 * eps);
      assert.ok(
        Math.abs(numeric - analytic[k]) < 1e-6 * Math.max(1, Math.abs(numeric)),
        `gene ${k}: numeric ${numeric}, backprop ${analytic[k]}`,
      );
    }
  }
});

test("behaviour cloning lowers the loss of Eq. 1 on the expert's demonstrations", () => {
  const data = bc.recordExpert([nodeio.loadTrack('oval')]);
  assert.ok(data.count > 500);
  assert.equal(data.perTrack[0].status, 1); // the expert itself finishes the oval
  const net = network.createNetwork('8-10-2');
  const g = network.initGenome(net, utils.createRng(1));
  const before = bc.loss(net, g, data);
  const losses = bc.train(net, g, data, 1, { epochs: 5 });
  assert.ok(losses[4] < before * 0.8, `${before} → ${losses[4]}`);
});
