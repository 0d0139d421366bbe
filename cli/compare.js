#!/usr/bin/env node
/* cli/compare.js — `npm run compare`: is the paper's GA faster than the alternatives? Every optimizer
 * of optimizers.js, behaviour cloning (bc.js) and PPO (ppo.js), on the same network, tracks and
 * metrics, for several seeds, at a matched budget of environment steps and, separately, of
 * wall-clock time, with dense rewards (Eq. 7) and sparse ones (checkpoints and crashes only).
 * Writes report.md, report.json, curves.svg (training) and heldout.svg (held-out success along
 * the steps budget) into the folder it names. Node-only.
 */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const cli = require('./flags.js');
const shards = require('./shards.js');
const nodeio = require('./nodeio.js');
const stats = require('../eval/stats.js');
const optimizers = require('../optimizers/index.js');
const experiment = require('./experiment.js');
const references = require('../eval/references.js');
const { seriesSvg } = require('../eval/svgchart.js');

const SPEC = [
  {
    name: 'optimizers',
    type: 'string',
    def: optimizers.NAMES.join(','),
    help: `which (${optimizers.NAMES.join(', ')})`,
  },
  { name: 'seeds', type: 'int', def: 10, min: 1, help: 'runs per optimizer and budget (seeds 1..N)' },
  {
    name: 'rewards',
    type: 'string',
    def: 'dense,sparse',
    help: 'what is scored: dense (Eq. 7) and/or sparse (0.4·C − crash penalty); bc has no reward and runs once',
  },
  { name: 'tracks', type: 'string', def: nodeio.DEFAULT_CURRICULUM.join(','), help: 'training tracks' },
  { name: 'fresh', type: 'int', def: 0, min: 0, help: 'also N circuits drawn afresh for each generation / episode' },
  { name: 'test', type: 'int', def: 10, min: 1, help: 'held-out circuits for the final metrics' },
  { name: 'steps', type: 'number', def: 8e6, min: 0, help: 'environment-step budget per run (car-steps; 0 = skip it)' },
  {
    name: 'seconds',
    type: 'number',
    def: 4,
    min: 0,
    help: 'wall-clock budget per run in the second comparison (0 = skip it)',
  },
  { name: 'workers', type: 'int', def: os.cpus().length, min: 1, help: 'worker threads per run' },
  { name: 'out', type: 'string', def: path.join('reports', 'compare'), help: 'folder for the report' },
  ...shards.SPEC,
  { name: 'help', type: 'bool', help: 'show this help' },
];

const COLORS = {
  ga: '#d62728',
  'simple-ga': '#ff7f0e',
  'openai-es': '#2ca02c',
  'cma-es': '#1f77b4',
  random: '#7f7f7f',
  bc: '#9467bd',
  ppo: '#8c564b',
};
const REWARD_TITLES = { dense: 'dense rewards (Eq. 7)', sparse: 'sparse rewards (checkpoints and crashes)' };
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
  const held = `final metrics on ${rep.testTracks.length} held-out circuits (${rep.testTracks[0]} …)`;
  const drawn = ` + ${rep.options.fresh} circuits drawn afresh for each generation (PPO: each episode)`;
  const fresh = rep.options.fresh ? drawn : '';
  const trainOn = rep.trainTracks.join(', ') + fresh;
  const setup = `${rep.options.seeds} seeds per optimizer, the [8-10-2] network, training on ${trainOn}`;
  const workers = `${rep.options.workers} worker${rep.options.workers > 1 ? 's' : ''} per run`;
  const shardWalls = rep.shardWallS && rep.shardWallS.map((w) => w.toFixed(0)).join(', ');
  const wall = shardWalls ? `${rep.shardWallS.length} shards of ${shardWalls} s` : `${rep.wallS.toFixed(0)} s`;
  const cost = `${workers}; wall time ${wall}; \`${rep.command}\``;
  L.push(`${setup}, ${held}. Machine: ${rep.machine}; ${cost}.`, '');
  for (const b of rep.budgets) {
    L.push(`## Budget: ${b.label}`, '');
    L.push(
      '| optimizer | held-out success % (Wilson) | over seeds (bootstrap) | routes finished % | collision avoidance ' +
        '% | reached 50 % training success: runs, median steps, s | reached 90 % | P(GA beats it) on held-out ' +
        'success |',
    );
    L.push('|---|---:|---:|---:|---:|---:|---:|---:|');
    for (const [name, g] of Object.entries(b.groups)) L.push(groupRow(name, g, b));
    for (const [name, s] of Object.entries(rep.references || {})) L.push(referenceRow(name, s));
    if (b.budget === 'steps') L.push(...heldOutTable(b, rep.options.steps));
    L.push('');
  }
  L.push(
    "Training success = the mean over the training tracks of the share of checkpoints passed by the generation's " +
      'best car (so random search, which keeps its best, can still reach a threshold). Behaviour cloning spends ' +
      'environment steps only on recording the expert; its training is backpropagation on those samples. ' +
      "PPO's training success is that of its mean policy, scored on the training tracks 40 times a run (steps " +
      'counted); PPO runs on one thread whatever --workers says. Sparse rewards: every optimizer selects on ' +
      '0.4·C − crash penalty, and PPO is rewarded by its change, so neither sees progress between checkpoints ' +
      'or time; the held-out metrics are the same in both.',
    '',
  );
  if (rep.options.steps > 0) L.push('![curves](curves.svg)', '', '![held-out success](heldout.svg)', '');
  return L.join('\n') + '\n';
}

/** The reference controllers on the held-out circuits: { parked, random, blind, expert } summaries. */
function referenceSummaries(testRoads) {
  const all = references.measureAll(testRoads, { seed: 1 });
  return Object.fromEntries(references.NAMES.map((n) => [n, all[n].summary]));
}

/** The reference controllers' row of a budget's table: held-out success, finished, avoidance. */
function referenceRow(name, s) {
  const avoid = s.collisionAvoidance === null ? '–' : f1(s.collisionAvoidance);
  const title = `*${references.TITLES[name]}*`;
  const cells = [title, f1(s.successRate), '–', f1(s.finishRate), avoid, '–', '–', '–'];
  return `| ${cells.join(' | ')} |`;
}

/** One optimizer's row of a budget's table. */
function groupRow(name, g, b) {
  const w = (x) => (x.p === null ? '–' : `${f1(100 * x.p)} [${f1(100 * x.lo)}, ${f1(100 * x.hi)}]`);
  const r = (x) => {
    const when = `, ${Math.round(x.medianSteps).toLocaleString('en-US')}, ${f1(x.medianSeconds)}`;
    return `${x.reached}/${x.of}${x.reached ? when : ''}`;
  };
  const seeds = `${f1(g.successSeeds.mean)} [${f1(g.successSeeds.lo)}, ${f1(g.successSeeds.hi)}]`;
  const beats = name === 'ga' ? '–' : f1(b.pGaBeats[name], 2);
  const cells = [name, w(g.success), seeds, w(g.finished), w(g.avoidance), r(g.reach50), r(g.reach90), beats];
  return `| ${cells.join(' | ')} |`;
}

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    const usage = 'node cli/compare.js [options]';
    process.stdout.write(cli.help('compare.js — the GA against the baselines', usage, SPEC));
    return 0;
  }
  const names = a.optimizers.split(',').map((x) => x.trim());
  for (const nm of names) if (!optimizers.NAMES.includes(nm)) throw new cli.UsageError(`--optimizers: unknown "${nm}"`);
  if (!(a.steps > 0) && !(a.seconds > 0))
    throw new cli.UsageError('--steps 0 and --seconds 0 leave no budget to compare');
  const rewards = a.rewards.split(',').map((x) => x.trim());
  for (const r of rewards) if (!REWARD_TITLES[r]) throw new cli.UsageError(`--rewards: unknown "${r}" (dense, sparse)`);
  const trainNames = nodeio.expandTracks(a.tracks);
  const testNames = nodeio.expandTracks(`test:${a.test}`);
  nodeio.checkWritable(path.join(a.out, 'report.json')); // before the run, not after it
  const roads = trainNames.map((t) => nodeio.loadTrack(t));
  const testRoads = testNames.map((t) => nodeio.loadTrack(t));
  const budgets = sections(a, names, rewards);
  const units = budgets.flatMap((b) => b.names.flatMap((nm) => seedList(a.seeds).map((s) => ({ b, nm, s }))));
  const progress = { t0: Date.now(), done: 0, total: units.length };
  const out = {
    date: new Date().toISOString().slice(0, 10),
    machine: `${os.cpus()[0].model.trim()} (${os.cpus().length} cores), Node ${process.version}`,
    command: cli.commandText('node cli/compare.js', argv),
    options: { seeds: a.seeds, workers: a.workers, steps: a.steps, seconds: a.seconds, rewards, fresh: a.fresh },
    trainTracks: trainNames,
    testTracks: testNames,
    budgets: [],
    // the floor and the ceiling on the same held-out circuits (eval/references.js)
    references: referenceSummaries(testRoads),
  };
  const labels = units.map((u) => `${u.b.key} ${u.nm} seed ${u.s}`);
  const all = await shards.runUnits(a, 'compare.js', labels, (label, i) => {
    const u = units[i];
    return runOne(u.b, u.nm, u.s, a, roads, testRoads, progress);
  });
  if (all === null) return 0; // a shard: its runs are written, the report is the merge's
  for (const b of budgets) {
    const mine = (nm) => all.filter((_, i) => units[i].b === b && units[i].nm === nm);
    const runs = Object.fromEntries(b.names.map((nm) => [nm, mine(nm)]));
    out.budgets.push(budgetResult(b, b.names, runs));
  }
  out.wallS = (Date.now() - progress.t0) / 1000;
  if (all.shardWallS) out.shardWallS = all.shardWallS;
  fs.mkdirSync(a.out, { recursive: true });
  nodeio.writeFileAtomic(path.join(a.out, 'report.json'), JSON.stringify(out) + '\n');
  nodeio.writeFileAtomic(path.join(a.out, 'report.md'), markdown(out));
  const files = a.steps > 0 ? 'report.json, curves.svg, heldout.svg' : 'report.json'; // the curves are of steps
  if (a.steps > 0) {
    nodeio.writeFileAtomic(path.join(a.out, 'curves.svg'), curves(out.budgets, a));
    nodeio.writeFileAtomic(path.join(a.out, 'heldout.svg'), heldOutCurves(out.budgets, a));
  }
  process.stdout.write(`\n${markdown(out)}\nwritten to ${path.join(a.out, 'report.md')}, ${files}\n`);
  return 0;
}

/** The report's sections: each budget (steps; seconds unless 0) with each reward; behaviour cloning,
 * which has no reward, only with the first. */
function sections(a, names, rewards) {
  const steps = `${a.steps.toLocaleString('en-US')} environment steps per run`;
  const kinds = a.steps > 0 ? [{ key: 'steps', label: steps, budgetSteps: a.steps }] : [];
  const seconds = `${a.seconds} s of wall-clock time per run`;
  if (a.seconds > 0) kinds.push({ key: 'seconds', label: seconds, budgetSeconds: a.seconds });
  return kinds.flatMap((k) =>
    rewards.map((reward, r) =>
      Object.assign({}, k, {
        key: `${k.key}-${reward}`,
        budget: k.key,
        reward,
        label: `${k.label}, ${REWARD_TITLES[reward]}`,
        names: names.filter((nm) => nm !== 'bc' || r === 0),
      }),
    ),
  );
}

const seedList = (n) => Array.from({ length: n }, (_, k) => k + 1);

/** One run: optimizer nm, one seed, budget b; its line of progress. */
async function runOne(b, nm, seed, a, roads, testRoads, progress) {
  const options = { optimizer: nm, seed, budgetSteps: b.budgetSteps, budgetSeconds: b.budgetSeconds, reward: b.reward };
  options.fresh = a.fresh;
  options.heldOutCurve = !!b.budgetSteps; // held-out success along a steps budget (its clock paused meanwhile)
  const r = await experiment.run(roads, testRoads, Object.assign(options, { workers: a.workers }));
  progress.done++;
  const el = (Date.now() - progress.t0) / 1000;
  const eta = (el / progress.done) * (progress.total - progress.done);
  const result = `held-out success ${r.heldOut.successRate.toFixed(1)} %`;
  const cost = `${r.envSteps.toLocaleString('en-US')} steps, ${r.seconds.toFixed(1)} s`;
  const time = `(${progress.done}/${progress.total}, elapsed ${cli.duration(el)}, ETA ≤${cli.duration(eta)})`;
  process.stdout.write(`${b.key} · ${nm} seed ${seed}/${a.seeds}: ${result}, ${cost}  ${time}\n`);
  return r;
}

/** A budget's summary per optimizer, P(GA beats it), and every run's curve and genome. */
function budgetResult(b, names, runs) {
  const groups = {};
  const pGaBeats = {};
  for (const nm of names) groups[nm] = summarizeGroup(runs[nm]);
  const success = (nm) => runs[nm].map((r) => r.heldOut.successRate);
  for (const nm of names) {
    if (runs.ga && nm !== 'ga') pGaBeats[nm] = experiment.probabilityBeats(success('ga'), success(nm));
  }
  const kept = (r) => ({
    curve: r.curve,
    heldOutCurve: r.heldOutCurve,
    envSteps: r.envSteps,
    seconds: r.seconds,
    heldOut: r.heldOut,
    genome: Array.from(r.genome),
  });
  const perRun = Object.fromEntries(Object.entries(runs).map(([k, v]) => [k, v.map(kept)]));
  return { key: b.key, budget: b.budget, reward: b.reward, label: b.label, groups, pGaBeats, runs: perRun };
}

/** curves.svg: training success of the best so far against environment steps, per optimizer, a
 * panel per reward of the steps budget. */
function curves(budgets, a) {
  const grid = Array.from({ length: 41 }, (_, k) => (a.steps * k) / 40);
  const panels = budgets
    .filter((b) => b.budget === 'steps')
    .map((b) => ({
      title: `training success of the best so far (%), ${REWARD_TITLES[b.reward]}`,
      series: Object.keys(b.runs).map((nm) => ({
        label: nm,
        color: COLORS[nm],
        runs: b.runs[nm].map((r) => grid.map((x) => experiment.valueAt(r.curve, 'success', 'steps', x))),
      })),
    }));
  const caption = `Training convergence against environment steps, median and interquartile band over ${a.seeds} seeds`;
  return seriesSvg(panels, grid.map((x) => `${(x / 1e6).toFixed(1)}M`), 'environment steps (car-steps)', caption);
}

/** heldout.svg: held-out success of each run's answer at every tenth of the steps budget. */
function heldOutCurves(budgets, a) {
  const tenths = Array.from({ length: 10 }, (_, k) => (a.steps * (k + 1)) / 10);
  const panels = budgets
    .filter((b) => b.budget === 'steps')
    .map((b) => ({
      title: `held-out success (%), ${REWARD_TITLES[b.reward]}`,
      series: Object.keys(b.runs)
        .filter((nm) => b.runs[nm].some((r) => r.heldOutCurve && r.heldOutCurve.length)) // not bc: no curve
        .map((nm) => ({
          label: nm,
          color: COLORS[nm],
          runs: b.runs[nm].map((r) => tenths.map((_, k) => (r.heldOutCurve[k] ? r.heldOutCurve[k].success : null))),
        })),
    }));
  const caption = `Held-out success against environment steps, median and interquartile band over ${a.seeds} seeds`;
  return seriesSvg(panels, tenths.map((x) => `${(x / 1e6).toFixed(1)}M`), 'environment steps (car-steps)', caption);
}

/** Markdown rows: held-out success at a tenth, a fifth, half and all of the steps budget, mean over
 * seeds with its bootstrap interval. */
function heldOutTable(b, steps) {
  const at = [1, 2, 5, 10];
  const L = ['', `Held-out success along the budget (mean over seeds [bootstrap 95 %]):`, ''];
  L.push(`| optimizer | ${at.map((k) => `${((steps * k) / 10).toLocaleString('en-US')} steps`).join(' | ')} |`);
  L.push(`|---|${at.map(() => '---:').join('|')}|`);
  for (const [nm, runs] of Object.entries(b.runs)) {
    if (!runs.every((r) => r.heldOutCurve && r.heldOutCurve.length >= 10)) continue;
    const cells = at.map((k) => {
      const m = stats.bootstrapMean(
        runs.map((r) => r.heldOutCurve[k - 1].success),
        7,
      );
      return `${f1(m.mean)} [${f1(m.lo)}, ${f1(m.hi)}]`;
    });
    L.push(`| ${nm} | ${cells.join(' | ')} |`);
  }
  return L;
}

cli.runMain(module, 'compare.js', main);

module.exports = { summarizeGroup, markdown };
