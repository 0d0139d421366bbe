'use strict';
// PPO (issue 19): GAE on a hand-computed trajectory, the clipped loss's gradient against numeric
// differences, learning on a toy task and on a circuit, the rewards' sums, determinism, and the
// saved brain driven by evaluate.js.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');
const utils = require('../utils.js');
const network = require('../network.js');
const fitness = require('../fitness.js');
const car = require('../car.js');
const trainer = require('../trainer.js');
const ppo = require('../optimizers/ppo.js');
const rollout = require('../optimizers/ppo-rollout.js');
const nodeio = require('../cli/nodeio.js');

const CLI = path.join(__dirname, '..', 'cli');
const close = (a, b, tol, what) => assert.ok(Math.abs(a - b) <= tol, `${what}: ${a} against ${b}`);

test('GAE on a hand-computed trajectory of interleaved cars: a crash, a timeout and a cut', () => {
  // car A: samples 0, 2, 4 (4 cut at the rollout's end: V after it 0.7); car B: 1, 3 (3 crashed:
  // nothing after it); car C: 5, timed out (the state it left is worth −0.2).
  const rewards = [1, 0.5, -1, 2, 0.25, 3];
  const values = [0.2, 0.1, 0.4, -0.3, 0.6, 1];
  const next = Int32Array.from([2, 3, 4, -1, -1, -1]);
  const terminal = Uint8Array.from([0, 0, 0, 1, 0, 0]);
  const bootV = [0, 0, 0, 0, 0.7, -0.2];
  const adv = new Float64Array(6);
  const ret = new Float64Array(6);
  ppo.gae(6, rewards, values, next, terminal, bootV, 0.9, 0.8, adv, ret);
  // by hand, γ = 0.9, γλ = 0.72: δ4 = 0.25 + 0.63 − 0.6 = 0.28, δ2 = −1 + 0.54 − 0.4 = −0.86,
  // δ0 = 1 + 0.36 − 0.2 = 1.16, δ3 = 2 + 0.3 = 2.3, δ1 = 0.5 − 0.27 − 0.1 = 0.13,
  // δ5 = 3 − 0.18 − 1 = 1.82;
  // A4 = 0.28, A2 = −0.86 + 0.72·0.28, A0 = 1.16 + 0.72·A2, A3 = 2.3, A1 = 0.13 + 0.72·2.3, A5 = 1.82
  const want = [0.685952, 1.786, -0.6584, 2.3, 0.28, 1.82];
  for (let s = 0; s < 6; s++) {
    close(adv[s], want[s], 1e-12, `A_${s}`);
    close(ret[s], want[s] + values[s], 1e-12, `R_${s}`);
  }
});

test('GAE equals its definition, Σ (γλ)^l δ_(t+l) along each car, on random interleaved trajectories', () => {
  const rng = utils.createRng(11);
  const n = 400;
  const cars = 7;
  const carOf = Int32Array.from({ length: n }, () => Math.floor(rng() * cars));
  const next = new Int32Array(n).fill(-1);
  const terminal = new Uint8Array(n);
  const last = new Int32Array(cars).fill(-1);
  for (let s = 0; s < n; s++) {
    const c = carOf[s];
    if (last[c] >= 0) next[last[c]] = s;
    last[c] = rng() < 0.05 ? -1 : s; // an episode ends now and then
    if (last[c] === -1) terminal[s] = rng() < 0.5 ? 1 : 0; // a crash, or a timeout
  }
  const rewards = Float64Array.from({ length: n }, () => rng() * 2 - 1);
  const values = Float64Array.from({ length: n }, () => rng() * 2 - 1);
  const bootV = Float64Array.from({ length: n }, () => rng() * 2 - 1);
  const [g, l] = [0.97, 0.9];
  const adv = new Float64Array(n);
  const ret = new Float64Array(n);
  ppo.gae(n, rewards, values, next, terminal, bootV, g, l, adv, ret);
  const vAfter = (s) => (next[s] >= 0 ? values[next[s]] : terminal[s] ? 0 : bootV[s]);
  for (let s = 0; s < n; s++) {
    let sum = 0;
    let w = 1;
    for (let t = s; t >= 0; t = next[t]) {
      sum += w * (rewards[t] + g * vAfter(t) - values[t]);
      w *= g * l;
    }
    close(adv[s], sum, 1e-12, `A_${s}`);
  }
});

/** A learner with random parameters and a batch of 8 samples whose ratios lie on both sides of the clip. */
function gradientSetup(offsets, advs) {
  const net = network.createNetwork('8-10-2');
  const L = ppo.createLearner(net, 7, { valueHidden: 6, entropyCoef: 0.01, clip: 0.2 });
  const rng = utils.createRng(99);
  for (let k = 0; k < L.size; k++) L.params[k] = (rng() * 2 - 1) * 0.8;
  L.params[L.offsets.logStd] = Math.log(0.4);
  L.params[L.offsets.logStd + 1] = Math.log(0.7);
  const n = offsets.length;
  const b = {
    obs: Float64Array.from({ length: n * 8 }, () => rng() * 2 - 1),
    act: new Float64Array(n * 2),
    logp: new Float64Array(n),
    adv: Float64Array.from(advs),
    ret: Float64Array.from({ length: n }, () => rng() * 4 - 2),
  };
  const mu = new Float64Array(2);
  for (let s = 0; s < n; s++) {
    ppo.mean(L, b.obs, s * 8, mu, 0);
    b.act[2 * s] = mu[0] + 0.3 * (rng() * 2 - 1);
    b.act[2 * s + 1] = mu[1] + 0.5 * (rng() * 2 - 1);
    // the old policy's log-probability: the new one's minus offsets[s], so the ratio is e^offsets[s]
    b.logp[s] = ppo.logProb(mu, L.params, L.offsets.logStd, b.act, 2 * s) - offsets[s];
  }
  return { L, b, idx: Int32Array.from({ length: n }, (_, k) => k), n };
}

test("the clipped loss's gradient matches central differences in every parameter", () => {
  // ratios e^offset: 0.55, 0.9, 1.1, 1.6 with advantages of both signs: clipped and unclipped samples
  const offsets = [-0.6, -0.1, 0.1, 0.47, -0.6, -0.1, 0.1, 0.47];
  const { L, b, idx, n } = gradientSetup(offsets, [1, -0.5, 2, 1.5, -1, 0.7, -2, -0.3]);
  const st = ppo.lossAndGrad(L, b, idx, 0, n, true);
  assert.ok(st.clipped > 0 && st.clipped < 1, `some samples clipped, some not: ${st.clipped}`);
  const analytic = L.grad.slice();
  const h = 1e-6;
  let worst = 0;
  for (let k = 0; k < L.size; k++) {
    const keep = L.params[k];
    L.params[k] = keep + h;
    const up = ppo.lossAndGrad(L, b, idx, 0, n, true).loss;
    L.params[k] = keep - h;
    const down = ppo.lossAndGrad(L, b, idx, 0, n, true).loss;
    L.params[k] = keep;
    const numeric = (up - down) / (2 * h);
    const err = Math.abs(numeric - analytic[k]) / Math.max(1, Math.abs(analytic[k]));
    worst = Math.max(worst, err);
    assert.ok(err < 1e-5, `parameter ${k}: analytic ${analytic[k]}, numeric ${numeric}`);
  }
  assert.ok(analytic.some((g) => Math.abs(g) > 1e-3), 'the gradient is not all zeros');
  assert.ok(worst < 1e-5);
});

test('samples outside the clip in the direction of their advantage give the policy no gradient', () => {
  // ratio 1.6 with Â > 0 and ratio 0.55 with Â < 0 (after normalisation the signs stay)
  const { L, b, idx, n } = gradientSetup([0.47, 0.47, -0.6, -0.6], [1, 2, -1, -2]);
  const st = ppo.lossAndGrad(L, b, idx, 0, n, true);
  assert.equal(st.clipped, 1);
  for (let k = 0; k < L.net.size; k++) assert.equal(L.grad[k], 0, `policy weight ${k}`);
  // log σ: only the entropy bonus pulls
  close(L.grad[L.offsets.logStd], -0.01, 1e-15, 'log σ0');
  assert.ok(L.grad.slice(L.offsets.value).some((g) => g !== 0), 'the value net still learns');
});

test('PPO learns a toy task: a one-step bandit whose best action depends on the input', () => {
  const net = network.createNetwork('8-10-2');
  const L = ppo.createLearner(net, 3, { learningRate: 3e-3, minibatch: 128, epochs: 4 });
  const rng = utils.createRng(5);
  const n = 512;
  const b = {
    obs: new Float64Array(n * 8),
    act: new Float64Array(n * 2),
    logp: new Float64Array(n),
    values: new Float64Array(n),
    rewards: new Float64Array(n),
    adv: new Float64Array(n),
    ret: new Float64Array(n),
  };
  const best = (o, s) => [o[s * 8] > 0 ? 0.6 : -0.6, -0.4]; // acceleration follows input 0's sign
  const test = Float64Array.from({ length: 200 * 8 }, () => rng() * 2 - 1);
  const mu = new Float64Array(2);
  const error = () => {
    let e = 0;
    for (let s = 0; s < 200; s++) {
      ppo.mean(L, test, s * 8, mu, 0);
      const t = best(test, s);
      e += (mu[0] - t[0]) ** 2 + (mu[1] - t[1]) ** 2;
    }
    return e / 200;
  };
  const before = error();
  const next = new Int32Array(n).fill(-1);
  const terminal = new Uint8Array(n).fill(1);
  const idx = new Int32Array(n);
  const a = new Float64Array(2);
  for (let u = 0; u < 60; u++) {
    for (let s = 0; s < n; s++) {
      for (let q = 0; q < 8; q++) b.obs[s * 8 + q] = rng() * 2 - 1;
      ppo.mean(L, b.obs, s * 8, mu, 0);
      b.values[s] = ppo.value(L, b.obs, s * 8);
      a[0] = mu[0] + Math.exp(L.params[L.offsets.logStd]) * utils.gaussian(rng);
      a[1] = mu[1] + Math.exp(L.params[L.offsets.logStd + 1]) * utils.gaussian(rng);
      b.act[2 * s] = a[0];
      b.act[2 * s + 1] = a[1];
      b.logp[s] = ppo.logProb(mu, L.params, L.offsets.logStd, a, 0);
      const t = best(b.obs, s);
      b.rewards[s] = -((a[0] - t[0]) ** 2) - (a[1] - t[1]) ** 2;
    }
    ppo.gae(n, b.rewards, b.values, next, terminal, b.values, 0.99, 0.95, b.adv, b.ret);
    ppo.update(L, b, n, idx);
  }
  const after = error();
  assert.ok(after < before / 5, `mean-action error ${before.toFixed(3)} → ${after.toFixed(3)}`);
  assert.ok(Math.exp(L.params[L.offsets.logStd]) < ppo.DEFAULTS.initStd, 'the policy grew surer');
});

test("a car's dense rewards sum to its Eq. 7 fitness, its sparse ones to 0.4·C − crash penalty", () => {
  const rd = nodeio.loadTrack('obstacles');
  const shipped = path.join(__dirname, '..', 'reports', 'city-8seeds', 'city-brain-1.json'); // committed
  const driver = network.fromJSON(JSON.parse(fs.readFileSync(shipped, 'utf8')));
  for (const reward of ['dense', 'sparse']) {
    const options = { seed: 4, populationSize: 12, ppo: { reward, rolloutSteps: 6000 } };
    if (reward === 'sparse') options.fitnessForm = 'sparse';
    const R = rollout.createRunner([rd], options);
    R.learner.params.set(driver.genome); // a brain that drives, so that checkpoints and crashes happen
    const env = R.envs[0];
    let guard = 0;
    while (env.ep.running > 0 && guard++ < 6000) rollout.tick(R, env);
    assert.equal(env.ep.running, 0);
    const scores = fitness.scoreEpisode(env.ep, new Float64Array(12), 0, trainer.scoring(R.options, rd));
    const sums = new Float64Array(12);
    const b = R.buf;
    for (let s = 0; s < R.n; s++) sums[b.car[s]] += b.rewards[s] / R.ppoOptions.rewardScale;
    let crashed = 0;
    let checkpoints = 0;
    for (let i = 0; i < 12; i++) {
      close(sums[i], scores[i], 1e-9, `${reward}: car ${i}'s return`);
      if (car.crashed(env.ep.status[i])) crashed++;
      checkpoints += env.ep.checkpoints[i];
    }
    const exercised = `the crash and checkpoint terms were exercised: ${crashed}, ${checkpoints}`;
    assert.ok(crashed > 0 && checkpoints > 12, exercised);
    if (reward === 'sparse') {
      const per = (0.4 * fitness.K) / rd.totalCheckpoints;
      for (let s = 0; s < R.n; s++) {
        const r = b.rewards[s] / R.ppoOptions.rewardScale;
        if (r === 0) continue;
        const rest = b.terminal[s] ? r + fitness.DEFAULTS.crashPenalty : r; // a crash pays the penalty
        const k = Math.round(rest / per);
        assert.ok(Math.abs(rest - k * per) < 1e-9 || Math.abs(r - per * Math.round(r / per)) < 1e-9, `reward ${r}`);
      }
    }
  }
});

test('PPO on a circuit: its mean policy learns to drive, and the same seed gives the same policy', () => {
  const rd = nodeio.loadTrack('oval');
  const R = rollout.createRunner([rd], { seed: 3 });
  const start = rollout.evaluateMean(R, [rd]).success;
  for (let k = 0; k < 15; k++) rollout.iterate(R);
  const end = rollout.evaluateMean(R, [rd]).success;
  const learnt = `checkpoints passed by the mean policy: ${start.toFixed(1)} % → ${end.toFixed(1)} %`;
  assert.ok(start < 10 && end >= 50, learnt);
  const again = rollout.createRunner([rd], { seed: 2 });
  const other = rollout.createRunner([rd], { seed: 3 });
  for (let k = 0; k < 3; k++) {
    rollout.iterate(again);
    rollout.iterate(other);
  }
  const twin = rollout.createRunner([rd], { seed: 2 });
  for (let k = 0; k < 3; k++) rollout.iterate(twin);
  assert.deepEqual(twin.learner.params, again.learner.params);
  assert.notDeepEqual(other.learner.params, again.learner.params);
  assert.throws(() => rollout.createRunner([rd], { ppo: { reward: 'shaped' } }), /ppo reward must be dense or sparse/);
});

const run = (script, args) => spawnSync(process.execPath, [path.join(CLI, script), ...args], { encoding: 'utf8' });

test('train.js --optimizer ppo saves an ordinary brain that evaluate.js drives; --fitness points is refused', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'ppo-'));
  const out = path.join(dir, 'ppo.json');
  const args = ['--optimizer', 'ppo', '--ppo-steps', '30000', '--tracks', 'oval', '--fresh', '2', '--select', '2'];
  const t = run('train.js', [...args, '--out', out]);
  assert.equal(t.status, 0, t.stderr);
  assert.match(t.stdout, /with PPO \(dense rewards\) on oval \+ 2 drawn afresh/);
  const file = JSON.parse(fs.readFileSync(out, 'utf8'));
  assert.equal(file.optimizer, 'ppo');
  assert.ok(file.envSteps >= 30000);
  const brain = network.fromJSON(file, out); // the page reads brain files with the same function
  assert.equal(brain.genome.length, 112);
  const e = run('evaluate.js', ['--brain', out, '--tracks', 'oval', '--references', 'no']);
  assert.equal(e.status, 0, e.stderr);
  assert.match(e.stdout, /success rate [\d.]+ %/);
  const bad = run('train.js', ['--optimizer', 'ppo', '--fitness', 'points', '--out', path.join(dir, 'x.json')]);
  assert.equal(bad.status, 2);
  assert.match(bad.stderr, /--optimizer ppo: rewards follow --fitness weighted \(dense\) or sparse, not points/);
  assert.ok(!fs.existsSync(path.join(dir, 'x.json')));
});

test('compare.js pits PPO against the GA with sparse rewards, held-out success along the budget', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cmp-ppo-'));
  const args = ['--seeds', '2', '--steps', '40000', '--seconds', '0', '--test', '2', '--optimizers', 'ga,ppo,bc'];
  const small = ['--workers', '1', '--tracks', 'oval'];
  const c = run('compare.js', [...args, '--rewards', 'dense,sparse', ...small, '--out', dir]);
  assert.equal(c.status, 0, c.stderr);
  const rep = JSON.parse(fs.readFileSync(path.join(dir, 'report.json'), 'utf8'));
  assert.deepEqual(rep.budgets.map((b) => b.key), ['steps-dense', 'steps-sparse']);
  assert.deepEqual(Object.keys(rep.budgets[1].groups), ['ga', 'ppo'], 'bc has no reward: it runs once');
  for (const b of rep.budgets)
    for (const r of b.runs.ppo) {
      assert.equal(r.heldOutCurve.length, 10);
      assert.ok(r.heldOutCurve.every((p, k) => p.steps >= (40000 * (k + 1)) / 10));
    }
  const md = fs.readFileSync(path.join(dir, 'report.md'), 'utf8');
  assert.match(md, /## Budget: 40,000 environment steps per run, sparse rewards \(checkpoints and crashes\)/);
  assert.match(md, /\| ppo \| [\d.]+ \[[\d.]+, [\d.]+\] \| [\d.]+ \[/);
  assert.match(fs.readFileSync(path.join(dir, 'heldout.svg'), 'utf8'), /<polyline/);
  // with circuits drawn afresh (each GA generation's, each PPO episode's) the runs train on other roads
  const dir2 = fs.mkdtempSync(path.join(os.tmpdir(), 'cmp-fresh-'));
  const f = run('compare.js', [...args, '--rewards', 'dense', '--fresh', '2', ...small, '--out', dir2]);
  assert.equal(f.status, 0, f.stderr);
  const fresh = JSON.parse(fs.readFileSync(path.join(dir2, 'report.json'), 'utf8'));
  const md2 = fs.readFileSync(path.join(dir2, 'report.md'), 'utf8');
  assert.match(md2, /training on oval \+ 2 circuits drawn afresh/);
  for (const nm of ['ga', 'ppo'])
    assert.notDeepEqual(fresh.budgets[0].runs[nm][0].genome, rep.budgets[0].runs[nm][0].genome, nm);
  const bad = run('compare.js', ['--rewards', 'shaped', '--out', dir]);
  assert.equal(bad.status, 2);
  assert.match(bad.stderr, /--rewards: unknown "shaped" \(dense, sparse\)/);
  const none = run('compare.js', ['--steps', '0', '--seconds', '0', '--out', dir]);
  assert.equal(none.status, 2);
  assert.match(none.stderr, /--steps 0 and --seconds 0 leave no budget to compare/);
  const rate = run('tuneppo.js', ['--learning-rates', '0.001,2', '--out', dir]);
  assert.equal(rate.status, 2);
  assert.match(rate.stderr, /--learning-rates: every value must lie in \(0, 1\), got "2"/);
});

test('Ctrl-C stops train.js --optimizer ppo and saves the best mean policy scored so far', async () => {
  const { spawn } = require('child_process');
  const out = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'ppo-int-')), 'b.json');
  const args = [path.join(CLI, 'train.js'), '--optimizer', 'ppo', '--ppo-steps', '4e6', '--tracks', 'oval'];
  const child = spawn(process.execPath, [...args, '--fresh', '0', '--out', out]);
  let text = '';
  child.stdout.on('data', (d) => {
    text += d;
    if (/% of the budget/.test(text) && !child.killed) child.kill('SIGINT'); // after the first evaluation
  });
  const code = await new Promise((resolve) => child.on('exit', resolve));
  assert.equal(code, 130);
  const file = JSON.parse(fs.readFileSync(out, 'utf8'));
  assert.equal(file.stopReason, 'interrupted');
  assert.ok(file.envSteps > 0 && file.envSteps < 4e6);
  assert.match(text, /interrupted after \d+ updates/);
});
