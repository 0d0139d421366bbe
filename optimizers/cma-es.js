/* optimizers/cma-es.js — CMA-ES with Hansen's standard settings ("The CMA Evolution Strategy:
 * A Tutorial", 2016; https://arxiv.org/abs/1604.00772): λ = 4 + ⌊3 ln n⌋ (18 for n = 112),
 * μ = ⌊λ/2⌋ log-weights, cumulative step-size adaptation, rank-one and rank-μ covariance updates,
 * eigendecomposition (cyclic Jacobi) refreshed every λ/(c1 + cμ)/n/10 evaluations. It searches
 * ℝ^n unconstrained (the GA's [−1, 1] box, Eq. 6, is part of the paper's method). DOM-free.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('optimizers/cma-es', [
  'utils',
], function (utils) {
  'use strict';

  const DEFAULTS = Object.freeze({ sigma0: 0.3 }); // initial step size (genes live around ±1)

  function standardLambda(n) {
    return 4 + Math.floor(3 * Math.log(n));
  }

  /** Eigen-decomposition of a symmetric matrix A (n × n, row-major, overwritten): eigenvalues
   * into d, eigenvectors as the columns of V. Cyclic Jacobi rotations. */
  function jacobiEigen(A, n, d, V) {
    V.fill(0);
    for (let i = 0; i < n; i++) V[i * n + i] = 1;
    for (let sweep = 0; sweep < 50; sweep++) {
      let off = 0;
      let diag = 0;
      for (let i = 0; i < n; i++) {
        diag += A[i * n + i] * A[i * n + i];
        for (let j = i + 1; j < n; j++) off += A[i * n + j] * A[i * n + j];
      }
      if (off <= 1e-22 * diag) break;
      for (let p = 0; p < n - 1; p++) {
        for (let q = p + 1; q < n; q++) {
          const apq = A[p * n + q];
          if (Math.abs(apq) < 1e-300) continue;
          const theta = (A[q * n + q] - A[p * n + p]) / (2 * apq);
          const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
          const c = 1 / Math.sqrt(t * t + 1);
          const s = t * c;
          for (let k = 0; k < n; k++) {
            // A ← Jᵀ A J
            const akp = A[k * n + p];
            const akq = A[k * n + q];
            A[k * n + p] = c * akp - s * akq;
            A[k * n + q] = s * akp + c * akq;
          }
          for (let k = 0; k < n; k++) {
            const apk = A[p * n + k];
            const aqk = A[q * n + k];
            A[p * n + k] = c * apk - s * aqk;
            A[q * n + k] = s * apk + c * aqk;
          }
          for (let k = 0; k < n; k++) {
            const vkp = V[k * n + p];
            const vkq = V[k * n + q];
            V[k * n + p] = c * vkp - s * vkq;
            V[k * n + q] = s * vkp + c * vkq;
          }
        }
      }
    }
    for (let i = 0; i < n; i++) d[i] = A[i * n + i];
  }

  /** The strategy parameters of Hansen's tutorial for dimension n and λ offspring: recombination
   * weights, μ_eff, learning rates cc, cs, c1, cμ, the damping and E‖N(0, I)‖. */
  function strategy(n, lambda) {
    const mu = Math.floor(lambda / 2);
    const w = new Float64Array(mu);
    let wsum = 0;
    for (let i = 0; i < mu; i++) {
      w[i] = Math.log(mu + 0.5) - Math.log(i + 1);
      wsum += w[i];
    }
    let w2 = 0;
    for (let i = 0; i < mu; i++) {
      w[i] /= wsum;
      w2 += w[i] * w[i];
    }
    const mueff = 1 / w2;
    const cc = (4 + mueff / n) / (n + 4 + (2 * mueff) / n);
    const cs = (mueff + 2) / (n + mueff + 5);
    const c1 = 2 / ((n + 1.3) * (n + 1.3) + mueff);
    const cmu = Math.min(1 - c1, (2 * (mueff - 2 + 1 / mueff)) / ((n + 2) * (n + 2) + mueff));
    const damps = 1 + 2 * Math.max(0, Math.sqrt((mueff - 1) / (n + 1)) - 1) + cs;
    const chiN = Math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n));
    return { n, lambda, mu, w, mueff, cc, cs, c1, cmu, damps, chiN };
  }

  function create(dim, popSize, seed, init, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const n = dim;
    const es = strategy(n, popSize || standardLambda(n));
    Object.assign(es, { seed, mean: init.slice(0, n), sigma: o.sigma0, counteval: 0, eigeneval: 0, t: 0 });
    Object.assign(es, { pc: new Float64Array(n), ps: new Float64Array(n), D: new Float64Array(n).fill(1) });
    for (const m of ['C', 'B', 'invsqrtC', 'work']) es[m] = new Float64Array(n * n);
    for (let i = 0; i < n; i++) {
      es.C[i * n + i] = 1;
      es.B[i * n + i] = 1;
      es.invsqrtC[i * n + i] = 1;
    }
    es.z = new Float64Array(n);
    es.y = new Float64Array(n);
    sample(es);
    return {
      name: 'cma-es',
      popSize: es.lambda,
      dim,
      state: () => ({ sigma: es.sigma, mean: es.mean.slice() }),
      ask: () => es.population,
      tell: (fitness) => tell(es, fitness),
    };
  }

  /** λ offspring mean + σ·B·D·z, z ~ N(0, I), from generation t's stream. */
  function sample(es) {
    const { n, lambda, D, B, z, y, mean } = es;
    const rng = utils.createRng(utils.deriveSeed(es.seed, 15, es.t));
    es.population = new Float64Array(lambda * n);
    for (let k = 0; k < lambda; k++) {
      for (let i = 0; i < n; i++) z[i] = D[i] * utils.gaussian(rng);
      for (let i = 0; i < n; i++) {
        let s = 0;
        for (let j = 0; j < n; j++) s += B[i * n + j] * z[j];
        y[i] = s;
      }
      for (let i = 0; i < n; i++) es.population[k * n + i] = mean[i] + es.sigma * y[i];
    }
  }

  /** One generation's update from the offspring's fitness (maximised), then the next sample. */
  function tell(es, fitness) {
    const { n, lambda, mu, w, population, mean } = es;
    es.counteval += lambda;
    const order = Array.from(fitness, (_, i) => i).sort((a, b) => fitness[b] - fitness[a] || a - b);
    const old = mean.slice();
    for (let i = 0; i < n; i++) {
      let s = 0;
      for (let k = 0; k < mu; k++) s += w[k] * population[order[k] * n + i];
      mean[i] = s;
    }
    const dm = new Float64Array(n);
    for (let i = 0; i < n; i++) dm[i] = (mean[i] - old[i]) / es.sigma;
    const { psn, hsig } = updatePaths(es, dm);
    updateCovariance(es, order, old, hsig);
    es.sigma *= Math.exp((es.cs / es.damps) * (psn / es.chiN - 1));
    if (es.counteval - es.eigeneval > lambda / (es.c1 + es.cmu) / n / 10) decompose(es);
    es.t++;
    sample(es);
  }

  /** The evolution paths p_σ and p_c; returns ‖p_σ‖ and the stall indicator h_σ. */
  function updatePaths(es, dm) {
    const { n, cs, cc, mueff, ps, pc, invsqrtC } = es;
    const csn = Math.sqrt(cs * (2 - cs) * mueff);
    for (let i = 0; i < n; i++) {
      let s = 0;
      for (let j = 0; j < n; j++) s += invsqrtC[i * n + j] * dm[j];
      ps[i] = (1 - cs) * ps[i] + csn * s;
    }
    let psn = 0;
    for (let i = 0; i < n; i++) psn += ps[i] * ps[i];
    psn = Math.sqrt(psn);
    const hsig =
      psn / Math.sqrt(1 - Math.pow(1 - cs, (2 * es.counteval) / es.lambda)) / es.chiN < 1.4 + 2 / (n + 1) ? 1 : 0;
    const ccn = Math.sqrt(cc * (2 - cc) * mueff);
    for (let i = 0; i < n; i++) pc[i] = (1 - cc) * pc[i] + hsig * ccn * dm[i];
    return { psn, hsig };
  }

  /** C ← (1 − c1 − cμ) C + c1 (p_c p_cᵀ + δ(h_σ) C) + cμ Σ w_k y_k y_kᵀ. */
  function updateCovariance(es, order, old, hsig) {
    const { n, mu, w, population, pc, C, c1, cmu, cc } = es;
    const art = new Float64Array(mu * n);
    for (let k = 0; k < mu; k++) {
      for (let i = 0; i < n; i++) art[k * n + i] = (population[order[k] * n + i] - old[i]) / es.sigma;
    }
    const keep = 1 - c1 - cmu;
    const fix = (1 - hsig) * cc * (2 - cc);
    for (let i = 0; i < n; i++) {
      for (let j = 0; j <= i; j++) {
        let r = 0;
        for (let k = 0; k < mu; k++) r += w[k] * art[k * n + i] * art[k * n + j];
        const v = keep * C[i * n + j] + c1 * (pc[i] * pc[j] + fix * C[i * n + j]) + cmu * r;
        C[i * n + j] = v;
        C[j * n + i] = v;
      }
    }
  }

  /** B and D from C's eigendecomposition, and C^(−1/2) = B D⁻¹ Bᵀ. */
  function decompose(es) {
    const { n, work, D, B, invsqrtC } = es;
    es.eigeneval = es.counteval;
    work.set(es.C);
    jacobiEigen(work, n, D, B);
    for (let i = 0; i < n; i++) D[i] = Math.sqrt(Math.max(D[i], 1e-20));
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        let s = 0;
        for (let k = 0; k < n; k++) s += (B[i * n + k] * B[j * n + k]) / D[k];
        invsqrtC[i * n + j] = s;
      }
    }
  }

  return { DEFAULTS, standardLambda, jacobiEigen, create };
});
