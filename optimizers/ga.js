/* optimizers/ga.js — the paper's GA (genetic.js) behind the ask/tell interface. DOM-free.
 * Streams as trainer.js: breeding after generation g draws from deriveSeed(seed, 2, g).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('optimizers/ga', [
  'utils',
  'genetic',
], function (utils, genetic) {
  'use strict';

  /** init: the first population (popSize × dim). options: genetic.DEFAULTS and `boundaries`. */
  function create(dim, popSize, seed, init, options) {
    const opts = genetic.options(Object.assign({}, options, { populationSize: popSize }));
    let population = init;
    let generation = 0;
    return {
      name: 'ga',
      popSize,
      dim,
      ask: () => population,
      tell(fitness) {
        generation++;
        const rng = utils.createRng(utils.deriveSeed(seed, 2, generation));
        population = genetic.nextGeneration(population, fitness, dim, opts, rng).population;
      },
    };
  }

  return { create };
});
