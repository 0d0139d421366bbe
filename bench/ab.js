/* bench/ab.js — another copy of the engine against this one, in one process: the bench scene
 * (scene.js) of each, built from the same seed, stepped in turns — old, new, new, old, … — so that
 * whatever the machine does (these vCPUs run a process fast or slow, and drift by a third within
 * minutes) falls on both alike. Per round, each side's car-steps/s over the same steps from the
 * same start; reported: each side's median, the median of the per-round ratios new / old and their
 * range. Two copies of one engine give a ratio of 1.00 ± 0.02 here, where two processes of one
 * engine differ by up to 50 %. The other copy is a folder, or a git revision this repository
 * checks out into a temporary folder. Node-only.
 */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { execFileSync } = require('child_process');

const ROOT = path.join(__dirname, '..');

/** The folder of the engine to compare with: `against` itself when it is a folder holding
 * bench/scene.js, else the git revision it names, checked out into a fresh temporary folder
 * (the caller removes it: done). Returns { dir, done }. */
function checkout(against) {
  const hasScene = (dir) => fs.existsSync(path.join(dir, 'bench', 'scene.js'));
  if (fs.existsSync(against) && fs.statSync(against).isDirectory()) {
    if (!hasScene(against)) throw new Error(`--against ${against}: no bench/scene.js in that folder`);
    return { dir: path.resolve(against), done: () => {} };
  }
  let rev;
  try {
    const args = ['rev-parse', '--verify', '--quiet', `${against}^{commit}`];
    rev = execFileSync('git', args, { cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim();
  } catch (e) {
    throw new Error(`--against ${against}: neither a folder nor a git revision of this repository`);
  }
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'bench-ab-'));
  const tar = execFileSync('git', ['archive', '--format=tar', rev], { cwd: ROOT, maxBuffer: 1 << 30 });
  execFileSync('tar', ['-x', '-C', dir], { input: tar });
  const done = () => fs.rmSync(dir, { recursive: true, force: true });
  if (hasScene(dir)) return { dir, done };
  done();
  throw new Error(`--against ${against}: revision ${rev} has no bench/scene.js`);
}

/** One timed run of a side: the scene from its start, warm steps, then `steps` timed. Returns its
 * car-steps/s and where its cars ended (every car's x and y, summed with weights: equal engines
 * end equal to the last bit). */
function timed(side, a) {
  side.scene.reset();
  side.run(side.scene, Math.min(a.warmup, 300)); // from the reset start to a running scene; the JIT is warm already
  const t0 = process.hrtime.bigint();
  const carSteps = side.run(side.scene, a.steps);
  const s = Number(process.hrtime.bigint() - t0) / 1e9;
  const cars = side.scene.ep.cars;
  let where = 0;
  for (let i = 0; i < a.cars; i++) where += (i + 1) * cars.x[i] + (i + 2) * cars.y[i];
  return { rate: carSteps / s, where };
}

const median = (v) => v.slice().sort((x, y) => x - y)[v.length >> 1];

/** Old (the folder oldDir) against new (this repository) on track, `a.rounds` rounds. Returns
 * { track, old, new, ratio, low, high, sameDrive } — sameDrive: the cars of both ended every round
 * where the other's did (an engine change that should change no result must keep it true). */
function compare(oldDir, track, a) {
  const sides = [oldDir, ROOT].map((dir) => {
    const { createScene, run } = require(path.join(dir, 'bench', 'scene.js'));
    return { scene: createScene(track, a.cars, a.seed), run, rates: [], where: [] };
  });
  for (const side of sides) side.run(side.scene, a.warmup); // JIT warm-up, untimed
  for (let k = 0; k < a.rounds; k++) {
    const order = k % 2 === 0 ? [0, 1] : [1, 0];
    for (const j of order) {
      const r = timed(sides[j], a);
      sides[j].rates.push(r.rate);
      sides[j].where.push(r.where);
    }
  }
  const [o, n] = sides;
  const ratios = n.rates.map((v, k) => v / o.rates[k]);
  return {
    track,
    old: Math.round(median(o.rates)),
    new: Math.round(median(n.rates)),
    ratio: +median(ratios).toFixed(3),
    low: +Math.min(...ratios).toFixed(3),
    high: +Math.max(...ratios).toFixed(3),
    sameDrive: o.where.every((v, k) => Object.is(v, n.where[k])),
  };
}

module.exports = { checkout, compare };
