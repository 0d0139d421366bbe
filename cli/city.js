#!/usr/bin/env node
/* cli/city.js — `npm run city`: Phases 2 and 3 measured. For each seed: evolve a brain on the
 * circuits (the default curriculum), go on with it on Helsinki training routes (curriculum) with
 * collision feedback (crash and near-miss penalties, Fig. 8), without it, and — from the city brain
 * with feedback, adversary levels rising with the population's competence (eval/curriculum.js) —
 * with adversarial vehicles on the routes; then Table 3's metrics of all four on held-out routes
 * of the training area, on routes in the held-out north of the map, and on held-out routes with adversaries
 * (their avoidance reported apart), and where each generation crashed (do later generations avoid
 * the zones where earlier ones crashed?). Writes report.md, report.json (cli/cityreport.js) and
 * the brains into --out; its options are cli/cityoptions.js. Node-only.
 */
'use strict';
const fs = require('fs');
const path = require('path');
const cli = require('./flags.js');
const nodeio = require('./nodeio.js');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const parallel = require('./parallel.js');
const shards = require('./shards.js');
const crashmap = require('../eval/crashmap.js');
const { measureBrain } = require('../eval/measure.js');
const references = require('../eval/references.js');
const cityreport = require('./cityreport.js');
const { SPEC, POOLS, sensorOf, brainShape, sensorMeta, adversaryLevels, checkOptions } = require('./cityoptions.js');
const curriculum = require('../eval/curriculum.js');
const diagnose = require('../eval/diagnose.js');
const races = require('../eval/races.js');
const race = require('../city/race.js');
const network = require('../network.js');

/** Evolves on roads (names) from an optional starting genome, with `fresh` draws per generation
 * (of circuits, or of the map's training routes when draw.map is given; eval/curriculum.js);
 * returns { genome, history, crashes }. */
async function evolve(names, options, workers, onGeneration, draw) {
  const fixed = names.map((n) => nodeio.loadTrack(n));
  const d = draw || {};
  const draws = { fresh: d.fresh || 0, map: d.map, family: d.family, seed: options.seed };
  Object.assign(draws, { levels: d.levels, rise: d.rise, select: d.select }); // unset: curriculum's defaults
  const schedule = curriculum.createSchedule(fixed, draws);
  const roads = schedule.roadsFor(0);
  const opts = Object.assign(curriculum.trainerOptions(d.fresh || 0), options);
  const tr = trainer.createTrainer(roads, opts);
  const pool = workers > 1 ? parallel.createPool(roads, opts, workers) : null;
  const crashes = crashmap.createCrashMap({ cellPx: 64 });
  const levels = []; // the adversary level each generation drew at (a city map)
  try {
    while (!tr.stopped) {
      // the last generation's drawn roads may move the adversary level up, and below the last level the
      // mean-fitness target cannot end the run (as for trainrun.js's circuit families)
      curriculum.beforeGeneration(schedule, tr);
      await parallel.useDraws(tr, pool, schedule);
      levels.push(schedule.level());
      const r = pool ? await pool.step(tr) : trainer.step(tr);
      const xs = [];
      const ys = []; // the generation just scored: its results hold where each car ended
      for (const res of tr.results) {
        const p = crashmap.crashPoints(res.status, res.x, res.y);
        xs.push(...p.xs);
        ys.push(...p.ys);
      }
      crashmap.recordPoints(crashes, r.generation, xs, ys);
      if (onGeneration) onGeneration(r);
    }
    await parallel.useRoads(tr, pool, schedule.selectionRoads());
    const best = pool ? await pool.finalBest(tr) : finalchoice.finalBest(tr);
    return { genome: best.genome, history: tr.history, crashes, net: tr.net, levels };
  } finally {
    if (pool) await pool.close();
  }
}

/** Share of a generation's crashes that fall in the cells where the first `early` generations
 * crashed most (their top `top` cells): falls when later generations avoid old crash zones. */
function oldZoneShare(crashes, early, top) {
  const h = crashmap.heat(crashes, 0, early - 1);
  const hot = new Set(
    [...h.cells]
      .sort((a, b) => b[1] - a[1])
      .slice(0, top)
      .map(([k]) => k),
  );
  return crashes.generations.map((g) => {
    let inside = 0;
    for (let k = 0; k < g.xs.length; k++)
      if (hot.has(`${Math.floor(g.xs[k] / crashes.cellPx)},${Math.floor(g.ys[k] / crashes.cellPx)}`)) inside++;
    return { generation: g.generation, crashes: g.xs.length, inOldZones: inside };
  });
}

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    const usage = 'node cli/city.js [options]';
    process.stdout.write(cli.help('city.js — Phase 2: urban driving on a real map, measured', usage, SPEC));
    return 0;
  }
  checkOptions(a); // bad options are refused before anything runs
  nodeio.checkWritable(path.join(a.out, 'report.json')); // before the run, not after it
  const t0 = Date.now();
  const open = nodeio.poolSuffix(a['traffic-yields'], a.open);
  const trainNames = nodeio.expandTracks(`${a.map}:train:${a.routes}${open}`);
  const [near, north] = POOLS[a.pool];
  const tests = {
    test: nodeio.expandTracks(`${a.map}:${near}:${a.test}${open}`),
    heldout: nodeio.expandTracks(`${a.map}:${north}:${a.test}${open}`),
    adversarial: nodeio.expandTracks(`${a.map}:${near}:${a.test}:a${a.adversaries}${open}`),
  };
  const testRoads = Object.fromEntries(
    Object.entries(tests).map(([k, names]) => [k, names.map((n) => nodeio.loadTrack(n))]),
  );
  const seeds = Array.from({ length: a.seeds }, (_, k) => `seed ${k + 1}`);
  const runs = await shards.runUnits(a, 'city.js', seeds, (unit, k) => runSeed(k + 1, a, trainNames, testRoads, t0));
  if (runs === null) return 0; // a shard: its runs are written, the report is the merge's
  process.stdout.write('\n');
  const refs = Object.fromEntries(
    Object.entries(testRoads).map(([where, roads]) => [where, references.measureAll(roads, referenceOptions(a))]),
  );
  const extra = afterTraining(a, runs, testRoads);
  const report = cityreport.summarize(a, runs, trainNames, tests, (Date.now() - t0) / 1000, refs, extra);
  fs.mkdirSync(a.out, { recursive: true });
  nodeio.writeFileAtomic(path.join(a.out, 'report.json'), JSON.stringify(report.json, null, 1) + '\n');
  nodeio.writeFileAtomic(path.join(a.out, 'report.md'), report.md);
  for (const run of runs) writeBrain(a.out, run, trainNames, a);
  process.stdout.write(report.md);
  return 0;
}

/** The reference controllers drive the paper's car, or with --emergency-brake (and its --back-out, --brake-*) the
 * same car as the brains: the brakes are the car's, so the floor shows what they do alone. */
function referenceOptions(a) {
  if (!a['emergency-brake']) return { seed: 1, sensor: undefined };
  const sensor = { emergencyBrake: true };
  if (a['back-out']) sensor.backOut = true;
  if (a['back-out-turn']) sensor.backOutTurn = true;
  if (a['brake-memory']) sensor.brakeMemory = true;
  if (a['brake-arc']) sensor.brakeArc = true;
  return { seed: 1, sensor };
}

/** The seeds' city brains as racers, each with its fan and throttle reading (city/race.js fanOf): a
 * --cruise brain races with its a read as a target speed, as it was trained. */
function racersOf(runs, brains, a) {
  const fan = race.fanOf(sensorMeta(a));
  return runs.map((r, k) => ({ name: `city brain ${r.seed}`, genome: brains[k].genome, fan }));
}

/** What the city brains (collision feedback) do wrong, and race mode: the failure causes of each
 * seed's brain on every test place (eval/diagnose.js), and the seeds' brains raced together, as the
 * page races them, on fresh routes of the training area and of the held-out area (eval/races.js). */
function afterTraining(a, runs, testRoads) {
  const net = network.createNetwork(brainShape(a));
  const brains = runs.map((r) => ({ net, genome: Float64Array.from(r.genomes.city), meta: { sensor: sensorMeta(a) } }));
  const causes = {};
  for (const [where, roads] of Object.entries(testRoads)) {
    causes[where] = {};
    for (const b of brains)
      for (const [c, v] of Object.entries(diagnose.diagnoseBrain(b, roads).counts))
        causes[where][c] = (causes[where][c] || 0) + v;
  }
  // race mode races the paper's car, on corridors
  const { raySpreadRad, rayFocus } = sensorOf(a); // a race shares one fan: the one these racers were trained with
  if (a.open || !race.canRace(net.shape, sensorMeta(a), raySpreadRad, rayFocus)) return { causes, races: null };
  const racers = racersOf(runs, brains, a);
  const data = nodeio.loadMap(a.map).data;
  const raceRuns = {};
  POOLS[a.pool].forEach((pool, k) => {
    const r = races.raceCheck(data, racers, { races: a.races, pool, raySpreadRad, rayFocus });
    const place = ['test', 'heldout'][k];
    raceRuns[place] = { finished: r.finished, runs: r.runs, byRacer: r.byRacer, races: r.races.length };
    raceRuns[place].references = races.referencesAlone(data, r); // each alone on the same roads
  });
  return { causes, races: raceRuns };
}

/** The trainer options every phase of seed `seed` shares, from the command line's options a. */
function phaseOptions(seed, a) {
  return {
    seed,
    shape: brainShape(a),
    sensor: sensorOf(a),
    maxGenerations: a.generations,
    dropoutP: a.dropout,
    finalChoice: a['final-choice'],
    sim: a['lane-rule'] ? { laneRule: true } : undefined,
    crashPenalty: a['crash-penalty'],
    nearMissWeight: a['near-miss-weight'],
    headwayWeight: a['headway-weight'],
    stallIsCrash: a['stall-is-crash'] === 'yes',
  };
}

/** How a city phase draws its routes (evolve's `draw`): with --fresh N, N new routes of the map's
 * training range every generation (adversaries at `level`, or rising through `levels`) instead of
 * the fixed list, the saved brain chosen on --select more; null without fresh draws. */
function cityDraws(a, level, levels) {
  if (!a.fresh) return null;
  const map = nodeio.loadMap(a.map, level, a.open);
  Object.assign(map, { traffic: a['train-traffic'], yielding: !!a['traffic-yields'] });
  return { fresh: a.fresh, map, levels, rise: a.rise, select: a.select };
}

/** One seed: the circuit brain, the three city brains grown from it, and their metrics. */
async function runSeed(seed, a, trainNames, testRoads, t0) {
  const suffix = nodeio.poolSuffix(a['traffic-yields'], a.open);
  const advNames = nodeio.expandTracks(`${a.map}:train:${a.routes}:a${a.adversaries}${suffix}`);
  const base = phaseOptions(seed, a);
  const say = (what) => (r) => {
    const where = `seed ${seed}/${a.seeds}  ${what}  generation ${r.generation + 1}`;
    const how = `best ${r.best.toFixed(1)}  crashed ${r.crashed}   ${cli.duration((Date.now() - t0) / 1000)}   `;
    if (process.stdout.isTTY) process.stdout.write(`\r${where}  ${how}`);
    else process.stdout.write(`${where}  ${how.trimEnd()}\n`); // a log file gets lines
  };
  const from = (options) => Object.assign({}, base, options);
  // the city phases' fitness (--fitness points: Eq. 12–13, whose scale the 850 target of Eq. 7 does not fit)
  const points = { fitnessForm: 'points', targetMeanFitness: Infinity };
  const cityFit = a.fitness === 'points' ? points : { targetMeanFitness: a['target-mean'] };
  const fromCity = (options) => from(Object.assign({}, cityFit, options));
  const fresh = a.fresh;
  const circuitDraw = { fresh, family: a['circuits-from'] === 'circuits' ? undefined : a['circuits-from'] };
  const circuits = await evolve(nodeio.DEFAULT_CURRICULUM.slice(), from({}), a.workers, say('circuits'), circuitDraw);
  const init = { initGenome: circuits.genome, initSigma: a['init-sigma'] };
  const routes = (level, levels) => cityDraws(a, level, levels);
  const cityNames = fresh ? [] : trainNames;
  const fed = await evolve(cityNames, fromCity(init), a.workers, say('city, collision feedback'), routes(0));
  const noFeedback = Object.assign({ collisionFeedback: 'off' }, init);
  const plain = await evolve(cityNames, fromCity(noFeedback), a.workers, say('city, Eq. 7 only'), routes(0));
  const levelsText = a['adversary-levels'] ? `levels ${a['adversary-levels']}` : `level ${a.adversaries}`;
  const adversaries = say(`city with adversaries (${levelsText})`);
  const advFixed = fresh ? [] : advNames;
  const advInit = a['adversaries-from'] === 'city' ? Object.assign({}, init, { initGenome: fed.genome }) : init;
  const ramp = adversaryLevels(a);
  const adv = await evolve(advFixed, fromCity(advInit), a.workers, adversaries, routes(a.adversaries, ramp));
  const brains = { circuits, city: fed, cityNoFeedback: plain, cityAdversarial: adv };
  const evals = {};
  for (const [k, b] of Object.entries(brains)) {
    const brain = { net: b.net, genome: b.genome, meta: { sensor: sensorMeta(a) } };
    evals[k] = Object.fromEntries(
      Object.entries(testRoads).map(([where, roads]) => [where, measureBrain(brain, roads)]),
    );
  }
  const generations = {
    circuits: circuits.history.length,
    city: fed.history.length,
    cityNoFeedback: plain.history.length,
    cityAdversarial: adv.history.length,
  };
  const rampLevels = ramp ? adv.levels : null; // the level each adversarial generation drew at
  const crashTrend = { city: oldZoneShare(fed.crashes, 5, 10), cityNoFeedback: oldZoneShare(plain.crashes, 5, 10) };
  const genomes = { city: Array.from(fed.genome), adversarial: Array.from(adv.genome) };
  return { seed, evals, generations, crashTrend, rampLevels, genomes };
}

/** city-brain-SEED.json: the brain trained with collision feedback (the page's demo racers come
 * from them), and adv-brain-SEED.json: the brain of the phase with adversaries, each with the command
 * that trains it again (its seed is one of that command's). */
function writeBrain(out, run, trainNames, a) {
  const fed = 'circuits, then city routes with collision feedback';
  const from = a['adversaries-from'] === 'city' ? `${fed}, then` : 'circuits, then';
  const ramp = adversaryLevels(a);
  const levels = ramp ? `levels ${ramp.join(' → ')} by competence` : `level ${a.adversaries}`;
  const kinds = [
    ['city', fed, run.genomes.city],
    ['adv', `${from} city routes with adversaries (${levels})`, run.genomes.adversarial],
  ];
  for (const [prefix, curriculum, genome] of kinds) {
    if (!genome) continue; // a shard written before the adversarial brains were kept
    const meta = { sensor: sensorMeta(a), seed: run.seed, tracks: trainNames, createdBy: 'city.js', curriculum };
    meta.command = cityreport.commandOf(a);
    const brain = network.toJSON(network.createNetwork(brainShape(a)), Float64Array.from(genome), meta);
    nodeio.writeFileAtomic(path.join(out, `${prefix}-brain-${run.seed}.json`), JSON.stringify(brain, null, 1) + '\n');
  }
}

cli.runMain(module, 'city.js', main);

module.exports = {
  SPEC,
  main,
  evolve,
  phaseOptions,
  cityDraws,
  oldZoneShare,
  racersOf,
  referenceOptions,
  pairedBySeed: cityreport.pairedBySeed,
};
