/* cli/navigatereport.js — the report of `npm run navigate` (cli/navigate.js runs the seeds): each
 * driver at each place with the mean over seeds and a bootstrap 95 % interval across them, the
 * reference controllers beside them on the same open routes — as report.md and report.json.
 * Node-only.
 */
'use strict';
const os = require('os');
const cli = require('./flags.js');
const stats = require('../eval/stats.js');
const { finishedAcross } = require('../eval/measure.js');
const references = require('../eval/references.js');

const f1 = (v) => (v === null || v === undefined ? '–' : v.toFixed(1));
const f2 = (v) => (v === null || v === undefined ? '–' : v.toFixed(2));

const PLACES = Object.freeze({ test: 'training area', heldout: 'held-out north', other: 'other map' });
/** The places of a run: the map's two, and the other map's (never trained on) when there is one. */
const placesOf = (a) => {
  const out = { test: PLACES.test, heldout: PLACES.heldout };
  if (a['other-map']) out.other = `${a['other-map']} (never trained on)`;
  return out;
};
const DRIVERS = Object.freeze({
  corridorOnCorridors: "paper's corridor driver [8-10-2], on corridors (side streets closed)",
  corridor: "paper's corridor driver [8-10-2], on open streets",
  route: 'route-aware driver [10-10-2] (beyond the paper), on open streets',
});

/** One figure over seeds: mean with a seeded bootstrap 95 % interval, and the per-seed values. */
function acrossSeeds(values) {
  const ci = stats.bootstrapMean(values, 1);
  return { mean: ci.mean, lo: ci.lo, hi: ci.hi, perSeed: values };
}

/** The figures of one summary (eval/metrics.js summarize). */
function figures(s) {
  return {
    reached: s.finishRate,
    wrongTurnsPerKm: s.wrongTurnsPerKm,
    detourM: s.detourM,
    crashed: 100 * (s.outcomes.crashed + s.outcomes.offroad),
    timedOut: 100 * s.outcomes.timeout,
  };
}

const KEYS = ['reached', 'wrongTurnsPerKm', 'detourM', 'crashed', 'timedOut'];

function driverRows(a, runs, json) {
  const places = placesOf(a);
  const rows = [];
  for (const [k, named] of Object.entries(DRIVERS)) {
    const speed = k === 'route' && a['route-speed'];
    const memory = a['route-brake-memory'] ? ' that remembers the blocks it saw' : '';
    const arc = a['route-brake-arc'] ? ' that looks along the turn' : '';
    const brake = k === 'route' && a['route-brake'] ? `, in a car with emergency braking${memory}${arc}` : '';
    const label = (speed ? named.replace('[10-10-2]', '[11-10-2], its own speed read too,') : named) + brake;
    json.drivers[k] = {};
    for (const where of Object.keys(places)) {
      const per = runs.map((r) => figures(r.summaries[k][where]));
      const out = Object.fromEntries(KEYS.map((f) => [f, acrossSeeds(per.map((p) => p[f]))]));
      out.reached.acrossRoutes = finishedAcross(runs.map((r) => r.summaries[k][where].statuses));
      json.drivers[k][where] = out;
      const r = out.reached;
      const wide = r.acrossRoutes ? ` [${f1(r.acrossRoutes.lo)}, ${f1(r.acrossRoutes.hi)}]` : '';
      const reached = `${f1(r.mean)} [${f1(r.lo)}, ${f1(r.hi)}]${wide}`;
      const cells = [label, places[where], reached, f2(out.wrongTurnsPerKm.mean), f1(out.detourM.mean)];
      rows.push(`| ${cells.concat(f1(out.crashed.mean), f1(out.timedOut.mean)).join(' | ')} |`);
    }
  }
  return rows;
}

function referenceRows(a, refs, json) {
  const places = placesOf(a);
  const rows = [];
  for (const name of references.NAMES) {
    json.references[name] = {};
    for (const where of Object.keys(places)) {
      const f = figures(refs[where][name]);
      json.references[name][where] = f;
      const cells = [`*${references.TITLES[name]}*`, places[where], f1(f.reached), f2(f.wrongTurnsPerKm)];
      rows.push(`| ${cells.concat(f1(f.detourM), f1(f.crashed), f1(f.timedOut)).join(' | ')} |`);
    }
  }
  return rows;
}

/** The real races' lines (navigate.js realRaces): finishes per kind, winners, how the races ended, for the
 * route-aware racers alone and for both kinds together. */
function raceLines(raced, seeds) {
  if (!raced) return [];
  const L = ['', 'Real races (city/race.js with open streets: racers solid to each other, a starting grid in an'];
  const who = `the drivers of seeds ${seeds.join(', ')}`;
  L.push(`order drawn from the race's seed) of ${who} on fresh routes of each place.`);
  L.push("The route-aware racers alone, as the page's real race ticks them:", '');
  const both = 'Both kinds together (the corridor drivers do not know the way):';
  L.push(...placeLines(raced.routeAware, false), '', both, '');
  L.push(...placeLines(raced.both, true));
  const refs = 'The reference controllers, each alone on the same roads (their streets, destinations and traffic),';
  L.push('', refs, 'destinations reached:', '');
  for (const [where, f] of Object.entries(raced.references)) {
    const each = references.NAMES.map((n) => `${references.TITLES[n]} ${f[n]}`).join(', ');
    L.push(`- ${PLACES[where]}: ${each} of ${f.routes}`);
  }
  return L;
}

function placeLines(raced, both) {
  return Object.entries(raced).map(([where, r]) => {
    const runs = r.races * r.perKind;
    const route = `route-aware drivers finished ${r.finished.route} of ${runs}`;
    const kinds = both ? `corridor drivers finished ${r.finished.corridor} of ${runs}, ${route}` : route;
    const won = `won by a corridor driver ${r.winners.corridor}, by a route-aware one ${r.winners.route}`;
    const ends = Object.entries(r.outcomes)
      .map(([k, v]) => `${k} ${v}`)
      .join(', ');
    const hit = `${r.racerCrashes} racers out by hitting a racer`;
    return `- ${PLACES[where]}: ${r.races} races; ${kinds}; ${both ? `${won}; ` : ''}${ends}; ${hit}`;
  });
}

/** report.md and report.json of a run; command: the command line that repeats it (navigate.js commandOf). */
function summarize(a, runs, tests, refs, elapsedS, raced, command) {
  const json = { map: a.map, seeds: a.seeds, pool: a.pool, generations: a.generations, testRoutes: tests, elapsedS };
  json.races = raced && raced.both; // both kinds together, as reports before 2026-12-24 evening
  json.racesRouteAware = raced && raced.routeAware;
  json.raceReferences = raced && raced.references; // each reference alone on the races' routes
  json.drivers = {};
  json.references = {};
  const rows = driverRows(a, runs, json).concat(referenceRows(a, refs, json));
  const from = a['corridor-from'];
  const again = a['route-from'];
  const machine = `${os.cpus()[0].model.trim()} (${os.cpus().length} cores) · Node ${process.version}`;
  const trained = [
    from ? `the corridor drivers are the \`npm run city\` brains in ${from} (trained the same way)` : '',
    again ? `the route-aware drivers are the brains in ${again}, trained by this command before` : '',
  ]
    .filter(Boolean)
    .join('; ') || 'both trained here';
  const firsts = Object.values(tests.open)
    .map((l) => `${l[0]} …`)
    .join(', ');
  const md = [
    `# Reaching a destination on open streets of ${a.map} — measured`,
    '',
    `${new Date().toISOString().slice(0, 10)} · ${machine} · \`${command}\` · ${cli.duration(elapsedS)}`,
    '',
    `Each seed: a driver evolved on the circuits, then on ${a.map}'s training routes (${a.fresh} drawn afresh every`,
    `generation, collision feedback, ${a.generations}-generation cap, Table 2 defaults); ${trained}. The corridor`,
    'driver learns on routes whose side streets are closed; the route-aware driver on open streets, reading its',
    'plan. Evaluated alone, without dropout, on the same held-out routes with the side streets open',
    `(${firsts}; ${a.test} per place). Mean over seeds, bootstrap 95 % interval across seeds (reached: then across`,
    'the seeds and the routes, a bootstrap of both: every seed drives the same routes). A wrong',
    "turn: settling on a street off the satnav's plan (city/navigate.js); detour: metres driven beyond the",
    'shortest way, reached destinations only. The references drive the planned route\'s centre line.',
    '',
    '| driver | routes | reached destination % | wrong turns per km | detour m | crashed or off-road % | timed out % |',
    '| --- | --- | --- | --- | --- | --- | --- |',
    ...rows,
    ...raceLines(raced, a.racerSeeds),
    '',
    'Map data © OpenStreetMap contributors, ODbL 1.0.',
    '',
  ].join('\n');
  return { md, json };
}

module.exports = { PLACES, DRIVERS, placesOf, figures, summarize };
