#!/usr/bin/env node
/* bench.js — `npm run bench`: car-steps per second of the simulation step on every shipped
 * track, and proof that the per-step loop allocates nothing (heap delta and GC count over the
 * timed run). A car-step = sense (8 rays), think (forward pass), move and collide for one car.
 * Cars whose episode ends start again at once (respawn), so all 150 cars work every step;
 * every timed run replays the same steps from the start pose, after an untimed warm-up.
 * Node-only; speed lives here, never in a test.
 */
'use strict';
const os = require('os');
const v8 = require('v8');
const vm = require('vm');
const { PerformanceObserver, performance } = require('perf_hooks');
const cli = require('./cli.js');
const nodeio = require('./nodeio.js');
const utils = require('./utils.js');
const network = require('./network.js');
const simulation = require('./simulation.js');

const SPEC = [
  { name: 'cars', type: 'int', def: 150, min: 1, help: 'cars per scenario' },
  { name: 'steps', type: 'int', def: 1000, min: 1, help: 'timed steps per run' },
  { name: 'warmup', type: 'int', def: 1000, min: 0, help: 'untimed steps first (lets the JIT settle)' },
  { name: 'runs', type: 'int', def: 5, min: 1, help: 'timed runs per scenario; the median is reported' },
  { name: 'tracks', type: 'string', def: 'highway,oval,scurves,hairpins,obstacles', help: 'scenarios (track names or files)' },
  { name: 'seed', type: 'int', def: 1, help: 'seed of the random brains' },
  { name: 'json', type: 'bool', help: 'print one JSON line instead of the table' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

v8.setFlagsFromString('--expose-gc');
const gc = vm.runInNewContext('gc');

const gcEntries = [];
const gcObserver = new PerformanceObserver((list) => { for (const e of list.getEntries()) gcEntries.push(e.startTime); });
gcObserver.observe({ entryTypes: ['gc'] });
const tick = () => new Promise((res) => setImmediate(res)); // lets the GC observer deliver its entries

async function scenario(name, a) {
  const rd = nodeio.loadTrack(name);
  const net = network.createNetwork('8-10-2');
  const rng = utils.createRng(a.seed);
  const genomes = new Float64Array(a.cars * net.size);
  for (let i = 0; i < a.cars; i++) network.initGenome(net, rng, genomes, i * net.size);
  const ep = simulation.createEpisode(rd, { count: a.cars, net, respawn: true, maxSteps: 1e9 });
  simulation.resetEpisode(ep, genomes, null);
  for (let k = 0; k < a.warmup; k++) simulation.stepEpisode(ep); // JIT warm-up, untimed
  const rates = [];
  let gcCount = 0, heapDelta = 0;
  for (let r = 0; r < a.runs; r++) {
    simulation.resetEpisode(ep, genomes, null); // every timed run is the same 1000 steps from the start
    gc();
    await tick();
    const before = process.memoryUsage().heapUsed, p0 = performance.now();
    let carSteps = 0;
    const t0 = process.hrtime.bigint();
    for (let k = 0; k < a.steps; k++) { carSteps += ep.running; simulation.stepEpisode(ep); }
    const ns = Number(process.hrtime.bigint() - t0);
    const p1 = performance.now();
    heapDelta = process.memoryUsage().heapUsed - before; // the last run is reported: earlier ones may include JIT tiering
    await tick();
    gcCount += gcEntries.filter((t) => t >= p0 && t <= p1).length;
    rates.push(carSteps / (ns / 1e9));
  }
  rates.sort((x, y) => x - y);
  return {
    track: name, cars: a.cars, steps: a.steps, borderSegments: rd.segs.length / 4, traffic: rd.traffic.length,
    carStepsPerSec: Math.round(rates[Math.floor(rates.length / 2)]), bestCarStepsPerSec: Math.round(rates[rates.length - 1]),
    heapDeltaBytes: heapDelta, gcDuringTimedRuns: gcCount,
  };
}

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) { process.stdout.write(cli.help('bench.js — simulation speed', 'node bench.js [options]', SPEC)); return 0; }
  const machine = { date: new Date().toISOString().slice(0, 10), cpu: os.cpus()[0].model.trim(), cores: os.cpus().length, node: process.version, platform: `${os.platform()} ${os.arch()}` };
  const results = [];
  for (const t of a.tracks.split(',')) {
    const r = await scenario(t.trim(), a);
    results.push(r);
    if (!a.json) {
      if (results.length === 1) {
        process.stdout.write(`${machine.date} · ${machine.cpu} (${machine.cores} cores) · Node ${machine.node} · one thread · ${a.cars} cars × ${a.steps} steps, median of ${a.runs}\n\n`);
        process.stdout.write('scenario    segments  traffic  car-steps/s   best run     heap Δ (bytes)  GCs\n');
      }
      process.stdout.write(`${r.track.padEnd(11)} ${String(r.borderSegments).padStart(8)}  ${String(r.traffic).padStart(7)}  ${r.carStepsPerSec.toLocaleString('en-US').padStart(11)}  ${r.bestCarStepsPerSec.toLocaleString('en-US').padStart(11)}  ${String(r.heapDeltaBytes).padStart(14)}  ${String(r.gcDuringTimedRuns).padStart(3)}\n`);
    }
  }
  if (a.json) process.stdout.write(JSON.stringify({ machine, options: { cars: a.cars, steps: a.steps, runs: a.runs, seed: a.seed }, results }) + '\n');
  return 0;
}

if (require.main === module) {
  main(process.argv.slice(2)).then((code) => { process.exitCode = code; gcObserver.disconnect(); }, (e) => {
    process.stderr.write(`bench.js: ${e.message}\n`);
    process.exitCode = e instanceof cli.UsageError ? 2 : 1;
    gcObserver.disconnect();
  });
}
