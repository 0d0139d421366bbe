#!/usr/bin/env node
/* cli/tuneppo.js — `npm run tune:ppo`: the small hyper-parameter search that gives PPO a fair
 * chance in `npm run compare` (issue 19). Every setting of a small grid (learning rate × discount)
 * is trained with each reward (dense, sparse) for a few seeds kept apart from the report's (101…),
 * and judged on the validation circuits — never on the held-out test pool. Writes report.md and
 * report.json; the settings chosen are optimizers/ppo.js's DEFAULTS (dense) and SPARSE (sparse).
 * Node-only.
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
const references = require('../eval/references.js');

const SPEC = [
  { name: 'learning-rates', type: 'string', def: '0.0003,0.001,0.003', help: 'Adam step sizes tried' },
  { name: 'gammas', type: 'string', def: '0.99,0.995', help: 'discounts tried' },
  { name: 'rewards', type: 'string', def: 'dense,sparse', help: 'reward forms searched (each on its own)' },
  { name: 'seeds', type: 'int', def: 3, min: 1, help: 'seeds per setting (101, 102, …)' },
  { name: 'steps', type: 'number', def: 2e6, min: 1e4, help: 'environment steps per run' },
  { name: 'tracks', type: 'string', def: nodeio.DEFAULT_CURRICULUM.join(','), help: 'training tracks' },
  { name: 'validation', type: 'int', def: 10, min: 1, help: 'validation circuits the settings are judged on' },
  { name: 'out', type: 'string', def: path.join('reports', 'ppo-search'), help: 'folder for the report' },
  ...shards.SPEC,
  { name: 'help', type: 'bool', help: 'show this help' },
];

const numbers = (flag, text) =>
  text.split(',').map((x) => {
    const v = Number(x);
    if (!(v > 0 && v < 1)) throw new cli.UsageError(`--${flag}: every value must lie in (0, 1), got "${x}"`);
    return v;
  });

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    const title = 'tuneppo.js — PPO settings chosen on validation circuits';
    process.stdout.write(cli.help(title, 'node cli/tuneppo.js [options]', SPEC));
    return 0;
  }
  const rates = numbers('learning-rates', a['learning-rates']);
  const gammas = numbers('gammas', a.gammas);
  const rewards = a.rewards.split(',');
  for (const r of rewards) if (r !== 'dense' && r !== 'sparse') throw new cli.UsageError(`--rewards: unknown "${r}"`);
  const roads = nodeio.expandTracks(a.tracks).map((t) => nodeio.loadTrack(t));
  const valNames = nodeio.expandTracks(`validation:${a.validation}`);
  const valRoads = valNames.map((t) => nodeio.loadTrack(t));
  nodeio.checkWritable(path.join(a.out, 'report.json'));
  const settings = rewards.flatMap((reward) =>
    rates.flatMap((learningRate) => gammas.map((gamma) => ({ reward, learningRate, gamma }))),
  );
  const seeds = Array.from({ length: a.seeds }, (_, k) => 101 + k);
  const label = (s, seed) => `${s.reward} lr ${s.learningRate} γ ${s.gamma} seed ${seed}`;
  const units = settings.flatMap((s) => seeds.map((seed) => label(s, seed)));
  const t0 = Date.now();
  const all = await shards.runUnits(a, 'tuneppo.js', units, async (unit, k) => {
    const s = settings[Math.floor(k / a.seeds)];
    const seed = seeds[k % a.seeds];
    const trainerOptions = { ppo: { learningRate: s.learningRate, gamma: s.gamma } };
    const opts = { optimizer: 'ppo', seed, budgetSteps: a.steps, reward: s.reward, trainer: trainerOptions };
    const r = await experiment.run(roads, valRoads, opts);
    const success = `validation success ${r.heldOut.successRate.toFixed(1)} %`;
    process.stdout.write(`${unit}: ${success} (${r.seconds.toFixed(0)} s)\n`);
    return { success: r.heldOut.successRate, finished: 100 * r.heldOut.outcomes.finished, seconds: r.seconds };
  });
  if (all === null) return 0;
  const rows = settings.map((s, q) => {
    const runs = all.slice(q * a.seeds, (q + 1) * a.seeds);
    return Object.assign({}, s, { runs, success: stats.bootstrapMean(runs.map((r) => r.success), 5) });
  });
  const chosen = Object.fromEntries(
    rewards.map((rw) => {
      const mine = rows.filter((r) => r.reward === rw);
      const best = mine.reduce((x, y) => (y.success.mean > x.success.mean ? y : x));
      return [rw, { learningRate: best.learningRate, gamma: best.gamma, success: best.success.mean }];
    }),
  );
  const rep = {
    date: new Date().toISOString().slice(0, 10),
    machine: `${os.cpus()[0].model.trim()} (${os.cpus().length} cores), Node ${process.version}`,
    command: cli.commandText('node cli/tuneppo.js', argv),
    options: { steps: a.steps, seeds, trainTracks: a.tracks, validation: valNames.length },
    rows,
    chosen,
    // the floor and the ceiling on the same validation circuits (eval/references.js)
    references: Object.fromEntries(
      Object.entries(references.measureAll(valRoads, { seed: 1 })).map(([k, v]) => [k, v.summary.successRate]),
    ),
    wallS: (Date.now() - t0) / 1000,
  };
  if (all.shardWallS) rep.shardWallS = all.shardWallS;
  fs.mkdirSync(a.out, { recursive: true });
  nodeio.writeFileAtomic(path.join(a.out, 'report.json'), JSON.stringify(rep) + '\n');
  nodeio.writeFileAtomic(path.join(a.out, 'report.md'), markdown(rep));
  process.stdout.write(`\n${markdown(rep)}\nwritten to ${path.join(a.out, 'report.md')}\n`);
  return 0;
}

/** "623 s", or for a merge "2 shards of 580, 623 s". */
function wallOf(rep) {
  if (!rep.shardWallS) return `${rep.wallS.toFixed(0)} s`;
  return `${rep.shardWallS.length} shards of ${rep.shardWallS.map((w) => w.toFixed(0)).join(', ')} s`;
}

function markdown(rep) {
  const f1 = (v) => (v === null ? '–' : v.toFixed(1));
  const L = [`# PPO's settings, chosen on the validation circuits — ${rep.date}`, ''];
  L.push(
    `Each setting trained for ${rep.options.steps.toLocaleString('en-US')} environment steps on ` +
      `${rep.options.trainTracks}, seeds ${rep.options.seeds.join(', ')}; judged on ${rep.options.validation} ` +
      `validation circuits (not the test pool). Machine: ${rep.machine}; wall time ${wallOf(rep)}; ` +
      `\`${rep.command}\`.`,
    '',
  );
  L.push('| reward | learning rate | γ | validation success % (mean over seeds [bootstrap 95 %]) | per seed |');
  L.push('|---|---:|---:|---:|---|');
  for (const r of rep.rows) {
    const s = r.success;
    const per = r.runs.map((x) => f1(x.success)).join(', ');
    L.push(`| ${r.reward} | ${r.learningRate} | ${r.gamma} | ${f1(s.mean)} [${f1(s.lo)}, ${f1(s.hi)}] | ${per} |`);
  }
  for (const [name, success] of Object.entries(rep.references || {}))
    L.push(`| *${references.TITLES[name]}* | – | – | ${f1(success)} | – |`);
  L.push('');
  for (const [rw, c] of Object.entries(rep.chosen))
    L.push(`Chosen for ${rw} rewards: learning rate ${c.learningRate}, γ ${c.gamma} (${f1(c.success)} %).`);
  return L.join('\n') + '\n';
}

cli.runMain(module, 'tuneppo.js', main);

module.exports = { markdown };
