/* optimizers/random.js — random search: every generation is a fresh sample of genomes drawn
 * uniformly from [−1, 1]^n; the run keeps the best it has seen (the trainer does). DOM-free.
 */
(function (root, factory) {
  if (typeof module === 'object' && module.exports) module.exports = factory(require('../utils.js'));
  else {
    root.optRandom = factory(root.utils);
    (root.moduleFactories = root.moduleFactories || []).push({ name: 'optRandom', deps: ['utils'], factory }); // lets the page rebuild it in a Web Worker
  }
})(typeof self !== 'undefined' ? self : this, function (utils) {
  'use strict';

  function create(dim, popSize, seed, init) {
    let population = init, generation = 0;
    return {
      name: 'random', popSize, dim,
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
