/* fitness.js — scores a finished episode (Eq. 7, or the points form of Eq. 12–13).
 * Owns: the units of C, D, T and V, and both fitness forms. Must not import anything but car; never
 * touches the browser. Definitions are repeated in docs/algorithm.md ("Fitness").
 *
 * Eq. 7: F = 0.4·C + 0.3·D − 0.2·T − 0.1·V, with every term on a per-mille scale of the episode:
 *   C = K · checkpoints passed / checkpoints of the route
 *   D = K · route progress made on steps without a boundary violation / route length
 *   T = 1000 · steps driven / step budget
 *   V = 1000 · violation steps / step budget
 * where K = 1000 / 0.7 ≈ 1428.6, so that a car which completes the route with perfect lane
 * discipline earns 0.4·C + 0.3·D = 1000 before the time and violation penalties. F lies in
 * [−300, 1000]; a clean finish in 40 % of the budget scores 920, so a population mean above the
 * paper's 850 stopping threshold means nearly every car finishes, cleanly and quickly.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('fitness', ['car'], function (car) {
  'use strict';

  const STATUS = car.STATUS;

  const DEFAULTS = Object.freeze({
    form: 'weighted', // 'weighted' (Eq. 7), 'points' (Eq. 12–13) or 'sparse' (beyond the paper: 0.4·C − crash)
    checkpointPoints: 100, // points per checkpoint (Eq. 12)
    finishBonus: 500, // points for completing the route (Section 3.D)
    crashTimePenalty: 0.5, // time factor added on leaving the track or crashing (Section 3.D)
    // Phase 2 (Fig. 8): also penalise crashes and near misses (trainer.js turns it on for city tracks)
    collisionFeedback: false,
    crashPenalty: 150, // per-mille points taken from a car whose episode ends in a crash or off the road
    nearMissWeight: 0.2, // weight of M = 1000 · near-miss steps / step budget
    headwayWeight: 0, // beyond the paper: weight of 1000 · tailgating steps / step budget (episode.js headwaySteps)
    // collision feedback: a car that stalled (timed out for lack of a new checkpoint) pays crashPenalty too (without
    // it, cars learn to stop: docs/city.md)
    stallIsCrash: true,
  });

  const K = 1000 / 0.7;

  /** The four terms of Eq. 7 for one car: { C, D, T, V }. */
  function terms(checkpoints, totalCheckpoints, disciplinedPx, routeLengthPx, steps, violations, maxSteps) {
    return {
      C: (K * checkpoints) / totalCheckpoints,
      D: (K * Math.min(disciplinedPx, routeLengthPx)) / routeLengthPx,
      T: (1000 * steps) / maxSteps,
      V: (1000 * violations) / maxSteps,
    };
  }

  /** Eq. 7. */
  function weighted(t) {
    return 0.4 * t.C + 0.3 * t.D - 0.2 * t.T - 0.1 * t.V;
  }

  /** Eq. 12–13: Points = 100 · checkpoints (+ finish bonus); Fitness = Points / TimeFactor, with
   * TimeFactor = 1 + (steps + violation steps) / budget (+ crashTimePenalty after a crash). */
  function points(checkpoints, finished, crashed, steps, violations, maxSteps, opts) {
    const o = opts || DEFAULTS;
    const pts = checkpoints * o.checkpointPoints + (finished ? o.finishBonus : 0); // Eq. 12
    const timeFactor = 1 + (steps + violations) / maxSteps + (crashed ? o.crashTimePenalty : 0);
    return pts / timeFactor; // Eq. 13
  }

  /** Collision feedback (Phase 2, Fig. 8), subtracted from Eq. 7 or Eq. 13:
   * crashPenalty · [crashed or off-road] + nearMissWeight · 1000 · near-miss steps / budget, and,
   * beyond the paper, + headwayWeight · 1000 · tailgating steps / budget (0 at the paper's setting). */
  function feedback(crashed, nearMisses, tailgating, maxSteps, opts) {
    const near = (opts.nearMissWeight * 1000 * nearMisses) / maxSteps;
    return (crashed ? opts.crashPenalty : 0) + near + (opts.headwayWeight * 1000 * tailgating) / maxSteps;
  }

  /** Beyond the paper (issue 19): the sparse-reward form the paper's robustness claim is about —
   * checkpoints and crashes only: F = 0.4·C − crashPenalty · [crashed or off-road]. No progress
   * between checkpoints, no time or violation penalty. */
  function sparse(checkpoints, totalCheckpoints, crashed, opts) {
    return (0.4 * K * checkpoints) / totalCheckpoints - (crashed ? opts.crashPenalty : 0);
  }

  /** Car i's score so far under opts (a full DEFAULTS object): at the end of its episode, its
   * fitness. Allocation-free, so a learner can score every step (optimizers/ppo-rollout.js: the
   * reward of a step is the change in this score, and a car's return is its fitness). */
  function carScore(ep, i, opts) {
    const rd = ep.road;
    const st = ep.status[i];
    let f;
    if (opts.form === 'points') {
      const fin = st === STATUS.FINISHED;
      f = points(ep.checkpoints[i], fin, car.crashed(st), ep.steps[i], ep.violations[i], ep.maxSteps, opts);
    } else if (opts.form === 'sparse') f = sparse(ep.checkpoints[i], rd.totalCheckpoints, car.crashed(st), opts);
    else {
      const total = rd.totalCheckpoints;
      const L = rd.routeLengthPx;
      f = weighted(terms(ep.checkpoints[i], total, ep.disciplined[i], L, ep.steps[i], ep.violations[i], ep.maxSteps));
    }
    if (opts.collisionFeedback && opts.form !== 'sparse') {
      const stalled = st === STATUS.TIMEOUT && ep.sinceCheckpoint[i] >= ep.stallSteps;
      const failed = car.crashed(st) || (opts.stallIsCrash && stalled);
      const tailgating = opts.headwayWeight > 0 ? ep.tailgating[i] : 0; // read only when the term is on
      f -= feedback(failed, ep.nearMisses[i], tailgating, ep.maxSteps, opts);
    }
    return f;
  }

  const FORMS = Object.freeze(['weighted', 'points', 'sparse']);

  /** Fitness of every car of a finished episode, written into out[o ..] (statuses: car.STATUS). */
  function scoreEpisode(ep, out, o, options) {
    const opts = Object.assign({}, DEFAULTS, options || {});
    if (opts.form !== undefined && !FORMS.includes(opts.form))
      throw new Error(`fitness form must be one of ${FORMS.join(', ')}, got ${opts.form}`);
    for (let i = 0; i < ep.count; i++) out[o + i] = carScore(ep, i, opts);
    return out;
  }

  return { DEFAULTS, FORMS, K, terms, weighted, points, sparse, feedback, carScore, scoreEpisode };
});
