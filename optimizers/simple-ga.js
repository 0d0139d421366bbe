/* optimizers/simple-ga.js — the mutation-only GA common in deep neuro-evolution (Such et al.
 * 2017): truncation selection of the top fraction, elites copied unchanged, every other child a
 * uniformly chosen parent plus Gaussian noise. No crossover. DOM-free.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('optimizers/simple-ga', [
  'utils',
  'genetic',
], function (utils, genetic) {
  'use strict';

  const DEFAULTS = Object.freeze({
    truncation: 0.2, // the top 20 % may be parents
    elites: 1, // copied unchanged
    sigma: 0.1, // Gaussian noise on every gene
  });

  function create(dim, popSize, seed, init, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    let population = init;
    let generation = 0;
    return {
      name: 'simple-ga',
      popSize,
      dim,
      ask: () => population,
      tell(fitness) {
        generation++;
        const rng = utils.createRng(utils.deriveSeed(seed, 12, generation));
        const order = genetic.rank(fitness);
        const T = Math.max(1, Math.round(popSize * o.truncation));
        const next = new Float64Array(popSize * dim);
        for (let c = 0; c < popSize; c++) {
          const p = c < o.elites ? order[c] : order[utils.randInt(rng, T)];
          for (let g = 0; g < dim; g++) {
            const v = population[p * dim + g] + (c < o.elites ? 0 : o.sigma * utils.gaussian(rng));
            next[c * dim + g] = utils.clamp(v, -1, 1);
          }
        }
        population = next;
      },
    };
  }

  return { DEFAULTS, create };
});
