/* cli/trainppo.js — `train.js --optimizer ppo`: PPO (optimizers/ppo.js, ppo-rollout.js) on the
 * curriculum, fresh draws included, to a budget of environment steps (--ppo-steps); the mean policy
 * scored on the selection roads 40 times a run, the best of them saved as an ordinary brain file,
 * which evaluate.js, the page and race mode drive like any other. Rewards follow --fitness: weighted
 * (Eq. 7: dense rewards) or sparse. One thread: PPO's update is serial. Node-only.
 */
'use strict';
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const network = require('../network.js');
const sensor = require('../sensor.js');
const measure = require('../eval/measure.js');
const experiment = require('./experiment.js');

/** The PPO run of train.js main: a, the parsed flags; config, configFrom(a); schedule, the curriculum's. */
async function trainPpo(a, config, trackNames, schedule) {
  if (config.fitnessForm === 'points')
    throw new cli.UsageError('--optimizer ppo: rewards follow --fitness weighted (dense) or sparse, not points');
  const reward = config.fitnessForm === 'sparse' ? 'sparse' : 'dense';
  const t0 = Date.now();
  const roadAt = schedule.fresh ? (round, k) => schedule.roadAt(round, k) : undefined;
  const trainer = experiment.withReward(trainerOptions(config), reward);
  const o = { seed: config.seed, budgetSteps: config.ppoSteps, reward, roadAt, trainer };
  const roads = schedule.roadsFor(0);
  if (!a.json) {
    const drawn = schedule.fresh ? ` + ${schedule.fresh} drawn afresh as their cars start over` : '';
    const what = `[${config.shape.join('-')}] × ${config.populationSize} cars with PPO (${reward} rewards)`;
    const budget = `${config.ppoSteps.toLocaleString('en-US')} environment steps, one thread`;
    process.stdout.write(`training ${what} on ${trackNames.join(', ')}${drawn} (seed ${config.seed}, ${budget}); ` +
      `writing ${a.out}\n`);
  }
  let interrupted = false;
  const onSigint = () => {
    interrupted = true;
  };
  process.on('SIGINT', onSigint);
  const onEvaluation = progress(a, config, t0);
  const selection = schedule.selectionRoads();
  let run;
  try {
    run = await experiment.trainPpo(roads, selection, o, { onEvaluation, stop: () => interrupted });
  } finally {
    process.removeListener('SIGINT', onSigint);
  }
  const { R, best } = run;
  const metrics = measure.scoreBrain(R.net, best.genome, selection, trainerOptions(config)); // as train.js scores
  const brain = network.toJSON(R.net, best.genome, {
    sensor: sensor.sensorSettings(R.sensor),
    seed: config.seed,
    tracks: trackNames,
    optimizer: 'ppo',
    reward,
    envSteps: R.envSteps,
    iterations: R.iterations,
    bestIteration: best.iteration,
    evaluationFitness: best.fitness,
    stopReason: interrupted ? 'interrupted' : 'budget',
    ppo: R.ppoOptions,
    metrics,
    options: Object.assign({}, config, { initGenome: undefined }),
    createdBy: 'train.js',
    createdAt: new Date().toISOString(),
  });
  nodeio.writeFileAtomic(a.out, JSON.stringify(brain, null, 1) + '\n');
  summary(a, R, best, metrics, interrupted, (Date.now() - t0) / 1000);
  return interrupted ? 130 : 0;
}

// What PPO reads of train.js's config: the network, the sensor, the population and the scoring.
const TRAINER_KEYS = ['shape', 'sensor', 'populationSize', 'fitnessForm'].concat(
  ['collisionFeedback', 'crashPenalty', 'nearMissWeight', 'stallIsCrash'],
);

function trainerOptions(config) {
  return Object.fromEntries(TRAINER_KEYS.map((k) => [k, config[k]]));
}

/** Prints one evaluation of the mean policy: a line of text, or a JSON object with --json. */
function progress(a, config, t0) {
  return (ev, best, R) => {
    const el = (Date.now() - t0) / 1000;
    const line = {
      type: 'evaluation',
      iteration: R.iterations,
      envSteps: R.envSteps,
      meanPolicyFitness: ev.meanFitness,
      meanPolicySuccess: ev.success,
      bestFitness: best.fitness,
      elapsedS: +el.toFixed(3),
    };
    if (a.json) process.stdout.write(JSON.stringify(line) + '\n');
    else {
      const pct = ((100 * R.envSteps) / config.ppoSteps).toFixed(0).padStart(3);
      const fit = `mean policy fitness ${ev.meanFitness.toFixed(1).padStart(6)}`;
      const cps = `checkpoints ${ev.success.toFixed(1)} %`;
      const sofar = `best ${best.fitness.toFixed(1)}  ${cli.duration(el)}`;
      process.stdout.write(`${pct} % of the budget  ${fit}, ${cps}  ${sofar}\n`);
    }
  };
}

/** The last lines: a JSON summary with --json, else the saved brain's tracks. */
function summary(a, R, best, metrics, interrupted, elapsedS) {
  if (a.json) {
    const sum = { type: 'summary', optimizer: 'ppo', evaluation: metrics, out: a.out, elapsedS };
    process.stdout.write(JSON.stringify(sum) + '\n');
    return;
  }
  const why = interrupted ? 'interrupted' : 'budget spent';
  process.stdout.write(`${why} after ${R.iterations} updates (${cli.duration(elapsedS)}); saved the mean policy ` +
    `of update ${best.iteration}, the best scored:\n`);
  for (const t of metrics.perTrack) {
    const cps = `checkpoints ${t.checkpoints}/${t.totalCheckpoints}`;
    process.stdout.write(`  ${t.track.padEnd(10)} ${t.status.padEnd(9)} ${cps}  fitness ${t.fitness.toFixed(1)}\n`);
  }
  process.stdout.write(`best brain written to ${a.out}\n`);
}

module.exports = { trainPpo };
