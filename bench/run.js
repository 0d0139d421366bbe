#!/usr/bin/env node
/* bench/run.js — `npm run bench`: how fast the engine is, where the time goes, and how far from the
 * machine's limit. Sections (--only picks some):
 *   throughput  car-steps/s per scenario on one thread, heap growth and GC count (no allocation)
 *   scaling     the same scenes on 1 worker thread and split over 2 running at once (fresh
 *               isolates every round, median of --runs rounds), and the ratio
 *   protocol    the paper protocol, 150 cars × 75 generations on the default curriculum, through
 *               train.js with 1 and with 2 workers: wall time and peak RSS
 *   profile     a car-step's time by phase, and the limit estimate
 * A car-step = sense (8 rays), think (forward pass), move and collide for one car; cars whose
 * episode ends start again at once, so all cars work every step. Node-only; speed lives here,
 * never in a test.
 */
'use strict';
const os = require('os');
const cli = require('../cli/flags.js');
const { throughput } = require('./throughput.js');
const { scaling } = require('./scaling.js');
const { protocol } = require('./protocol.js');
const prof = require('./profile.js');

const SECTIONS = ['throughput', 'scaling', 'protocol', 'profile'];
const SPEC = [
  { name: 'only', type: 'string', def: SECTIONS.join(','), help: `sections to run (${SECTIONS.join(', ')})` },
  { name: 'cars', type: 'int', def: 150, min: 1, help: 'cars per scenario' },
  { name: 'steps', type: 'int', def: 1000, min: 1, help: 'timed steps per run' },
  { name: 'warmup', type: 'int', def: 1000, min: 0, help: 'untimed steps first (lets the JIT settle)' },
  { name: 'runs', type: 'int', def: 5, min: 1, help: 'timed runs per scenario; the median is reported' },
  {
    name: 'tracks',
    type: 'string',
    def: 'highway,oval,scurves,hairpins,obstacles,helsinki',
    help: 'scenarios (track names or files; helsinki is the city map, 5,000+ border segments)',
  },
  { name: 'workers', type: 'int', def: 2, min: 2, help: 'worker threads for the scaling and parallel protocol runs' },
  { name: 'generations', type: 'int', def: 75, min: 1, help: 'generations of the protocol run' },
  { name: 'seed', type: 'int', def: 1, help: 'seed of the random brains and of the protocol run' },
  { name: 'json', type: 'bool', help: 'print one JSON line instead of tables' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

const fmt = (n) => Math.round(n).toLocaleString('en-US');
const say = (a, text) => {
  if (!a.json) process.stdout.write(text);
};

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    process.stdout.write(cli.help('bench.js — simulation speed', 'node bench/run.js [options]', SPEC));
    return 0;
  }
  const only = a.only.split(',').map((s) => s.trim());
  for (const s of only)
    if (!SECTIONS.includes(s)) throw new cli.UsageError(`--only: unknown section "${s}" (${SECTIONS.join(', ')})`);
  const tracks = a.tracks.split(',').map((s) => s.trim());
  const machine = {
    date: new Date().toISOString().slice(0, 10),
    cpu: os.cpus()[0].model.trim(),
    cores: os.cpus().length,
    node: process.version,
    platform: `${os.platform()} ${os.arch()}`,
  };
  const out = { machine, options: { cars: a.cars, steps: a.steps, runs: a.runs, seed: a.seed, workers: a.workers } };
  say(
    a,
    `${machine.date} · ${machine.cpu} (${machine.cores} cores) · Node ${machine.node} · ${a.cars} cars × ${a.steps} steps, median of ${a.runs}\n`,
  );

  if (only.includes('throughput') || only.includes('scaling')) {
    out.throughput = [];
    if (only.includes('scaling')) out.scaling = [];
    say(
      a,
      `\nscenario    segments  traffic  1 thread car-steps/s  heap Δ (bytes)  GCs${only.includes('scaling') ? `   1 worker car-steps/s  ${a.workers} workers car-steps/s  scaling` : ''}\n`,
    );
    for (const t of tracks) {
      const r = await throughput(t, a);
      out.throughput.push(r);
      let line = `${r.track.padEnd(11)} ${String(r.borderSegments).padStart(8)}  ${String(r.traffic).padStart(7)}  ${fmt(r.carStepsPerSec).padStart(20)}  ${String(r.heapDeltaBytes).padStart(14)}  ${String(r.gcDuringTimedRuns).padStart(3)}`;
      if (only.includes('scaling')) {
        const s = await scaling(t, a.workers, a);
        out.scaling.push(s);
        line += `   ${fmt(s.oneWorkerCarStepsPerSec).padStart(19)}  ${fmt(s.carStepsPerSec).padStart(20)}  ${s.ratio.toFixed(2)}×`;
      }
      say(a, line + '\n');
    }
    const rate = (name) => (out.throughput.find((r) => r.track === name) || {}).carStepsPerSec;
    for (const r of out.throughput) {
      if (r.track === 'highway' || !rate('highway') || r.borderSegments < 1000) continue; // the city scenarios
      r.shareOfHighway = +(r.carStepsPerSec / rate('highway')).toFixed(3);
      say(
        a,
        `${r.track}: ${r.borderSegments} segments at ${(100 * r.shareOfHighway).toFixed(0)} % of highway's car-steps/s (aim: at least 50 %)\n`,
      );
    }
  }

  if (only.includes('protocol')) {
    say(
      a,
      `\npaper protocol: 150 cars × ${a.generations} generations on oval, scurves, hairpins, obstacles (node cli/train.js --generations ${a.generations} --stagnation 100000 --target-mean 1e9)\n`,
    );
    out.protocol = [];
    for (const w of [1, a.workers]) {
      const r = protocol(w, a);
      out.protocol.push(r);
      say(
        a,
        `  ${String(w).padStart(2)} worker${w > 1 ? 's' : ' '}  wall ${r.wallS.toFixed(1).padStart(6)} s   peak RSS ${String(r.peakRssMB).padStart(4)} MB   generations ${r.generations}   the saved brain finishes ${r.tracksFinishedByBrain} tracks\n`,
      );
    }
    out.protocol.speedup = +(out.protocol[0].wallS / out.protocol[1].wallS).toFixed(2);
    say(a, `  speed-up ${out.protocol.speedup}×\n`);
  }

  if (only.includes('profile')) {
    const ray = prof.machineRayTests();
    const mac = prof.machineMacs();
    out.machineRates = { rayTestsPerSec: Math.round(ray.testsPerSec), macsPerSec: Math.round(mac.macsPerSec) };
    say(a, `\nwhere a car-step's time goes (ns per car-step; phases run one after another over all cars)\n`);
    say(
      a,
      `scenario    total  ${prof.PHASES.map((p) => p.padStart(12)).join('')}   ray tests  MACs   limit car-steps/s  engine at\n`,
    );
    out.profile = [];
    const rates = new Map((out.throughput || []).map((r) => [r.track, r.carStepsPerSec]));
    for (const t of tracks) {
      const p = prof.profile(t, a);
      p.limitCarStepsPerSec = prof.limit(
        p,
        ray.testsPerSec ? { testsPerSec: ray.testsPerSec, macsPerSec: mac.macsPerSec } : null,
      );
      const actual = rates.get(t) || 1e9 / p.nsPerCarStep;
      p.engineShareOfLimit = +(actual / p.limitCarStepsPerSec).toFixed(3);
      out.profile.push(p);
      say(
        a,
        `${t.padEnd(11)} ${p.nsPerCarStep.toFixed(0).padStart(5)}  ${prof.PHASES.map((ph) => `${p.phases[ph].nsPerCarStep.toFixed(0)} (${Math.round(p.phases[ph].share * 100)}%)`.padStart(12)).join('')}   ${p.rayTestsPerCarStep.toFixed(1).padStart(9)}  ${String(p.macsPerCarStep).padStart(4)}   ${fmt(p.limitCarStepsPerSec).padStart(17)}  ${(p.engineShareOfLimit * 100).toFixed(0).padStart(5)} %\n`,
      );
    }
    say(
      a,
      `machine, tight typed-array loops: ${fmt(ray.testsPerSec)} ray–segment tests/s, ${fmt(mac.macsPerSec)} multiply-adds/s\n`,
    );
  }
  if (a.json) process.stdout.write(JSON.stringify(out) + '\n');
  return 0;
}

if (require.main === module) {
  main(process.argv.slice(2)).then(
    (code) => {
      process.exitCode = code;
    },
    (e) => {
      process.stderr.write(`bench.js: ${e.message}\n`);
      process.exitCode = e instanceof cli.UsageError ? 2 : 1;
    },
  );
}
