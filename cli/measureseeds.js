#!/usr/bin/env node
/* cli/measureseeds.js — `npm run measure-seeds`: the brains of a run's seeds (PREFIX-1.json … PREFIX-N.json, as
 * `npm run city`, `npm run navigate` and `npm run generalise` write them) on the same held-out places, each brain
 * alone: finished % per seed, the mean with its 95 % interval across the seeds and across the seeds and the routes
 * (eval/stats.js bootstrapSeedsRoutes), beside the reference controllers on the same routes; with --back-out-turn
 * (beyond the paper) in a car that also backs out turning. Node-only.
 */
'use strict';
const fs = require('fs');
const os = require('os');
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const stats = require('../eval/stats.js');
const { measureBrain, finishedAcross } = require('../eval/measure.js');
const references = require('../eval/references.js');

const SPEC = [
  {
    name: 'brains',
    type: 'string',
    def: '',
    help: 'the brain files PREFIX-1.json … PREFIX-N.json, given as PREFIX (e.g. reports/city/adv-brain)',
  },
  { name: 'seeds', type: 'int', def: 10, min: 1, help: 'how many seeds: PREFIX-1.json … PREFIX-N.json' },
  {
    name: 'places',
    type: 'string',
    def: '',
    help: 'the held-out places, comma-separated track lists (e.g. helsinki:test:200,helsinki:heldout:200)',
  },
  {
    name: 'back-out-turn',
    type: 'bool',
    help:
      'beyond the paper: drive each brain (trained with emergency braking) in a car that also backs out turning ' +
      '(sensor.js backOut, backOutTurn), the reference controllers too',
  },
  { name: 'json', type: 'bool', help: 'print one JSON object instead of the table' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

const pct = (x) => (x === null ? '–' : x.toFixed(1));
const interval = (ci) => `[${pct(ci.lo)}, ${pct(ci.hi)}]`;

/** One place: each seed's brain alone on its routes, and the references on the same routes (finished %). */
function measurePlace(brains, place) {
  const roads = nodeio.expandTracks(place).map(nodeio.loadTrack);
  const measured = brains.map((b) => measureBrain(b, roads));
  const perSeed = measured.map((m) => m.summary.finishRate);
  const refs = references.measureAll(roads, { seed: 1, sensor: brains[0].meta.sensor });
  return {
    place,
    routes: roads.length,
    perSeed,
    seeds: stats.bootstrapMean(perSeed, 1),
    seedsAndRoutes: finishedAcross(measured.map((m) => m.perTrack.map((t) => t.status))),
    references: Object.fromEntries(Object.entries(refs).map(([k, v]) => [k, v.summary.finishRate])),
  };
}

function table(result) {
  const L = ['| place | routes | finished % | 95 % across seeds | across seeds and routes | per seed |'];
  L.push('| --- | ---: | ---: | ---: | ---: | --- |');
  for (const p of result.places) {
    const cells = [p.place, p.routes, pct(p.seeds.mean), interval(p.seeds), interval(p.seedsAndRoutes)];
    L.push(`| ${cells.concat(p.perSeed.map(pct).join(' · ')).join(' | ')} |`);
  }
  const refs = "The reference controllers on the same routes, in the first seed's car (its sensor, its brakes)";
  L.push('', `${refs}, finished %:`, '');
  for (const p of result.places) {
    const each = references.NAMES.map((n) => `${references.TITLES[n]} ${pct(p.references[n])}`).join(', ');
    L.push(`- ${p.place}: ${each}`);
  }
  return L.join('\n') + '\n';
}

/** --back-out-turn: brain b (from file) driven in a car that also backs out turning; its inputs are the same. A
 * brain without emergency braking is refused, naming the file: backing out is for a car the brakes hold. */
function backingOutTurning(b, file) {
  const s = b.meta.sensor || {};
  if (!s.emergencyBrake)
    throw new cli.UsageError(`--back-out-turn: ${file} has no emergency braking (sensor.emergencyBrake)`);
  b.meta = Object.assign({}, b.meta, { sensor: Object.assign({}, s, { backOut: true, backOutTurn: true }) });
}

function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    const usage = 'node cli/measureseeds.js --brains PREFIX [--seeds N] --places TRACKS,TRACKS';
    process.stdout.write(cli.help("measureseeds.js — a run's seeds on held-out places, two intervals", usage, SPEC));
    return 0;
  }
  if (!a.brains) throw new cli.UsageError('--brains: give the prefix of the brain files, e.g. reports/city/adv-brain');
  if (!a.places) throw new cli.UsageError('--places: give the held-out tracks, e.g. helsinki:test:200');
  const files = Array.from({ length: a.seeds }, (_, k) => `${a.brains}-${k + 1}.json`);
  const missing = files.find((f) => !fs.existsSync(f));
  if (missing) throw new cli.UsageError(`--brains ${a.brains} --seeds ${a.seeds}: there is no ${missing}`);
  const brains = files.map((f) => nodeio.readBrain(f));
  if (a['back-out-turn']) brains.forEach((b, k) => backingOutTurning(b, files[k]));
  const t0 = Date.now();
  const places = a.places.split(',').map((p) => measurePlace(brains, p.trim()));
  const machine = `${os.cpus()[0].model.trim()} (${os.cpus().length} cores) · Node ${process.version}`;
  const result = { brains: files, places, elapsedS: (Date.now() - t0) / 1000, machine };
  const turning = a['back-out-turn'] ? ', driven backing out turning' : '';
  if (a.json) process.stdout.write(JSON.stringify(result) + '\n');
  else process.stdout.write(`${a.seeds} seeds of ${a.brains}${turning}, each alone · ${machine}\n\n${table(result)}`);
  return 0;
}

cli.runMain(module, 'measureseeds.js', main);

module.exports = { SPEC, main, measurePlace };
