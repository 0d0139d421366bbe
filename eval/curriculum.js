/* eval/curriculum.js — fresh draws: the tracks a generation is judged on, drawn afresh each
 * generation from the procedural training range, so the GA cannot fit a fixed set of layouts.
 * Owns: which circuits generation g draws (the same for every car of the generation, a pure
 * function of the run seed and g), and the fixed selection set the final brain is chosen on.
 * Beyond the paper (which trains on a fixed list): opt-in with fresh > 0. DOM-free.
 *
 * A schedule = the fixed roads (the --tracks list) + `fresh` circuits from trackgen's train range,
 * seed deriveSeed(runSeed, 9, g, k) mod the range. The final choice (trainer.finalBest) is made
 * on the fixed roads + `select` circuits of the train range drawn for generation −1, never on a
 * validation or test seed.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/curriculum', [
  'utils',
  'road',
  'eval/trackgen',
], function (utils, road, trackgen) {
  'use strict';

  const DEFAULTS = Object.freeze({
    fresh: 0, // circuits drawn afresh per generation (0: the paper's fixed curriculum)
    select: 20, // circuits of the train range the final brain is chosen on (with fresh > 0)
  });

  const SELECTION = 0x7fffffff; // the "generation" whose draw is the selection set

  /** The training-range seeds generation g draws (count of them). */
  function freshSeeds(runSeed, generation, count) {
    const [lo, hi] = trackgen.RANGES.train;
    const out = [];
    for (let k = 0; k < count; k++) out.push(lo + (utils.deriveSeed(runSeed, 9, generation, k) % (hi - lo)));
    return out;
  }

  /** A built road for circuit `seed` of the training range. */
  function circuit(seed) {
    return road.buildRoad(trackgen.generate(seed), `gen-${seed}`);
  }

  /** fixed: built roads (road.buildRoad) always in the curriculum; options: DEFAULTS + seed. */
  function createSchedule(fixed, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    if (!Number.isInteger(o.fresh) || o.fresh < 0) throw new Error(`fresh must be a whole number ≥ 0, got ${o.fresh}`);
    if (!Number.isInteger(o.select) || o.select < 0) throw new Error(`select must be a whole number ≥ 0, got ${o.select}`);
    let selection = null;
    return {
      fresh: o.fresh,
      select: o.select,
      fixed,
      /** The roads generation g is judged on (fixed first). */
      roadsFor(generation) {
        if (!o.fresh) return fixed;
        return fixed.concat(freshSeeds(o.seed, generation, o.fresh).map(circuit));
      },
      /** The roads the final brain is chosen on. */
      selectionRoads() {
        if (!o.fresh) return fixed;
        if (!selection) selection = fixed.concat(freshSeeds(o.seed, SELECTION, o.select).map(circuit));
        return selection;
      },
    };
  }

  return { DEFAULTS, freshSeeds, createSchedule };
});
