/* cli/cityoptions.js — the options of `npm run city` (cli/city.js) and what follows from them:
 * the route pools of --pool, the brains' sensor and network shape, and the adversary levels of the
 * competence curriculum, checked before anything runs. Node-only.
 */
'use strict';
const os = require('os');
const path = require('path');
const cli = require('./flags.js');
const trainer = require('../trainer.js');
const genetic = require('../genetic.js');
const HEADWAY = require('../episode.js').DEFAULTS.headwaySteps;
const shards = require('./shards.js');
const curriculum = require('../eval/curriculum.js');
const cityroutes = require('../city/cityroutes.js');
const sensor = require('../sensor.js');
const carflags = require('./carflags.js');

const SPEC = [
  { name: 'map', type: 'string', def: 'helsinki', help: 'the city map (a track with a road graph)' },
  { name: 'seeds', type: 'int', def: 3, min: 1, help: 'runs (seeds 1..N)' },
  { name: 'routes', type: 'int', def: 8, min: 1, help: 'training routes (MAP:train:N), with --fresh 0' },
  {
    name: 'fresh',
    type: 'int',
    def: 8,
    min: 0,
    max: 1000,
    help: 'circuits (phase 1) and training routes (city phases) drawn afresh every generation; 0: fixed lists',
  },
  { name: 'test', type: 'int', def: 30, min: 1, help: 'held-out routes of each kind (MAP:test:N and MAP:heldout:N)' },
  {
    name: 'pool',
    type: 'string',
    def: 'test',
    choices: ['test', 'validation'],
    help: 'held-out routes: validation (MAP:validation:N, MAP:validation-north:N) for design choices, test to report',
  },
  {
    name: 'circuits-from',
    type: 'string',
    def: 'circuits',
    choices: ['circuits', ...curriculum.DRAW_FAMILIES],
    help: "phase 1's fresh draws: trackgen's default circuits, a family of it, or a mix (eval/curriculum.js)",
  },
  {
    name: 'train-traffic',
    type: 'int',
    def: cityroutes.DEFAULTS.traffic,
    min: cityroutes.DEFAULTS.traffic,
    max: 50,
    help: "traffic cars on every drawn training route of the city phases (held-out routes keep the pool's own)",
  },
  {
    name: 'route-inputs',
    type: 'bool',
    help: 'beyond the paper: [10-10-2] brains that also read the bearings of the route ahead (sensor.js route)',
  },
  {
    name: 'route-lane',
    type: 'bool',
    help: "beyond the paper, with --route-inputs: they point at the car's lane ahead, not the street's centre",
  },
  carflags.ROUTE_GAIN,
  carflags.ROUTE_AHEAD,
  {
    name: 'lane-rule',
    type: 'bool',
    help:
      'beyond the paper, training: on two-way streets a car over the centre line (outside junctions) is in ' +
      'violation, as near a border',
  },
  {
    name: 'speed-input',
    type: 'bool',
    help: 'beyond the paper: brains that also read their own speed (sensor.js speed), one input more',
  },
  carflags.CRUISE,
  carflags.EMERGENCY_BRAKE,
  carflags.BACK_OUT,
  carflags.BACK_OUT_TURN,
  carflags.BRAKE_MEMORY,
  carflags.BRAKE_ARC,
  {
    name: 'rays',
    type: 'int',
    def: 8,
    min: 1,
    max: 64,
    help: "rays in the fan (the paper's 8; beyond it, 9 puts one straight ahead: sensor.js), the network's inputs",
  },
  {
    name: 'ray-spread',
    type: 'number',
    def: 180,
    min: 0,
    max: 360,
    help: 'degrees between the outermost rays (the paper does not say; 180 is the default: sensor.js)',
  },
  {
    name: 'ray-length',
    type: 'number',
    def: sensor.DEFAULTS.rayLengthPx,
    min: 1,
    max: 1000,
    help: "the rays' reach, px (the paper does not say; 150, the classic course's, is the default: sensor.js)",
  },
  carflags.RAY_FOCUS,
  {
    name: 'split-rays',
    type: 'bool',
    help: 'beyond the paper: each ray reads borders and obstacles/vehicles apart ([16-10-2]; sensor.js split)',
  },
  {
    name: 'occlude',
    type: 'bool',
    help: 'with --split-rays: the object readings stop at a wall, not at a barrier (sensor.js occlude)',
  },
  {
    name: 'open',
    type: 'bool',
    help: 'issue 17: city routes on open streets (no barriers; the destination reached any way; wrong turns counted)',
  },
  {
    name: 'traffic-yields',
    type: 'bool',
    help: "beyond the paper: every route's traffic brakes for the car in its path (adversary.js yield, a route's -y)",
  },
  { name: 'generations', type: 'int', def: 75, min: 1, help: 'generation cap of each phase' },
  {
    name: 'target-mean',
    type: 'number',
    def: genetic.DEFAULTS.targetMeanFitness,
    help: "Eq. 7's city phases stop once a generation's mean fitness exceeds this (Section 3.C.2e; 1e9: never)",
  },
  {
    name: 'adversaries',
    type: 'int',
    def: 2,
    min: 1,
    max: 3,
    help: 'adversary level of the adversarial training and test routes (MAP:train:N:aL, MAP:test:N:aL)',
  },
  {
    name: 'adversary-levels',
    type: 'string',
    help:
      'the adversarial phase: a competence curriculum of levels, lowest first; the draws move up once a ' +
      'generation finishes --rise of them, the brain is chosen at the last (default 1,…,--adversaries; ' +
      'one level, e.g. 2: that level throughout)',
  },
  {
    name: 'rise',
    type: 'number',
    def: curriculum.DEFAULTS.rise,
    min: 0,
    max: 1,
    help: 'with --adversary-levels: share of the drawn routes finished before the next level',
  },
  {
    name: 'adversaries-from',
    type: 'string',
    def: 'city',
    choices: ['circuits', 'city'],
    help: 'the adversarial phase starts from the city brain (collision feedback), or from the circuit brain',
  },
  {
    name: 'hidden',
    type: 'int',
    def: 10,
    min: 1,
    max: 64,
    help: "hidden units of every phase's network (the paper's 10; beyond the paper otherwise)",
  },
  {
    name: 'fitness',
    type: 'string',
    def: 'weighted',
    choices: ['weighted', 'points'],
    help:
      "the city phases' fitness: Eq. 7, or the paper's points form (Eq. 12–13: 100 a checkpoint, 500 on " +
      'finishing, over a time factor; no mean-fitness target, which is on the scale of Eq. 7); circuits keep Eq. 7',
  },
  {
    name: 'crash-penalty',
    type: 'number',
    def: trainer.DEFAULTS.crashPenalty,
    min: 0,
    help: 'collision feedback: points taken for a crash',
  },
  {
    name: 'near-miss-weight',
    type: 'number',
    def: trainer.DEFAULTS.nearMissWeight,
    min: 0,
    help: 'collision feedback: weight of the near-miss term',
  },
  {
    name: 'headway-weight',
    type: 'number',
    def: trainer.DEFAULTS.headwayWeight,
    min: 0,
    help: `beyond the paper: collision feedback also charges steps closer than ${HEADWAY} steps behind a vehicle`,
  },
  {
    name: 'stall-is-crash',
    type: 'string',
    def: 'yes',
    choices: ['yes', 'no'],
    help: 'collision feedback: a car that stalls pays the crash penalty too',
  },
  {
    name: 'select',
    type: 'int',
    def: curriculum.DEFAULTS.select,
    min: 1,
    help: "city phases, with fresh draws: training-range routes each phase's saved brain is chosen on",
  },
  {
    name: 'final-choice',
    type: 'string',
    def: trainer.DEFAULTS.finalChoice,
    choices: ['fitness', 'finished'],
    help:
      "each phase's saved brain: the highest mean fitness (the paper's best), or beyond the paper the most " +
      'routes finished (a tie to the fitness)',
  },
  {
    name: 'dropout',
    type: 'number',
    def: trainer.DEFAULTS.dropoutP,
    min: 0,
    max: 0.9,
    help: "hidden dropout p while training, every phase (the paper's 0.2, Section 3.B)",
  },
  {
    name: 'init-sigma',
    type: 'number',
    def: trainer.DEFAULTS.initSigma,
    min: 0,
    help: 'city phases: spread of the population round the circuit brain (Gaussian σ per gene)',
  },
  { name: 'races', type: 'int', def: 10, min: 1, max: 1000, help: 'race-mode races per pool, all seeds racing' },
  { name: 'workers', type: 'int', def: os.cpus().length, min: 1, help: 'worker threads per run' },
  { name: 'out', type: 'string', def: path.join('reports', 'city'), help: 'folder for report.md and report.json' },
  ...shards.SPEC,
  { name: 'help', type: 'bool', help: 'show this help' },
];

// per --pool: the route pools of the training area and of the held-out north (city/cityroutes.js)
const POOLS = Object.freeze({ test: ['test', 'heldout'], validation: ['validation', 'validation-north'] });

/** The brains' sensor and network: the paper's 8 rays and [8-10-2], or with --split-rays,
 * --route-inputs and --speed-input the inputs that sensor gives, and --hidden units. */
const sensorOf = (a) => ({
  rayCount: a.rays,
  rayLengthPx: a['ray-length'],
  raySpreadRad: (a['ray-spread'] * Math.PI) / 180,
  rayFocus: a['ray-focus'],
  split: !!a['split-rays'],
  occlude: !!a.occlude,
  route: !!a['route-inputs'],
  routeLane: !!a['route-lane'],
  routeGain: a['route-gain'],
  routeAheadPx: carflags.routeAhead(a['route-ahead']),
  speed: !!a['speed-input'],
  cruise: !!a.cruise,
  emergencyBrake: !!a['emergency-brake'],
  backOut: !!a['back-out'],
  backOutTurn: !!a['back-out-turn'],
  brakeMemory: !!a['brake-memory'],
  brakeArc: !!a['brake-arc'],
});
const brainShape = (a) => [sensor.createSensor(sensorOf(a)).inputs, a.hidden, 2];
const sensorMeta = (a) => sensor.sensorSettings(sensor.createSensor(sensorOf(a)));

/** --adversary-levels as a list, checked: ascending, ending at --adversaries. Unset, it is filled
 * into `a` as 1, …, --adversaries with fresh draws (so the report names the levels it used); with
 * fixed routes (--fresh 0) it stays unset and the list is null: --adversaries alone. */
function adversaryLevels(a) {
  if (a['adversary-levels'] === undefined) {
    if (!a.fresh) return null;
    a['adversary-levels'] = Array.from({ length: a.adversaries }, (_, k) => k + 1).join(',');
  }
  const levels = String(a['adversary-levels']).split(',').map((x) => Number(x.trim()));
  const ascending = levels.every((l, k) => Number.isInteger(l) && l >= 0 && l <= 3 && (k === 0 || l > levels[k - 1]));
  if (!ascending || levels[levels.length - 1] !== a.adversaries)
    throw new cli.UsageError(
      `--adversary-levels ${a['adversary-levels']}: expected levels 0–3, ascending, ending at ` +
        `--adversaries ${a.adversaries}`,
    );
  if (!a.fresh) throw new cli.UsageError('--adversary-levels needs fresh draws (--fresh above 0)');
  return levels;
}

/** Refuses options that cannot go together, before anything runs or is written (a cli.UsageError). */
function checkOptions(a) {
  adversaryLevels(a);
  if (a['train-traffic'] !== cityroutes.DEFAULTS.traffic && !a.fresh)
    throw new cli.UsageError('--train-traffic needs fresh draws (--fresh above 0): the fixed routes keep their own');
  if (a.occlude && !a['split-rays'])
    throw new cli.UsageError('--occlude needs --split-rays (it stops the object readings of split rays at walls)');
  carflags.checkNeeds(a);
}

module.exports = { SPEC, POOLS, sensorOf, brainShape, sensorMeta, adversaryLevels, checkOptions };
