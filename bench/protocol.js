/* bench/protocol.js — the paper protocol end to end: 150 cars × 75 generations (the early stops
 * switched off, so all 75 run) on the paper's four tracks, and npm run train's default job (the
 * four and 8 fresh circuits a generation), through train.js itself; wall time and
 * peak resident memory of the process (all its threads). Node-only.
 */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');

/** fresh: the circuits drawn afresh every generation (0: the paper's fixed four; train.js's
 * default draws 8 and picks the saved brain on 20 more). */
function protocol(workers, a, fresh) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'bench-protocol-'));
  const args = [
    path.join(__dirname, '..', 'cli', 'train.js'),
    '--generations',
    String(a.generations),
    '--population',
    '150',
    '--stagnation',
    '100000',
    '--target-mean',
    '1e9',
    '--workers',
    String(workers),
    '--seed',
    String(a.seed),
    '--fresh',
    String(fresh),
    '--json',
    '--out',
    path.join(dir, 'b.json'),
  ];
  const t0 = process.hrtime.bigint();
  const r = spawnSync(process.execPath, args, { encoding: 'utf8', maxBuffer: 64 << 20 });
  const wallS = Number(process.hrtime.bigint() - t0) / 1e9;
  fs.rmSync(dir, { recursive: true, force: true });
  if (r.status !== 0) throw new Error(`train.js failed: ${r.stderr}`);
  const lines = r.stdout
    .trim()
    .split('\n')
    .map((l) => JSON.parse(l));
  const summary = lines[lines.length - 1];
  const finished = summary.evaluation.perTrack.filter((t) => t.status === 'finished').length;
  return {
    workers,
    generations: summary.generations,
    wallS: +wallS.toFixed(2),
    peakRssMB: Math.round(summary.peakRssMB),
    tracksFinishedByBrain: `${finished}/${summary.evaluation.perTrack.length}`,
  };
}

module.exports = { protocol };
