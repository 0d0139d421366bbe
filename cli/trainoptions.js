/* cli/trainoptions.js — the options of cli/train.js: every flag with its default and help (the
 * paper's defaults, Table 2; the car's flags it shares with `npm run city` are cli/carflags.js's), and the
 * trainer configuration they make. Node-only.
 */
'use strict';
const os = require('os');
const path = require('path');
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const network = require('../network.js');
const sensor = require('../sensor.js');
const genetic = require('../genetic.js');
const trainer = require('../trainer.js');
const optimizers = require('../optimizers/index.js');
const bc = require('../optimizers/bc.js');

const carflags = require('./carflags.js');
const curriculum = require('../eval/curriculum.js');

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
    name: 'fresh',
    type: 'int',
    def: 8,
    min: 0,
    max: 1000,
    help:
      'also N procedural circuits drawn afresh every generation (eval/curriculum.js; 0: the fixed --tracks ' +
      'list alone, as the paper trains)',
  },
  {
    name: 'fresh-from',
    type: 'string',
    def: 'circuits',
    help:
      `with --fresh: draw circuits, a family or mix of them (${curriculum.DRAW_FAMILIES.join(', ')}; ` +
      'docs/formats.md) or routes of this city map (helsinki, a file)',
  },
  {
    name: 'select',
    type: 'int',
    def: curriculum.DEFAULTS.select,
    min: 1,
    max: 1000,
    help: 'with --fresh: training-range circuits (beside --tracks) the saved brain is chosen on',
  },
  {
    name: 'final-choice',
    type: 'string',
    def: trainer.DEFAULTS.finalChoice,
    choices: ['fitness', 'finished'],
    help:
      "the saved brain among the final candidates: the highest mean fitness (the paper's best), or beyond " +
      'the paper the most tracks finished (a tie to the fitness)',
  },
  {
    name: 'worst-share',
    type: 'number',
    def: trainer.DEFAULTS.worstShare,
    min: 0.01,
    max: 1,
    help:
      "beyond the paper: a car's fitness is its mean over this share of a generation's tracks, its worst " +
      '(1: over all of them, the paper)',
  },
  {
    name: 'optimizer',
    type: 'string',
    def: 'ga',
    choices: optimizers.NAMES,
    help:
      "the paper's GA, or a baseline: mutation-only GA, OpenAI-ES, CMA-ES, random search, behaviour cloning, " +
      'PPO (reinforcement learning)',
  },
  { name: 'generations', type: 'int', def: G.maxGenerations, min: 1, help: 'maximum generations T' },
  {
    name: 'ppo-steps',
    type: 'number',
    def: 4e6,
    min: 1e3,
    help: '--optimizer ppo: its budget of environment steps (car-steps); rewards follow --fitness (dense or sparse)',
  },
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
    choices: ['weighted', 'points', 'sparse'],
    help: 'fitness: Eq. 7 weighted, Eq. 12-13 points, or sparse (beyond the paper: 0.4·C − crash penalty)',
  },
  {
    name: 'rays',
    type: 'int',
    def: sensor.DEFAULTS.rayCount,
    min: 1,
    help: 'sensor rays (must equal the network inputs)',
  },
  {
    name: 'split-rays',
    type: 'bool',
    help: 'beyond the paper: each ray reads borders and obstacles/vehicles apart (2 × rays inputs; alone: 16-10-2)',
  },
  {
    name: 'route-inputs',
    type: 'bool',
    help: 'beyond the paper: 2 more inputs, the bearings of the route 60 and 180 px ahead (alone: 10-10-2)',
  },
  {
    name: 'route-lane',
    type: 'bool',
    help: "beyond the paper, with --route-inputs: on city routes they point at the car's lane, not the street's centre",
  },
  carflags.ROUTE_GAIN,
  carflags.ROUTE_AHEAD,
  {
    name: 'speed-input',
    type: 'bool',
    help: "beyond the paper: 1 more input, last, the car's own speed over its top speed (alone: 9-10-2)",
  },
  carflags.CRUISE,
  carflags.EMERGENCY_BRAKE,
  carflags.BACK_OUT,
  carflags.BACK_OUT_TURN,
  carflags.BRAKE_MEMORY,
  carflags.BRAKE_ARC,
  { name: 'ray-length', type: 'number', def: sensor.DEFAULTS.rayLengthPx, min: 1, help: 'ray length, px' },
  { name: 'ray-spread', type: 'number', def: 180, min: 0, max: 360, help: 'angle between the outermost rays, degrees' },
  carflags.RAY_FOCUS,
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

/** What fresh draws change in the trainer (eval/curriculum.js), an explicit --stagnation kept. */
function freshOptions(a) {
  const o = curriculum.trainerOptions(a.fresh);
  if (a.given && a.given.has('stagnation')) delete o.stagnationLimit;
  return o;
}

/** The network shape and ray count from --shape, --rays and the presets (--split-rays,
 * --route-inputs, --speed-input): a preset given without --shape keeps the paper's hidden layer. */
function shapeFrom(a) {
  const split = !!a['split-rays'];
  const speed = !!a['speed-input'];
  const extra = (a['route-inputs'] ? sensor.ROUTE_AHEAD_PX.length : 0) + (speed ? 1 : 0); // inputs after the rays
  const perRay = split ? 2 : 1;
  const given = (k) => a.given && a.given.has(k);
  if ((split || extra) && !given('shape')) a.shape = `${perRay * a.rays + extra}-10-2`;
  let shape;
  try {
    shape = network.createNetwork(a.shape).shape;
  } catch (e) {
    throw new cli.UsageError(`--shape ${a.shape}: ${e.message}`);
  }
  const rayInputs = shape[0] - extra;
  const routeFlag = a['route-inputs'] && '--route-inputs';
  const presets = [split && '--split-rays', routeFlag, speed && '--speed-input'].filter(Boolean).join(' ');
  if (rayInputs < perRay || rayInputs % perRay) {
    const why = split ? `an even number of ray inputs` : 'at least one ray input';
    throw new cli.UsageError(`${presets} needs ${why}, --shape ${a.shape} has ${rayInputs}`);
  }
  if (presets && given('rays') && a.rays * perRay + extra !== shape[0])
    throw new cli.UsageError(
      `${presets}: --rays ${a.rays} makes ${a.rays * perRay + extra} inputs, --shape ${a.shape} takes ${shape[0]}`,
    );
  if (!presets && a.rays !== shape[0] && a.rays !== sensor.DEFAULTS.rayCount)
    throw new cli.UsageError(`--rays ${a.rays} does not match the network's ${shape[0]} inputs (--shape ${a.shape})`);
  a.rays = rayInputs / perRay; // a shape given alone sets the ray count
  return { shape, split, route: !!a['route-inputs'], speed };
}

function configFrom(a) {
  const { shape, split, route, speed } = shapeFrom(a);
  carflags.checkNeeds(a);
  // bc clones an expert's accelerations, and ppo drives through its own policy: neither reads a as a speed
  if (a.cruise && (a.optimizer === 'bc' || a.optimizer === 'ppo'))
    throw new cli.UsageError(`--cruise: --optimizer ${a.optimizer} learns the paper's throttle, an acceleration`);
  // and each learns from the controls it chose, not from those the brakes put in their place
  if (a['emergency-brake'] && (a.optimizer === 'bc' || a.optimizer === 'ppo')) {
    const why = 'learns from its own controls, not from those the brakes put in their place';
    throw new cli.UsageError(`--emergency-brake: --optimizer ${a.optimizer} ${why}`);
  }
  return {
    optimizer: a.optimizer,
    fresh: a.fresh,
    freshFrom: a['fresh-from'],
    select: a.select,
    finalChoice: a['final-choice'],
    worstShare: a['worst-share'],
    bcEpochs: a['bc-epochs'],
    ppoSteps: a['ppo-steps'],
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
    ...freshOptions(a),
    collisionFeedback: a['collision-feedback'],
    crashPenalty: a['crash-penalty'],
    nearMissWeight: a['near-miss-weight'],
    stallIsCrash: a['stall-is-crash'] === 'yes',
    initSigma: a['init-sigma'],
    sensor: {
      rayCount: a.rays,
      rayLengthPx: a['ray-length'],
      raySpreadRad: (a['ray-spread'] * Math.PI) / 180,
      rayFocus: a['ray-focus'],
      split,
      route,
      routeLane: !!a['route-lane'],
      routeGain: a['route-gain'],
      routeAheadPx: carflags.routeAhead(a['route-ahead']),
      speed,
      cruise: !!a.cruise,
      emergencyBrake: !!a['emergency-brake'],
      backOut: !!a['back-out'],
      backOutTurn: !!a['back-out-turn'],
      brakeMemory: !!a['brake-memory'],
      brakeArc: !!a['brake-arc'],
    },
  };
}

module.exports = { SPEC, configFrom };
