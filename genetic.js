/* genetic.js — the operators of Algorithm 1 over a population of flat genomes.
 * Owns: selection (tournament, roulette), crossover (two-point at matrix boundaries, uniform),
 * adaptive mutation (Eq. 11) with Gaussian and heavy-tailed steps, elitism, the fitness-scaled
 * update of Eq. 14–15, and the stopping rule. Must not import anything but utils; never touches
 * the browser; every random draw comes from the rng passed in.
 *
 * A population is one Float64Array of size × genomeLength (genome i at i · genomeLength).
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('genetic', ['utils'], function (utils) {
  'use strict';

  const DEFAULTS = Object.freeze({
    populationSize: 150, // m (Eq. 8, Table 2)
    maxGenerations: 75, // T (Table 2)
    selection: 'tournament', // 'tournament' (Section 3.C.2b) or 'roulette' (Fig. 3)
    tournamentSize: 5, // k
    crossover: 'two-point', // 'two-point' at matrix boundaries (Section 3.C.2c) or 'uniform' (Section 3.D)
    crossoverProbability: 0.7, // Table 2
    mutationRate: 0.04, // μ: probability that a gene is perturbed (Table 2)
    adaptiveMutation: true, // μ_adaptive = μ(1 − f/f_max) (Eq. 11); false keeps μ fixed
    mutationSigma: 0.2, // standard deviation of a Gaussian perturbation (genes live in [−1, 1])
    heavyTailProbability: 0.1, // share of perturbations drawn from a Cauchy instead (larger jumps)
    heavyTailScale: 0.2, // Cauchy scale of a heavy-tailed jump
    eliteFraction: 0.02, // ε: the top 2 % (3 of 150) are copied unchanged
    fitnessUpdate: false, // apply the fitness-scaled update of Eq. 14–15 to offspring
    learningRate: 0.02, // α of Eq. 14 (Table 2)
    targetMeanFitness: 850, // stop when the mean fitness exceeds this (Section 3.C.2e)
    stagnationLimit: 15, // stop after this many generations without a new best
    geneMin: -1, // Eq. 6: Ω ∈ [−1, 1]^n
    geneMax: 1,
  });

  function options(o) {
    const opts = Object.assign({}, DEFAULTS, o || {});
    if (!['tournament', 'roulette'].includes(opts.selection))
      throw new Error(`selection must be "tournament" or "roulette", got ${JSON.stringify(opts.selection)}`);
    if (!['two-point', 'uniform'].includes(opts.crossover))
      throw new Error(`crossover must be "two-point" or "uniform", got ${JSON.stringify(opts.crossover)}`);
    if (!(Number.isInteger(opts.populationSize) && opts.populationSize >= 2))
      throw new Error(`populationSize must be a whole number ≥ 2, got ${opts.populationSize}`);
    if (!(Number.isInteger(opts.tournamentSize) && opts.tournamentSize >= 1))
      throw new Error(`tournamentSize must be a whole number ≥ 1, got ${opts.tournamentSize}`);
    for (const k of ['crossoverProbability', 'mutationRate', 'eliteFraction', 'heavyTailProbability']) {
      if (!(opts[k] >= 0 && opts[k] <= 1)) throw new Error(`${k} must be within 0..1, got ${opts[k]}`);
    }
    return opts;
  }

  /** Number of elites: e = ⌊p·ε⌉ (Algorithm 1, step viii): 3 of 150 at 2 %. */
  function eliteCount(populationSize, eliteFraction) {
    return Math.min(populationSize, Math.round(populationSize * eliteFraction));
  }

  /** Tournament of size k (with replacement): the fittest of k uniformly drawn individuals. */
  function tournamentSelect(fitness, k, rng) {
    let best = utils.randInt(rng, fitness.length);
    for (let j = 1; j < k; j++) {
      const c = utils.randInt(rng, fitness.length);
      if (fitness[c] > fitness[best]) best = c;
    }
    return best;
  }

  /** Roulette wheel (Fig. 3): probability proportional to fitness − min fitness (+ a small
   * floor so that a population of equals is drawn uniformly). */
  function rouletteSelect(fitness, rng, fMin, total) {
    let r = rng() * total;
    const floor = total / fitness.length / 1e6 + 1e-12;
    for (let i = 0; i < fitness.length; i++) {
      r -= fitness[i] - fMin + floor;
      if (r <= 0) return i;
    }
    return fitness.length - 1;
  }

  /** Two-point crossover with both cut points on block boundaries (W1 | b1 | W2 | b2): the child
   * takes parent a outside [c1, c2) and parent b inside. boundaries = net.boundaries
   * ([0, 80, 90, 110, 112] for [8-10-2]); the pair (0, end) — a plain copy of b — is excluded.
   * Returns the cut points packed as c1 · 65536 + c2 (so tests can check them, no allocation). */
  function crossoverTwoPoint(pop, aOff, bOff, child, cOff, len, boundaries, rng) {
    if (!boundaries || boundaries.length < 3) boundaries = everyIndex(len); // no blocks: any two cut points
    const nb = boundaries.length;
    let i;
    let j;
    do {
      i = utils.randInt(rng, nb);
      j = utils.randInt(rng, nb);
    } while (i === j || (Math.min(i, j) === 0 && Math.max(i, j) === nb - 1));
    const c1 = boundaries[Math.min(i, j)];
    const c2 = boundaries[Math.max(i, j)];
    for (let g = 0; g < len; g++) child[cOff + g] = g >= c1 && g < c2 ? pop[bOff + g] : pop[aOff + g];
    return c1 * 65536 + c2;
  }

  const everyIndexCache = new Map();
  function everyIndex(len) {
    if (!everyIndexCache.has(len))
      everyIndexCache.set(
        len,
        Array.from({ length: len + 1 }, (_, k) => k),
      );
    return everyIndexCache.get(len);
  }

  /** Uniform crossover: each gene from either parent with probability 1/2. */
  function crossoverUniform(pop, aOff, bOff, child, cOff, len, rng) {
    for (let g = 0; g < len; g++) child[cOff + g] = rng() < 0.5 ? pop[aOff + g] : pop[bOff + g];
  }

  /** Eq. 11: μ_adaptive = μ · (1 − f / f_max). Fitness may be negative, so f and f_max are taken
   * relative to the generation's worst (f − f_min); the ratio is clamped to [0, 1]. */
  function adaptiveRate(mu, f, fMin, fMax) {
    const span = fMax - fMin;
    if (!(span > 0)) return mu;
    return mu * (1 - utils.clamp((f - fMin) / span, 0, 1));
  }

  /** Perturbs each gene with probability rate: a Gaussian step (σ) or, with probability
   * heavyTailProbability, a Cauchy jump; genes are clamped to [geneMin, geneMax] (Eq. 6).
   * Returns how many genes changed. */
  function mutate(genome, off, len, rate, opts, rng) {
    let changed = 0;
    for (let g = 0; g < len; g++) {
      if (rng() >= rate) continue;
      const step =
        rng() < opts.heavyTailProbability
          ? utils.cauchy(rng) * opts.heavyTailScale
          : utils.gaussian(rng) * opts.mutationSigma;
      genome[off + g] = utils.clamp(genome[off + g] + step, opts.geneMin, opts.geneMax);
      changed++;
    }
    return changed;
  }

  /** Eq. 14–15: Δw = α · f(x) · r · (p − f(x)), w' = w + Δw, with r ∈ [0, 1] drawn per weight.
   * f and p (the population mean) are normalised to [0, 1] by the generation's fitness range,
   * so that the step is small (|Δw| ≤ α/4) and shrinks for the strongest controllers. */
  function fitnessScaledUpdate(genome, off, len, f, mean, fMin, fMax, alpha, opts, rng) {
    const span = fMax - fMin;
    if (!(span > 0)) return;
    const fx = (f - fMin) / span;
    const p = (mean - fMin) / span;
    for (let g = 0; g < len; g++) {
      genome[off + g] = utils.clamp(genome[off + g] + alpha * fx * rng() * (p - fx), opts.geneMin, opts.geneMax);
    }
  }

  /** Indices sorted by fitness, best first (ties by index, so the order is deterministic). */
  function rank(fitness) {
    const idx = Array.from(fitness, (_, i) => i);
    idx.sort((a, b) => fitness[b] - fitness[a] || a - b);
    return idx;
  }

  /** P(t+1) = M(P(t)) (Eq. 9): elites copied unchanged, then offspring by selection, crossover
   * (with probability crossoverProbability; otherwise a copy of the first parent) and adaptive
   * mutation. Returns { population, elites, stats }. Called once per generation, so it may
   * allocate (the per-step loop never calls it). */
  function nextGeneration(pop, fitness, len, o, rng) {
    const opts = options(o);
    const n = fitness.length;
    const out = new Float64Array(n * len);
    const order = rank(fitness);
    let fMin = Infinity;
    let fMax = -Infinity;
    let sum = 0;
    for (let i = 0; i < n; i++) {
      const f = fitness[i];
      if (f < fMin) fMin = f;
      if (f > fMax) fMax = f;
      sum += f;
    }
    const mean = sum / n;
    const total = sum - n * fMin + n * ((sum - n * fMin) / n / 1e6 + 1e-12);
    const e = eliteCount(n, opts.eliteFraction);
    for (let k = 0; k < e; k++) out.set(pop.subarray(order[k] * len, order[k] * len + len), k * len); // step viii
    const boundaries = o && o.boundaries ? o.boundaries : null; // null: plain two-point crossover
    let crossovers = 0;
    let mutatedGenes = 0;
    for (let c = e; c < n; c++) {
      const pick = () =>
        opts.selection === 'roulette'
          ? rouletteSelect(fitness, rng, fMin, total)
          : tournamentSelect(fitness, opts.tournamentSize, rng);
      const a = pick();
      const b = pick(); // step v
      const cOff = c * len;
      if (rng() < opts.crossoverProbability) {
        // step vi
        crossovers++;
        if (opts.crossover === 'uniform') crossoverUniform(pop, a * len, b * len, out, cOff, len, rng);
        else crossoverTwoPoint(pop, a * len, b * len, out, cOff, len, boundaries, rng);
      } else out.set(pop.subarray(a * len, a * len + len), cOff);
      const fParent = Math.max(fitness[a], fitness[b]);
      // step vii, Eq. 11
      const rate = opts.adaptiveMutation ? adaptiveRate(opts.mutationRate, fParent, fMin, fMax) : opts.mutationRate;
      mutatedGenes += mutate(out, cOff, len, rate, opts, rng);
      if (opts.fitnessUpdate)
        fitnessScaledUpdate(out, cOff, len, fParent, mean, fMin, fMax, opts.learningRate, opts, rng);
    }
    return {
      population: out,
      elites: order.slice(0, e),
      stats: { best: fMax, mean, worst: fMin, bestIndex: order[0], crossovers, mutatedGenes },
    };
  }

  /** Algorithm 1's loop condition plus Section 3.C.2e's mean-fitness target. Returns the reason
   * to stop ('generations', 'target', 'stagnation') or '' to go on. */
  function stopReason(state, o) {
    const opts = Object.assign({}, DEFAULTS, o || {});
    if (state.generation >= opts.maxGenerations) return 'generations';
    if (state.lastMean > opts.targetMeanFitness) return 'target';
    if (state.stagnant >= opts.stagnationLimit) return 'stagnation';
    return '';
  }

  return {
    DEFAULTS,
    options,
    eliteCount,
    tournamentSelect,
    rouletteSelect,
    crossoverTwoPoint,
    crossoverUniform,
    adaptiveRate,
    mutate,
    fitnessScaledUpdate,
    rank,
    nextGeneration,
    stopReason,
  };
});
