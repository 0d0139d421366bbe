/* eval/races.js — race mode measured: the page's races (city/race.js) run headless on fresh
 * routes, so "do the shipped racers finish?" is a number, not an impression. Owns: the races of
 * a check (route seeds of a city map's test or held-out pool, the route's traffic and blocks, an
 * optional adversary level), the racers' outcomes and their summary. DOM-free.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/races', [
  'road',
  'city/race',
  'city/cityroutes',
  'eval/references',
], function (road, race, cityroutes, references) {
  'use strict';

  const DEFAULTS = Object.freeze({
    races: 10, // races per check
    pool: 'test', // route seeds: 'test' (training area, never trained on) or 'heldout' (held-out area)
    adversaries: 0, // adversary level of the races (0: the page's default)
    maxSteps: 20000, // a race that has not ended by then is stopped (every racer still out counts as not finished)
    open: false, // real races (city/race.js): open streets, solid racers; racers may be route-aware
    deadHeatS: 0.5, // s: every racer finishing within this of the winner is a dead heat, not a race decided
  });

  /** Runs one race to its end: from → to on mapData with racers [{ name, genome }]. */
  function runRace(mapData, from, to, racers, options) {
    const r = race.createRace(mapData, from, to, racers, options);
    r.countdown = 0;
    r.state = 'racing';
    while (r.state !== 'done' && r.step < options.maxSteps) race.stepRace(r, null);
    return race.standings(r);
  }

  /** Races every racer together on `races` routes of the pool: { races: [{ seed, rows, outcome }],
   * finished, runs, byRacer: { name: finished }, racerCrashes (racers out by hitting a racer),
   * outcomes: { decided, 'dead heat', 'nobody finished' } }. racers: [{ name, genome, route? }]. */
  function raceCheck(mapData, racers, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const first = cityroutes.RANGES[o.pool][0];
    const out = { races: [], finished: 0, runs: 0, byRacer: {}, racerCrashes: 0 };
    out.outcomes = { decided: 0, 'dead heat': 0, 'nobody finished': 0 };
    for (const rc of racers) out.byRacer[rc.name] = 0;
    for (let k = 0; k < o.races; k++) {
      const seed = first + 500000 + k; // routes of the pool that the metrics' first routes do not use
      const pick = cityroutes.pickRoute(mapData, seed);
      const settings = { seed, adversaries: o.adversaries, maxSteps: o.maxSteps, open: o.open };
      if (o.raySpreadRad !== undefined) settings.raySpreadRad = o.raySpreadRad; // the racers' fan
      if (o.rayFocus !== undefined) settings.rayFocus = o.rayFocus;
      const rows = runRace(mapData, pick.from, pick.to, racers, settings);
      const outcome = outcomeOf(rows, o);
      out.races.push({ seed, from: pick.from, to: pick.to, rows, outcome });
      out.outcomes[outcome]++;
      for (const row of rows) {
        out.runs++;
        if (row.crashedInto === 'racer') out.racerCrashes++;
        if (row.timeS !== null) {
          out.finished++;
          out.byRacer[row.name]++;
        }
      }
    }
    return out;
  }

  /** The floor and the ceiling of a check's races: each reference controller (eval/references.js) alone on the road
   * of each race (race.raceTrack: its streets, destination, traffic and adversaries, options as the check's: open,
   * adversaries), from the route's start. check: raceCheck's result, or any { races: [{ seed, from, to }] }. Returns
   * { routes, parked, random, blind, expert }: how many of the roads each reached the destination on. */
  function referencesAlone(mapData, check, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const settings = (r) => ({ seed: r.seed, open: o.open, adversaries: o.adversaries });
    const roads = check.races.map((r) => road.buildRoad(race.raceTrack(mapData, r.from, r.to, settings(r)), 'race'));
    const out = { routes: roads.length };
    for (const [name, m] of Object.entries(references.measureAll(roads, { seed: 1 })))
      out[name] = m.perTrack.filter((t) => t.status === 'finished').length;
    return out;
  }

  /** How a race ended: 'decided' (someone won, and not every racer in a dead heat with the winner),
   * 'dead heat' (all finished within deadHeatS of the winner), or 'nobody finished'. */
  function outcomeOf(rows, o) {
    const times = rows.filter((r) => r.timeS !== null).map((r) => r.timeS);
    if (!times.length) return 'nobody finished';
    const all = times.length === rows.length;
    return all && rows.length > 1 && Math.max(...times) - Math.min(...times) < o.deadHeatS ? 'dead heat' : 'decided';
  }

  return { DEFAULTS, runRace, raceCheck, referencesAlone };
});
