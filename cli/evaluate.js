#!/usr/bin/env node
/* cli/evaluate.js — `npm run evaluate`: the paper's metrics (Section 3.F, Table 3) of one brain, on
 * held-out procedural circuits (by default) or on named tracks, as a table and JSON (the metrics
 * are eval/measure.js). Node-only.
 */
'use strict';
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const { measureBrain, table, beside } = require('../eval/measure.js');
const references = require('../eval/references.js');

const SPEC = [
  { name: 'brain', type: 'string', def: 'brains/best-brain.json', help: 'the brain file to evaluate' },
  {
    name: 'tracks',
    type: 'string',
    def: 'test',
    help: '"test" (held-out procedural circuits), or comma-separated names, files, gen-SEED, train:N, test:N',
  },
  {
    name: 'episodes',
    type: 'int',
    def: 20,
    min: 1,
    help: 'held-out circuits used by --tracks test, and obstacle-dense circuits for track adaptation',
  },
  {
    name: 'references',
    type: 'string',
    def: 'yes',
    choices: ['yes', 'no'],
    help: 'also drive the reference controllers (parked, random, blind lane follower, expert) on the same tracks',
  },
  {
    name: 'expert',
    type: 'string',
    def: 'follower',
    choices: ['follower', 'planner'],
    help:
      "the expert reference on circuits: bc.js's lane follower, or the city routes' planner (eval/cityexpert.js), " +
      'which also knows where the traffic will be',
  },
  {
    name: 'traffic',
    type: 'string',
    def: 'keep',
    choices: ['keep', 'none'],
    help: 'none: every track without its traffic cars (adversaries kept), the references too',
  },
  { name: 'json', type: 'bool', help: 'print one JSON object instead of the table' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    process.stdout.write(
      cli.help(
        "evaluate.js — the paper's metrics for one brain",
        'node cli/evaluate.js [--brain FILE] [--tracks test|NAME,…] [--episodes N]',
        SPEC,
      ),
    );
    return 0;
  }
  const brain = nodeio.readBrain(a.brain);
  const names = a.tracks === 'test' ? nodeio.expandTracks(`test:${a.episodes}`) : nodeio.expandTracks(a.tracks);
  const load = (n) => (a.traffic === 'none' ? nodeio.withoutTraffic(nodeio.loadTrack(n)) : nodeio.loadTrack(n));
  const roads = names.map(load);
  // track adaptation: success on a layout family never trained on (obstacle-dense circuits)
  const unseen = nodeio.expandTracks(`dense:${a.episodes}`).map(load);
  const r = measureBrain(brain, roads);
  r.summary.trackAdaptation = measureBrain(brain, unseen).summary.successRate;
  const refOptions = { seed: 1, sensor: brain.meta.sensor, expert: a.expert };
  const refs = a.references === 'yes' ? references.measureAll(roads, refOptions) : null;
  if (refs) {
    const again = references.measureAll(unseen, refOptions);
    for (const n of references.NAMES) refs[n].summary.trackAdaptation = again[n].summary.successRate;
  }
  if (a.json) {
    const out = Object.assign({ brain: a.brain }, r);
    if (refs) out.references = Object.fromEntries(Object.entries(refs).map(([k, v]) => [k, v.summary]));
    process.stdout.write(JSON.stringify(out) + '\n');
    return 0;
  }
  const where = a.tracks === 'test' ? `${a.episodes} held-out circuits` : names.join(', ');
  process.stdout.write(`${a.brain} on ${where}\n\n${table(r)}`);
  if (refs) {
    const rows = [{ label: `the brain (${a.brain})`, summary: r.summary }];
    for (const n of references.NAMES) {
      const label = n === 'expert' && a.expert === 'planner' ? 'privileged planner' : references.TITLES[n];
      rows.push({ label, summary: refs[n].summary });
    }
    process.stdout.write(`\nthe same tracks, beside its floor and ceiling (eval/references.js)\n${beside(rows)}`);
  }
  return 0;
}

cli.runMain(module, 'evaluate.js', main);

module.exports = { SPEC, main };
