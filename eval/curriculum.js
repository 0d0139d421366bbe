/* eval/curriculum.js — fresh draws: the tracks a generation is judged on, drawn afresh each
 * generation from the procedural training range, so the GA cannot fit a fixed set of layouts.
 * Owns: which circuits generation g draws (the same for every car of the generation, a pure
 * function of the run seed and g), and the fixed selection set the final brain is chosen on.
 * Beyond the paper (which trains on a fixed list): opt-in with fresh > 0. DOM-free.
 *
 * A schedule = the fixed roads (the --tracks list) + `fresh` circuits from trackgen's train range,
 * seed deriveSeed(runSeed, 9, g, k) mod the range, of one family or alternating (MIXES). The final
 * choice (optimizers/finalchoice.js finalBest) is made on the fixed roads + `select` circuits of the train range,
 * drawn as for generation SELECTION, never on a validation or test seed. On a city map (option
 * map) the draws are routes of its training range
 * (city/cityroutes.js), with the map's adversary level — or, with option `levels`, a competence
 * curriculum: the draws start at the first level of the list and move to the next once a
 * generation's cars finished at least `rise` of their drawn routes (observe); the final choice is
 * made at the last level. The level a generation draws at is a function of the generations
 * before it, which every worker count scores alike, so runs stay deterministic.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/curriculum', [
  'utils',
  'road',
  'car',
  'city/cityroutes',
  'eval/trackgen',
], function (utils, road, car, cityroutes, trackgen) {
  'use strict';

  const DEFAULTS = Object.freeze({
    fresh: 0, // circuits drawn afresh per generation (0: the paper's fixed curriculum)
    select: 20, // circuits of the train range the final brain is chosen on (with fresh > 0)
    levels: null, // city maps: adversary levels, lowest first, for a competence curriculum (null: the map's)
    families: null, // circuits: families (or mixes; 'circuits' the default layouts), easiest first, the same way
    rise: 0.5, // with levels or families: share of the drawn roads a generation's cars finish before the next
  });

  const SELECTION = 0x7fffffff; // the "generation" whose draw is the selection set

  /** The training-range seeds generation g draws (count of them); range: [lo, hi) of the seeds
   * (trackgen's train range unless given: a city map's is cityroutes.RANGES.train). */
  function freshSeeds(runSeed, generation, count, range) {
    const [lo, hi] = range || trackgen.RANGES.train;
    const out = [];
    for (let k = 0; k < count; k++) out.push(lo + (utils.deriveSeed(runSeed, 9, generation, k) % (hi - lo)));
    return out;
  }

  // draws that alternate families: draw k of a generation is of family list[k % length] (null: the
  // default 2-lane layouts). mixed: half 2-lane circuits, half 3-lane ones (trackgen's three);
  // following: half 2-lane circuits, half 1-lane ones with slow cars to follow (trackgen's follow).
  const MIXES = Object.freeze({ mixed: Object.freeze([null, 'three']), following: Object.freeze([null, 'follow']) });

  // circuit families fresh draws may use: every trackgen family but the held-out dense one (track
  // adaptation, Table 3), and every mix
  const HELD_OUT = Object.freeze(['dense']);
  const DRAW_FAMILIES = Object.freeze(
    Object.keys(trackgen.FAMILIES)
      .filter((f) => !HELD_OUT.includes(f))
      .concat(Object.keys(MIXES)),
  );

  /** The family of draw k under option family (a trackgen family, a mix, or none). */
  function familyOf(family, k) {
    const mix = family && MIXES[family];
    return mix ? mix[k % mix.length] : family;
  }

  /** The name of circuit `seed` of family as circuit builds it, and of route `seed` of map as route builds it. */
  const circuitName = (seed, family) => `${family || 'gen'}-${seed}`;
  const routeName = (map, seed) =>
    map.name + cityroutes.variantSuffix(seed, map.level || 0, !!map.open, map.traffic, !!map.yielding);

  /** A built road for circuit `seed` of the training range, of trackgen's default layouts or of
   * one of its families (named FAMILY-SEED, as cli/nodeio.js loads it). */
  function circuit(seed, family) {
    const f = family ? trackgen.FAMILIES[family] : null;
    if (family && !f) throw new Error(`no circuit family ${JSON.stringify(family)}`);
    return road.buildRoad(trackgen.generate(seed, f), circuitName(seed, family));
  }

  /** The draw of a city map: route `seed` of map { data, name, level, open, traffic, yielding } (name
   * MAP-rSEED[-aL][-tN][-y][-open], as cli/nodeio.js loads it; traffic unset: the route's own). */
  function route(map, seed) {
    const data = cityroutes.variant(map.data, seed, map.level || 0, !!map.open, map.traffic, !!map.yielding);
    return road.buildRoad(data, routeName(map, seed)); // the map as named, then -rSEED…
  }

  /** fixed: built roads (road.buildRoad) always in the curriculum; options: DEFAULTS + seed, and
   * map ({ data, name, level }) to draw routes of a city map's training range instead of circuits. */
  function createSchedule(fixed, options) {
    const o = Object.assign({}, DEFAULTS);
    for (const [k, v] of Object.entries(options || {})) if (v !== undefined) o[k] = v; // unset: the default
    for (const k of ['fresh', 'select'])
      if (!Number.isInteger(o[k]) || o[k] < 0) throw new Error(`${k} must be a whole number ≥ 0, got ${o[k]}`);
    let selection = null;
    const range = o.map ? cityroutes.RANGES.train : trackgen.RANGES.train;
    if (o.family && !MIXES[o.family] && !trackgen.FAMILIES[o.family])
      throw new Error(`no circuit family ${JSON.stringify(o.family)}`);
    checkLevels(o);
    checkFamilies(o);
    const stages = o.levels || o.families; // a competence curriculum's steps, or null
    let stage = 0; // with levels or families: which of them the draws are at
    const mapAt = (k) => (o.levels ? Object.assign({}, o.map, { level: o.levels[k] }) : o.map);
    const familyAt = (k) => (o.families ? (o.families[k] === 'circuits' ? null : o.families[k]) : o.family);
    const drawAt = (at) => (o.map ? (sd) => route(mapAt(at), sd) : (sd, k) => circuit(sd, familyOf(familyAt(at), k)));
    const draw = (sd, k) => drawAt(stage)(sd, k);
    const nameOf = (sd, k) => (o.map ? routeName(mapAt(stage), sd) : circuitName(sd, familyOf(familyAt(stage), k)));
    return {
      fresh: o.fresh,
      select: o.select,
      fixed,
      /** The adversary level the draws are at now (a city map), or null. */
      level() {
        return o.map ? mapAt(stage).level || 0 : null;
      },
      /** The circuit family (or mix) the draws are of now: 'circuits' for the default layouts; null on a map. */
      family() {
        return o.map ? null : familyAt(stage) || 'circuits';
      },
      /** Is a competence curriculum (circuit families, or a city map's adversary levels) still below its
       * last step? Then a population that reaches the mean-fitness target moves up instead of stopping
       * (holdTarget): the target is the last step's. */
      climbing() {
        return !!stages && stage < stages.length - 1;
      },
      /** A generation's cars finished this share of its drawn roads: with levels or families, the
       * draws may move up. */
      observe(finishedShare) {
        if (stages && stage < stages.length - 1 && finishedShare >= o.rise) stage++;
      },
      /** The roads generation g is judged on (fixed first). */
      roadsFor(generation) {
        if (!o.fresh) return fixed;
        return fixed.concat(freshSeeds(o.seed, generation, o.fresh, range).map(draw));
      },
      /** The names (road.file) of the roads roadsFor(generation) draws, in order, none of them built: a worker pool
       * builds them in its workers (cli/parallel.js useDraws). */
      drawNames(generation) {
        if (!o.fresh) return [];
        return freshSeeds(o.seed, generation, o.fresh, range).map(nameOf);
      },
      /** Road k of roadsFor(generation), the only one drawn (a learner whose roads start over one by
       * one: optimizers/ppo-rollout.js). */
      roadAt(generation, k) {
        if (k < fixed.length) return fixed[k];
        return draw(freshSeeds(o.seed, generation, o.fresh, range)[k - fixed.length], k - fixed.length);
      },
      /** The roads the final brain is chosen on. */
      selectionRoads() {
        if (!o.fresh) return fixed;
        if (selection) return selection;
        const atLast = drawAt(stages ? stages.length - 1 : 0); // the final choice is made at the last step
        selection = fixed.concat(freshSeeds(o.seed, SELECTION, o.select, range).map(atLast));
        return selection;
      },
    };
  }

  function checkLevels(o) {
    if (o.levels === null) return;
    const ok = Array.isArray(o.levels) && o.levels.length > 0 && o.levels.every((l) => Number.isInteger(l) && l >= 0);
    if (!ok) throw new Error(`levels must be a list of adversary levels (whole numbers ≥ 0), got ${o.levels}`);
    if (!o.map) throw new Error('levels (a competence curriculum of adversary levels) need a city map');
    if (!o.fresh) throw new Error('levels (a competence curriculum) need fresh draws (fresh > 0)');
    if (!(o.rise >= 0 && o.rise <= 1)) throw new Error(`rise must be a share within 0..1, got ${o.rise}`);
  }

  function checkFamilies(o) {
    if (o.families === null) return;
    const known = (f) => f === 'circuits' || DRAW_FAMILIES.includes(f);
    if (!Array.isArray(o.families) || !o.families.length || !o.families.every(known))
      throw new Error(
        `families must be a list of circuit families (circuits, ${DRAW_FAMILIES.join(', ')}), got ${o.families}`,
      );
    if (o.map) throw new Error('families (a curriculum of circuit families) are for circuits, not a city map');
    if (o.family) throw new Error('families and family: give one of them');
    if (!o.fresh) throw new Error('families (a competence curriculum) need fresh draws (fresh > 0)');
    if (!(o.rise >= 0 && o.rise <= 1)) throw new Error(`rise must be a share within 0..1, got ${o.rise}`);
  }

  /** Share of the episodes of a generation's results (trainer results, one per road) from road
   * `from` on that finished: what a competence curriculum observes. */
  function finishedShare(results, from) {
    let k = 0;
    let n = 0;
    for (let r = from; r < results.length; r++) {
      const status = results[r].status;
      for (let i = 0; i < status.length; i++) {
        n++;
        if (status[i] === car.STATUS.FINISHED) k++;
      }
    }
    return n ? k / n : 0;
  }

  /** Before generation tr.generation of trainer tr, whose roads are still the last generation's:
   * the curriculum sees how its drawn roads went, and while it is climbing (circuit families, adversary
   * levels), the mean-fitness target cannot end the run; it applies again at the last step. Deterministic: it
   * depends only on generations already scored. */
  function beforeGeneration(schedule, tr) {
    if (tr.generation > 0) schedule.observe(finishedShare(tr.results, schedule.fixed.length));
    holdTarget(schedule, tr);
  }

  const heldTargets = new WeakMap(); // trainer → its own mean-fitness target

  /** The mean-fitness target of tr, held off (Infinity) while the schedule is climbing. */
  function holdTarget(schedule, tr) {
    if (!heldTargets.has(tr)) heldTargets.set(tr, tr.ga.targetMeanFitness);
    const target = schedule.climbing() ? Infinity : heldTargets.get(tr);
    if (tr.ga.targetMeanFitness !== target) tr.ga = Object.assign({}, tr.ga, { targetMeanFitness: target });
  }

  /** What fresh draws change in the trainer (trainer.js options): a generation's fitness is on its
   * own tracks, so "no new best for 15 generations" compares draws, not drivers — the stagnation
   * rule is off (the paper's cap and mean-fitness target stay) — and the best of every generation
   * is a final candidate. Options given explicitly win (cli/train.js --stagnation). */
  function trainerOptions(fresh) {
    return fresh > 0 ? { stagnationLimit: Infinity, keepGenerationBests: true } : {};
  }

  return {
    DEFAULTS,
    MIXES,
    HELD_OUT,
    DRAW_FAMILIES,
    freshSeeds,
    familyOf,
    createSchedule,
    trainerOptions,
    finishedShare,
    beforeGeneration,
  };
});
