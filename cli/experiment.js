/* cli/experiment.js — one budgeted training run, for compare.js and ablate.js: any optimizer, on a
 * curriculum, until a budget of environment steps (car-steps) or of wall-clock seconds is spent;
 * records the convergence curve and returns the final brain's metrics on held-out circuits.
 * Node-only.
 */
'use strict';
const network = require('../network.js');
const sensor = require('../sensor.js');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const parallel = require('./parallel.js');
const bc = require('../optimizers/bc.js');
const ppo = require('../optimizers/ppo.js');
const ppoRollout = require('../optimizers/ppo-rollout.js');
const measure = require('../eval/measure.js');
const curriculum = require('../eval/curriculum.js');

const HELD_OUT_POINTS = 10; // a steps budget: held-out success measured at every tenth of it
const PPO_EVALUATIONS = 40; // PPO: the mean policy scored on the training tracks 40 times a budget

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

/** A clock that can be paused: the held-out measurements along a run are not its training time. */
function createClock() {
  let paused = 0;
  const t0 = process.hrtime.bigint();
  const now = () => Number(process.hrtime.bigint() - t0) / 1e9;
  return {
    elapsed: () => now() - paused,
    excluding(fn) {
      const a = now();
      const r = fn();
      paused += now() - a;
      return r;
    },
  };
}

/** Held-out success along a steps budget: heldOutCurve gets { steps, success } each time the run
 * passes another tenth of o.budgetSteps; genome() is the run's answer at that point. */
function heldOutTracker(o, net, sens, testRoads, clock) {
  const curve = [];
  let next = 1;
  return {
    curve,
    passed(steps, genome) {
      if (!o.budgetSteps || !o.heldOutCurve) return;
      while (next <= HELD_OUT_POINTS && steps >= (o.budgetSteps * next) / HELD_OUT_POINTS) {
        const g = genome();
        const measured = () => measure.measureBrain(asBrain(net, sens, g), testRoads).summary.successRate;
        const success = clock.excluding(measured);
        curve.push({ steps, success });
        next++;
      }
    },
  };
}

/** The trainer options of a reward: 'dense' (the paper's Eq. 7, as trainer options say) or 'sparse'. */
function withReward(trainerOptions, reward) {
  const t = Object.assign({}, trainerOptions);
  if (reward === 'sparse') {
    t.fitnessForm = 'sparse';
    t.ppo = Object.assign({}, t.ppo, { reward: 'sparse' });
  }
  return t;
}

/** options: { optimizer, seed, budgetSteps, budgetSeconds, workers, reward ('dense' | 'sparse'),
 * heldOutCurve (measure held-out success along a steps budget), fresh (circuits drawn afresh beside
 * the roads, eval/curriculum.js: each generation's, or each PPO episode's; behaviour cloning records
 * the expert on the roads alone), trainer: {…} }.
 * Returns { curve: [{ steps, seconds, generation, best, success }], heldOutCurve: [{ steps, success }],
 * genome, envSteps, seconds, heldOut }. */
async function run(roads, testRoads, options) {
  const o = Object.assign({}, options, { trainer: withReward(options.trainer, options.reward) });
  const clock = createClock();
  const elapsed = clock.elapsed;
  const schedule = curriculum.createSchedule(roads, { fresh: o.fresh || 0, seed: o.seed });
  if (o.optimizer === 'ppo') return runPpo(schedule, testRoads, o, clock);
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
      heldOutCurve: [],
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
    curriculum.trainerOptions(schedule.fresh),
    o.trainer,
  );
  const tr = trainer.createTrainer(roads, cfg);
  const pool = o.workers > 1 ? parallel.createPool(roads, cfg, o.workers) : null;
  const held = heldOutTracker(o, tr.net, tr.sensor, testRoads, clock);
  const curve = [];
  let steps = 0;
  let bestSuccess = 0;
  let bestFitness = -Infinity;
  try {
    while (steps < (o.budgetSteps || Infinity) && elapsed() < (o.budgetSeconds || Infinity)) {
      await parallel.useDraws(tr, pool, schedule); // fresh draws (else the same roads)
      const rec = pool ? await pool.step(tr) : trainer.step(tr);
      steps += rec.carSteps;
      let b = 0;
      for (let i = 1; i < tr.fitness.length; i++) if (tr.fitness[i] > tr.fitness[b]) b = i;
      bestSuccess = Math.max(bestSuccess, carSuccess(tr, b));
      bestFitness = Math.max(bestFitness, rec.best);
      curve.push({ steps, seconds: elapsed(), generation: tr.generation, best: bestFitness, success: bestSuccess });
      held.passed(steps, () => tr.best.genome);
      if (tr.stopped) break;
    }
    await parallel.useRoads(tr, pool, schedule.selectionRoads());
    const final = pool ? await pool.finalBest(tr) : finalchoice.finalBest(tr);
    const seconds = elapsed();
    return {
      curve,
      heldOutCurve: held.curve,
      genome: final.genome,
      envSteps: steps,
      seconds,
      heldOut: measure.measureBrain(asBrain(tr.net, tr.sensor, final.genome), testRoads).summary,
    };
  } finally {
    if (pool) await pool.close();
  }
}

/** PPO (optimizers/ppo-rollout.js) to a budget (o.budgetSteps, o.budgetSeconds). Its mean policy
 * is scored on `selection` PPO_EVALUATIONS times a budget (those steps are counted), and the best
 * scored is the run's answer, as the GA's is the best it has seen. o.roadsFor: fresh draws
 * (eval/curriculum.js schedule.roadsFor). hooks: { clock, onIteration(R), onEvaluation(ev, best),
 * stop() }. Returns { R, best, curve }; the curve's success is that of the mean policies scored. */
async function trainPpo(roads, selection, o, hooks) {
  const h = hooks || {};
  const clock = h.clock || createClock();
  const R = ppoRollout.createRunner(roads, Object.assign({ seed: o.seed, roadsFor: o.roadsFor }, o.trainer));
  const curve = [];
  const best = { fitness: -Infinity, success: 0, genome: ppo.policyGenome(R.learner), iteration: 0 };
  const over = () => R.envSteps >= (o.budgetSteps || Infinity) || clock.elapsed() >= (o.budgetSeconds || Infinity);
  const share = () => (o.budgetSteps ? R.envSteps / o.budgetSteps : clock.elapsed() / o.budgetSeconds);
  let evaluations = 0;
  while (!over() && !(h.stop && h.stop())) {
    ppoRollout.iterate(R);
    if (share() * PPO_EVALUATIONS >= evaluations + 1 || over()) {
      evaluations = Math.floor(share() * PPO_EVALUATIONS);
      const ev = ppoRollout.evaluateMean(R, selection);
      R.envSteps += ev.steps;
      if (ev.meanFitness > best.fitness)
        Object.assign(best, { fitness: ev.meanFitness, genome: ev.genome, iteration: R.iterations });
      best.success = Math.max(best.success, ev.success);
      if (h.onEvaluation) h.onEvaluation(ev, best, R);
    }
    const point = { steps: R.envSteps, seconds: clock.elapsed(), generation: R.iterations };
    curve.push(Object.assign(point, { best: best.fitness, success: best.success }));
    if (h.onIteration) h.onIteration(R, best);
    if (h.stop) await new Promise(setImmediate); // let a signal in
  }
  return { R, best, curve };
}

async function runPpo(schedule, testRoads, o, clock) {
  let held = null;
  const onIteration = (R, best) => {
    if (!held) held = heldOutTracker(o, R.net, R.sensor, testRoads, clock);
    held.passed(R.envSteps, () => best.genome);
  };
  const roadAt = schedule.fresh ? (round, k) => schedule.roadAt(round, k) : undefined;
  const po = Object.assign({}, o, { roadAt });
  const hooks = { clock, onIteration };
  const { R, best, curve } = await trainPpo(schedule.roadsFor(0), schedule.selectionRoads(), po, hooks);
  return {
    curve,
    heldOutCurve: held ? held.curve : [],
    genome: best.genome,
    envSteps: R.envSteps,
    seconds: clock.elapsed(),
    heldOut: measure.measureBrain(asBrain(R.net, R.sensor, best.genome), testRoads).summary,
  };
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

module.exports = { run, trainPpo, withReward, toReach, probabilityBeats, valueAt, carSuccess };
