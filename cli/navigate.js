#!/usr/bin/env node
/* cli/navigate.js — `npm run navigate`: issue 17's question measured. Can a driver reach a destination
 * through open streets it never drove, taking the right turns? For each seed it trains two drivers:
 * - the corridor driver: the paper's [8-10-2] car, trained as `npm run city` trains its city brain
 *   (circuits, then city routes whose side streets are closed by barriers);
 * - the route-aware driver (beyond the paper): [10-10-2], the rays plus the bearings of its plan
 *   60 and 180 px ahead (sensor.js route), trained the same way but on open streets (route.open,
 *   city/navigate.js).
 * Both, and the reference controllers, then drive held-out routes on open streets (the training
 * area and the held-out north): reached destination %, wrong turns per km, detour, crashes, with
 * intervals across seeds; the corridor driver also on the same routes as corridors. Writes
 * report.md, report.json (cli/navigatereport.js) and the route-aware brains into --out; its options are
 * cli/navigateoptions.js, its races cli/navigateraces.js. Node-only.
 */
'use strict';
const fs = require('fs');
const path = require('path');
const cli = require('./flags.js');
const shards = require('./shards.js');
const { SPEC, checkOptions, commandOf } = require('./navigateoptions.js');
const nodeio = require('./nodeio.js');
const city = require('./city.js');
const carflags = require('./carflags.js');
const navigatereport = require('./navigatereport.js');
const navigateraces = require('./navigateraces.js');
const network = require('../network.js');
const sensor = require('../sensor.js');
const { measureBrain } = require('../eval/measure.js');
const references = require('../eval/references.js');
const race = require('../city/race.js');
const cityroutes = require('../city/cityroutes.js');


// the two drivers: network, sensor, and the streets they train on
const MODES = Object.freeze({
  corridor: { shape: [8, 10, 2], sensor: { rayCount: 8 }, open: false },
  route: { shape: [10, 10, 2], sensor: { rayCount: 8, route: true }, open: true },
});
const POOLS = Object.freeze({ test: ['test', 'heldout'], validation: ['validation', 'validation-north'] });

/** The two drivers of a run: MODES, with the route-aware driver's fan of --route-spread, with
 * --route-speed its own speed as one more input, and with --route-brake emergency braking. */
function modesOf(a) {
  const fan = { raySpreadRad: (a['route-spread'] * Math.PI) / 180, rayFocus: a['route-focus'] };
  const extra = a['route-speed'] ? { speed: true } : {};
  if (a['route-brake']) extra.emergencyBrake = true;
  if (a['route-back-out']) extra.backOut = true;
  if (a['route-back-out-turn']) extra.backOutTurn = true;
  if (a['route-brake-memory']) extra.brakeMemory = true;
  if (a['route-brake-arc']) extra.brakeArc = true;
  if (a['route-lane']) extra.routeLane = true;
  if (a['route-gain'] !== 1) extra.routeGain = a['route-gain'];
  const ahead = carflags.routeAhead(a['route-ahead']);
  if (!sensor.sameAhead(ahead, sensor.ROUTE_AHEAD_PX)) extra.routeAheadPx = ahead;
  const shape = a['route-speed'] ? [MODES.route.shape[0] + 1, 10, 2] : MODES.route.shape;
  const route = Object.assign({}, MODES.route, { shape, sensor: Object.assign({}, MODES.route.sensor, fan, extra) });
  return { corridor: MODES.corridor, route };
}

const sensorMeta = (m) => sensor.sensorSettings(sensor.createSensor(m.sensor));

/** The city brain of one mode for one seed: circuits, then the map's training routes (open
 * streets or corridors), with fresh draws every generation, as `npm run city` trains. */
async function trainMode(seed, mode, a, say) {
  const m = modesOf(a)[mode];
  const stop = { maxGenerations: a.generations, targetMeanFitness: a['target-mean'] };
  const base = Object.assign({ seed, shape: m.shape, sensor: m.sensor }, stop);
  const fromInit = mode === 'route' && a['route-init'];
  const from = fromInit ? storedBrain(mode, a['route-init'], seed, a, a['route-init-brain']) : null;
  const circuits = from
    ? { genome: from } // --route-init: a route-input brain trained on corridors
    : await city.evolve(nodeio.DEFAULT_CURRICULUM.slice(), base, a.workers, say('circuits'), { fresh: a.fresh });
  const init = Object.assign({ initGenome: circuits.genome }, base);
  const map = nodeio.loadMap(a.map, 0, m.open);
  Object.assign(map, { traffic: a['train-traffic'], yielding: !!a['traffic-yields'] });
  const routes = { fresh: a.fresh, map, select: a.select };
  const streets = m.open ? 'open streets' : 'corridors';
  const b = await city.evolve([], init, a.workers, say(`city, ${streets}`), routes);
  return b.genome;
}

/** A driver trained before (--corridor-from: by `npm run city`; --route-from: by this command;
 * --route-init: by `npm run city -- --route-inputs`, prefix 'city' or 'adv', or by this command, prefix 'route'):
 * its genome, checked against the mode's network and sensor. A --route-init brain is a start, so its route gain
 * may differ (the GA trains on with the readings of --route-gain), and so may its backing out (--route-back-out). */
function storedBrain(mode, dir, seed, a, prefix) {
  const file = path.join(dir, `${prefix || (mode === 'route' ? 'route' : 'city')}-brain-${seed}.json`);
  const m = modesOf(a)[mode];
  const b = nodeio.readBrain(file, m.shape);
  const s = b.meta.sensor || {};
  const fan = s.raySpreadRad === undefined ? sensor.DEFAULTS.raySpreadRad : s.raySpreadRad;
  const focus = s.rayFocus === undefined ? 1 : s.rayFocus;
  const sameFan = Math.abs(fan - sensorMeta(m).raySpreadRad) < 1e-9 && focus === (m.sensor.rayFocus || 1);
  const sameInputs = !!s.route === !!m.sensor.route && !!s.speed === !!m.sensor.speed && !s.split;
  if (!sameInputs || (s.rayCount !== undefined && s.rayCount !== 8) || !sameFan) {
    const rays = m.sensor.speed ? 'the 8 rays, the route readings and the speed' : 'the 8 rays and the route readings';
    const what = mode === 'route' ? rays : "the paper's 8 rays";
    const deg = Math.round((sensorMeta(m).raySpreadRad * 180) / Math.PI);
    throw new network.BrainError(file, 'meta.sensor', `expected ${what} over ${deg}°, as the ${mode} driver reads`);
  }
  if (!!s.routeLane !== !!m.sensor.routeLane) {
    const want = m.sensor.routeLane ? 'route inputs on the lane (--route-lane)' : 'route inputs on the centre line';
    throw new network.BrainError(file, 'meta.sensor.routeLane', `expected ${want}, as the ${mode} driver reads`);
  }
  const gain = s.routeGain === undefined ? 1 : s.routeGain;
  if (!prefix && gain !== (m.sensor.routeGain || 1)) {
    const want = `route readings of gain ${m.sensor.routeGain || 1} (--route-gain)`;
    throw new network.BrainError(file, 'meta.sensor.routeGain', `expected ${want}, as the ${mode} driver reads`);
  }
  const ahead = (set) => (set.routeAheadPx || sensor.ROUTE_AHEAD_PX).join(',');
  if (!prefix && ahead(s) !== ahead(m.sensor)) {
    const want = `route readings ${ahead(m.sensor)} px ahead (--route-ahead)`;
    throw new network.BrainError(file, 'meta.sensor.routeAheadPx', `expected ${want}, as the ${mode} driver reads`);
  }
  if (!!s.emergencyBrake !== !!m.sensor.emergencyBrake) {
    const want = m.sensor.emergencyBrake ? 'a car with emergency braking (--route-brake)' : 'no emergency braking';
    throw new network.BrainError(file, 'meta.sensor.emergencyBrake', `expected ${want}, as the ${mode} driver has`);
  }
  if (!prefix && !!s.backOut !== !!m.sensor.backOut) {
    const want = m.sensor.backOut ? 'a car that backs out (--route-back-out)' : 'a car that does not back out';
    throw new network.BrainError(file, 'meta.sensor.backOut', `expected ${want}, as the ${mode} driver has`);
  }
  if (!prefix && !!s.backOutTurn !== !!m.sensor.backOutTurn) {
    const want = m.sensor.backOutTurn ? 'a car that backs out turning (--route-back-out-turn)' : 'backing out straight';
    throw new network.BrainError(file, 'meta.sensor.backOutTurn', `expected ${want}, as the ${mode} driver has`);
  }
  if (!prefix && !!s.brakeMemory !== !!m.sensor.brakeMemory) {
    const want = m.sensor.brakeMemory ? 'brakes that remember (--route-brake-memory)' : 'brakes that do not remember';
    throw new network.BrainError(file, 'meta.sensor.brakeMemory', `expected ${want}, as the ${mode} driver has`);
  }
  if (!prefix && !!s.brakeArc !== !!m.sensor.brakeArc) {
    const want = m.sensor.brakeArc ? 'brakes that look along the turn (--route-brake-arc)' : 'brakes that look ahead';
    throw new network.BrainError(file, 'meta.sensor.brakeArc', `expected ${want}, as the ${mode} driver has`);
  }
  return b.genome;
}

const FROM = Object.freeze({ corridor: 'corridor-from', route: 'route-from' });

/** Everything of one seed: both drivers and their summaries at every place. */
async function runSeed(seed, a, roads, t0) {
  const say = (mode) => (what) => (r) => {
    const where = `seed ${seed}/${a.seeds}  ${mode}: ${what}  generation ${r.generation + 1}`;
    const how = `best ${r.best.toFixed(1)}  crashed ${r.crashed}   ${cli.duration((Date.now() - t0) / 1000)}   `;
    if (process.stdout.isTTY) process.stdout.write(`\r${where}  ${how}`);
    else process.stdout.write(`${where}  ${how.trimEnd()}\n`);
  };
  const genomes = {};
  for (const mode of Object.keys(MODES)) {
    const dir = a[FROM[mode]];
    const label = mode === 'route' ? 'route-aware' : mode;
    genomes[mode] = dir ? storedBrain(mode, dir, seed, a) : await trainMode(seed, mode, a, say(label));
  }
  const modes = modesOf(a);
  const brain = (mode) => ({
    net: network.createNetwork(modes[mode].shape),
    genome: Float64Array.from(genomes[mode]),
    meta: { sensor: sensorMeta(modes[mode]) },
  });
  // each summary with its drives' statuses, route by route (the report's interval across seeds and routes)
  const measured = (b, list) => {
    const m = measureBrain(b, list);
    return Object.assign(m.summary, { statuses: m.perTrack.map((t) => t.status) });
  };
  const summaries = { corridorOnCorridors: {}, corridor: {}, route: {} };
  for (const where of Object.keys(roads.open)) {
    summaries.corridorOnCorridors[where] = measured(brain('corridor'), roads.corridors[where]);
    summaries.corridor[where] = measured(brain('corridor'), roads.open[where]);
    summaries.route[where] = measured(brain('route'), roads.open[where]);
  }
  return { seed, summaries, genomes: { corridor: Array.from(genomes.corridor), route: Array.from(genomes.route) } };
}

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    const usage = 'node cli/navigate.js [options]';
    process.stdout.write(cli.help('navigate.js — reaching a destination on open streets, measured', usage, SPEC));
    return 0;
  }
  checkOptions(a); // a.racerSeeds too
  nodeio.checkWritable(path.join(a.out, 'report.json')); // after the usage checks: a refused command makes no folder
  for (const mode of Object.keys(MODES)) {
    if (a[FROM[mode]]) for (let s = 1; s <= a.seeds; s++) storedBrain(mode, a[FROM[mode]], s, a); // before training
  }
  const kind = a['route-init-brain'];
  if (a['route-init']) for (let s = 1; s <= a.seeds; s++) storedBrain('route', a['route-init'], s, a, kind);
  const t0 = Date.now();
  const [near, north] = POOLS[a.pool];
  const names = (open) => {
    const o = nodeio.poolSuffix(a['traffic-yields'], open);
    const out = {
      test: nodeio.expandTracks(`${a.map}:${near}:${a.test}${o}`),
      heldout: nodeio.expandTracks(`${a.map}:${north}:${a.test}${o}`),
    };
    if (a['other-map']) out.other = nodeio.expandTracks(`${a['other-map']}:${near}:${a.test}${o}`);
    return out;
  };
  const tests = { open: names(true), corridors: names(false) };
  const load = (list) => Object.fromEntries(Object.entries(list).map(([k, v]) => [k, v.map(nodeio.loadTrack)]));
  const roads = { open: load(tests.open), corridors: load(tests.corridors) };
  const seeds = Array.from({ length: a.seeds }, (_, k) => `seed ${k + 1}`);
  const runs = await shards.runUnits(a, 'navigate.js', seeds, (unit, k) => runSeed(k + 1, a, roads, t0));
  if (runs === null) return 0; // a shard: its runs are written, the report is the merge's
  process.stdout.write('\n');
  const refs = {};
  for (const where of Object.keys(roads.open)) {
    const all = references.measureAll(roads.open[where], { seed: 1 });
    refs[where] = Object.fromEntries(Object.entries(all).map(([k, v]) => [k, v.summary]));
  }
  const fan = race.fanOf(sensorMeta(modesOf(a).route)); // each route-aware racer with its own fan (city/race.js)
  const raced = a.races ? navigateraces.realRaces(a, runs, POOLS[a.pool], fan) : null;
  const report = navigatereport.summarize(a, runs, tests, refs, (Date.now() - t0) / 1000, raced, commandOf(a));
  fs.mkdirSync(a.out, { recursive: true });
  nodeio.writeFileAtomic(path.join(a.out, 'report.json'), JSON.stringify(report.json, null, 1) + '\n');
  nodeio.writeFileAtomic(path.join(a.out, 'report.md'), report.md);
  for (const run of runs) writeBrain(a, run);
  process.stdout.write(report.md);
  return 0;
}

/** ' with N traffic cars each' when the training routes had more than the pools' own. */
const trafficOf = (a) => {
  const n = a['train-traffic'];
  const more = n !== cityroutes.DEFAULTS.traffic ? ` with ${n} traffic cars each` : '';
  return more + (a['traffic-yields'] ? ', their traffic yielding' : '');
};

/** route-brain-SEED.json: the route-aware driver of a seed, trained on open streets, with the command
 * that trains it again (its seed is one of that command's). */
function writeBrain(a, run) {
  const which = { adv: 'adversarial', city: 'corridor', route: 'route-aware' }[a['route-init-brain']];
  const start = a['route-init'] ? `the ${which} brain of ${a['route-init']}` : 'circuits';
  const meta = {
    sensor: sensorMeta(modesOf(a).route),
    seed: run.seed,
    createdBy: 'navigate.js',
    curriculum: `${start}, then ${a.map} routes on open streets${trafficOf(a)} with collision feedback`,
    command: commandOf(a),
  };
  const net = network.createNetwork(modesOf(a).route.shape);
  const brain = network.toJSON(net, Float64Array.from(run.genomes.route), meta);
  nodeio.writeFileAtomic(path.join(a.out, `route-brain-${run.seed}.json`), JSON.stringify(brain, null, 1) + '\n');
}

cli.runMain(module, 'navigate.js', main);

module.exports = { SPEC, MODES, main, commandOf, modesOf, storedBrain }; // SPEC, commandOf: cli/navigateoptions.js
