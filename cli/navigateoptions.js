/* cli/navigateoptions.js — the options of `npm run navigate` (cli/navigate.js): their flags and defaults, the checks
 * that refuse a command before anything runs, and the command line that repeats a run. Node-only.
 */
'use strict';
const os = require('os');
const path = require('path');
const cli = require('./flags.js');
const shards = require('./shards.js');
const genetic = require('../genetic.js');
const sensor = require('../sensor.js');
const cityroutes = require('../city/cityroutes.js');
const curriculum = require('../eval/curriculum.js');

const SPEC = [
  { name: 'map', type: 'string', def: 'helsinki', help: 'the city map (a track with a road graph)' },
  { name: 'seeds', type: 'int', def: 10, min: 1, help: 'runs (seeds 1..N)' },
  { name: 'fresh', type: 'int', def: 8, min: 1, max: 1000, help: 'circuits, then routes, drawn afresh per generation' },
  {
    name: 'select',
    type: 'int',
    def: curriculum.DEFAULTS.select,
    min: 1,
    max: 1000,
    help: "training-range routes each city phase's saved brain is chosen on (as npm run city)",
  },
  { name: 'test', type: 'int', def: 30, min: 1, help: 'held-out routes of each place' },
  {
    name: 'pool',
    type: 'string',
    def: 'test',
    choices: ['test', 'validation'],
    help: 'held-out routes: validation for design choices, test to report (as npm run city)',
  },
  {
    name: 'other-map',
    type: 'string',
    def: 'kamppi',
    help: "a map never trained on, whose routes (MAP:POOL:N) are a third place; '' for none",
  },
  { name: 'generations', type: 'int', def: 75, min: 1, help: 'generation cap of each phase' },
  {
    name: 'target-mean',
    type: 'number',
    def: genetic.DEFAULTS.targetMeanFitness,
    help:
      "each phase this command trains stops when a generation's mean fitness exceeds this (Section 3.C.2e); " +
      'under fresh draws that is a draw easy enough, so a larger value lets every seed train to --generations',
  },
  {
    name: 'train-traffic',
    type: 'int',
    def: cityroutes.DEFAULTS.traffic,
    min: cityroutes.DEFAULTS.traffic,
    max: 50,
    help: "traffic cars on every drawn training route (held-out routes keep the pool's own), as npm run city's",
  },
  {
    name: 'corridor-from',
    type: 'string',
    def: '',
    help: 'a folder of `npm run city` brains (city-brain-SEED.json): the corridor drivers, instead of training them',
  },
  {
    name: 'races',
    type: 'int',
    def: 10,
    min: 0,
    max: 1000,
    help: "real races per place: the --racers seeds' drivers, as the page races the shipped ones",
  },
  {
    name: 'racers',
    type: 'string',
    def: '',
    help: "the seeds whose drivers race, e.g. 4,8,3 (each within --seeds); '' for the first three",
  },
  {
    name: 'route-from',
    type: 'string',
    def: '',
    help: 'a folder of this command\'s route-aware brains (route-brain-SEED.json), measured again instead of trained',
  },
  {
    name: 'route-init',
    type: 'string',
    def: '',
    help:
      'a folder of `npm run city -- --route-inputs` brains (city-brain-SEED.json, of the same fan): the ' +
      'route-aware driver starts its open streets from them instead of from circuits',
  },
  {
    name: 'route-init-brain',
    type: 'string',
    def: 'city',
    help:
      "which of --route-init's brains start it: city (city-brain-SEED.json, trained on routes), adv " +
      '(adv-brain-SEED.json, trained on with adversaries) or route (route-brain-SEED.json, a run of this ' +
      'command: its open streets go on for another stage)',
  },
  {
    name: 'route-spread',
    type: 'number',
    def: 180,
    min: 0,
    max: 360,
    help: "the route-aware driver's fan, degrees between its outermost rays (the corridor driver keeps 180°)",
  },
  {
    name: 'traffic-yields',
    type: 'bool',
    help: "beyond the paper: the routes' traffic brakes for the car in its path (a route's -y); races keep theirs",
  },
  {
    name: 'route-focus',
    type: 'number',
    def: 1,
    min: 1,
    max: 4,
    help: "the route-aware driver's rays crowded to the heading (sensor.js rayFocus; 1 an even fan)",
  },
  {
    name: 'route-speed',
    type: 'bool',
    help: 'the route-aware driver also reads its own speed (sensor.speed, beyond the paper): [11-10-2]',
  },
  {
    name: 'route-lane',
    type: 'bool',
    help: "beyond the paper: the route-aware driver's route inputs point at its lane ahead, not the street's centre",
  },
  {
    name: 'route-gain',
    type: 'number',
    def: 1,
    min: 1,
    max: 8,
    help: "beyond the paper: the route-aware driver's route readings are G × the bearing over π, clamped to ±1",
  },
  {
    name: 'route-ahead',
    type: 'string',
    def: sensor.ROUTE_AHEAD_PX.join(','),
    help: "beyond the paper: how far ahead the route-aware driver's two route readings look, px, NEAR,FAR",
  },
  {
    name: 'route-brake',
    type: 'bool',
    help: "beyond the paper: the route-aware driver's car brakes for what its middle rays see (emergencyBrake)",
  },
  {
    name: 'route-brake-memory',
    type: 'bool',
    help: "beyond the paper, with --route-brake: the route-aware driver's brakes remember the blocks its rays saw",
  },
  {
    name: 'route-brake-arc',
    type: 'bool',
    help: "beyond the paper, with --route-brake: the route-aware driver's brakes look along the arc it is turning on",
  },
  {
    name: 'route-back-out',
    type: 'bool',
    help: "beyond the paper, with --route-brake: the route-aware driver's car backs out when its brakes hold it",
  },
  {
    name: 'route-back-out-turn',
    type: 'bool',
    help: 'beyond the paper, with --route-back-out: it backs out turning, its nose swung the way its driver steers',
  },
  { name: 'workers', type: 'int', def: os.cpus().length, min: 1, help: 'worker threads per run' },
  { name: 'out', type: 'string', def: path.join('reports', 'navigate'), help: 'folder for the report and brains' },
  ...shards.SPEC,
  { name: 'help', type: 'bool', help: 'show this help' },
];

/** Refuses (a cli.UsageError) options that cannot go together, before anything runs; sets a.racerSeeds. */
function checkOptions(a) {
  if (a['route-back-out'] && !a['route-brake'])
    throw new cli.UsageError('--route-back-out needs --route-brake (the car backs out when its brakes hold it)');
  if (a['route-back-out-turn'] && !a['route-back-out'])
    throw new cli.UsageError('--route-back-out-turn needs --route-back-out (it turns as the car backs out)');
  if (a['route-brake-memory'] && !a['route-brake'])
    throw new cli.UsageError('--route-brake-memory needs --route-brake (what the car remembers is for its brakes)');
  if (a['route-brake-arc'] && !a['route-brake'])
    throw new cli.UsageError('--route-brake-arc needs --route-brake (the arc is where the brakes look)');
  if (a['route-speed'] && a.races) {
    throw new cli.UsageError('--route-speed: a real race feeds no speed reading (city/race.js); give --races 0');
  }
  if (!['city', 'adv', 'route'].includes(a['route-init-brain']))
    throw new cli.UsageError(`--route-init-brain: city, adv or route, got "${a['route-init-brain']}"`);
  if (a['route-init-brain'] !== 'city' && !a['route-init'])
    throw new cli.UsageError('--route-init-brain needs --route-init');
  a.racerSeeds = racerSeeds(a);
}

/** --racers as seeds: distinct whole numbers within --seeds (a UsageError names the flag), or seeds 1–3. */
function racerSeeds(a) {
  const text = a.racers;
  if (text === '') return Array.from({ length: Math.min(3, a.seeds) }, (_, k) => k + 1);
  const list = text.split(',').map((t) => t.trim());
  const seeds = list.map(Number);
  const bad = list.findIndex((t, k) => !/^[0-9]+$/.test(t) || seeds[k] < 1 || seeds[k] > a.seeds);
  if (bad >= 0) throw new cli.UsageError(`--racers: "${list[bad]}" is not a seed of 1..${a.seeds} (--seeds)`);
  if (new Set(seeds).size !== seeds.length) throw new cli.UsageError(`--racers: "${text}" names a seed twice`);
  return seeds;
}

/** The command line that repeats the run: its size, then every option that changes what it computes and
 * is not its default, in the order --help lists them. */
function commandOf(a) {
  const always = ['seeds', 'fresh', 'test', 'generations', 'races'];
  const how = ['workers', 'out', 'shard', 'merge', 'help'];
  return cli.commandLine('node cli/navigate.js', SPEC, a, { always, how });
}

module.exports = { SPEC, checkOptions, commandOf };
