#!/usr/bin/env node
/* cli/compare.js — `npm run compare`: is the paper's GA faster than the alternatives? Every optimizer
 * of optimizers.js and behaviour cloning (bc.js), on the same network, tracks and metrics, for
 * several seeds, at a matched budget of environment steps and, separately, of wall-clock time.
 * Writes report.md, report.json and curves.svg into the folder it names. Node-only.
 */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const stats = require('../eval/stats.js');
const optimizers = require('../optimizers/index.js');
const experiment = require('./experiment.js');
const { seriesSvg } = require('../eval/svgchart.js');

const SPEC = [
  {
    name: 'optimizers',
    type: 'string',
    def: optimizers.NAMES.join(','),
    help: `which (${optimizers.NAMES.join(', ')})`,
  },
  { name: 'seeds', type: 'int', def: 10, min: 1, help: 'runs per optimizer and budget (seeds 1..N)' },
  { name: 'tracks', type: 'string', def: nodeio.DEFAULT_CURRICULUM.join(','), help: 'training tracks' },
  { name: 'test', type: 'int', def: 10, min: 1, help: 'held-out circuits for the final metrics' },
  { name: 'steps', type: 'number', def: 8e6, min: 1e4, help: 'environment-step budget per run (car-steps)' },
  {
    name: 'seconds',
    type: 'number',
    def: 4,
    min: 0,
    help: 'wall-clock budget per run in the second comparison (0 = skip it)',
  },
  { name: 'workers', type: 'int', def: os.cpus().length, min: 1, help: 'worker threads per run' },
  { name: 'out', type: 'string', def: path.join('reports', 'compare'), help: 'folder for the report' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

const COLORS = {
  ga: '#d62728',
  'simple-ga': '#ff7f0e',
  'openai-es': '#2ca02c',
  'cma-es': '#1f77b4',
  random: '#7f7f7f',
  bc: '#9467bd',
};
const f1 = (v, d = 1) => (v === null || v === undefined || Number.isNaN(v) ? '–' : v.toFixed(d));

function summarizeGroup(runs) {
  const k = runs.reduce((s, r) => s + r.heldOut.checkpoints, 0);
  const n = runs.reduce((s, r) => s + r.heldOut.totalCheckpoints, 0);
  const fin = runs.reduce((s, r) => s + Math.round(r.heldOut.outcomes.finished * r.heldOut.episodes), 0);
  const eps = runs.reduce((s, r) => s + r.heldOut.episodes, 0);
  const av = runs.reduce((s, r) => s + r.heldOut.avoided, 0);
  const en = runs.reduce((s, r) => s + r.heldOut.encounters, 0);
  const reach = (x) => {
    const hits = runs.map((r) => experiment.toReach(r.curve, x)).filter(Boolean);
    return {
      reached: hits.length,
      of: runs.length,
      medianSteps: hits.length
        ? stats.quantile(
            hits.map((h) => h.steps),
            0.5,
          )
        : null,
      medianSeconds: hits.length
        ? stats.quantile(
            hits.map((h) => h.seconds),
            0.5,
          )
        : null,
    };
  };
  return {
    success: stats.wilson(k, n),
    successSeeds: stats.bootstrapMean(
      runs.map((r) => r.heldOut.successRate),
      3,
    ),
    finished: stats.wilson(fin, eps),
    avoidance: stats.wilson(av, en),
    reach50: reach(50),
    reach90: reach(90),
    envSteps: stats.quantile(
      runs.map((r) => r.envSteps),
      0.5,
    ),
    seconds: stats.quantile(
      runs.map((r) => r.seconds),
      0.5,
    ),
  };
}

function markdown(rep) {
  const L = [`# Does the GA converge faster? — ${rep.date}`, ''];
  L.push(
    `${rep.options.seeds} seeds per optimizer, the [8-10-2] network, training on ${rep.trainTracks.join(', ')}, final metrics on ${rep.testTracks.length} held-out circuits (${rep.testTracks[0]} …). Machine: ${rep.machine}; ${rep.options.workers} workers per run; wall time ${rep.wallS.toFixed(0)} s; \`${rep.command}\`.`,
    '',
  );
  for (const b of rep.budgets) {
    L.push(`## Budget: ${b.label}`, '');
    L.push(
      '| optimizer | held-out success % (Wilson) | over seeds (bootstrap) | routes finished % | collision avoidance % | reached 50 % training success: runs, median steps, s | reached 90 % | P(GA beats it) on held-out success |',
    );
    L.push('|---|---:|---:|---:|---:|---:|---:|---:|');
    for (const [name, g] of Object.entries(b.groups)) {
      const w = (x) => (x.p === null ? '–' : `${f1(100 * x.p)} [${f1(100 * x.lo)}, ${f1(100 * x.hi)}]`);
      const r = (x) =>
        `${x.reached}/${x.of}${x.reached ? `, ${Math.round(x.medianSteps).toLocaleString('en-US')}, ${f1(x.medianSeconds)}` : ''}`;
      L.push(
        `| ${name} | ${w(g.success)} | ${f1(g.successSeeds.mean)} [${f1(g.successSeeds.lo)}, ${f1(g.successSeeds.hi)}] | ${w(g.finished)} | ${w(g.avoidance)} | ${r(g.reach50)} | ${r(g.reach90)} | ${name === 'ga' ? '–' : f1(b.pGaBeats[name], 2)} |`,
      );
    }
    L.push('');
  }
  L.push(
    "Training success = the mean over the training tracks of the share of checkpoints passed by the generation's best car (so random search, which keeps its best, can still reach a threshold). Behaviour cloning spends environment steps only on recording the expert; its training is backpropagation on those samples.",
    '',
  );
  L.push('![curves](curves.svg)', '');
  return L.join('\n') + '\n';
}

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    process.stdout.write(cli.help('compare.js — the GA against the baselines', 'node cli/compare.js [options]', SPEC));
    return 0;
  }
  const names = a.optimizers.split(',').map((x) => x.trim());
  for (const nm of names) if (!optimizers.NAMES.includes(nm)) throw new cli.UsageError(`--optimizers: unknown "${nm}"`);
  const trainNames = nodeio.expandTracks(a.tracks);
  const testNames = nodeio.expandTracks(`test:${a.test}`);
  const roads = trainNames.map((t) => nodeio.loadTrack(t));
  const testRoads = testNames.map((t) => nodeio.loadTrack(t));
  const budgets = [
    { key: 'steps', label: `${a.steps.toLocaleString('en-US')} environment steps per run`, budgetSteps: a.steps },
  ];
  if (a.seconds > 0)
    budgets.push({ key: 'seconds', label: `${a.seconds} s of wall-clock time per run`, budgetSeconds: a.seconds });
  const t0 = Date.now();
  const total = budgets.length * names.length * a.seeds;
  let done = 0;
  const out = {
    date: new Date().toISOString().slice(0, 10),
    machine: `${os.cpus()[0].model.trim()} (${os.cpus().length} cores), Node ${process.version}`,
    command: `node cli/compare.js ${argv.join(' ')}`.trim(),
    options: { seeds: a.seeds, workers: a.workers, steps: a.steps, seconds: a.seconds },
    trainTracks: trainNames,
    testTracks: testNames,
    budgets: [],
  };
  for (const b of budgets) {
    const runs = {};
    for (const nm of names) {
      runs[nm] = [];
      for (let seed = 1; seed <= a.seeds; seed++) {
        const r = await experiment.run(roads, testRoads, {
          optimizer: nm,
          seed,
          budgetSteps: b.budgetSteps,
          budgetSeconds: b.budgetSeconds,
          workers: a.workers,
        });
        runs[nm].push(r);
        done++;
        const el = (Date.now() - t0) / 1000;
        process.stdout.write(
          `${b.key} budget · ${nm} seed ${seed}/${a.seeds}: held-out success ${r.heldOut.successRate.toFixed(1)} %, ${r.envSteps.toLocaleString('en-US')} steps, ${r.seconds.toFixed(1)} s  (${done}/${total}, elapsed ${cli.duration(el)}, ETA ≤${cli.duration((el / done) * (total - done))})\n`,
        );
      }
    }
    const groups = {};
    const pGaBeats = {};
    for (const nm of names) groups[nm] = summarizeGroup(runs[nm]);
    if (runs.ga)
      for (const nm of names)
        if (nm !== 'ga')
          pGaBeats[nm] = experiment.probabilityBeats(
            runs.ga.map((r) => r.heldOut.successRate),
            runs[nm].map((r) => r.heldOut.successRate),
          );
    out.budgets.push({
      key: b.key,
      label: b.label,
      groups,
      pGaBeats,
      runs: Object.fromEntries(
        Object.entries(runs).map(([k, v]) => [
          k,
          v.map((r) => ({
            curve: r.curve,
            envSteps: r.envSteps,
            seconds: r.seconds,
            heldOut: r.heldOut,
            genome: Array.from(r.genome),
          })),
        ]),
      ),
    });
  }
  out.wallS = (Date.now() - t0) / 1000;
  fs.mkdirSync(a.out, { recursive: true });
  nodeio.writeFileAtomic(path.join(a.out, 'report.json'), JSON.stringify(out) + '\n');
  nodeio.writeFileAtomic(path.join(a.out, 'report.md'), markdown(out));
  const sb = out.budgets[0];
  const grid = Array.from({ length: 41 }, (_, k) => (a.steps * k) / 40);
  const series = (key) =>
    names.map((nm) => ({
      label: nm,
      color: COLORS[nm],
      runs: sb.runs[nm].map((r) => grid.map((x) => experiment.valueAt(r.curve, key, 'steps', x))),
    }));
  nodeio.writeFileAtomic(
    path.join(a.out, 'curves.svg'),
    seriesSvg(
      [
        { title: 'best fitness so far', series: series('best') },
        { title: 'training success of the best car so far (%)', series: series('success') },
      ],
      grid.map((x) => `${(x / 1e6).toFixed(1)}M`),
      'environment steps (car-steps)',
      `Convergence against environment steps, median and interquartile band over ${a.seeds} seeds`,
    ),
  );
  process.stdout.write(`\n${markdown(out)}\nwritten to ${path.join(a.out, 'report.md')}, report.json, curves.svg\n`);
  return 0;
}

if (require.main === module) {
  main(process.argv.slice(2)).then(
    (c) => {
      process.exitCode = c;
    },
    (e) => {
      process.stderr.write(`compare.js: ${e.message}\n`);
      process.exitCode = e instanceof cli.UsageError ? 2 : 1;
    },
  );
}

module.exports = { summarizeGroup, markdown };
