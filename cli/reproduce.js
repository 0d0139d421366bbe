#!/usr/bin/env node
/* cli/reproduce.js — `npm run reproduce`: the paper protocol (150 cars, a 75-generation cap,
 * Table 2 defaults) for several seeds, then Table 3's metrics of the initial and the final
 * controller on held-out circuits, with 95 % intervals across seeds, beside the paper's numbers.
 * Writes report.md, report.json and convergence.svg into the folder it names. Node-only.
 */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const cli = require('./flags.js');
const shards = require('./shards.js');
const nodeio = require('./nodeio.js');
const { trainToStop } = require('./trainrun.js');
const stats = require('../eval/stats.js');
const { measureBrain } = require('../eval/measure.js');
const references = require('../eval/references.js');
const { convergenceSvg } = require('../eval/svgchart.js');

const SPEC = [
  { name: 'seeds', type: 'int', def: 10, min: 1, help: 'training runs (seeds 1..N)' },
  { name: 'workers', type: 'int', def: os.cpus().length, min: 1, help: 'worker threads per training run' },
  {
    name: 'train',
    type: 'string',
    def: `${nodeio.DEFAULT_CURRICULUM.join(',')},train:8`,
    help: 'training curriculum (names, gen-SEED, train:N)',
  },
  {
    name: 'fresh',
    type: 'int',
    def: 0,
    min: 0,
    max: 1000,
    help: 'beyond the paper: also N training circuits drawn afresh every generation (eval/curriculum.js)',
  },
  { name: 'test', type: 'int', def: 30, min: 1, help: 'held-out circuits for the metrics (and as many dense ones)' },
  {
    name: 'pool',
    type: 'string',
    def: 'test',
    choices: ['test', 'validation'],
    help: 'the held-out pool measured: validation for design choices, test only for the final report',
  },
  { name: 'generations', type: 'int', def: 75, min: 1, help: 'generation cap' },
  { name: 'population', type: 'int', def: 150, min: 2, help: 'population size' },
  {
    name: 'out',
    type: 'string',
    def: path.join('reports', 'latest'),
    help: 'folder for report.md, report.json and convergence.svg',
  },
  { name: 'json', type: 'bool', help: 'progress as JSON lines' },
  ...shards.SPEC,
  { name: 'help', type: 'bool', help: 'show this help' },
];

/** Table 3 as the paper gives it; null = no "initial" value reported. */
const PAPER = {
  successRate: { label: 'Success rate (Eq. 16)', unit: '%', initial: 34.2, final: 91.7 },
  navigationScore: { label: 'Navigation score (Eq. 17)', unit: '', initial: 0.412, final: 0.893 },
  efficiency: { label: 'Efficiency (Eq. 18)', unit: '%', initial: 52.3, final: 87.4 },
  completionTimeS: { label: 'Completion time', unit: 's', initial: null, final: 127.3 },
  pathDeviation: { label: 'Path deviation', unit: '%', initial: null, final: 12.3 },
  collisionAvoidance: { label: 'Collision avoidance rate', unit: '%', initial: null, final: 96.8 },
  trackAdaptation: { label: 'Track adaptation success', unit: '%', initial: null, final: 89.3 },
  obstacleResponseS: { label: 'Average obstacle response', unit: 's', initial: null, final: 0.42 },
};

/** Across-seed aggregate of one metric, the headline: the mean of the seeds' own values with a
 * percentile bootstrap over the seeds (seeds, not checkpoints, are the independent trials). For
 * rates, `pooled`: a Wilson interval on the counts pooled over the seeds, kept as a second figure. */
function aggregate(evals, key) {
  const values = evals.map((e) => e.summary[key]).filter((v) => v !== null && v !== undefined);
  const b = values.length ? stats.bootstrapMean(values, 7) : { mean: null, lo: null, hi: null };
  const out = { value: b.mean, lo: b.lo, hi: b.hi, method: `bootstrap over ${values.length} seeds` };
  const counts = {
    successRate: (s) => [s.checkpoints, s.totalCheckpoints],
    collisionAvoidance: (s) => [s.avoided, s.encounters],
    finishRate: (s) => [Math.round(s.outcomes.finished * s.episodes), s.episodes],
  }[key];
  if (counts) {
    const k = evals.reduce((t, e) => t + counts(e.summary)[0], 0);
    const n = evals.reduce((t, e) => t + counts(e.summary)[1], 0);
    const w = stats.wilson(k, n);
    const pct = (v) => (v === null ? null : 100 * v);
    const what = { successRate: 'checkpoints', collisionAvoidance: 'encounters', finishRate: 'episodes' }[key];
    out.pooled = { value: pct(w.p), lo: pct(w.lo), hi: pct(w.hi), method: `Wilson, ${k}/${n} ${what}` };
  }
  return out;
}

/** measureBrain on the test roads, with track adaptation: success on the unseen family. */
function measureWithAdaptation(brain, testRoads, adaptRoads) {
  const r = measureBrain(brain, testRoads);
  r.summary.trackAdaptation = measureBrain(brain, adaptRoads).summary.successRate;
  return r;
}

async function trainSeed(seed, a, roads, testRoads, adaptRoads, progress) {
  const opts = { seed, populationSize: a.population, maxGenerations: a.generations, fresh: a.fresh };
  const { tr, best, initial, brain } = await trainToStop(roads, opts, a.workers, progress);
  const finalBestFitness = tr.history.reduce((m, h) => Math.max(m, h.best), -Infinity);
  return {
    seed,
    generations: tr.generation,
    stopReason: tr.stopped,
    convergenceGeneration:
      tr.history.findIndex((h) => h.best >= finalBestFitness - 0.05 * Math.abs(finalBestFitness)) + 1,
    history: tr.history.map((h) => ({ best: h.best, mean: h.mean, maxProgressPx: h.maxProgressPx })),
    initial: measureWithAdaptation(brain(initial), testRoads, adaptRoads),
    final: measureWithAdaptation(brain(best.genome), testRoads, adaptRoads),
    finalGenome: Array.from(best.genome),
  };
}

const fmt = (v, unit) =>
  v === null || v === undefined || Number.isNaN(v) ? '–' : unit === '' ? v.toFixed(3) : v.toFixed(1);
const cell = (m, unit) =>
  m.value === null || m.value === undefined ? '–' : `${fmt(m.value, unit)} [${fmt(m.lo, unit)}, ${fmt(m.hi, unit)}]`;

function markdown(rep) {
  const L = [];
  L.push(`# Reproduction of Table 3 — ${rep.date}`, '');
  const seeds = rep.seeds.map((s) => s.seed).join(', ');
  const each = `each ${rep.options.population} cars, at most ${rep.options.generations} generations, Table 2 defaults`;
  const fresh = rep.options.fresh ? `, plus ${rep.options.fresh} circuits drawn afresh every generation` : '';
  L.push(`${rep.seeds.length} training runs (seeds ${seeds}), ${each}, on ${rep.trainTracks.join(', ')}${fresh}.`);
  L.push(
    `Metrics of each run's initial controller (the best of generation 1) and final controller (train.js's saved ` +
      `brain) on ${rep.testTracks.length} held-out procedural circuits (${rep.testTracks[0]} … ` +
      `${rep.testTracks[rep.testTracks.length - 1]}, seeds never trained on). Mean and 95 % interval across seeds: ` +
      `a percentile bootstrap over the seeds' own values, for every metric (docs/results.md defines each).`,
    '',
  );
  L.push(`Machine: ${rep.machine}. Wall time: ${rep.wallS.toFixed(0)} s. Command: \`${rep.command}\`.`, '');
  const refs = rep.references || {};
  const names = Object.keys(refs);
  const head = `| metric | paper initial | ours initial | paper final | ours final | ${names.join(' | ')} |`;
  L.push(head, `|---|---:|---:|---:|---:|${names.map(() => '---:|').join('')}`);
  const refCells = (k, unit) => names.map((n) => fmt(refs[n][k], unit)).join(' | ');
  for (const [k, p] of Object.entries(PAPER)) {
    L.push(
      `| ${p.label}${p.unit ? ` (${p.unit})` : ''} | ${p.initial === null ? '–' : p.initial} | ` +
        `${cell(rep.initial[k], p.unit)} | ${p.final} | ${cell(rep.final[k], p.unit)} | ${refCells(k, p.unit)} |`,
    );
  }
  const finished = `${cell(rep.initial.finishRate, '%')} | – | ${cell(rep.final.finishRate, '%')}`;
  L.push(`| Routes finished (%) | – | ${finished} | ${refCells('finishRate', '%')} |`, '');
  L.push(
    'The last columns are the reference controllers on the same circuits (eval/references.js): a parked car, a ' +
      'random brain, a lane follower blind to obstacles, the privileged expert. Track adaptation is the success ' +
      'rate on as many obstacle-dense circuits (a generator setting never trained on). The same final rates on ' +
      'counts pooled over the seeds (Wilson intervals, which treat every checkpoint or encounter as independent):',
    '',
  );
  const sr = rep.final.successRate;
  const half = (sr.hi - sr.lo) / 2;
  const need = Math.ceil(rep.seeds.length * (half / 3) ** 2);
  const enough = half <= 3 ? 'within the aim of ±3 points' : `short of ±3 points, which needs about ${need} seeds`;
  L.push(`The final success interval is ±${half.toFixed(1)} points over ${rep.seeds.length} seeds: ${enough}.`, '');
  const pooled = (k) => cell(rep.final[k].pooled || {}, '%');
  L.push(
    `success rate ${pooled('successRate')} %, collision avoidance ${pooled('collisionAvoidance')} %, routes ` +
      `finished ${pooled('finishRate')} %.`,
    '',
  );
  L.push('Outcomes of the final controllers on the held-out circuits (share of episodes):', '');
  const o = rep.finalOutcomes;
  L.push(
    `finished ${(100 * o.finished).toFixed(1)} %, crashed ${(100 * o.crashed).toFixed(1)} %, off-road ` +
      `${(100 * o.offroad).toFixed(1)} %, timed out ${(100 * o.timeout).toFixed(1)} %.`,
    '',
  );
  L.push("Generations to convergence (first generation whose best fitness is within 5 % of the run's final best):", '');
  L.push(
    '| seed | generations run | stop | converged at | final success % | final finished % |',
    '|---:|---:|---|---:|---:|---:|',
  );
  for (const s of rep.seeds)
    L.push(
      `| ${s.seed} | ${s.generations} | ${s.stopReason} | ${s.convergenceGeneration} | ` +
        `${s.final.summary.successRate.toFixed(1)} | ${(100 * s.final.summary.outcomes.finished).toFixed(1)} |`,
    );
  L.push(
    '',
    `Median generation of convergence: ${stats.quantile(
      rep.seeds.map((s) => s.convergenceGeneration),
      0.5,
    )} (the paper: "full convergence by the 47th generation").`,
    '',
  );
  L.push('![convergence](convergence.svg)', '');
  return L.join('\n') + '\n';
}

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    const usage = 'node cli/reproduce.js [options]';
    process.stdout.write(cli.help('reproduce.js — Table 3 of the paper, measured', usage, SPEC));
    return 0;
  }
  const trainNames = nodeio.expandTracks(a.train);
  const testNames = nodeio.expandTracks(`${a.pool}:${a.test}`);
  for (const t of trainNames) if (testNames.includes(t)) throw new Error(`${t} is both a training and a test track`);
  nodeio.checkWritable(path.join(a.out, 'report.json')); // before the run, not after it
  const roads = trainNames.map((t) => nodeio.loadTrack(t));
  const testRoads = testNames.map((t) => nodeio.loadTrack(t));
  const adaptRoads = nodeio.expandTracks(`dense:${a.test}`).map((t) => nodeio.loadTrack(t));
  const refs = referenceRows(testRoads, adaptRoads);
  const t0 = Date.now();
  const seeds = Array.from({ length: a.seeds }, (_, k) => `seed ${k + 1}`);
  const runs = await shards.runUnits(a, 'reproduce.js', seeds, async (unit, i) => {
    const k = i + 1;
    const tick = (tr) => progress(a, k, tr, (Date.now() - t0) / 1000);
    const r = await trainSeed(k, a, roads, testRoads, adaptRoads, tick);
    if (a.json) return r;
    const success = `${r.initial.summary.successRate.toFixed(1)} % → ${r.final.summary.successRate.toFixed(1)} %`;
    const seed = `seed ${k}: ${r.generations} generations (${r.stopReason})`;
    process.stdout.write(`${process.stdout.isTTY ? '\n' : ''}${seed}; held-out success ${success}\n`);
    return r;
  });
  if (runs === null) return 0; // a shard: its runs are written, the report is the merge's
  const rep = report(a, argv, runs, trainNames, testNames, (Date.now() - t0) / 1000);
  rep.references = refs;
  fs.mkdirSync(a.out, { recursive: true });
  nodeio.writeFileAtomic(path.join(a.out, 'report.json'), JSON.stringify(rep, null, 1) + '\n');
  nodeio.writeFileAtomic(path.join(a.out, 'report.md'), markdown(rep));
  const series = (key) => runs.map((r) => r.history.map((h) => h[key]));
  const panels = [
    { title: 'best fitness', color: '#2e9d4c', runs: series('best') },
    { title: 'mean fitness', color: '#2f6fd0', runs: series('mean') },
    { title: 'maximum distance (px)', color: '#e08a00', runs: series('maxProgressPx') },
  ];
  const svg = convergenceSvg(panels, `Convergence over ${runs.length} seeds (Fig. 11)`);
  nodeio.writeFileAtomic(path.join(a.out, 'convergence.svg'), svg);
  if (!a.json) {
    const written = `written to ${path.join(a.out, 'report.md')}, report.json, convergence.svg`;
    process.stdout.write(`\n${markdown(rep)}\n${written}\n`);
  }
  return 0;
}

/** The reference controllers' summaries on the same roads (eval/references.js), each with its
 * track adaptation: { parked: summary, random, blind, expert }. */
function referenceRows(testRoads, adaptRoads) {
  const on = references.measureAll(testRoads, { seed: 1 });
  const unseen = references.measureAll(adaptRoads, { seed: 1 });
  return Object.fromEntries(
    references.NAMES.map((n) => [n, Object.assign(on[n].summary, { trackAdaptation: unseen[n].summary.successRate })]),
  );
}

/** The progress of seed k: a JSON line, a line redrawn on a terminal, or every 10th generation. */
function progress(a, k, tr, el) {
  const done = k - 1 + tr.generation / a.generations;
  const eta = (el / done) * (a.seeds - done);
  const best = tr.history[tr.history.length - 1].best.toFixed(1);
  const time = `elapsed ${cli.duration(el)}  ETA ≤${cli.duration(eta)}`;
  const line = `seed ${k}/${a.seeds}  generation ${tr.generation}  best ${best}  ${time}`;
  if (a.json) process.stdout.write(JSON.stringify({ seed: k, generation: tr.generation, elapsedS: el }) + '\n');
  else if (process.stdout.isTTY) process.stdout.write(`\r\x1b[2K${line}`);
  else if (tr.generation % 10 === 0 || tr.stopped) process.stdout.write(`${line}\n`);
}

/** report.json: the table's aggregates, the spread over seeds, outcomes, and every seed's run. */
function report(a, argv, runs, trainNames, testNames, wallS) {
  const keys = [...Object.keys(PAPER), 'finishRate'];
  const agg = (which) => {
    const of = (k) => aggregate(runs.map((r) => r[which]), k === 'trackAdaptation' ? 'trackAdaptation' : k);
    return Object.fromEntries(keys.map((k) => [k, of(k)]));
  };
  const finals = runs.flatMap((r) => r.final.perTrack);
  const share = (k) => finals.filter((m) => m.status === k).length / finals.length;
  return {
    date: new Date().toISOString().slice(0, 10),
    machine: `${os.cpus()[0].model.trim()} (${os.cpus().length} cores), Node ${process.version}`,
    command: cli.commandText('node cli/reproduce.js', argv),
    wallS,
    options: {
      seeds: a.seeds,
      population: a.population,
      generations: a.generations,
      workers: a.workers,
      fresh: a.fresh,
    },
    trainTracks: trainNames,
    testTracks: testNames,
    paper: PAPER,
    initial: agg('initial'),
    final: agg('final'),
    finalOutcomes: Object.fromEntries(['finished', 'crashed', 'offroad', 'timeout'].map((k) => [k, share(k)])),
    seeds: runs.map((r) => ({
      seed: r.seed,
      generations: r.generations,
      stopReason: r.stopReason,
      convergenceGeneration: r.convergenceGeneration,
      history: r.history,
      initial: r.initial,
      final: r.final,
      finalGenome: r.finalGenome,
    })),
  };
}

cli.runMain(module, 'reproduce.js', main);

module.exports = { PAPER, aggregate, markdown };
