#!/usr/bin/env node
/* cli/train.js — the main job: evolve a brain with the paper's GA on a curriculum and save the best.
 * Owns: the run, progress output, Ctrl-C handling and the brain file it writes; its options are
 * cli/trainoptions.js.
 * Node-only; the simulation and GA live in the shared modules.
 */
'use strict';
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const network = require('../network.js');
const sensor = require('../sensor.js');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const measure = require('../eval/measure.js');
const parallel = require('./parallel.js');
const bc = require('../optimizers/bc.js');
const curriculum = require('../eval/curriculum.js');
const { SPEC, configFrom } = require('./trainoptions.js');
const { trainPpo } = require('./trainppo.js');

/** The brain file: genome + shape + sensor + seed + tracks + final metrics (network.fromJSON reads it). */
async function brainFile(tr, trackNames, config, reason, pool, schedule) {
  await parallel.useRoads(tr, pool, schedule.selectionRoads()); // fresh draws: chosen on a fixed set
  const best = pool ? await pool.finalBest(tr) : finalchoice.finalBest(tr);
  const final = measure.scoreBrain(tr.net, best.genome, tr.roads, {
    sensor: config.sensor,
    fitnessForm: config.fitnessForm,
    collisionFeedback: config.collisionFeedback,
    crashPenalty: config.crashPenalty,
    nearMissWeight: config.nearMissWeight,
    stallIsCrash: config.stallIsCrash,
  });
  return network.toJSON(tr.net, best.genome, {
    sensor: sensor.sensorSettings(tr.sensor),
    seed: config.seed,
    tracks: trackNames,
    generations: tr.generation,
    // the saved genome's generation: the last population (evaluated if the run stopped, just bred
    // if it was interrupted) or the one where the best training fitness was seen
    generation: best.fromPopulation ? (tr.stopped ? tr.generation - 1 : tr.generation) : best.bestOf,
    evaluationFitness: best.fitness,
    bestTrainingFitness: tr.best.fitness,
    bestTrainingGeneration: tr.best.generation,
    stopReason: reason,
    metrics: final,
    options: Object.assign({}, config, { initGenome: undefined }),
    createdBy: 'train.js',
    createdAt: new Date().toISOString(),
  });
}

const NO_INIT_HINT = ' (npm run train makes brains/best-brain.json, the circuit brain npm run train:city starts from)';

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    const title = "train.js — evolve a driving brain with the paper's genetic algorithm";
    process.stdout.write(cli.help(title, 'node cli/train.js [options]', SPEC));
    return 0;
  }
  const config = configFrom(a);
  if (a.init) startFrom(config, a.init, a.given);
  const trackNames = nodeio.expandTracks(a.tracks);
  const roads = trackNames.map((t) => nodeio.loadTrack(t));
  nodeio.checkWritable(a.out); // before the run, not after it
  const draws = Object.assign(
    { fresh: config.fresh, select: config.select, seed: config.seed },
    drawsFrom(a['fresh-from']),
  );
  const schedule = curriculum.createSchedule(roads, draws);
  if (config.optimizer === 'bc') return trainBc(a, config, trackNames, roads);
  if (config.optimizer === 'ppo') return trainPpo(a, config, trackNames, schedule);
  const tr = trainer.createTrainer(roads, config);
  const t0 = Date.now();
  const pool = a.workers > 1 ? parallel.createPool(roads, config, a.workers) : null;
  if (!a.json) {
    const workers = `${a.workers} worker${a.workers > 1 ? 's' : ''}`;
    const net = `[${config.shape.join('-')}] × ${tr.fitness.length}`;
    const kind = a['fresh-from'] === 'circuits' ? 'circuits' : `${a['fresh-from']} draws`;
    const drawn = config.fresh ? ` + ${config.fresh} ${kind} drawn afresh each generation` : '';
    const what = `${net} with ${config.optimizer} on ${trackNames.join(', ')}${drawn}`;
    process.stdout.write(`training ${what} (seed ${config.seed}, ${workers}); writing ${a.out}\n`);
  }
  const run = await evolve(tr, pool, a, config, t0, schedule);
  const reason = run.failure ? 'failed' : run.interrupted ? 'interrupted' : tr.stopped;
  if (!tr.best.genome) {
    if (pool) await pool.close();
    const why = `${run.failure ? run.failure.message + '\n' : ''}${reason}`;
    process.stderr.write(`train.js: ${why} before the first generation was scored; no brain written\n`);
    return run.failure ? 1 : 130;
  }
  const late = lateInterrupt(run.interrupted);
  let brain;
  try {
    const job = brainFile(tr, trackNames, config, reason, run.failure ? null : pool, schedule);
    job.catch(() => {}); // abandoned by a second Ctrl-C: its workers are closed under it
    brain = await Promise.race([job, late.signalled]);
  } finally {
    if (pool) await pool.close();
  }
  if (brain === LATE) {
    brain = bestSeenBrain(tr, trackNames, config);
    nodeio.writeFileAtomic(a.out, JSON.stringify(brain, null, 1) + '\n');
    late.dispose();
    const which = `generation ${brain.generation + 1}, training fitness ${tr.best.fitness.toFixed(1)}`;
    const what = `the best genome seen in training (${which}), not re-evaluated,`;
    process.stderr.write(`train.js: interrupted again: ${what} was written to ${a.out}\n`);
    return 130;
  }
  nodeio.writeFileAtomic(a.out, JSON.stringify(brain, null, 1) + '\n');
  late.dispose();
  report(a, tr, brain, reason, (Date.now() - t0) / 1000);
  if (run.failure) {
    const saved = `the best brain so far (generation ${brain.generation + 1}) was written to ${a.out}`;
    process.stderr.write(`train.js: ${run.failure.message}\n${saved}\n`);
    return 1;
  }
  return run.interrupted ? 130 : 0;
}

const LATE = Symbol('interrupted during the final evaluation');

/** While the final candidates are re-evaluated, Ctrl-C (again) resolves `signalled` with LATE so
 * that the best genome seen is saved at once instead of the run dying with nothing written. */
function lateInterrupt(already) {
  let onSigint;
  const signalled = new Promise((resolve) => {
    onSigint = () => resolve(LATE);
  });
  process.on('SIGINT', onSigint);
  if (already) {
    const hint = 'Ctrl-C again saves the best genome seen in training at once';
    process.stderr.write(`train.js: interrupted: re-evaluating the best candidates without dropout (${hint})\n`);
  }
  return { signalled, dispose: () => process.removeListener('SIGINT', onSigint) };
}

/** The brain file of the best genome seen in training, without the final re-evaluation. */
function bestSeenBrain(tr, trackNames, config) {
  return network.toJSON(tr.net, tr.best.genome, {
    sensor: sensor.sensorSettings(tr.sensor),
    seed: config.seed,
    tracks: trackNames,
    generations: tr.generation,
    generation: tr.best.generation,
    bestTrainingFitness: tr.best.fitness,
    bestTrainingGeneration: tr.best.generation,
    stopReason: 'interrupted during the final evaluation',
    options: Object.assign({}, config, { initGenome: undefined }),
    createdBy: 'train.js',
    createdAt: new Date().toISOString(),
  });
}

/** --fresh-from: circuits of trackgen's default layouts, of a family or mix of them
 * (curriculum.DRAW_FAMILIES), or routes of a city map. */
function drawsFrom(from) {
  if (from === 'circuits') return {};
  if (curriculum.HELD_OUT.includes(from))
    throw new cli.UsageError(`--fresh-from ${from}: the ${from} family is held out (track adaptation)`);
  if (curriculum.DRAW_FAMILIES.includes(from)) return { family: from };
  try {
    return { map: nodeio.loadMap(from) };
  } catch (e) {
    const choices = `circuits, ${curriculum.DRAW_FAMILIES.join(', ')} or a city map`;
    throw new cli.UsageError(`--fresh-from ${from}: ${e.message} (choices: ${choices})`);
  }
}

/** --init: the population starts from this brain file (curriculum learning), with the brain's
 * sensor; a sensor flag given on the command line that contradicts the brain is refused. */
function startFrom(config, file, given) {
  let start;
  try {
    start = nodeio.readBrain(file, config.shape.join('-'));
  } catch (e) {
    throw new Error(`--init: ${e.message}${/no such file/.test(e.message) ? NO_INIT_HINT : ''}`);
  }
  const s = start.meta.sensor || {};
  const flags = [
    ['rayLengthPx', 'ray-length', (v) => v, 'px'],
    ['raySpreadRad', 'ray-spread', (v) => (v * 180) / Math.PI, '°'],
    ['rayFocus', 'ray-focus', (v) => v, ''],
  ];
  for (const [key, flag, shown, unit] of flags) {
    if (s[key] === undefined || Math.abs(s[key] - config.sensor[key]) < 1e-9) continue;
    const value = (v) => `${+shown(v).toFixed(6)}${unit ? ' ' + unit : ''}`;
    if (given && given.has(flag)) {
      const brain = `${file} was trained with ${value(s[key])} (sensor.${key})`;
      const asked = `--${flag} asks for ${value(config.sensor[key])}`;
      throw new cli.UsageError(`--init: ${brain}, but ${asked}`);
    }
    config.sensor[key] = s[key]; // the brain's sensor, not the default
  }
  config.initGenome = Array.from(start.genome);
  config.initFrom = file;
}

/** Generations until a stopping rule, Ctrl-C or a failing worker: { failure, interrupted }. */
async function evolve(tr, pool, a, config, t0, schedule) {
  const tty = process.stdout.isTTY && !a.json;
  const run = { failure: null, interrupted: false };
  const onSigint = () => {
    run.interrupted = true;
  };
  process.on('SIGINT', onSigint);
  while (!tr.stopped && !run.interrupted) {
    let r;
    try {
      await parallel.useDraws(tr, pool, schedule);
      r = pool ? await pool.step(tr) : trainer.step(tr);
    } catch (e) {
      run.failure = e; // a worker threw: end the run with its error, but keep the best brain so far
      break;
    }
    const elapsed = (Date.now() - t0) / 1000;
    if (a.json) {
      const record = Object.assign({ type: 'generation', elapsedS: +elapsed.toFixed(3) }, r);
      process.stdout.write(JSON.stringify(record) + '\n');
    } else {
      const line = progressLine(r, tr, config, elapsed);
      process.stdout.write(tty ? `\r\x1b[2K${line}` : `${line}\n`);
    }
    await new Promise((res) => setImmediate(res)); // lets Ctrl-C through between generations
  }
  process.removeListener('SIGINT', onSigint);
  if (tty) process.stdout.write('\n');
  return run;
}

/** One generation's line: best and mean fitness, checkpoints, finishers, time and ETA. */
function progressLine(r, tr, config, elapsed) {
  const eta = (elapsed / tr.generation) * (config.maxGenerations - tr.generation);
  const cars = config.populationSize * tr.roads.length;
  const fitness = `best ${r.best.toFixed(1).padStart(6)}  mean ${r.mean.toFixed(1).padStart(6)}`;
  const checkpoints = `checkpoints max ${r.maxCheckpoints} mean ${r.meanCheckpoints.toFixed(1)}`;
  const progress = `${checkpoints}  finished ${r.finished}/${cars}`;
  const time = `elapsed ${cli.duration(elapsed)}  ETA ≤${cli.duration(eta)}`;
  return `gen ${String(r.generation + 1).padStart(3)}/${config.maxGenerations}  ${fitness}  ${progress}  ${time}`;
}

/** The run's end: a JSON summary, or what stopped it and how the saved brain drives. */
function report(a, tr, brain, reason, elapsedS) {
  const summary = {
    type: 'summary',
    stopReason: reason,
    generations: tr.generation,
    savedGeneration: brain.generation,
    bestTrainingGeneration: tr.best.generation,
    bestTrainingFitness: tr.best.fitness,
    evaluation: brain.metrics,
    out: a.out,
    elapsedS,
    peakRssMB: process.resourceUsage().maxRSS / 1024,
  };
  if (a.json) {
    process.stdout.write(JSON.stringify(summary) + '\n');
    return;
  }
  const best = `best training fitness ${tr.best.fitness.toFixed(1)} in generation ${tr.best.generation + 1}`;
  const why = {
    generations: `the generation limit (${a.generations})`,
    target: `the mean fitness passed the target (${a['target-mean']})`,
    stagnation: `${a.stagnation} generations without a new best`,
  }[reason];
  const stopped = `stopped after ${tr.generation} generations: ${why || reason}`;
  process.stdout.write(`${stopped} (${cli.duration(elapsedS)}); ${best}\n`);
  const which = 'the best of the final population and the best seen, re-run without dropout';
  process.stdout.write(`saved brain (generation ${brain.generation + 1}, ${which}):\n`);
  for (const t of brain.metrics.perTrack) {
    const cps = `checkpoints ${t.checkpoints}/${t.totalCheckpoints}`;
    const rest = `fitness ${t.fitness.toFixed(1)}  steps ${t.steps}  violations ${t.violations}`;
    const status = t.status === 'offroad' ? 'off-road' : t.status; // the file keeps the name, people read words
    process.stdout.write(`  ${t.track.padEnd(10)} ${status.padEnd(9)} ${cps}  ${rest}\n`);
  }
  process.stdout.write(`best brain written to ${a.out}\n`);
}

/** --optimizer bc: record the expert on the tracks, fit the network by backpropagation (Eq. 1),
 * and save it like any other brain. */
function trainBc(a, config, trackNames, roads) {
  const t0 = Date.now();
  const net = network.createNetwork(config.shape);
  const sens = sensor.createSensor(config.sensor);
  const { genome, data, losses } = bc.cloneExpert(roads, net, sens, config.seed, {
    epochs: config.bcEpochs,
    dropoutP: config.dropoutP,
  });
  const metrics = measure.scoreBrain(net, genome, roads, { sensor: config.sensor, fitnessForm: config.fitnessForm });
  const brain = network.toJSON(net, genome, {
    sensor: sensor.sensorSettings(sens),
    seed: config.seed,
    tracks: trackNames,
    optimizer: 'bc',
    envSteps: data.envSteps,
    demonstrations: data.count,
    finalLoss: losses[losses.length - 1],
    metrics,
    options: config,
    createdBy: 'train.js',
    createdAt: new Date().toISOString(),
  });
  nodeio.writeFileAtomic(a.out, JSON.stringify(brain, null, 1) + '\n');
  const summary = {
    type: 'summary',
    optimizer: 'bc',
    demonstrations: data.count,
    envSteps: data.envSteps,
    losses,
    evaluation: metrics,
    out: a.out,
    elapsedS: (Date.now() - t0) / 1000,
  };
  if (a.json) process.stdout.write(JSON.stringify(summary) + '\n');
  else {
    process.stdout.write(
      `behaviour cloning: ${data.count} expert samples (${data.envSteps} env steps) on ${trackNames.join(', ')}; ` +
        `loss ${losses[0].toFixed(4)} → ${losses[losses.length - 1].toFixed(4)} in ${losses.length} epochs\n`,
    );
    for (const t of metrics.perTrack) {
      const cps = `checkpoints ${t.checkpoints}/${t.totalCheckpoints}`;
      process.stdout.write(`  ${t.track.padEnd(10)} ${t.status.padEnd(9)} ${cps}  fitness ${t.fitness.toFixed(1)}\n`);
    }
    process.stdout.write(`brain written to ${a.out}\n`);
  }
  return 0;
}

cli.runMain(module, 'train.js', main);

module.exports = { SPEC, configFrom, main };
