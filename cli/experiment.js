/* cli/experiment.js — one budgeted training run, for compare.js and ablate.js: any optimizer, on a
 * curriculum, until a budget of environment steps (car-steps) or of wall-clock seconds is spent;
 * records the convergence curve and returns the final brain's metrics on held-out circuits.
 * Node-only.
 */
'use strict';
const network = require('../network.js');
const sensor = require('../sensor.js');
const trainer = require('../trainer.js');
const parallel = require('./parallel.js');
const bc = require('../optimizers/bc.js');
const measure = require('../eval/measure.js');

/** Training success of car i: the mean over tracks of its completed checkpoint share, × 100. */
function carSuccess(tr, i) {
  let s = 0;
  tr.results.forEach((r, t) => {
    s += r.checkpoints[i] / tr.roads[t].totalCheckpoints;
  });
  return (100 * s) / tr.results.length;
}

function asBrain(net, sens, genome) {
  return network.fromJSON(network.toJSON(net, genome, { sensor: sensor.sensorSettings(sens) }), 'run');
}

/** options: { optimizer, seed, budgetSteps, budgetSeconds, workers, trainer: {…} }.
 * Returns { curve: [{ steps, seconds, generation, best, success }], genome, envSteps, seconds, heldOut }. */
async function run(roads, testRoads, options) {
  const o = options;
  const t0 = process.hrtime.bigint();
  const elapsed = () => Number(process.hrtime.bigint() - t0) / 1e9;
  if (o.optimizer === 'bc') {
    const cfg = Object.assign({ shape: '8-10-2' }, o.trainer);
    const net = network.createNetwork(cfg.shape);
    const sens = sensor.createSensor(Object.assign({ rayCount: net.nIn }, cfg.sensor));
    const { genome, data } = bc.cloneExpert(roads, net, sens, o.seed, { epochs: o.bcEpochs || bc.DEFAULTS.epochs });
    const ev = measure.scoreBrain(net, genome, roads);
    const success =
      (100 * ev.perTrack.reduce((s, p) => s + p.checkpoints / p.totalCheckpoints, 0)) / ev.perTrack.length;
    const seconds = elapsed();
    return {
      curve: [{ steps: data.envSteps, seconds, generation: 0, best: ev.meanFitness, success }],
      genome,
      envSteps: data.envSteps,
      seconds,
      heldOut: measure.measureBrain(asBrain(net, sens, genome), testRoads).summary,
    };
  }
  const cfg = Object.assign(
    {
      seed: o.seed,
      optimizer: o.optimizer,
      maxGenerations: Infinity,
      targetMeanFitness: Infinity,
      stagnationLimit: Infinity,
    },
    o.trainer,
  );
  const tr = trainer.createTrainer(roads, cfg);
  const pool = o.workers > 1 ? parallel.createPool(roads, cfg, o.workers) : null;
  const curve = [];
  let steps = 0;
  let bestSuccess = 0;
  let bestFitness = -Infinity;
  try {
    while (steps < (o.budgetSteps || Infinity) && elapsed() < (o.budgetSeconds || Infinity)) {
      const rec = pool ? await pool.step(tr) : trainer.step(tr);
      steps += rec.carSteps;
      let b = 0;
      for (let i = 1; i < tr.fitness.length; i++) if (tr.fitness[i] > tr.fitness[b]) b = i;
      bestSuccess = Math.max(bestSuccess, carSuccess(tr, b));
      bestFitness = Math.max(bestFitness, rec.best);
      curve.push({ steps, seconds: elapsed(), generation: tr.generation, best: bestFitness, success: bestSuccess });
      if (tr.stopped) break;
    }
    const final = pool ? await pool.finalBest(tr) : trainer.finalBest(tr);
    const seconds = elapsed();
    return {
      curve,
      genome: final.genome,
      envSteps: steps,
      seconds,
      heldOut: measure.measureBrain(asBrain(tr.net, tr.sensor, final.genome), testRoads).summary,
    };
  } finally {
    if (pool) await pool.close();
  }
}

/** The first curve point reaching `success` %: { steps, seconds } or null. */
function toReach(curve, success) {
  const p = curve.find((c) => c.success >= success);
  return p ? { steps: p.steps, seconds: p.seconds } : null;
}

/** P(a value of xs beats one of ys), ties counting half: the probability of superiority. */
function probabilityBeats(xs, ys) {
  let s = 0;
  for (const x of xs) for (const y of ys) s += x > y ? 1 : x === y ? 0.5 : 0;
  return s / (xs.length * ys.length);
}

/** A curve's value at budget point b (the last point at or before it; null before the first). */
function valueAt(curve, key, axis, b) {
  let v = null;
  for (const c of curve) {
    if (c[axis] <= b) v = c[key];
    else break;
  }
  return v;
}

module.exports = { run, toReach, probabilityBeats, valueAt, carSuccess };
