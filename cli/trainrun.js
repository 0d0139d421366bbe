/* cli/trainrun.js — one training run to its stopping rule, for the report commands (reproduce.js,
 * generalise.js): the paper's GA on a curriculum, with fresh draws when asked (eval/curriculum.js),
 * on worker threads when asked, and the final choice of Algorithm 1 step xi. Node-only.
 */
'use strict';
const network = require('../network.js');
const sensor = require('../sensor.js');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const curriculum = require('../eval/curriculum.js');
const parallel = require('./parallel.js');

/** roads: the fixed curriculum (built); opts: trainer options (seed, fresh, select, …); workers;
 * onGeneration(tr) after each generation. Returns { tr, best, initial, brain(genome) }: the trainer
 * at its stop, the final choice (finalchoice.finalBest), the best genome of generation 1. */
async function trainToStop(roads, opts, workers, onGeneration) {
  opts = Object.assign(curriculum.trainerOptions(opts.fresh || 0), opts);
  const tr = trainer.createTrainer(roads, opts);
  const draws = { fresh: opts.fresh || 0, select: opts.select, seed: opts.seed, family: opts.family };
  Object.assign(draws, { families: opts.families, rise: opts.rise }); // unset: curriculum's defaults
  const schedule = curriculum.createSchedule(roads, draws);
  const pool = workers > 1 ? parallel.createPool(roads, opts, workers) : null;
  let initial = null;
  try {
    while (!tr.stopped) {
      curriculum.beforeGeneration(schedule, tr); // a competence curriculum (opts.families) moves up
      await parallel.useDraws(tr, pool, schedule);
      const before = tr.generation === 0 ? tr.population.slice() : null;
      if (pool) await pool.step(tr);
      else trainer.step(tr);
      if (before) initial = bestOf(before, tr.fitness, tr.net.size);
      if (onGeneration) onGeneration(tr);
    }
    await parallel.useRoads(tr, pool, schedule.selectionRoads());
    const best = pool ? await pool.finalBest(tr) : finalchoice.finalBest(tr);
    const meta = { sensor: sensor.sensorSettings(tr.sensor) };
    const brain = (g, extra) => network.fromJSON(network.toJSON(tr.net, g, Object.assign({}, meta, extra)), 'run');
    return { tr, best, initial, brain };
  } finally {
    if (pool) await pool.close();
  }
}

/** "initial": the best genome of generation 1, as the paper's Table 3 reports it. */
function bestOf(population, fitness, size) {
  let b = 0;
  for (let i = 1; i < fitness.length; i++) if (fitness[i] > fitness[b]) b = i;
  return population.slice(b * size, (b + 1) * size);
}

module.exports = { trainToStop };
