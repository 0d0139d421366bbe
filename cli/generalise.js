#!/usr/bin/env node
/* cli/generalise.js — `npm run generalise`: do the drivers drive where they were never trained?
 * Trains each configuration (the paper's fixed list, fresh draws, the beyond-the-paper preset, …)
 * for N seeds with the paper's GA (150 cars, at most 75 generations, Table 2), then measures every
 * saved brain on held-out circuits and on held-out circuits of other families (FAMILIES),
 * diagnoses each failure (eval/diagnose.js), and drives the reference controllers on the same
 * circuits. Intervals are a bootstrap over the seeds. Writes report.md (cli/generalisereport.js),
 * report.json and the brains into the folder it names. Node-only.
 */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const cli = require('./flags.js');
const shards = require('./shards.js');
const nodeio = require('./nodeio.js');
const network = require('../network.js');
const stats = require('../eval/stats.js');
const diagnose = require('../eval/diagnose.js');
const references = require('../eval/references.js');
const { measureBrain, finishedAcross } = require('../eval/measure.js');
const { trainToStop } = require('./trainrun.js');
const { markdown, cityRows, show: f } = require('./generalisereport.js');
const { CONFIGS, DEFAULT_CONFIGS, trainerOptions } = require('./generaliseconfigs.js');

// held-out circuit families, each on the pool's seeds (trackgen.FAMILIES): name → how the report names it
const FAMILIES = Object.freeze({
  dense: { column: 'dense', about: 'obstacle-dense' },
  three: { column: '3-lane', about: '3-lane' },
  traffic: { column: 'traffic', about: 'with traffic' },
});
const SHIPPED = ['oval', 'scurves', 'hairpins', 'obstacles', 'highway']; // each seed's brain on each: finished?

const SPEC = [
  { name: 'seeds', type: 'int', def: 10, min: 1, max: 1000, help: 'training runs per configuration (seeds 1..N)' },
  {
    name: 'configs',
    type: 'string',
    def: DEFAULT_CONFIGS,
    help: `configurations, comma-separated: ${Object.keys(CONFIGS).join(', ')}`,
  },
  { name: 'generations', type: 'int', def: 75, min: 1, max: 1000, help: "generation cap (the paper's 75)" },
  { name: 'test', type: 'int', def: 30, min: 1, max: 10000, help: 'held-out circuits (and as many of each family)' },
  {
    name: 'pool',
    type: 'string',
    def: 'test',
    choices: ['test', 'validation'],
    help: 'the held-out pool: validation for design choices, test only for the final report',
  },
  { name: 'workers', type: 'int', def: os.cpus().length, min: 1, help: 'worker threads per training run' },
  { name: 'out', type: 'string', def: path.join('reports', 'generalise'), help: 'folder for the report and brains' },
  {
    name: 'city',
    type: 'string',
    def: path.join('reports', 'city', 'report.json'),
    help: "npm run city's report.json, whose city rows the report repeats with intervals across seeds ('' for none)",
  },
  { name: 'json', type: 'bool', help: 'progress as JSON lines' },
  ...shards.SPEC,
  { name: 'help', type: 'bool', help: 'show this help' },
];

/** Trains config c with seed k and measures the saved brain. */
async function runSeed(c, k, pools, generations) {
  const roads = nodeio.expandTracks(c.tracks).map((t) => nodeio.loadTrack(t));
  const opts = trainerOptions(c, k, generations);
  const t0 = Date.now();
  let { tr, best, brain } = await trainToStop(roads, opts, pools.workers);
  let stages = tr.generation;
  if (c.then) {
    const next = Object.assign({}, opts, c.then, { initGenome: Array.from(best.genome) });
    ({ tr, best, brain } = await trainToStop(roads, next, pools.workers));
    stages += tr.generation;
  }
  const seconds = (Date.now() - t0) / 1000;
  const last = c.then ? Object.assign({}, opts, c.then) : opts; // the options of the stage that made the brain
  const b = brain(best.genome);
  const measured = measureBrain(b, pools.test);
  const test = measured.summary;
  const families = {};
  for (const fam of Object.keys(FAMILIES)) families[fam] = measureBrain(b, pools.families[fam]).summary;
  const shipped = measureBrain(b, pools.shipped).perTrack.map((t) => t.status);
  const diag = diagnose.diagnoseBrain(b, pools.test);
  return {
    seed: k,
    generations: stages, // both stages' generations for a two-stage configuration
    stopReason: tr.stopped,
    seconds,
    carSteps: tr.history.reduce((s, h) => s + h.carSteps, 0),
    test,
    statuses: measured.perTrack.map((t) => t.status), // per held-out circuit, in order
    families, // per held-out family: its summary
    shipped, // per shipped track (SHIPPED), in order
    causes: diag.counts,
    failures: diag.runs.filter((r) => r.cause !== 'finished'),
    brain: network.toJSON(b.net, b.genome, { sensor: b.meta.sensor, seed: k, options: last, createdBy: 'generalise' }),
  };
}

const KEYS = ['finishRate', 'collisionAvoidance', 'successRate', 'navigationScore', 'efficiency'];

/** Per configuration: every key's bootstrap over the seeds (test pool), each family's finish rate,
 * the failure causes summed over the seeds. */
function aggregate(runs) {
  const agg = {};
  const present = (v) => v !== null && v !== undefined; // a seed that met no block has no avoidance
  for (const k of KEYS) agg[k] = stats.bootstrapMean(runs.map((r) => r.test[k]).filter(present), 7);
  agg.finishAcrossRoutes = finishedAcross(runs.map((r) => r.statuses), 7); // every seed drives the same circuits
  agg.familyFinish = {};
  for (const fam of Object.keys(FAMILIES))
    agg.familyFinish[fam] = stats.bootstrapMean(runs.map((r) => r.families[fam].finishRate), 7);
  agg.shippedFinished = SHIPPED.map((t, i) => runs.filter((r) => r.shipped[i] === 'finished').length);
  agg.minFinish = Math.min(...runs.map((r) => r.test.finishRate));
  agg.causes = {};
  for (const r of runs) for (const [c, v] of Object.entries(r.causes)) agg.causes[c] = (agg.causes[c] || 0) + v;
  agg.seconds = stats.mean(runs.map((r) => r.seconds));
  agg.carSteps = stats.mean(runs.map((r) => r.carSteps));
  return agg;
}

function referenceRows(test, families) {
  const on = references.measureAll(test, { seed: 1 });
  const off = {};
  for (const fam of Object.keys(FAMILIES)) off[fam] = references.measureAll(families[fam], { seed: 1 });
  const out = {};
  for (const n of references.NAMES) {
    const familyFinish = {};
    for (const fam of Object.keys(FAMILIES)) familyFinish[fam] = off[fam][n].summary.finishRate;
    out[n] = Object.assign({}, on[n].summary, { familyFinish });
  }
  return out;
}

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    const usage = 'node cli/generalise.js [--seeds N] [--configs fixed,fresh,…] [--pool test|validation]';
    process.stdout.write(cli.help('generalise.js — how the drivers do where they never trained', usage, SPEC));
    return 0;
  }
  const names = a.configs.split(',').map((s) => s.trim()).filter(Boolean);
  if (!names.length) throw new cli.UsageError('--configs names no configuration');
  for (const n of names) if (!CONFIGS[n]) throw new cli.UsageError(`--configs: no configuration ${JSON.stringify(n)}`);
  nodeio.checkWritable(path.join(a.out, 'report.json'));
  const testNames = nodeio.expandTracks(`${a.pool}:${a.test}`);
  const familyNames = {};
  for (const fam of Object.keys(FAMILIES)) familyNames[fam] = testNames.map((t) => t.replace(/^gen-/, `${fam}-`));
  const pools = {
    workers: a.workers,
    test: testNames.map((t) => nodeio.loadTrack(t)),
    families: {},
    shipped: SHIPPED.map((t) => nodeio.loadTrack(t)),
  };
  for (const fam of Object.keys(FAMILIES)) pools.families[fam] = familyNames[fam].map((t) => nodeio.loadTrack(t));
  const t0 = Date.now();
  const units = names.flatMap((n) => Array.from({ length: a.seeds }, (_, k) => `${n} seed ${k + 1}`));
  const all = await shards.runUnits(a, 'generalise.js', units, async (unit, i) => {
    const n = names[Math.floor(i / a.seeds)];
    const k = (i % a.seeds) + 1;
    const r = await runSeed(CONFIGS[n], k, pools, a.generations);
    const line = { config: n, seed: k, finished: r.test.finishRate, avoidance: r.test.collisionAvoidance };
    const text = `${n} seed ${k}: finished ${f(r.test.finishRate)} %, avoidance ${f(r.test.collisionAvoidance)} %`;
    process.stdout.write(a.json ? JSON.stringify(line) + '\n' : `${text} (${f(r.seconds, 0)} s)\n`);
    return r;
  });
  if (all === null) return 0; // a shard: its runs are written, the report is the merge's
  const runs = Object.fromEntries(names.map((n, j) => [n, all.slice(j * a.seeds, (j + 1) * a.seeds)]));
  const rep = {
    date: new Date().toISOString().slice(0, 10),
    machine: `${os.cpus()[0].model.trim()} (${os.cpus().length} cores), Node ${process.version}`,
    command: cli.commandText(argv.length ? 'npm run generalise --' : 'npm run generalise', argv),
    wallS: (Date.now() - t0) / 1000,
    seeds: a.seeds,
    generations: a.generations,
    pool: a.pool,
    testTracks: testNames,
    families: FAMILIES,
    familyTracks: familyNames,
    shippedTracks: SHIPPED,
    configs: Object.fromEntries(names.map((n) => [n, CONFIGS[n]])),
    aggregates: Object.fromEntries(names.map((n) => [n, aggregate(runs[n])])),
    references: referenceRows(pools.test, pools.families),
    city: a.city ? cityRows(a.city) : null,
    runs,
  };
  writeReport(a.out, rep);
  if (!a.json) process.stdout.write(`\n${markdown(rep)}\nwritten to ${path.join(a.out, 'report.md')}\n`);
  return 0;
}

/** report.md, report.json (without the brains) and brains/CONFIG-seedK.json. */
function writeReport(out, rep) {
  fs.mkdirSync(path.join(out, 'brains'), { recursive: true });
  for (const [n, list] of Object.entries(rep.runs))
    for (const r of list) {
      const file = path.join(out, 'brains', `${n}-seed${r.seed}.json`);
      nodeio.writeFileAtomic(file, JSON.stringify(r.brain) + '\n');
    }
  const withoutBrain = (r) => Object.assign({}, r, { brain: undefined });
  const runs = Object.fromEntries(Object.entries(rep.runs).map(([n, l]) => [n, l.map(withoutBrain)]));
  const slim = Object.assign({}, rep, { runs });
  nodeio.writeFileAtomic(path.join(out, 'report.json'), JSON.stringify(slim, null, 1) + '\n');
  nodeio.writeFileAtomic(path.join(out, 'report.md'), markdown(rep));
}

cli.runMain(module, 'generalise.js', main);

module.exports = { CONFIGS, SPEC, aggregate, main };
