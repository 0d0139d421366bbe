/* optimizers/openai-es.js — OpenAI-ES (Salimans et al. 2017): a Gaussian search distribution
 * around θ, antithetic pairs θ ± σε, centred-rank fitness shaping, and Adam on the estimated
 * gradient. σ = 0.02, learning rate 0.01, as in the paper. DOM-free.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('optimizers/openai-es', [
  'utils',
], function (utils) {
  'use strict';

  const DEFAULTS = Object.freeze({
    sigma: 0.02, // noise standard deviation
    learningRate: 0.01, // Adam step size
    beta1: 0.9,
    beta2: 0.999,
    epsilon: 1e-8, // Adam
    weightDecay: 0.005, // L2 coefficient, as in the paper's experiments
  });

  /** Centred ranks in [−0.5, 0.5] (ties broken by index, so the result is deterministic). */
  function centredRanks(f) {
    const idx = Array.from(f, (_, i) => i).sort((a, b) => f[a] - f[b] || a - b);
    const r = new Float64Array(f.length);
    idx.forEach((i, k) => {
      r[i] = f.length > 1 ? k / (f.length - 1) - 0.5 : 0;
    });
    return r;
  }

  function create(dim, popSize, seed, init, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const pairs = Math.max(1, Math.floor(popSize / 2));
    const lambda = pairs * 2;
    const theta = init.slice(0, dim);
    const m = new Float64Array(dim);
    const v = new Float64Array(dim);
    const eps = new Float64Array(pairs * dim);
    let t = 0;
    let population = null;
    const sample = () => {
      const rng = utils.createRng(utils.deriveSeed(seed, 14, t));
      population = new Float64Array(lambda * dim);
      for (let p = 0; p < pairs; p++) {
        for (let g = 0; g < dim; g++) {
          const e = utils.gaussian(rng);
          eps[p * dim + g] = e;
          population[2 * p * dim + g] = theta[g] + o.sigma * e;
          population[(2 * p + 1) * dim + g] = theta[g] - o.sigma * e;
        }
      }
    };
    sample();
    return {
      name: 'openai-es',
      popSize: lambda,
      dim,
      theta,
      ask: () => population,
      tell(fitness) {
        const r = centredRanks(fitness);
        const grad = new Float64Array(dim);
        for (let p = 0; p < pairs; p++) {
          const w = r[2 * p] - r[2 * p + 1];
          for (let g = 0; g < dim; g++) grad[g] += w * eps[p * dim + g];
        }
        t++;
        for (let g = 0; g < dim; g++) {
          // ascent on fitness = descent on −fitness
          const gr = -grad[g] / (lambda * o.sigma) + o.weightDecay * theta[g];
          m[g] = o.beta1 * m[g] + (1 - o.beta1) * gr;
          v[g] = o.beta2 * v[g] + (1 - o.beta2) * gr * gr;
          const mh = m[g] / (1 - Math.pow(o.beta1, t));
          const vh = v[g] / (1 - Math.pow(o.beta2, t));
          theta[g] -= (o.learningRate * mh) / (Math.sqrt(vh) + o.epsilon);
        }
        sample();
      },
    };
  }

  return { DEFAULTS, centredRanks, create };
});
