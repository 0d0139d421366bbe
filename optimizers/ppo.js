/* optimizers/ppo.js — the learner of PPO (Schulman et al. 2017), the gradient-based RL baseline of
 * issue 19: the paper's [8-10-2] network as the mean of a Gaussian policy over (acceleration,
 * steering), a learned log-std per output, a small value network, GAE (Schulman et al. 2016), the
 * clipped surrogate objective, and Adam on minibatches. Owns the parameter layout, the loss and its
 * gradient (checked against numeric gradients in tests/ppo.test.js), GAE and the update. The
 * rollouts that feed it live in ppo-rollout.js. DOM-free, allocation-free after create.
 *
 * Parameters, one flat Float64Array:
 *   [ policy genome (network.js layout, net.size) | log σ (2) | value net: W (vH × nIn) | b (vH) | w (vH) | c ]
 * The policy genome is an ordinary brain: its mean action is what network.forward computes, so a
 * trained policy is saved and driven like any other brain. The value net is V(s) = w·tanh(W s + b) + c.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('optimizers/ppo', [
  'utils',
  'network',
], function (utils, network) {
  'use strict';

  const DEFAULTS = Object.freeze({
    learningRate: 1e-3, // Adam step size (chosen on the validation circuits: cli/tuneppo.js, docs/ppo.md)
    gamma: 0.995, // discount (chosen likewise)
    lambda: 0.95, // GAE λ
    clip: 0.2, // ε of the clipped objective
    epochs: 4, // passes over a rollout
    minibatch: 512, // samples per gradient step
    valueCoef: 0.5, // c1: weight of the value loss
    entropyCoef: 0, // c2: weight of the entropy bonus
    maxGradNorm: 0.5, // the gradient is scaled down to this global norm
    initStd: 0.5, // σ of the Gaussian before training
    minLogStd: -5, // log σ is kept in [minLogStd, maxLogStd]
    maxLogStd: 1,
    valueHidden: 32, // hidden units of the value net
    rolloutSteps: 64, // ticks of the 150 parallel cars between updates (ppo-rollout.js)
    rewardScale: 0.01, // rewards are Eq. 7 points (a route is worth ~1000) times this
    reward: 'dense', // 'dense' (the change in Eq. 7's terms each step) or 'sparse' (checkpoints and crashes)
  });

  // What sparse rewards change (chosen on the validation circuits like DEFAULTS: cli/tuneppo.js)
  const SPARSE = Object.freeze({ learningRate: 3e-3, gamma: 0.995 });

  const LOG_2PI = Math.log(2 * Math.PI);

  /** A learner for network net (network.createNetwork). seed: the run seed; options: DEFAULTS. */
  function createLearner(net, seed, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const nIn = net.nIn;
    const vH = o.valueHidden;
    const P = net.size;
    const ls = P; // log σ
    const v = P + 2; // value net
    const size = v + vH * nIn + vH + vH + 1;
    const params = new Float64Array(size);
    network.initGenome(net, utils.createRng(utils.deriveSeed(seed, 1)), params, 0); // Eq. 10, as the GA's first car
    params[ls] = Math.log(o.initStd);
    params[ls + 1] = Math.log(o.initStd);
    const vr = utils.createRng(utils.deriveSeed(seed, 22));
    for (let k = 0; k < vH * nIn + vH; k++) params[v + k] = ((vr() * 2 - 1) * 1) / Math.sqrt(nIn);
    for (let k = 0; k < vH; k++) params[v + vH * nIn + vH + k] = ((vr() * 2 - 1) * 1) / Math.sqrt(vH);
    return {
      net,
      options: o,
      seed,
      size,
      offsets: { logStd: ls, value: v, vB: v + vH * nIn, vW2: v + vH * nIn + vH, vC: size - 1 },
      params,
      grad: new Float64Array(size),
      m: new Float64Array(size), // Adam moments
      s: new Float64Array(size),
      t: 0, // Adam steps
      updates: 0,
      hidden: new Float64Array(net.nHidden),
      vHidden: new Float64Array(vH),
      mu: new Float64Array(2),
      pre: new Float64Array(net.nHidden), // scratch: hidden pre-activations of the policy
      clippedLast: false, // did the clip hold the last sample's policy term (policyTerm)
      out: new Float64Array(3), // scratch results: V, a sample's policy term, its value term
      stats: { loss: 0, policy: 0, value: 0, entropy: 0, clipped: 0 },
    };
  }

  /** The policy's mean action for inputs[i..] into out[o], out[o + 1] (network.forward, no dropout). */
  function mean(L, inputs, i, out, o) {
    network.forward(L.net, L.params, 0, inputs, i, out, o, L.hidden, 0, null, 0);
  }

  /** V(inputs[i..]), written to L.out[0] (a double returned from a call V8 does not inline is
   * boxed: the loops write scratch instead); fills L.vHidden with the hidden activations. */
  function valueTo(L, inputs, i) {
    const p = L.params;
    const nIn = L.net.nIn;
    const vH = L.options.valueHidden;
    const off = L.offsets;
    let out = p[off.vC];
    for (let j = 0; j < vH; j++) {
      let sum = p[off.vB + j];
      const row = off.value + j * nIn;
      for (let k = 0; k < nIn; k++) sum += p[row + k] * inputs[i + k];
      const h = Math.tanh(sum);
      L.vHidden[j] = h;
      out += p[off.vW2 + j] * h;
    }
    L.out[0] = out;
  }

  /** V(inputs[i..]). */
  function value(L, inputs, i) {
    valueTo(L, inputs, i);
    return L.out[0];
  }

  /** log π(a | s) of a Gaussian with mean mu[0..1] and log σ ls[0..1] at actions a[o], a[o + 1]. */
  function logProb(mu, p, ls, a, o) {
    let lp = 0;
    for (let d = 0; d < 2; d++) {
      const z = (a[o + d] - mu[d]) / Math.exp(p[ls + d]);
      lp += -0.5 * z * z - p[ls + d] - 0.5 * LOG_2PI;
    }
    return lp;
  }

  /** Generalised advantage estimation over n samples of many interleaved trajectories. Sample s is
   * followed by sample next[s] of the same car (next[s] > s), or by nothing: then terminal[s] = 1 if
   * the episode ended there (finished, crashed, off-road: the value after it is 0), and otherwise it
   * was truncated or cut, and bootV[s] is the value of the state it left. Writes adv and ret (= adv + V). */
  function gae(n, rewards, values, next, terminal, bootV, gamma, lambda, adv, ret) {
    for (let s = n - 1; s >= 0; s--) {
      const nx = next[s];
      const vNext = nx >= 0 ? values[nx] : terminal[s] ? 0 : bootV[s];
      const delta = rewards[s] + gamma * vNext - values[s];
      adv[s] = delta + (nx >= 0 ? gamma * lambda * adv[nx] : 0);
      ret[s] = adv[s] + values[s];
    }
  }

  /** The PPO loss on the samples idx[from..to) of batch b and its gradient into L.grad:
   *   L = −mean min(r·Â, clip(r, 1 − ε, 1 + ε)·Â) + c1·mean (V − R)² − c2·H(π),
   * r = π(a|s) / π_old(a|s), Â the advantages normalised over these samples (when normalise).
   * b: { obs (n × nIn), act (n × 2), logp, adv, ret }. Returns L.stats (reused): { loss, policy,
   * value, entropy, clipped (the share of samples whose policy term was clipped) }. */
  function lossAndGrad(L, b, idx, from, to, normalise) {
    const o = L.options;
    const p = L.params;
    const g = L.grad;
    const ls = L.offsets.logStd;
    const B = to - from;
    g.fill(0);
    let am = 0;
    let asd = 1;
    if (normalise) {
      for (let k = from; k < to; k++) am += b.adv[idx[k]];
      am /= B;
      let vs = 0;
      for (let k = from; k < to; k++) vs += (b.adv[idx[k]] - am) ** 2;
      asd = Math.sqrt(vs / B) + 1e-8;
    }
    let lossP = 0;
    let lossV = 0;
    let clipped = 0;
    for (let k = from; k < to; k++) {
      const s = idx[k];
      policyTerm(L, b, s, (b.adv[s] - am) / asd, B);
      lossP += L.out[1];
      if (L.clippedLast) clipped++;
      valueTerm(L, b, s, B);
      lossV += L.out[2];
    }
    // entropy of the Gaussian: Σ_d (log σ_d + ½ log 2πe)
    const entropy = p[ls] + p[ls + 1] + LOG_2PI + 1;
    g[ls] -= o.entropyCoef;
    g[ls + 1] -= o.entropyCoef;
    const st = L.stats;
    st.policy = lossP / B;
    st.value = lossV / B;
    st.entropy = entropy;
    st.clipped = clipped / B;
    st.loss = st.policy + o.valueCoef * st.value - o.entropyCoef * entropy;
    return st;
  }

  /** Sample s's clipped policy term −min(r·A, clip(r)·A) to L.out[1], its gradient (over B samples)
   * added to L.grad; L.clippedLast says whether the clip held it (no gradient then). */
  function policyTerm(L, b, s, A, B) {
    const o = L.options;
    const p = L.params;
    const g = L.grad;
    const net = L.net;
    const nIn = net.nIn;
    const nH = net.nHidden;
    const off = net.offsets;
    const ls = L.offsets.logStd;
    const h = L.hidden;
    const pre = L.pre;
    const mu = L.mu;
    const x = s * nIn;
    for (let j = 0; j < nH; j++) {
      let sum = p[off.b1 + j];
      for (let q = 0; q < nIn; q++) sum += p[j * nIn + q] * b.obs[x + q];
      pre[j] = sum;
      h[j] = sum > 0 ? sum : 0; // Eq. 3
    }
    for (let d = 0; d < 2; d++) {
      let sum = p[off.b2 + d];
      for (let j = 0; j < nH; j++) sum += p[off.w2 + d * nH + j] * h[j];
      mu[d] = Math.tanh(sum); // Eq. 4
    }
    const sig0 = Math.exp(p[ls]);
    const sig1 = Math.exp(p[ls + 1]);
    const z0 = (b.act[2 * s] - mu[0]) / sig0;
    const z1 = (b.act[2 * s + 1] - mu[1]) / sig1;
    const lp = -0.5 * (z0 * z0 + z1 * z1) - p[ls] - p[ls + 1] - LOG_2PI;
    const ratio = Math.exp(lp - b.logp[s]);
    const clip = Math.min(Math.max(ratio, 1 - o.clip), 1 + o.clip) * A;
    L.out[1] = -Math.min(ratio * A, clip);
    L.clippedLast = A >= 0 ? ratio > 1 + o.clip : ratio < 1 - o.clip;
    if (L.clippedLast) return;
    const gl = (-A * ratio) / B; // ∂L/∂log π
    // ∂ log π / ∂μ_d = z_d / σ_d; ∂ log π / ∂ log σ_d = z_d² − 1
    g[ls] += gl * (z0 * z0 - 1);
    g[ls + 1] += gl * (z1 * z1 - 1);
    const gp0 = ((gl * z0) / sig0) * (1 - mu[0] * mu[0]);
    const gp1 = ((gl * z1) / sig1) * (1 - mu[1] * mu[1]);
    g[off.b2] += gp0;
    g[off.b2 + 1] += gp1;
    for (let j = 0; j < nH; j++) {
      g[off.w2 + j] += gp0 * h[j];
      g[off.w2 + nH + j] += gp1 * h[j];
      if (pre[j] <= 0) continue;
      const gh = gp0 * p[off.w2 + j] + gp1 * p[off.w2 + nH + j];
      g[off.b1 + j] += gh;
      for (let q = 0; q < nIn; q++) g[j * nIn + q] += gh * b.obs[x + q];
    }
  }

  /** Sample s's squared value error (V − R)² to L.out[2], its gradient (× c1, over B samples) added
   * to L.grad. */
  function valueTerm(L, b, s, B) {
    const p = L.params;
    const g = L.grad;
    const nIn = L.net.nIn;
    const vo = L.offsets;
    const x = s * nIn;
    valueTo(L, b.obs, x);
    const err = L.out[0] - b.ret[s];
    const gv = (2 * L.options.valueCoef * err) / B;
    g[vo.vC] += gv;
    for (let j = 0; j < L.options.valueHidden; j++) {
      const hv = L.vHidden[j];
      g[vo.vW2 + j] += gv * hv;
      const gz = gv * p[vo.vW2 + j] * (1 - hv * hv);
      g[vo.vB + j] += gz;
      const row = vo.value + j * nIn;
      for (let q = 0; q < nIn; q++) g[row + q] += gz * b.obs[x + q];
    }
    L.out[2] = err * err;
  }

  /** One Adam step on L.grad (scaled to maxGradNorm first); log σ kept in its bounds. */
  function adamStep(L) {
    const o = L.options;
    const g = L.grad;
    let norm = 0;
    for (let k = 0; k < L.size; k++) norm += g[k] * g[k];
    norm = Math.sqrt(norm);
    const scale = o.maxGradNorm > 0 && norm > o.maxGradNorm ? o.maxGradNorm / norm : 1;
    L.t++;
    const c1 = 1 - Math.pow(0.9, L.t);
    const c2 = 1 - Math.pow(0.999, L.t);
    for (let k = 0; k < L.size; k++) {
      const gk = g[k] * scale;
      L.m[k] = 0.9 * L.m[k] + 0.1 * gk;
      L.s[k] = 0.999 * L.s[k] + 0.001 * gk * gk;
      L.params[k] -= (o.learningRate * (L.m[k] / c1)) / (Math.sqrt(L.s[k] / c2) + 1e-8);
    }
    const ls = L.offsets.logStd;
    for (let d = 0; d < 2; d++) L.params[ls + d] = utils.clamp(L.params[ls + d], o.minLogStd, o.maxLogStd);
    return norm;
  }

  /** The PPO update on a rollout batch of n samples (b as lossAndGrad, with adv and ret filled by
   * gae): epochs passes, each over a fresh shuffle (drawn from deriveSeed(seed, 21, update, epoch))
   * in minibatches. idx: scratch Int32Array (≥ n). Returns the last minibatch's stats. */
  function update(L, b, n, idx) {
    const o = L.options;
    let st = null;
    for (let e = 0; e < o.epochs; e++) {
      for (let k = 0; k < n; k++) idx[k] = k;
      const rng = utils.createRng(utils.deriveSeed(L.seed, 21, L.updates, e));
      for (let k = n - 1; k > 0; k--) {
        const r = Math.floor(rng() * (k + 1));
        const t = idx[k];
        idx[k] = idx[r];
        idx[r] = t;
      }
      for (let from = 0; from < n; from += o.minibatch) {
        const to = Math.min(n, from + o.minibatch);
        if (to - from < 2) break; // a lone sample has no advantage to normalise
        st = lossAndGrad(L, b, idx, from, to, true);
        adamStep(L);
      }
    }
    L.updates++;
    return st;
  }

  /** The policy's genome (the mean action): an ordinary brain's genome. */
  function policyGenome(L) {
    return L.params.slice(0, L.net.size);
  }

  return { DEFAULTS, SPARSE, createLearner, mean, value, logProb, gae, lossAndGrad, adamStep, update, policyGenome };
});
