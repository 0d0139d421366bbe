/* optimizers/random.js — random search: every generation is a fresh sample of genomes drawn
 * uniformly from [−1, 1]^n; the run keeps the best it has seen (the trainer does). DOM-free.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('optimizers/random', [
  'utils',
], function (utils) {
  'use strict';

  function create(dim, popSize, seed, init) {
    let population = init;
    let generation = 0;
    return {
      name: 'random',
      popSize,
      dim,
      ask: () => population,
      tell() {
        generation++;
        const rng = utils.createRng(utils.deriveSeed(seed, 13, generation));
        population = new Float64Array(popSize * dim);
        for (let k = 0; k < population.length; k++) population[k] = rng() * 2 - 1;
      },
    };
  }

  return { create };
});
