#!/usr/bin/env node
/* cli/ablate.js — `npm run ablate`: the paper's GA with one switch changed at a time (Table 2's grid
 * and each operator the paper credits), at a matched budget of environment steps, over several
 * seeds; the effect of each switch on held-out success, with a bootstrap interval of the
 * difference from the default. Writes report.md and report.json. Node-only.
 */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const cli = require('./flags.js');
const shards = require('./shards.js');
const nodeio = require('./nodeio.js');
const stats = require('../eval/stats.js');
const experiment = require('./experiment.js');

/** One switch each: [label, trainer options]. The first is the default (Table 2, Section 3.C). */
const VARIANTS = [
  ['default (tournament, two-point, p_c 0.7, adaptive μ, heavy tails, 3 elites, dropout, pop 150, [8-10-2])', {}],
  ['roulette selection', { selection: 'roulette' }],
  ['uniform crossover', { crossover: 'uniform' }],
  ['crossover probability 0.5', { crossoverProbability: 0.5 }],
  ['crossover probability 0.9', { crossoverProbability: 0.9 }],
  ['fixed mutation rate (no Eq. 11)', { adaptiveMutation: false }],
  ['no heavy-tailed jumps', { heavyTailProbability: 0 }],
  ['no elitism', { eliteFraction: 0 }],
  ['10 elites', { eliteFraction: 10 / 150 }],
  ['no dropout', { dropoutP: 0 }],
  ['with the Eq. 14–15 update', { fitnessUpdate: true }],
  ['population 30', { populationSize: 30 }],
  ['population 75', { populationSize: 75 }],
  ['[6-8-2] (6 rays)', { shape: [6, 8, 2], sensor: { rayCount: 6 } }],
  ['[9-12-2] (9 rays)', { shape: [9, 12, 2], sensor: { rayCount: 9 } }],
];

const SPEC = [
  { name: 'seeds', type: 'int', def: 5, min: 2, help: 'runs per variant (seeds 1..N)' },
  { name: 'steps', type: 'number', def: 6e6, min: 1e4, help: 'environment-step budget per run (car-steps)' },
  { name: 'tracks', type: 'string', def: nodeio.DEFAULT_CURRICULUM.join(','), help: 'training tracks' },
  { name: 'test', type: 'int', def: 10, min: 1, help: 'held-out circuits' },
  {
    name: 'only',
    type: 'string',
    def: '',
    help: 'comma-separated variant numbers to run (0 = default; all when empty)',
  },
  { name: 'workers', type: 'int', def: os.cpus().length, min: 1, help: 'worker threads per run' },
  { name: 'out', type: 'string', def: path.join('reports', 'ablate'), help: 'folder for the report' },
  ...shards.SPEC,
  { name: 'help', type: 'bool', help: 'show this help' },
];

const f1 = (v, d = 1) => (v === null || v === undefined ? '–' : v.toFixed(d));

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    const usage = 'node cli/ablate.js [options]';
    process.stdout.write(cli.help('ablate.js — one switch of the GA at a time', usage, SPEC));
    return 0;
  }
  const pick = a.only ? a.only.split(',').map(Number) : VARIANTS.map((_, k) => k);
  if (!pick.includes(0)) pick.unshift(0);
  const trainNames = nodeio.expandTracks(a.tracks);
  const testNames = nodeio.expandTracks(`test:${a.test}`);
  nodeio.checkWritable(path.join(a.out, 'report.json')); // before the run, not after it
  const roads = trainNames.map((t) => nodeio.loadTrack(t));
  const testRoads = testNames.map((t) => nodeio.loadTrack(t));
  const t0 = Date.now();
  const units = pick.flatMap((k) => Array.from({ length: a.seeds }, (_, s) => `variant ${k} seed ${s + 1}`));
  const all = await shards.runUnits(a, 'ablate.js', units, (unit, i) => {
    const k = pick[Math.floor(i / a.seeds)];
    return runOne(k, (i % a.seeds) + 1, a, roads, testRoads, t0);
  });
  if (all === null) return 0; // a shard: its runs are written, the report is the merge's
  const results = pick.map((k, j) => {
    const [label, options] = VARIANTS[k];
    return { k, label, options, runs: all.slice(j * a.seeds, (j + 1) * a.seeds) };
  });
  compareToDefault(results);
  const rep = {
    date: new Date().toISOString().slice(0, 10),
    machine: `${os.cpus()[0].model.trim()} (${os.cpus().length} cores), Node ${process.version}`,
    command: cli.commandText('node cli/ablate.js', argv),
    options: { seeds: a.seeds, steps: a.steps },
    trainTracks: trainNames,
    testTracks: testNames,
    wallS: (Date.now() - t0) / 1000,
    results,
  };
  const md = markdown(rep, a);
  fs.mkdirSync(a.out, { recursive: true });
  nodeio.writeFileAtomic(path.join(a.out, 'report.json'), JSON.stringify(rep, null, 1) + '\n');
  nodeio.writeFileAtomic(path.join(a.out, 'report.md'), md);
  process.stdout.write(`\n${md}\nwritten to ${path.join(a.out, 'report.md')}, report.json\n`);
  return 0;
}

/** Variant k on one seed: held-out success, finishes, best fitness, steps to 90 % training success. */
async function runOne(k, seed, a, roads, testRoads, t0) {
  const [label, opts] = VARIANTS[k];
  const options = { optimizer: 'ga', seed, budgetSteps: a.steps, workers: a.workers, trainer: opts };
  const r = await experiment.run(roads, testRoads, options);
  const elapsed = cli.duration((Date.now() - t0) / 1000);
  const result = `held-out success ${r.heldOut.successRate.toFixed(1)} %`;
  process.stdout.write(`${label} · seed ${seed}/${a.seeds}: ${result}  (elapsed ${elapsed})\n`);
  return {
    heldOut: r.heldOut.successRate,
    finished: r.heldOut.outcomes.finished * 100,
    best: r.curve[r.curve.length - 1].best,
    reach90: (experiment.toReach(r.curve, 90) || {}).steps || null,
  };
}

/** Each variant's mean held-out success, its effect against the default (variant 0), the median
 * best fitness and how many runs reached 90 % training success. */
function compareToDefault(results) {
  const base = results[0].runs;
  for (const r of results) {
    const held = r.runs.map((x) => x.heldOut);
    r.heldOut = stats.bootstrapMean(held, 5);
    r.effect = stats.bootstrapDiff(held, base.map((x) => x.heldOut), 9);
    r.bestFitness = stats.quantile(r.runs.map((x) => x.best), 0.5);
    const reached = r.runs.map((x) => x.reach90).filter((x) => x !== null);
    r.reach90 = { reached: reached.length, medianSteps: reached.length ? stats.quantile(reached, 0.5) : null };
  }
}

function markdown(rep, a) {
  const L = [
    `# Ablations of the paper's GA — ${rep.date}`,
    '',
    `${a.seeds} seeds per variant, ${a.steps.toLocaleString('en-US')} environment steps per run, training on ` +
      `${rep.trainTracks.join(', ')}, held-out success on ${rep.testTracks.length} circuits. Effect = mean held-out ` +
      `success minus the default's, with a 95 % bootstrap interval (seeds resampled in each group): an interval ` +
      `that excludes 0 is a real effect at this sample size. Machine: ${rep.machine}; wall time ` +
      `${rep.wallS.toFixed(0)} s; \`${rep.command}\`.`,
    '',
  ];
  L.push(
    '| variant | held-out success % (mean [95 %]) | effect vs default (points) | median best fitness | reached 90 % ' +
      'training success (runs, median steps) |',
    '|---|---:|---:|---:|---:|',
  );
  for (const r of rep.results) {
    const held = `${f1(r.heldOut.mean)} [${f1(r.heldOut.lo)}, ${f1(r.heldOut.hi)}]`;
    const effect = r.k === 0 ? '–' : `${f1(r.effect.diff)} [${f1(r.effect.lo)}, ${f1(r.effect.hi)}]`;
    const steps = r.reach90.medianSteps ? `, ${Math.round(r.reach90.medianSteps).toLocaleString('en-US')}` : '';
    L.push(`| ${r.label} | ${held} | ${effect} | ${f1(r.bestFitness)} | ${r.reach90.reached}/${a.seeds}${steps} |`);
  }
  return L.join('\n') + '\n';
}

cli.runMain(module, 'ablate.js', main);

module.exports = { VARIANTS };
