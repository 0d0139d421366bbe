/* optimizers/index.js — one ask/tell interface over flat genomes for every optimizer the project
 * compares: the paper's GA and the baselines (issue: "is the GA really faster?").
 *   opt = optimizers.create(name, { dim, popSize, seed, init, options })
 *   opt.ask() → Float64Array (opt.popSize × dim) to evaluate;  opt.tell(fitness) → next ask
 * Every random draw comes from deriveSeed(seed, …). DOM-free. Behaviour cloning and PPO are not
 * population methods; they live in bc.js and ppo.js / ppo-rollout.js.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('optimizers/index', [
  'optimizers/ga',
  'optimizers/simple-ga',
  'optimizers/openai-es',
  'optimizers/cma-es',
  'optimizers/random',
], function (ga, simpleGa, openaiEs, cmaEs, random) {
  'use strict';

  const REGISTRY = Object.freeze({ ga, 'simple-ga': simpleGa, 'openai-es': openaiEs, 'cma-es': cmaEs, random });
  const NAMES = Object.freeze([...Object.keys(REGISTRY), 'bc', 'ppo']);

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
