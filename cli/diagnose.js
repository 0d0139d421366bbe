#!/usr/bin/env node
/* cli/diagnose.js — `npm run diagnose`: why brains fail off their training tracks. Drives each
 * brain alone on held-out circuits (or named tracks) and prints, per failure class, how many
 * episodes ended that way, then one row per failure: where on the route, the speed at the end,
 * the bend there, and for a crash the object, when a ray first saw it and whether the car
 * answered (eval/diagnose.js). Node-only.
 */
'use strict';
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const diagnose = require('../eval/diagnose.js');

const SPEC = [
  { name: 'brain', type: 'string', def: 'brains/best-brain.json', help: 'brain files, comma-separated' },
  {
    name: 'tracks',
    type: 'string',
    def: 'validation:30',
    help: 'the tracks (names, files, gen-SEED, validation:N, test:N, dense:N, MAP:heldout:N …)',
  },
  {
    name: 'traffic',
    type: 'string',
    def: 'keep',
    choices: ['keep', 'none'],
    help: "none: the same routes without their traffic (adversaries kept), to see what traffic costs",
  },
  { name: 'rows', type: 'string', def: 'yes', choices: ['yes', 'no'], help: 'print a row per failure' },
  { name: 'json', type: 'bool', help: 'print one JSON object instead of the tables' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

const pct = (k, n) => `${((100 * k) / n).toFixed(1)} %`;
const f = (v, d) => (v === null || v === undefined ? '–' : v === Infinity ? '∞' : v.toFixed(d));

/** What a car that timed out faced at the end, for its row. */
const facingText = (at) => (at ? `facing ${at.object}${at.clearPx === null ? '' : ` ${f(at.clearPx, 0)} px off`}` : '');
function failureRow(file, r) {
  const h = r.hit || {};
  const cells = [
    file.padEnd(22).slice(0, 22),
    r.track.padEnd(18).slice(0, 18),
    r.cause.padEnd(40),
    `${(100 * r.routeShare).toFixed(0)} %`.padStart(6),
    f(r.endSpeed, 2).padStart(6),
    f(r.endSteer, 2).padStart(6),
    f(r.bendPx, 0).padStart(6),
    (r.side || '–').padStart(6),
    (h.seen ? `ray ${h.ray} at ${f(h.seenDistPx, 0)} px, ${h.stepsFromSight} steps` : r.facing ? '' : '–') +
      (h.heading ? `; ${h.vehicle}, ${h.heading}, ${h.struck}` : '') +
      (h.barrier ? `; through a barrier ${h.barrier.stepsSince} steps before` : '') +
      facingText(r.facing),
  ];
  return cells.join(' ');
}

/** The crashes into vehicles, by the vehicle's heading and by who drove into whom, then by what the
 * vehicle was (traffic, or an adversary's behaviour). */
function vehicleCrashes(all) {
  const by = {};
  const byVehicle = {};
  for (const d of all) {
    for (const r of d.runs) {
      if (!r.hit || r.hit.object !== 'vehicle') continue;
      const k = `${r.hit.heading}, ${r.hit.struck}`;
      by[k] = (by[k] || 0) + 1;
      byVehicle[r.hit.vehicle] = (byVehicle[r.hit.vehicle] || 0) + 1;
    }
  }
  const n = Object.values(by).reduce((x, y) => x + y, 0);
  if (!n) return [];
  const line = ([k, v]) => `  ${k.padEnd(40)} ${String(v).padStart(5)}  ${pct(v, n).padStart(8)}`;
  const sorted = (o) => Object.entries(o).sort((x, y) => y[1] - x[1]);
  const out = ['', `crashes into a vehicle: ${n}`].concat(sorted(by).map(line));
  out.push(...throughBarriers(all, n), '  the vehicle hit:', ...sorted(byVehicle).map(line));
  return out;
}
/** The episodes that timed out, by what the car's middle rays faced at the end (eval/diagnose.js facing). */
function timeouts(all) {
  const by = {};
  for (const d of all) for (const r of d.runs) if (r.facing) by[r.facing.object] = (by[r.facing.object] || 0) + 1;
  const n = Object.values(by).reduce((x, y) => x + y, 0);
  if (!n) return [];
  const out = ['', `timed out (stalled or too slow): ${n}, facing at the end`];
  for (const [k, v] of Object.entries(by).sort((x, y) => y[1] - x[1]))
    out.push(`  ${k.padEnd(40)} ${String(v).padStart(5)}  ${pct(v, n).padStart(8)}`);
  return out;
}
/** The vehicle crashes whose traffic car came out through a barrier of the corridor (eval/diagnose.js). */
function throughBarriers(all, n) {
  const hidden = [];
  for (const d of all) for (const r of d.runs) if (r.hit && r.hit.barrier) hidden.push(r.hit.barrier.hiddenSteps);
  if (!hidden.length) return [];
  hidden.sort((x, y) => x - y);
  const steps = diagnose.DEFAULTS.barrierWindowSteps;
  return [
    `  of which the vehicle came through a corridor barrier in the last ${steps} steps: ${hidden.length}` +
      `  ${pct(hidden.length, n).padStart(8)}; hidden by a barrier within reach, median ` +
      `${hidden[hidden.length >> 1]} of those steps`,
  ];
}

function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    process.stdout.write(
      cli.help('diagnose.js — where and how brains fail', 'node cli/diagnose.js [--brain A,B] [--tracks …]', SPEC),
    );
    return 0;
  }
  const files = a.brain.split(',').map((s) => s.trim()).filter(Boolean);
  if (!files.length) throw new cli.UsageError('--brain names no file');
  const brains = files.map((file) => ({ file, brain: nodeio.readBrain(file) }));
  const loaded = nodeio.expandTracks(a.tracks, '--tracks').map((n) => nodeio.loadTrack(n));
  const roads = a.traffic === 'none' ? loaded.map(nodeio.withoutTraffic) : loaded;
  const all = brains.map(({ file, brain }) => Object.assign({ file }, diagnose.diagnoseBrain(brain, roads)));
  if (a.json) {
    process.stdout.write(JSON.stringify({ tracks: a.tracks, brains: all }) + '\n');
    return 0;
  }
  const counts = {};
  let episodes = 0;
  for (const d of all) {
    episodes += d.episodes;
    for (const [k, v] of Object.entries(d.counts)) counts[k] = (counts[k] || 0) + v;
  }
  const without = a.traffic === 'none' ? ', without their traffic' : '';
  const out = [`${files.length} brain(s) × ${roads.length} tracks (${a.tracks}${without}): ${episodes} episodes`, ''];
  for (const [k, v] of Object.entries(counts).sort((x, y) => y[1] - x[1]))
    out.push(`${k.padEnd(42)} ${String(v).padStart(5)}  ${pct(v, episodes).padStart(8)}`);
  out.push(...vehicleCrashes(all), ...timeouts(all));
  if (a.rows === 'yes') {
    out.push('', 'brain                  track              cause                                    ' +
      'route  speed  steer  bend   side  first sight');
    for (const d of all) for (const r of d.runs) if (r.cause !== 'finished') out.push(failureRow(d.file, r));
  }
  process.stdout.write(out.join('\n') + '\n');
  return 0;
}

cli.runMain(module, 'diagnose', main);

module.exports = { main, SPEC };
