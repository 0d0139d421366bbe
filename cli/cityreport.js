/* cli/cityreport.js — the report of `npm run city` (cli/city.js runs the seeds): each brain at
 * each place pooled over the seeds, the reference controllers beside them, collision feedback
 * against Eq. 7 paired by seed, and the crash trend — as report.md and report.json. Node-only.
 */
'use strict';
const os = require('os');
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const stats = require('../eval/stats.js');
const { finishedAcross } = require('../eval/measure.js');
const references = require('../eval/references.js');
const curriculum = require('../eval/curriculum.js');
const cityroutes = require('../city/cityroutes.js');
const cityoptions = require('./cityoptions.js');

const pct = (v) => (v === null || v === undefined ? '–' : v.toFixed(1));

function pooled(evals, key) {
  const k = evals.reduce((s, e) => s + e.summary[key === 'success' ? 'checkpoints' : 'avoided'], 0);
  const n = evals.reduce((s, e) => s + e.summary[key === 'success' ? 'totalCheckpoints' : 'encounters'], 0);
  const w = stats.wilson(k, n);
  return w.p === null ? null : { value: 100 * w.p, lo: 100 * w.lo, hi: 100 * w.hi, k, n };
}

function pooledAdversaries(evals) {
  const k = evals.reduce((s, e) => s + e.summary.adversaryAvoided, 0);
  const n = evals.reduce((s, e) => s + e.summary.adversaryEncounters, 0);
  const w = stats.wilson(k, n);
  return w.p === null ? null : { value: 100 * w.p, lo: 100 * w.lo, hi: 100 * w.hi, k, n };
}

function finishes(evals) {
  const k = evals.reduce((s, e) => s + Math.round(e.summary.outcomes.finished * e.summary.episodes), 0);
  const n = evals.reduce((s, e) => s + e.summary.episodes, 0);
  const w = stats.wilson(k, n);
  const acrossRoutes = finishedAcross(evals.map((e) => e.perTrack && e.perTrack.map((t) => t.status)));
  return { value: 100 * w.p, lo: 100 * w.lo, hi: 100 * w.hi, k, n, acrossRoutes };
}

const KINDS = (a) => ({
  circuits: 'circuits only',
  city: 'circuits → city, collision feedback',
  cityNoFeedback: 'circuits → city, Eq. 7 only',
  cityAdversarial:
    a['adversaries-from'] === 'circuits'
      ? `circuits → city with adversaries (${adversaryText(a)}), feedback`
      : `circuits → city → city with adversaries (${adversaryText(a)}), feedback`,
});
/** The adversarial phase's levels: one, or a competence curriculum of several. */
const adversaryText = (a) => {
  const ramp = a['adversary-levels'] ? a['adversary-levels'].split(',') : [String(a.adversaries)];
  return ramp.length > 1 ? `levels ${ramp.join(' → ')} by competence` : `level ${ramp[0]}`;
};

/** With --adversary-levels: per seed, the generation each level was first drawn at. */
function rampText(runs) {
  const firsts = runs.map((r) => {
    const at = {};
    r.rampLevels.forEach((l, g) => {
      if (at[l] === undefined) at[l] = g + 1;
    });
    const levels = Object.entries(at).map(([l, g]) => `level ${l} from generation ${g}`);
    return `seed ${r.seed}: ${levels.join(', ')} of ${r.rampLevels.length}`;
  });
  return `Competence curriculum (adversarial phase): ${firsts.join('; ')}.`;
}
const PLACES = (a) =>
  a.pool === 'validation'
    ? {
        test: 'validation routes, training area',
        heldout: 'validation routes, north of the map',
        adversarial: `validation routes with adversaries (level ${a.adversaries})`,
      }
    : {
        test: 'held-out routes, training area',
        heldout: 'held-out north of the map',
        adversarial: `held-out routes with adversaries (level ${a.adversaries})`,
      };

function summarize(a, runs, trainNames, tests, elapsedS, refs, extra) {
  const json = {
    brains: KINDS(a), // what each brain is (npm run generalise repeats the rows with these names)
    map: a.map,
    seeds: a.seeds,
    generations: a.generations,
    trainRoutes: trainNames,
    testRoutes: tests,
    elapsedS,
    results: {},
  };
  const rows = results(a, runs, json).concat(referenceRows(a, refs, json));
  json.crashTrend = Object.fromEntries(runs.map((r) => [r.seed, r.crashTrend]));
  if (runs[0] && runs[0].rampLevels) json.rampLevels = Object.fromEntries(runs.map((r) => [r.seed, r.rampLevels]));
  // the feedback question, seed by seed: pooled intervals treat checkpoints as independent and
  // understate how much runs differ, so the comparison is paired over the seeds
  json.feedbackPaired = {};
  const places = PLACES(a);
  const pairedLines = Object.keys(places).map((where) => {
    const p = pairedBySeed(
      runs.map((r) => r.evals.city[where].summary.successRate),
      runs.map((r) => r.evals.cityNoFeedback[where].summary.successRate),
    );
    json.feedbackPaired[where] = p;
    const sign = (v) => (v === null ? '–' : `${v >= 0 ? '+' : '−'}${Math.abs(v).toFixed(1)}`);
    const perSeed = `per seed ${p.a.map(pct).join(' / ')} against ${p.b.map(pct).join(' / ')}`;
    const diff = `${sign(p.diff)} points [${sign(p.lo)}, ${sign(p.hi)}]`;
    return `- ${places[where]}: ${diff}, better on ${p.better} of ${p.n} seeds (${perSeed})`;
  });
  json.causes = extra.causes;
  json.races = extra.races;
  const md = markdown(a, runs, trainNames, tests, elapsedS, rows, pairedLines).replace(
    'Map data ©',
    `${extraText(a, extra)}\nMap data ©`,
  );
  return { md, json };
}

/** The failure causes of the collision-feedback brains, and race mode's finishes. */
function extraText(a, extra) {
  const places = PLACES(a);
  const L = ['How the collision-feedback brains failed (all seeds; eval/diagnose.js):', ''];
  for (const [where, c] of Object.entries(extra.causes)) {
    const n = Object.values(c).reduce((s, v) => s + v, 0);
    const parts = Object.entries(c)
      .sort((x, y) => y[1] - x[1])
      .map(([k, v]) => `${k} ${((100 * v) / n).toFixed(1)} %`);
    L.push(`- ${places[where]}: ${parts.join(', ')}`);
  }
  if (!extra.races) {
    const paper = "it races the page's [8-10-2] car, 8 rays over 180°; these brains sense otherwise";
    const why = a.open ? 'it races on corridors' : paper;
    L.push('', `Race mode: not run (${why}).`);
    return L.join('\n') + '\n';
  }
  L.push('', `Race mode (city/race.js, as the page races): the ${a.seeds} seeds' brains raced together, routes never`);
  L.push('trained on, with their traffic and road-works blocks:', '');
  const pools = { test: 'training area', heldout: 'held-out north' };
  for (const [pool, r] of Object.entries(extra.races)) {
    const w = stats.wilson(r.finished, r.runs);
    const ci = `[${pct(100 * w.lo)}, ${pct(100 * w.hi)}]`;
    const share = `${pct(100 * w.p)} % ${ci}`;
    L.push(`- ${pools[pool]}: ${r.races} races, ${r.finished} of ${r.runs} racer runs finished (${share})`);
    const f = r.references;
    if (!f) continue; // a report of before 2026-12-25
    const each = references.NAMES.map((n) => `${references.TITLES[n]} ${f[n]}`).join(', ');
    L.push(`  (each reference alone on the same roads, destinations reached: ${each} of ${f.routes})`);
  }
  return L.join('\n') + '\n';
}

/** Each brain at each place, pooled over the seeds: the table's rows (json.results gets the numbers). */
function results(a, runs, json) {
  const places = PLACES(a);
  const rows = [];
  for (const [k, label] of Object.entries(KINDS(a))) {
    json.results[k] = {};
    for (const where of Object.keys(places)) {
      const evals = runs.map((r) => r.evals[k][where]);
      const s = pooled(evals, 'success');
      const f = finishes(evals);
      const av = pooled(evals, 'avoid');
      const adv = pooledAdversaries(evals);
      const crashes = evals.reduce((t, e) => t + e.summary.outcomes.crashed + e.summary.outcomes.offroad, 0);
      const crashed = crashes / evals.length;
      json.results[k][where] = {
        successRate: s,
        finishRate: f,
        collisionAvoidance: av,
        adversaryAvoidance: adv,
        crashedOrOffroad: 100 * crashed,
        perSeed: evals.map((e) => e.summary),
      };
      const ci = (x) => `${pct(x.value)} [${pct(x.lo)}, ${pct(x.hi)}]`;
      const routes = (x) => (x.acrossRoutes ? ` [${pct(x.acrossRoutes.lo)}, ${pct(x.acrossRoutes.hi)}]` : '');
      const count = (x) => (x ? `${pct(x.value)} (${x.k}/${x.n})` : '–');
      const cells = [label, places[where], ci(s), ci(f) + routes(f), count(av), count(adv), pct(100 * crashed)];
      rows.push(`| ${cells.join(' | ')} |`);
    }
  }
  return rows;
}

/** The reference controllers at each place (eval/references.js): the floor and the ceiling. */
function referenceRows(a, refs, json) {
  const places = PLACES(a);
  const rows = [];
  json.references = {};
  for (const name of references.NAMES) {
    json.references[name] = {};
    for (const where of Object.keys(places)) {
      const s = refs[where][name].summary;
      json.references[name][where] = s;
      const avoid = s.encounters ? `${pct(s.collisionAvoidance)} (${s.avoided}/${s.encounters})` : '–';
      const advCount = `(${s.adversaryAvoided}/${s.adversaryEncounters})`;
      const adv = s.adversaryEncounters ? `${pct(s.adversaryAvoidance)} ${advCount}` : '–';
      const crashed = 100 * (s.outcomes.crashed + s.outcomes.offroad);
      const cells = [`*${references.TITLES[name]}*`, places[where], pct(s.successRate), pct(s.finishRate), avoid, adv];
      rows.push(`| ${cells.concat(pct(crashed)).join(' | ')} |`);
    }
  }
  return rows;
}

/** Crashes of generations 1, 5 and the last, and their share in the early crash zones. */
function trendText(runs, k) {
  const lists = runs.map((r) => r.crashTrend[k]);
  const at = (g) => lists.map((l) => l[Math.min(g, l.length - 1)]);
  const mean = (xs, f) => xs.reduce((s, x) => s + f(x), 0) / xs.length;
  const count = (xs) => mean(xs, (x) => x.crashes).toFixed(0);
  const share = (xs) => pct(100 * mean(xs, (x) => x.inOldZones / Math.max(1, x.crashes)));
  const first = at(0);
  const fifth = at(4);
  const last = lists.map((l) => l[l.length - 1]);
  const zones = 'in the 10 hottest cells of generations 1–5';
  const start = `generation 1: ${count(first)} crashes (${share(first)} % ${zones})`;
  const end = `last generation: ${count(last)} (${share(last)} %)`;
  return `${start}; generation 5: ${count(fifth)} (${share(fifth)} %); ${end}`;
}

/** Did the run draw its training routes with more traffic than the route pools' own (--train-traffic)? */
const moreTraffic = (a) => a['train-traffic'] !== undefined && a['train-traffic'] !== cityroutes.DEFAULTS.traffic;

/** The command line that repeats the run: the size and feedback flags, then every option that
 * changes what the run computes and is not its default (--rise with --adversary-levels, which it
 * belongs to), in the order --help lists them. */
function commandOf(a) {
  const always = ['seeds', 'fresh', 'routes', 'test', 'generations', 'crash-penalty', 'near-miss-weight'];
  const how = ['workers', 'out', 'shard', 'merge', 'help'];
  const decide = (s) => (s.name === 'rise' ? a['adversary-levels'] !== undefined : undefined);
  return cli.commandLine('node cli/city.js', cityoptions.SPEC, a, { always, how, decide });
}

function markdown(a, runs, trainNames, tests, elapsedS, rows, pairedLines) {
  const command = commandOf(a);
  const machine = `${os.cpus()[0].model.trim()} (${os.cpus().length} cores) · Node ${process.version}`;
  const stalls = a['stall-is-crash'] === 'yes' ? ', also for a car that stalls' : ', not for a car that stalls';
  const feedback = `crash ${a['crash-penalty']} points${stalls}, near-miss weight ${a['near-miss-weight']}`;
  const places3 = [
    `${a.test} routes never trained on in the training area (${tests.test[0]} …)`,
    `${a.test} routes in the held-out north of the map (${tests.heldout[0]} …)`,
    `${a.test} held-out routes with adversaries (${tests.adversarial[0]} …; their avoidance apart)`,
  ];
  const family = a['circuits-from'] && a['circuits-from'] !== 'circuits' ? ` (${a['circuits-from']})` : '';
  const drawn = `plus ${a.fresh} circuits${family} drawn afresh every generation`;
  const circuits = `${nodeio.DEFAULT_CURRICULUM.join(', ')}${a.fresh ? `, ${drawn}` : ''}`;
  const cars = (moreTraffic(a) ? ` with ${a['train-traffic']} traffic cars each` : '') +
    (a['traffic-yields'] ? ', their traffic yielding (adversary.js yield, every route of the run so)' : '');
  const routes = a.fresh
    ? `${a.fresh} routes of ${a.map}'s training range${cars} drawn afresh every generation (the final brain chosen ` +
      `on ${a.select === undefined ? curriculum.DEFAULTS.select : a.select} more)`
    : `${a.routes} training routes of ${a.map} (${trainNames[0]} …)`;
  const setup = [
    `Each seed: a brain evolved on the circuits (${circuits}), then ${routes},`,
    `starting from it, with and without collision feedback (${feedback}),`,
    `and with feedback on such routes with adversaries (${adversaryText(a)}), starting from the ${
      a['adversaries-from'] === 'circuits' ? 'circuit brain' : 'city brain with feedback'
    }; ${a.generations}-generation`,
    `cap, Table 2 defaults. Evaluated alone, without dropout, on ${places3[0]} ${places3[1]} and ${places3[2]}.`,
    'Intervals: Wilson 95 % over pooled checkpoints / episodes / encounters; routes finished also across the seeds ' +
      'and the routes, a bootstrap of both (npm run measure-seeds): every seed drives the same routes.',
  ];
  if (a.fitness === 'points')
    setup.splice(-1, 0, "The city phases score with the paper's points form (Eq. 12–13), not Eq. 7, to the cap.");
  if (a['emergency-brake'])
    setup.splice(-1, 0, 'Every car has emergency braking (beyond the paper, sensor.js emergencyBrake), the ' +
      'reference controllers too: the floor is what the brakes do alone.');
  if (a['back-out'])
    setup.splice(-1, 0, 'A car its brakes hold at a stop backs out (beyond the paper, sensor.js backOut), the ' +
      "reference controllers' too.");
  if (a['back-out-turn'])
    setup.splice(-1, 0, 'It backs out turning, its nose swung the way its driver steers (beyond the paper, ' +
      "sensor.js backOutTurn), the reference controllers' too.");
  if (a['brake-memory'])
    setup.splice(-1, 0, 'Its brakes remember the blocks its rays saw (beyond the paper, sensor.js brakeMemory), the ' +
      "reference controllers' too.");
  if (a['brake-arc'])
    setup.splice(-1, 0, 'Its brakes look along the arc it is turning on (beyond the paper, sensor.js brakeArc), the ' +
      "reference controllers' too.");
  const columns = [
    'brain',
    'routes',
    'success rate % (Eq. 16)',
    'routes finished %',
    'collision avoidance %, obstacles and traffic',
    'adversaries avoided %',
    'crashed or off-road %',
  ];
  return [
    `# Phases 2 and 3: urban driving on ${a.map}, and adversaries — measured`,
    '',
    `${new Date().toISOString().slice(0, 10)} · ${machine} · \`${command}\` · ${cli.duration(elapsedS)}`,
    '',
    setup.join(' '),
    '',
    `| ${columns.join(' | ')} |`,
    '| --- | --- | --- | --- | --- | --- | --- |',
    ...rows,
    '',
    'Collision feedback against Eq. 7 only, paired by seed (the same circuit brain continued both ways): success ' +
      'with feedback minus without, mean over seeds with a bootstrap 95 % interval over the seeds:',
    ...pairedLines,
    '',
    ...(runs[0] && runs[0].rampLevels ? [rampText(runs), ''] : []),
    'Where the population crashed while training on the city (mean over seeds):',
    `- with collision feedback: ${trendText(runs, 'city')}`,
    `- Eq. 7 only: ${trendText(runs, 'cityNoFeedback')}`,
    '',
    'Map data © OpenStreetMap contributors, ODbL 1.0.',
    '',
  ].join('\n');
}

/** a[i] − b[i] over paired runs: the mean difference with a seeded bootstrap 95 % interval over
 * the pairs, and on how many pairs a is the higher. */
function pairedBySeed(a, b) {
  const d = a.map((v, i) => v - b[i]);
  const ci = stats.bootstrapMean(d, 1);
  return { diff: ci.mean, lo: ci.lo, hi: ci.hi, better: d.filter((x) => x > 0).length, n: d.length, a, b };
}

module.exports = { KINDS, PLACES, summarize, pairedBySeed, commandOf };
