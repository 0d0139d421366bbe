/* optimizers.js — one ask/tell interface over flat genomes for every optimizer the project
 * compares: the paper's GA and the baselines (issue: "is the GA really faster?").
 *   opt = optimizers.create(name, { dim, popSize, seed, init, options })
 *   opt.ask() → Float64Array (opt.popSize × dim) to evaluate;  opt.tell(fitness) → next ask
 * Every random draw comes from deriveSeed(seed, …). DOM-free. Behaviour cloning is not a
 * population method; it lives in bc.js.
 */
(function (root, factory) {
  if (typeof module === 'object' && module.exports) {
    module.exports = factory(require('./optimizers/ga.js'), require('./optimizers/simple-ga.js'), require('./optimizers/openai-es.js'), require('./optimizers/cma-es.js'), require('./optimizers/random.js'));
  } else {
    root.optimizers = factory(root.optGa, root.optSimpleGa, root.optOpenaiEs, root.optCmaEs, root.optRandom);
    (root.moduleFactories = root.moduleFactories || []).push({ name: 'optimizers', deps: ['optGa', 'optSimpleGa', 'optOpenaiEs', 'optCmaEs', 'optRandom'], factory }); // lets the page rebuild it in a Web Worker
  }
})(typeof self !== 'undefined' ? self : this, function (ga, simpleGa, openaiEs, cmaEs, random) {
  'use strict';

  const REGISTRY = Object.freeze({ ga, 'simple-ga': simpleGa, 'openai-es': openaiEs, 'cma-es': cmaEs, random });
  const NAMES = Object.freeze([...Object.keys(REGISTRY), 'bc']);

  /** The population size an optimizer uses by default for a genome of dim numbers. */
  function defaultPopSize(name, dim, requested) {
    if (name === 'cma-es') return cmaEs.standardLambda(dim);
    return requested;
  }

  function create(name, spec) {
    const m = REGISTRY[name];
    if (!m) throw new Error(`optimizer must be one of ${NAMES.join(', ')}, got ${JSON.stringify(name)}`);
    return m.create(spec.dim, spec.popSize, spec.seed, spec.init, spec.options);
  }

  return { NAMES, REGISTRY, defaultPopSize, create };
});
