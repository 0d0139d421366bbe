/* eval/stats.js — intervals for reports: Wilson score intervals for rates, seeded percentile
 * bootstrap for means, quantiles. DOM-free, no dependencies but utils (the bootstrap's PRNG).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/stats', ['utils'], function (utils) {
  'use strict';

  const Z95 = 1.959963984540054; // two-sided 95 % normal quantile

  /** Wilson score interval for k successes in n trials: { p, lo, hi } as fractions.
   * https://en.wikipedia.org/wiki/Binomial_proportion_confidence_interval#Wilson_score_interval */
  function wilson(k, n, z) {
    const zz = z || Z95;
    if (!(n > 0)) return { p: null, lo: null, hi: null };
    const p = k / n;
    const z2 = zz * zz;
    const den = 1 + z2 / n;
    const centre = (p + z2 / (2 * n)) / den;
    const half = (zz * Math.sqrt((p * (1 - p)) / n + z2 / (4 * n * n))) / den;
    return { p, lo: Math.max(0, centre - half), hi: Math.min(1, centre + half) };
  }

  /** Linear-interpolation quantile (type 7) of a sorted array. */
  function quantileSorted(s, q) {
    if (s.length === 0) return null;
    const h = (s.length - 1) * q;
    const lo = Math.floor(h);
    const hi = Math.ceil(h);
    return s[lo] + (s[hi] - s[lo]) * (h - lo);
  }

  function quantile(values, q) {
    return quantileSorted(
      values.slice().sort((a, b) => a - b),
      q,
    );
  }

  function mean(values) {
    return values.length ? values.reduce((s, v) => s + v, 0) / values.length : null;
  }

  /** Percentile bootstrap 95 % interval of the mean: { mean, lo, hi }, from `resamples` resamples
   * drawn with a seeded PRNG (the same data and seed give the same interval). */
  function bootstrapMean(values, seed, resamples) {
    const v = values.filter((x) => x !== null && Number.isFinite(x));
    if (v.length === 0) return { mean: null, lo: null, hi: null };
    const B = resamples || 4000;
    const rng = utils.createRng(seed === undefined ? 1 : seed);
    const means = new Float64Array(B);
    for (let b = 0; b < B; b++) {
      let s = 0;
      for (let i = 0; i < v.length; i++) s += v[utils.randInt(rng, v.length)];
      means[b] = s / v.length;
    }
    means.sort();
    return { mean: mean(v), lo: quantileSorted(means, 0.025), hi: quantileSorted(means, 0.975) };
  }

  /** Percentile bootstrap 95 % interval of mean(xs) − mean(ys), resampling each group. */
  function bootstrapDiff(xs, ys, seed, resamples) {
    const a = xs.filter(Number.isFinite);
    const b = ys.filter(Number.isFinite);
    if (!a.length || !b.length) return { diff: null, lo: null, hi: null };
    const B = resamples || 4000;
    const rng = utils.createRng(seed === undefined ? 1 : seed);
    const d = new Float64Array(B);
    for (let k = 0; k < B; k++) {
      let sa = 0;
      let sb = 0;
      for (let i = 0; i < a.length; i++) sa += a[utils.randInt(rng, a.length)];
      for (let i = 0; i < b.length; i++) sb += b[utils.randInt(rng, b.length)];
      d[k] = sa / a.length - sb / b.length;
    }
    d.sort();
    return { diff: mean(a) - mean(b), lo: quantileSorted(d, 0.025), hi: quantileSorted(d, 0.975) };
  }

  /** Percentile bootstrap 95 % interval of the mean of a seeds × routes table (rows: one per seed, each a value per
   * route, the same routes in the same order), resampling the seeds and the routes, each with replacement. An
   * interval across seeds alone says how another seed would do on these routes; this one also how the seeds would
   * do on other routes of the same pool, which a pool of 30 routes leaves wide. { mean, lo, hi }. */
  function bootstrapSeedsRoutes(rows, seed, resamples) {
    const S = rows.length;
    const R = S ? rows[0].length : 0;
    if (!S || !R) return { mean: null, lo: null, hi: null };
    if (rows.some((r) => r.length !== R)) throw new Error('bootstrapSeedsRoutes: every seed needs a value per route');
    const B = resamples || 4000;
    const rng = utils.createRng(seed === undefined ? 1 : seed);
    const means = new Float64Array(B);
    const cols = new Int32Array(R);
    for (let b = 0; b < B; b++) {
      for (let j = 0; j < R; j++) cols[j] = utils.randInt(rng, R);
      let s = 0;
      for (let i = 0; i < S; i++) {
        const row = rows[utils.randInt(rng, S)];
        for (let j = 0; j < R; j++) s += row[cols[j]];
      }
      means[b] = s / (S * R);
    }
    means.sort();
    let total = 0;
    for (const row of rows) for (const v of row) total += v;
    return { mean: total / (S * R), lo: quantileSorted(means, 0.025), hi: quantileSorted(means, 0.975) };
  }

  return { Z95, wilson, quantile, quantileSorted, mean, bootstrapMean, bootstrapDiff, bootstrapSeedsRoutes };
});
