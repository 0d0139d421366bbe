/* cli/navigateraces.js — the real races of `npm run navigate` (cli/navigate.js): the --racers' route-aware racers
 * alone, as the page's real race ticks them, and beside the corridor drivers, on fresh routes of each place, summed
 * up for the report (cli/navigatereport.js raceLines). Node-only.
 */
'use strict';
const nodeio = require('./nodeio.js');
const races = require('../eval/races.js');

/** Real races (city/race.js open: open streets, solid racers) on fresh routes of each place (pools: the report's
 * two), of the drivers of the seeds a.racerSeeds (navigateoptions.js racerSeeds; fan: the route-aware racers' fan):
 * { routeAware: the route-aware racers alone, as the page's real race ticks them; both: both kinds together, as
 * before (2026-12-24): the corridor racers do not know the way }, each { place: summary }. */
function realRaces(a, runs, pools, fan) {
  const data = nodeio.loadMap(a.map).data;
  const corridor = [];
  const route = [];
  for (const seed of a.racerSeeds) {
    const run = runs.find((r) => r.seed === seed);
    corridor.push({ name: `corridor ${run.seed}`, genome: Float64Array.from(run.genomes.corridor) });
    route.push({ name: `route-aware ${run.seed}`, genome: Float64Array.from(run.genomes.route), route: true, fan });
  }
  const both = [];
  corridor.forEach((c, k) => both.push(c, route[k]));
  const routeAware = racesOf(a, data, route, pools);
  return { routeAware, both: racesOf(a, data, both, pools), references: referencesOn(data, routeAware) };
}

/** The floor and the ceiling of the races, per place: each reference alone on each race's road (eval/races.js
 * referencesAlone). */
function referencesOn(data, raced) {
  const out = {};
  for (const [place, r] of Object.entries(raced)) {
    out[place] = races.referencesAlone(data, { races: r.routes }, { open: true });
  }
  return out;
}

/** The real races of these racers on fresh routes of each place: { place: { races, perKind, finished: { corridor,
 * route }, winners, outcomes, racerCrashes, byRacer } } (perKind: route-aware racers). */
function racesOf(a, data, racers, pools) {
  const out = {};
  pools.forEach((pool, k) => {
    const r = races.raceCheck(data, racers, { races: a.races, pool, open: true });
    const place = ['test', 'heldout'][k];
    const kinds = { corridor: 0, route: 0 };
    for (const [name, n] of Object.entries(r.byRacer)) kinds[name.startsWith('route') ? 'route' : 'corridor'] += n;
    const winners = { corridor: 0, route: 0 };
    for (const race of r.races) {
      const w = race.rows[0];
      if (w.timeS !== null) winners[w.name.startsWith('route') ? 'route' : 'corridor']++;
    }
    const perKind = racers.filter((rc) => rc.route).length;
    out[place] = { races: r.races.length, perKind, finished: kinds, winners, outcomes: r.outcomes };
    out[place].racerCrashes = r.racerCrashes;
    out[place].byRacer = r.byRacer;
    out[place].routes = r.races.map((x) => ({ seed: x.seed, from: x.from, to: x.to })); // (referencesOn)
  });
  return out;
}

module.exports = { realRaces };
