/* bench/cores.js — how fast each of the machine's cores is right now: the bench's highway scene pinned to each core
 * in turn (taskset), so a reader of `npm run bench` sees when the cores differ and every figure depends on where it
 * ran (on this VM one core ran 1.4–1.7× slower than the other for an hour or more, docs/speed.md). Node-only;
 * needs taskset (util-linux), and says so when it is missing.
 */
'use strict';
const path = require('path');
const { spawnSync } = require('child_process');

// The bench's highway scene (bench/scene.js: 150 random brains), 1000 steps to warm up, then the best of 3 runs of
// 500 from the start: car-steps/s. The engine's own step: the work every figure below is made of.
const probe = (scene) => `
const { createScene, run } = require(${JSON.stringify(scene)});
const sc = createScene('highway', 150, 1, 0, false);
run(sc, 1000);
let best = 0;
for (let r = 0; r < 3; r++) {
  sc.reset();
  const t0 = process.hrtime.bigint();
  const cs = run(sc, 500);
  best = Math.max(best, cs / (Number(process.hrtime.bigint() - t0) / 1e9));
}
process.stdout.write(String(best));
`;

/** The highway scene's car-steps/s on each of `count` cores, the better of two turns through the cores (a process
 * that starts slow once does not make its core look slow), or null when taskset is missing or fails. */
function coreSpeeds(count) {
  const code = probe(path.join(__dirname, 'scene.js'));
  const speeds = new Array(count).fill(0);
  for (let turn = 0; turn < 2; turn++) {
    for (let k = 0; k < count; k++) {
      const r = spawnSync('taskset', ['-c', String(k), process.execPath, '-e', code], { encoding: 'utf8' });
      if (r.error || r.status !== 0) return null;
      speeds[k] = Math.max(speeds[k], Number(r.stdout));
    }
  }
  return speeds;
}

/** The bench's line about the cores: their speeds, and whether they differ by more than 10 %. */
function coreLine(speeds) {
  if (!speeds) return 'cores: not measured (taskset is missing)';
  const list = speeds.map((s, k) => `core ${k} ${(s / 1e6).toFixed(2)} M`).join(' · ');
  const slowest = Math.min(...speeds) / Math.max(...speeds);
  const verdict =
    slowest < 0.9
      ? `unequal: the slowest at ${(100 * slowest).toFixed(0)} % of the fastest, so every figure below depends on ` +
        'the core it ran on; compare engines pinned to one core (taskset -c K)'
      : 'equal within 10 %';
  return `cores (the highway scene pinned to each, car-steps/s): ${list}: ${verdict}`;
}

module.exports = { coreSpeeds, coreLine };
