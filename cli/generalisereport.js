/* cli/generalisereport.js — npm run generalise's report.md: every configuration beside the
 * reference controllers, the shipped tracks, the causes of failure, the seeds one by one, and
 * npm run city's rows repeated with intervals across its seeds (cityRows reads its report.json).
 * Reads only the report object cli/generalise.js builds. Node-only.
 */
'use strict';
const fs = require('fs');
const stats = require('../eval/stats.js');
const references = require('../eval/references.js');

/** The family columns of a row: cell(value) per held-out family, in the report's order. */
const famCells = (rep, finish, cell) => Object.keys(rep.families).map((fam) => cell(finish[fam])).join(' | ');
const f = (v, d = 1) => (v === null || v === undefined ? '–' : v.toFixed(d));
const ci = (b, d = 1) => `${f(b.mean, d)} [${f(b.lo, d)}, ${f(b.hi, d)}]`;

/** report.md: the headline table beside the references, then the shipped tracks, the causes of
 * failure, the seeds one by one and npm run city's rows. */
function markdown(rep) {
  const L = [`# Driving where it never trained — ${rep.date}`, ''];
  L.push(...headline(rep), ...trainLine(rep), ...shippedTable(rep), ...causesTable(rep), ...perSeed(rep));
  L.push(...cityText(rep.city));
  return L.join('\n') + '\n';
}

/** ' [lo, hi]': the interval across seeds and circuits, when the runs hold their per-circuit outcomes. */
const wide = (x) => (x ? ` [${f(x.lo)}, ${f(x.hi)}]` : '');

/** The setting and the table of every configuration beside the reference controllers. */
function headline(rep) {
  const fams = Object.keys(rep.families);
  const L = [
    `${rep.seeds} seeds per configuration, 150 cars, at most ${rep.generations} generations, Table 2 defaults; ` +
      'each saved brain ' +
      `driven alone on ${rep.testTracks.length} held-out circuits of the ${rep.pool} pool ` +
      `(${rep.testTracks[0]} … ${rep.testTracks[rep.testTracks.length - 1]}) and as many of each other family ` +
      `(${Object.values(rep.families).map((t) => t.about).join(', ')}: trackgen.FAMILIES, the same seeds). ` +
      'Mean and 95 % interval across seeds (percentile bootstrap over the seeds); finished also across the seeds ' +
      'and the circuits (a bootstrap of both: every seed drives the same circuits).',
    '',
    `Machine: ${rep.machine}. Wall time: ${f(rep.wallS, 0)} s. Command: \`${rep.command}\`.`,
    '',
    '| configuration | finished % | collision avoidance % | success % | nav score | efficiency % | ' +
      `${Object.values(rep.families).map((t) => `${t.column} finished %`).join(' | ')} | worst seed finished % | ` +
      's per run |',
    `|---|---:|---:|---:|---:|---:|${fams.map(() => '---:|').join('')}---:|---:|`,
  ];
  for (const [name, a] of Object.entries(rep.aggregates)) {
    const c = rep.configs[name];
    L.push(
      `| ${c.label} | ${ci(a.finishRate)}${wide(a.finishAcrossRoutes)} | ${ci(a.collisionAvoidance)} | ` +
        `${ci(a.successRate)} | ${ci(a.navigationScore, 3)} | ${ci(a.efficiency)} | ` +
        `${famCells(rep, a.familyFinish, ci)} | ${f(a.minFinish)} | ${f(a.seconds, 0)} |`,
    );
  }
  for (const [n, s] of Object.entries(rep.references)) {
    L.push(
      `| reference: ${references.TITLES[n]} | ${f(s.finishRate)} | ${f(s.collisionAvoidance)} | ` +
        `${f(s.successRate)} | ${f(s.navigationScore, 3)} | ${f(s.efficiency)} | ` +
        `${famCells(rep, s.familyFinish, f)} | – | – |`,
    );
  }
  return L;
}

/** What npm run train's brain (configuration fresh, seed 1) does on the first 20 circuits. */
function trainLine(rep) {
  const first = rep.runs.fresh && rep.runs.fresh[0];
  if (!first || first.seed !== 1) return [];
  const st = first.statuses.slice(0, 20);
  const done = st.filter((s) => s === 'finished').length;
  return [
    '',
    `The brain \`npm run train\` writes is configuration fresh, seed 1 (its defaults): it finished ${done} of the ` +
      `first ${st.length} held-out circuits (${f((100 * done) / st.length)} %).`,
  ];
}

function shippedTable(rep) {
  const shipped = rep.shippedTracks;
  const L = ['', 'Shipped tracks (trained on or not), seeds whose saved brain finishes each:', ''];
  L.push(`| configuration | ${shipped.join(' | ')} |`, `|---|${shipped.map(() => '---:|').join('')}`);
  for (const [name, a] of Object.entries(rep.aggregates))
    L.push(`| ${name} | ${a.shippedFinished.map((v) => `${v} of ${rep.seeds}`).join(' | ')} |`);
  return L;
}

function causesTable(rep) {
  const L = ['', 'How the episodes ended (all seeds, held-out circuits; eval/diagnose.js defines each cause):', ''];
  const causes = [...new Set(Object.values(rep.aggregates).flatMap((a) => Object.keys(a.causes)))].sort();
  const names = Object.keys(rep.aggregates);
  L.push(`| cause | ${names.join(' | ')} |`, `|---|${names.map(() => '---:|').join('')}`);
  for (const cause of causes) {
    const counts = names.map((n) => rep.aggregates[n].causes[cause] || 0);
    L.push(`| ${cause} | ${counts.join(' | ')} |`);
  }
  return L;
}

function perSeed(rep) {
  const names = Object.keys(rep.aggregates);
  const L = ['', 'Per seed (finished % on the held-out circuits):', ''];
  L.push(`| seed | ${names.join(' | ')} |`, `|---:|${names.map(() => '---:|').join('')}`);
  for (let k = 0; k < rep.seeds; k++) {
    const cells = names.map((n) => {
      const r = rep.runs[n][k];
      return `${f(r.test.finishRate)} (${r.generations} gen, ${r.stopReason})`;
    });
    L.push(`| ${k + 1} | ${cells.join(' | ')} |`);
  }
  return L;
}

const CITY_BRAINS = {
  circuits: 'circuits only',
  city: 'circuits → city routes, collision feedback (the shipped racers)',
  cityNoFeedback: 'circuits → city routes, Eq. 7 only',
  cityAdversarial: "the adversarial phase (its start and levels: the city report's command)",
};
const CITY_PLACES = { test: 'training area', heldout: 'held-out north', adversarial: 'with adversaries (level 2)' };

/** The city section: npm run city's rows with intervals across its seeds, and race mode. */
function cityText(city) {
  if (!city) return [];
  if (city.error) return ['', `City: ${city.file}: ${city.error}.`];
  const L = ['', `## City routes (${city.map}, from \`${city.file}\`, ${city.seeds} seeds)`, ''];
  L.push(
    'Held-out routes, each brain alone; mean over the seeds and a bootstrap 95 % interval over the seeds; ' +
      'the reference controllers (in italics) once each, on the same routes:',
    '',
  );
  L.push('| brain | where | finished % | success % |', '|---|---|---:|---:|');
  for (const r of city.rows) {
    const name = (city.brains && city.brains[r.brain]) || CITY_BRAINS[r.brain] || r.brain;
    const what = `${name} | ${CITY_PLACES[r.where] || r.where}`;
    L.push(`| ${what} | ${ci(r.finished)} | ${ci(r.success)} |`);
  }
  for (const [name, places] of Object.entries(city.references || {})) // the floor and the ceiling, one run each
    for (const [where, s] of Object.entries(places)) {
      const what = `*${references.TITLES[name] || name}* | ${CITY_PLACES[where] || where}`;
      L.push(`| ${what} | ${f(s.finished)} | ${f(s.success)} |`);
    }
  if (city.races) {
    L.push('', "Race mode (eval/races.js): every seed's city brain raced together on routes never trained on:", '');
    for (const [pool, r] of Object.entries(city.races))
      L.push(`- ${CITY_PLACES[pool] || pool}: ${r.finished} of ${r.runs} racer runs finished in ${r.races} races`);
  }
  return L;
}

/** The city rows of npm run city's report.json: per brain and place, the finished and success
 * rates as means over the seeds with a bootstrap interval over the seeds; and race mode. */
function cityRows(file) {
  let rep;
  try {
    rep = JSON.parse(fs.readFileSync(file, 'utf8'));
  } catch (e) {
    return { file, error: e.code === 'ENOENT' ? 'no such file (run npm run city first)' : e.message };
  }
  const rows = [];
  for (const [brain, places] of Object.entries(rep.results || {}))
    for (const [where, r] of Object.entries(places)) {
      if (!r.perSeed) continue;
      const seeds = r.perSeed;
      rows.push({
        brain,
        where,
        seeds: seeds.length,
        finished: stats.bootstrapMean(seeds.map((s) => s.finishRate), 7),
        success: stats.bootstrapMean(seeds.map((s) => s.successRate), 7),
      });
    }
  const brains = rep.brains || null; // older reports name no brains
  const refs = {}; // the floor and the ceiling: finished and success % of each reference at each place
  for (const [name, places] of Object.entries(rep.references || {})) {
    refs[name] = {};
    for (const [where, r] of Object.entries(places))
      refs[name][where] = { finished: r.finishRate, success: r.successRate };
  }
  const out = { file, map: rep.map, seeds: rep.seeds, brains, rows, references: refs };
  return Object.assign(out, { races: rep.races || null, causes: rep.causes || null });
}

module.exports = { markdown, cityRows, cityText, show: f };
