#!/usr/bin/env node
/* cli/train.js — the main job: evolve a brain with the paper's GA on a curriculum and save the best.
 * Owns: the command line, progress output, Ctrl-C handling and the brain file it writes.
 * Node-only; the simulation and GA live in the shared modules.
 */
'use strict';
const path = require('path');
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const network = require('../network.js');
const sensor = require('../sensor.js');
const genetic = require('../genetic.js');
const trainer = require('../trainer.js');
const os = require('os');
const parallel = require('./parallel.js');
const optimizers = require('../optimizers/index.js');
const bc = require('../optimizers/bc.js');

const G = genetic.DEFAULTS;
const SPEC = [
  {
    name: 'tracks',
    type: 'string',
    def: nodeio.DEFAULT_CURRICULUM.join(','),
    help: 'comma-separated track names, files (.js / .json), gen-SEED or train:N (N procedural circuits); fitness is ' +
      'the mean over them',
  },
  {
    name: 'optimizer',
    type: 'string',
    def: 'ga',
    choices: optimizers.NAMES,
    help: "the paper's GA, or a baseline: mutation-only GA, OpenAI-ES, CMA-ES, random search, behaviour cloning",
  },
  { name: 'generations', type: 'int', def: G.maxGenerations, min: 1, help: 'maximum generations T' },
  {
    name: 'population',
    type: 'int',
    def: G.populationSize,
    min: 2,
    help: 'population size p (CMA-ES uses its standard λ = 4 + ⌊3 ln n⌋)',
  },
  {
    name: 'bc-epochs',
    type: 'int',
    def: bc.DEFAULTS.epochs,
    min: 1,
    help: "behaviour cloning: passes over the expert's demonstrations",
  },
  { name: 'seed', type: 'int', def: 1, help: 'run seed: the same seed gives the same result, bit for bit' },
  { name: 'out', type: 'string', def: path.join('brains', 'best-brain.json'), help: 'where the best brain is written' },
  {
    name: 'shape',
    type: 'string',
    def: '8-10-2',
    help: 'network inputs-hidden-outputs (6-8-2, 8-10-2, 9-12-2 or any I-H-2)',
  },
  {
    name: 'selection',
    type: 'string',
    def: G.selection,
    choices: ['tournament', 'roulette'],
    help: 'parent selection',
  },
  { name: 'tournament-size', type: 'int', def: G.tournamentSize, min: 1, help: 'tournament size k' },
  {
    name: 'crossover',
    type: 'string',
    def: G.crossover,
    choices: ['two-point', 'uniform'],
    help: 'crossover: two-point at matrix boundaries, or uniform',
  },
  {
    name: 'crossover-prob',
    type: 'number',
    def: G.crossoverProbability,
    min: 0,
    max: 1,
    help: 'crossover probability',
  },
  {
    name: 'mutation-rate',
    type: 'number',
    def: G.mutationRate,
    min: 0,
    max: 1,
    help: 'base mutation rate μ (per-gene probability)',
  },
  { name: 'fixed-mutation', type: 'bool', help: 'keep μ fixed instead of Eq. 11 adaptive mutation' },
  {
    name: 'mutation-sigma',
    type: 'number',
    def: G.mutationSigma,
    min: 0,
    help: 'std. dev. of a Gaussian perturbation',
  },
  {
    name: 'heavy-tail-prob',
    type: 'number',
    def: G.heavyTailProbability,
    min: 0,
    max: 1,
    help: 'share of perturbations that are Cauchy jumps',
  },
  { name: 'heavy-tail-scale', type: 'number', def: G.heavyTailScale, min: 0, help: 'Cauchy scale of a jump' },
  {
    name: 'elite-fraction',
    type: 'number',
    def: G.eliteFraction,
    min: 0,
    max: 1,
    help: 'elitism rate ε (0.02 keeps 3 of 150)',
  },
  { name: 'fitness-update', type: 'bool', help: 'also apply the fitness-scaled update of Eq. 14–15' },
  { name: 'learning-rate', type: 'number', def: G.learningRate, min: 0, help: 'α of Eq. 14' },
  { name: 'target-mean', type: 'number', def: G.targetMeanFitness, help: 'stop when mean fitness exceeds this' },
  {
    name: 'stagnation',
    type: 'int',
    def: G.stagnationLimit,
    min: 1,
    help: 'stop after this many generations without a new best',
  },
  {
    name: 'dropout',
    type: 'number',
    def: trainer.DEFAULTS.dropoutP,
    min: 0,
    max: 0.95,
    help: 'hidden dropout p while training',
  },
  {
    name: 'fitness',
    type: 'string',
    def: 'weighted',
    choices: ['weighted', 'points'],
    help: 'fitness: Eq. 7 weighted, or Eq. 12-13 points',
  },
  {
    name: 'rays',
    type: 'int',
    def: sensor.DEFAULTS.rayCount,
    min: 1,
    help: 'sensor rays (must equal the network inputs)',
  },
  { name: 'ray-length', type: 'number', def: sensor.DEFAULTS.rayLengthPx, min: 1, help: 'ray length, px' },
  { name: 'ray-spread', type: 'number', def: 180, min: 0, max: 360, help: 'angle between the outermost rays, degrees' },
  {
    name: 'init',
    type: 'string',
    help:
      'curriculum: start the population from this brain file (e.g. one trained on circuits) instead of ' +
      'random weights',
  },
  {
    name: 'init-sigma',
    type: 'number',
    def: trainer.DEFAULTS.initSigma,
    min: 0,
    help: "with --init: std. dev. of the perturbation of the other cars' genes",
  },
  {
    name: 'crash-penalty',
    type: 'number',
    def: trainer.DEFAULTS.crashPenalty,
    min: 0,
    help: 'collision feedback: points taken from a car that crashes or leaves the road',
  },
  {
    name: 'near-miss-weight',
    type: 'number',
    def: trainer.DEFAULTS.nearMissWeight,
    min: 0,
    help: 'collision feedback: weight of 1000 · near-miss steps / budget',
  },
  {
    name: 'stall-is-crash',
    type: 'string',
    def: 'yes',
    choices: ['yes', 'no'],
    help: 'collision feedback: a car that stalls (no new checkpoint for 5 s) pays the crash penalty too',
  },
  {
    name: 'collision-feedback',
    type: 'string',
    def: trainer.DEFAULTS.collisionFeedback,
    choices: ['auto', 'on', 'off'],
    help: 'crash and near-miss penalties in the fitness (auto: on city tracks, Phase 2)',
  },
  {
    name: 'workers',
    type: 'int',
    def: os.cpus().length,
    min: 1,
    help: 'worker threads evaluating the population (1 = this thread); the result is the same for any number',
  },
  { name: 'json', type: 'bool', help: 'print one JSON object per generation (and a final summary) instead of text' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

function configFrom(a) {
  const shape = network.createNetwork(a.shape).shape;
  if (a.rays !== shape[0]) {
    if (a.rays !== sensor.DEFAULTS.rayCount)
      throw new cli.UsageError(`--rays ${a.rays} does not match the network's ${shape[0]} inputs (--shape ${a.shape})`);
    a.rays = shape[0]; // a shape given alone sets the ray count
  }
  return {
    optimizer: a.optimizer,
    bcEpochs: a['bc-epochs'],
    seed: a.seed,
    shape,
    dropoutP: a.dropout,
    fitnessForm: a.fitness,
    populationSize: a.population,
    maxGenerations: a.generations,
    selection: a.selection,
    tournamentSize: a['tournament-size'],
    crossover: a.crossover,
    crossoverProbability: a['crossover-prob'],
    mutationRate: a['mutation-rate'],
    adaptiveMutation: !a['fixed-mutation'],
    mutationSigma: a['mutation-sigma'],
    heavyTailProbability: a['heavy-tail-prob'],
    heavyTailScale: a['heavy-tail-scale'],
    eliteFraction: a['elite-fraction'],
    fitnessUpdate: !!a['fitness-update'],
    learningRate: a['learning-rate'],
    targetMeanFitness: a['target-mean'],
    stagnationLimit: a.stagnation,
    collisionFeedback: a['collision-feedback'],
    crashPenalty: a['crash-penalty'],
    nearMissWeight: a['near-miss-weight'],
    stallIsCrash: a['stall-is-crash'] === 'yes',
    initSigma: a['init-sigma'],
    sensor: { rayCount: a.rays, rayLengthPx: a['ray-length'], raySpreadRad: (a['ray-spread'] * Math.PI) / 180 },
  };
}

/** The brain file: genome + shape + sensor + seed + tracks + final metrics (network.fromJSON reads it). */
async function brainFile(tr, trackNames, config, reason, pool) {
  const best = pool ? await pool.finalBest(tr) : trainer.finalBest(tr);
  const final = trainer.scoreBrain(tr.net, best.genome, tr.roads, {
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
    generation: best.fromPopulation ? (tr.stopped ? tr.generation - 1 : tr.generation) : tr.best.generation,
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
  if (a.init) startFrom(config, a.init);
  const trackNames = nodeio.expandTracks(a.tracks);
  const roads = trackNames.map((t) => nodeio.loadTrack(t));
  if (config.optimizer === 'bc') return trainBc(a, config, trackNames, roads);
  const tr = trainer.createTrainer(roads, config);
  const t0 = Date.now();
  const pool = a.workers > 1 ? parallel.createPool(roads, config, a.workers) : null;
  if (!a.json) {
    const workers = `${a.workers} worker${a.workers > 1 ? 's' : ''}`;
    const net = `[${config.shape.join('-')}] × ${tr.fitness.length}`;
    const what = `${net} with ${config.optimizer} on ${trackNames.join(', ')}`;
    process.stdout.write(`training ${what} (seed ${config.seed}, ${workers}); writing ${a.out}\n`);
  }
  const run = await evolve(tr, pool, a, config, t0);
  const reason = run.failure ? 'failed' : run.interrupted ? 'interrupted' : tr.stopped;
  if (!tr.best.genome) {
    if (pool) await pool.close();
    const why = `${run.failure ? run.failure.message + '\n' : ''}${reason}`;
    process.stderr.write(`train.js: ${why} before the first generation was scored; no brain written\n`);
    return run.failure ? 1 : 130;
  }
  let brain;
  try {
    brain = await brainFile(tr, trackNames, config, reason, run.failure ? null : pool);
  } finally {
    if (pool) await pool.close();
  }
  nodeio.writeFileAtomic(a.out, JSON.stringify(brain, null, 1) + '\n');
  report(a, tr, brain, reason, (Date.now() - t0) / 1000);
  if (run.failure) {
    const saved = `the best brain so far (generation ${brain.generation + 1}) was written to ${a.out}`;
    process.stderr.write(`train.js: ${run.failure.message}\n${saved}\n`);
    return 1;
  }
  return run.interrupted ? 130 : 0;
}

/** --init: the population starts from this brain file (curriculum learning). */
function startFrom(config, file) {
  let start;
  try {
    start = nodeio.readBrain(file, config.shape.join('-'));
  } catch (e) {
    throw new Error(`--init: ${e.message}${/no such file/.test(e.message) ? NO_INIT_HINT : ''}`);
  }
  config.initGenome = Array.from(start.genome);
  config.initFrom = file;
}

/** Generations until a stopping rule, Ctrl-C or a failing worker: { failure, interrupted }. */
async function evolve(tr, pool, a, config, t0) {
  const tty = process.stdout.isTTY && !a.json;
  const run = { failure: null, interrupted: false };
  const onSigint = () => {
    run.interrupted = true;
  };
  process.on('SIGINT', onSigint);
  while (!tr.stopped && !run.interrupted) {
    let r;
    try {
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
  process.stdout.write(`stopped: ${reason} after ${tr.generation} generations (${cli.duration(elapsedS)}); ${best}\n`);
  const which = 'the best of the final population and the best seen, re-run without dropout';
  process.stdout.write(`saved brain (generation ${brain.generation + 1}, ${which}):\n`);
  for (const t of brain.metrics.perTrack) {
    const cps = `checkpoints ${t.checkpoints}/${t.totalCheckpoints}`;
    const rest = `fitness ${t.fitness.toFixed(1)}  steps ${t.steps}  violations ${t.violations}`;
    process.stdout.write(`  ${t.track.padEnd(10)} ${t.status.padEnd(9)} ${cps}  ${rest}\n`);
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
  const metrics = trainer.scoreBrain(net, genome, roads, { sensor: config.sensor, fitnessForm: config.fitnessForm });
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

if (require.main === module) {
  main(process.argv.slice(2)).then(
    (code) => {
      process.exitCode = code;
    },
    (e) => {
      process.stderr.write(`train.js: ${e.message}\n`);
      process.exitCode = e instanceof cli.UsageError ? 2 : 1;
    },
  );
}

module.exports = { SPEC, configFrom, main };
