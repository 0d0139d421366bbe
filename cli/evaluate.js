#!/usr/bin/env node
/* cli/evaluate.js — `npm run evaluate`: the paper's metrics (Section 3.F, Table 3) of one brain, on
 * held-out procedural circuits (by default) or on named tracks, as a table and JSON. Node-only.
 */
'use strict';
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const sensor = require('../sensor.js');
const simulation = require('../simulation.js');
const metrics = require('../eval/metrics.js');

const SPEC = [
  { name: 'brain', type: 'string', def: 'brains/best-brain.json', help: 'the brain file to evaluate' },
  {
    name: 'tracks',
    type: 'string',
    def: 'test',
    help: '"test" (held-out procedural circuits), or comma-separated names, files, gen-SEED, train:N, test:N',
  },
  { name: 'episodes', type: 'int', def: 20, min: 1, help: 'held-out circuits used by --tracks test' },
  { name: 'json', type: 'bool', help: 'print one JSON object instead of the table' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

/** The metrics of a brain ({ net, genome, meta }) driving alone, once per road. */
function evaluateBrain(brain, roads) {
  const sens = sensor.createSensor(
    brain.meta.sensor
      ? {
          rayCount: brain.meta.sensor.rayCount,
          rayLengthPx: brain.meta.sensor.rayLengthPx,
          raySpreadRad: brain.meta.sensor.raySpreadRad,
        }
      : { rayCount: brain.net.nIn },
  );
  const perTrack = roads.map((rd) => {
    const ep = simulation.createEpisode(rd, { count: 1, net: brain.net, sensor: sens, dropoutP: 0 });
    simulation.resetEpisode(ep, brain.genome, [0]);
    return Object.assign({ track: rd.name }, metrics.runAndMeasure(ep)[0]);
  });
  return { perTrack, summary: metrics.summarize(perTrack) };
}

const f1 = (v, d = 1) => (v === null || v === undefined ? '–' : v.toFixed(d));

function table(r) {
  const rows = [
    'track             outcome    success %  nav score  efficiency %  time s  deviation %  avoided  response s',
  ];
  for (const t of r.perTrack) {
    rows.push(
      `${t.track.padEnd(17)} ${t.status.padEnd(9)} ${f1(t.successRate).padStart(9)}  ${f1(t.navigationScore, 3).padStart(9)}  ${f1(t.efficiency).padStart(12)}  ${f1(t.completionTimeS).padStart(6)}  ${f1(t.pathDeviation).padStart(11)}  ${`${t.avoided}/${t.encounters}`.padStart(7)}  ${f1(t.obstacleResponseS, 2).padStart(10)}`,
    );
  }
  const s = r.summary;
  rows.push('');
  rows.push(
    `over ${s.episodes} episodes: success rate ${f1(s.successRate)} % (finished ${f1(s.finishRate)} %), navigation score ${f1(s.navigationScore, 3)}, efficiency ${f1(s.efficiency)} %,`,
  );
  rows.push(
    `completion time ${f1(s.completionTimeS)} s, path deviation ${f1(s.pathDeviation)} %, collision avoidance ${f1(s.collisionAvoidance)} % (${s.avoided}/${s.encounters}), obstacle response ${f1(s.obstacleResponseS, 2)} s`,
  );
  if (s.adversaryEncounters)
    rows.push(
      `adversarial vehicles (apart from the above): avoided ${f1(s.adversaryAvoidance)} % (${s.adversaryAvoided}/${s.adversaryEncounters})`,
    );
  rows.push(
    `outcomes: ${Object.entries(s.outcomes)
      .map(([k, v]) => `${k} ${f1(100 * v)} %`)
      .join(', ')}`,
  );
  return rows.join('\n') + '\n';
}

function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    process.stdout.write(
      cli.help(
        "evaluate.js — the paper's metrics for one brain",
        'node cli/evaluate.js --brain FILE [--tracks test|NAME,…] [--episodes N]',
        SPEC,
      ),
    );
    return 0;
  }
  const brain = nodeio.readBrain(a.brain);
  const names = a.tracks === 'test' ? nodeio.expandTracks(`test:${a.episodes}`) : nodeio.expandTracks(a.tracks);
  const r = evaluateBrain(
    brain,
    names.map((n) => nodeio.loadTrack(n)),
  );
  process.stdout.write(
    a.json
      ? JSON.stringify(Object.assign({ brain: a.brain }, r)) + '\n'
      : `${a.brain} on ${a.tracks === 'test' ? `${a.episodes} held-out circuits` : names.join(', ')}\n\n${table(r)}`,
  );
  return 0;
}

if (require.main === module) {
  try {
    process.exitCode = main(process.argv.slice(2));
  } catch (e) {
    process.stderr.write(`evaluate.js: ${e.message}\n`);
    process.exitCode = e instanceof cli.UsageError ? 2 : 1;
  }
}

module.exports = { SPEC, evaluateBrain, table };
