#!/usr/bin/env node
/* bench/run.js — `npm run bench`: how fast the engine is, where the time goes, and how far from the
 * machine's limit. Sections (--only picks some):
 *   throughput  car-steps/s per scenario on one thread, heap growth and GC count (no allocation)
 *   scaling     the same scenes on 1 worker thread and split over 2 running at once (fresh
 *               isolates every round, rounds of --scaling-steps), and the median ratio with its range
 *   protocol    the paper protocol, 150 cars × 75 generations on the paper's four tracks, and npm
 *               run train's default job (those and 8 fresh circuits a generation), through train.js
 *               with 1 and with 2 workers: wall time and peak RSS
 *   profile     a car-step's time by phase, and the limit estimate
 *   sparse      two maps that are mostly empty space: build and drive time, peak RSS (sparse.js)
 *   ab          with --against REV|DIR: that engine against this one in one process, in turns (ab.js);
 *               the way to measure an engine change on a machine that drifts (not in the defaults)
 * Before them, a line on the cores: the highway scene pinned to each (cores.js), which says when they differ.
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
const { sparseMaps } = require('./sparse.js');
const ab = require('./ab.js');
const cores = require('./cores.js');

const SECTIONS = ['throughput', 'scaling', 'protocol', 'profile', 'sparse', 'ab'];
const DEFAULT_SECTIONS = SECTIONS.filter((s) => s !== 'ab');
const SPEC = [
  { name: 'only', type: 'string', def: DEFAULT_SECTIONS.join(','), help: `sections to run (${SECTIONS.join(', ')})` },
  { name: 'cars', type: 'int', def: 150, min: 1, help: 'cars per scenario' },
  { name: 'steps', type: 'int', def: 1000, min: 1, help: 'timed steps per run' },
  { name: 'warmup', type: 'int', def: 1000, min: 0, help: 'untimed steps first (lets the JIT settle)' },
  { name: 'runs', type: 'int', def: 5, min: 1, help: 'timed runs per scenario; the median is reported' },
  {
    name: 'scaling-steps',
    type: 'int',
    def: 5000,
    min: 1,
    help: 'timed steps per scaling round: a round of 1000 (25–60 ms) times the fresh isolates, not the step',
  },
  {
    name: 'scaling-warmup',
    type: 'int',
    def: 10000,
    min: 0,
    help: 'untimed steps in each isolate of a scaling round, from the same start as the timed ones (V8 compiles first)',
  },
  {
    name: 'tracks',
    type: 'string',
    def: 'highway,oval,scurves,hairpins,obstacles,helsinki,kamppi',
    help: 'scenarios (track names or files; helsinki is the city map, 5,000+ border segments)',
  },
  { name: 'workers', type: 'int', def: 2, min: 2, help: 'worker threads for the scaling and parallel protocol runs' },
  { name: 'generations', type: 'int', def: 75, min: 1, help: 'generations of the protocol run' },
  { name: 'seed', type: 'int', def: 1, help: 'seed of the random brains and of the protocol run' },
  {
    name: 'against',
    type: 'string',
    def: '',
    help: 'with --only ab: the engine to compare with, a git revision (e.g. HEAD~1) or a folder',
  },
  { name: 'rounds', type: 'int', def: 7, min: 1, help: 'with --only ab: timed runs of each side, in turns' },
  { name: 'json', type: 'bool', help: 'print one JSON line instead of tables' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

const fmt = (n) => Math.round(n).toLocaleString('en-US');
const say = (a, text) => {
  if (!a.json) process.stdout.write(text);
};

/** A row of right-aligned cells: [text, width] pairs, two spaces apart. */
const row = (cells) => cells.map(([text, width]) => String(text).padStart(width)).join('  ');

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    process.stdout.write(cli.help('bench.js — simulation speed', 'node bench/run.js [options]', SPEC));
    return 0;
  }
  const only = a.only.split(',').map((s) => s.trim());
  for (const s of only) {
    if (!SECTIONS.includes(s)) throw new cli.UsageError(`--only: unknown section "${s}" (${SECTIONS.join(', ')})`);
  }
  if (only.includes('ab') !== !!a.against) throw new cli.UsageError('--only ab and --against REV go together');
  const tracks = a.tracks.split(',').map((s) => s.trim());
  const machine = {
    date: new Date().toISOString().slice(0, 10),
    cpu: os.cpus()[0].model.trim(),
    cores: os.cpus().length,
    node: process.version,
    platform: `${os.platform()} ${os.arch()}`,
  };
  const options = {
    cars: a.cars,
    steps: a.steps,
    runs: a.runs,
    seed: a.seed,
    workers: a.workers,
    scalingSteps: a['scaling-steps'],
    scalingWarmup: a['scaling-warmup'],
  };
  const out = { machine, options };
  const where = `${machine.date} · ${machine.cpu} (${machine.cores} cores) · Node ${machine.node}`;
  const medianOf = only.some((s) => s !== 'ab') ? `, median of ${a.runs}` : '';
  say(a, `${where} · ${a.cars} cars × ${a.steps} steps${medianOf}\n`);
  machine.coreSpeeds = cores.coreSpeeds(machine.cores); // car-steps/s of the highway pinned to each core, or null
  say(a, `${cores.coreLine(machine.coreSpeeds)}\n`);
  if (only.includes('throughput') || only.includes('scaling')) await throughputSection(a, tracks, only, out);
  if (only.includes('protocol')) protocolSection(a, out);
  if (only.includes('profile')) profileSection(a, tracks, out);
  if (only.includes('sparse')) sparseSection(a, out);
  if (only.includes('ab')) abSection(a, tracks, out);
  if (a.json) process.stdout.write(JSON.stringify(out) + '\n');
  return 0;
}

// the tracks the bench also drives with cars that drive (bench/scene.js createScene's driving)
const DRIVING = ['highway', 'helsinki', 'kamppi'];

/** Car-steps/s per scenario on one thread (and, with scaling, on 1 worker and on N at once), for the random brains
 * and, on the DRIVING tracks, for cars that drive. */
async function throughputSection(a, tracks, only, out) {
  const withScaling = only.includes('scaling');
  out.throughput = [];
  if (withScaling) out.scaling = [];
  const scalingHead = `   1 worker car-steps/s  ${a.workers} workers car-steps/s  scaling (range)`;
  const head = '\nscenario    segments  traffic  1 thread car-steps/s  standing %  heap Δ (bytes)  GCs';
  if (withScaling) {
    const rounds = `${a['scaling-steps']} timed steps after ${a['scaling-warmup']} untimed, fresh isolates each round`;
    say(a, `scaling: ${a.runs} rounds of 1 worker and of ${a.workers}, ${rounds}\n`);
  }
  say(a, `${head}${withScaling ? scalingHead : ''}\n`);
  const cellsOf = (r) => [
    [r.borderSegments, 8],
    [r.traffic, 7],
    [fmt(r.carStepsPerSec), 20],
    [(100 * r.standingShare).toFixed(0), 10],
    [r.heapDeltaBytes, 14],
    [r.gcDuringTimedRuns, 3],
  ];
  for (const t of tracks) {
    const r = await throughput(t, a);
    out.throughput.push(r);
    let line = `${r.track.padEnd(11)} ${row(cellsOf(r))}`;
    if (withScaling) {
      const s = await scaling(t, a.workers, a);
      out.scaling.push(s);
      line += scalingCells(s);
    }
    say(a, line + '\n');
  }
  // the random brains' scenes are two thirds cars standing, which the engine does not sense again: the same tracks
  // with cars that drive
  out.driving = [];
  for (const t of tracks.filter((name) => DRIVING.includes(name))) {
    const r = await throughput(t, a, true);
    out.driving.push(r);
    let line = `${(t + '·d').padEnd(11)} ${row(cellsOf(r))}`;
    if (withScaling) {
      r.scaling = await scaling(t, a.workers, a, true);
      line += scalingCells(r.scaling);
    }
    say(a, line + '\n');
  }
  if (out.driving.length > 0) say(a, "·d: driving, every car the page's first city brain, training's dropout\n");
  const rate = (name) => (out.throughput.find((r) => r.track === name) || {}).carStepsPerSec;
  for (const r of out.throughput) {
    if (!r.city || !rate('highway')) continue; // the city maps, against issue 18's aim
    r.shareOfHighway = +(r.carStepsPerSec / rate('highway')).toFixed(3);
    const share = `${(100 * r.shareOfHighway).toFixed(0)} % of highway's car-steps/s`;
    say(a, `${r.track}: ${r.borderSegments} segments at ${share} (aim: at least 70 %)\n`);
  }
}

/** A scaling result's cells of the throughput table: the rates on 1 worker and on N, and the ratio with its range. */
function scalingCells(s) {
  const ratio = `${s.ratio.toFixed(2)}× (${s.ratioLow.toFixed(2)}–${s.ratioHigh.toFixed(2)})`;
  return `   ${row([[fmt(s.oneWorkerCarStepsPerSec), 19], [fmt(s.carStepsPerSec), 20]])}  ${ratio}`;
}

/** The paper protocol and npm run train's default job through cli/train.js on 1 worker and on N:
 * wall time and peak RSS. */
function protocolSection(a, out) {
  const jobs = [
    ['protocol', 0, 'paper protocol: 150 cars ×', 'on oval, scurves, hairpins, obstacles'],
    ['protocolDefault', 8, "npm run train's default:", 'on those four and 8 fresh circuits a generation'],
  ];
  for (const [key, fresh, title, where] of jobs) {
    const stopsOff = '--stagnation 100000 --target-mean 1e9';
    const command = `node cli/train.js --generations ${a.generations} ${stopsOff} --fresh ${fresh}`;
    say(a, `\n${title} ${a.generations} generations ${where} (${command})\n`);
    out[key] = [];
    for (const w of [1, a.workers]) {
      const r = protocol(w, a, fresh);
      out[key].push(r);
      const workers = `${String(w).padStart(2)} worker${w > 1 ? 's' : ' '}`;
      const cost = `wall ${r.wallS.toFixed(1).padStart(6)} s   peak RSS ${String(r.peakRssMB).padStart(4)} MB`;
      const result = `generations ${r.generations}   the saved brain finishes ${r.tracksFinishedByBrain} tracks`;
      say(a, `  ${workers}  ${cost}   ${result}\n`);
    }
    out[key].speedup = +(out[key][0].wallS / out[key][1].wallS).toFixed(2);
    say(a, `  speed-up ${out[key].speedup}×\n`);
  }
}

/** The engine of --against against this one, scene by scene, in one process (ab.js). */
function abSection(a, tracks, out) {
  const { dir, done } = ab.checkout(a.against);
  say(a, `\nold: ${a.against} · new: this folder · ${a.rounds} rounds each, in turns, ${a.steps} timed steps\n`);
  say(a, 'scenario      old car-steps/s  new car-steps/s  new / old (median, range)  same drive\n');
  out.ab = { against: a.against, rounds: a.rounds, scenes: [] };
  try {
    for (const t of tracks) {
      const r = ab.compare(dir, t, a);
      out.ab.scenes.push(r);
      const range = `${r.ratio.toFixed(2)} (${r.low.toFixed(2)}–${r.high.toFixed(2)})`;
      const cells = [[fmt(r.old), 15], [fmt(r.new), 15], [range, 25], [r.sameDrive ? 'yes' : 'no', 10]];
      say(a, `${t.padEnd(11)} ${row(cells)}\n`);
    }
  } finally {
    done();
  }
}

/** Where a car-step's time goes, phase by phase, and how far the engine is from its limit. The
 * machine's tight-loop rates are measured just before and just after each scene's profile (the
 * faster of the two), and the engine's rate is that of the same steps run unphased right after the
 * profile: this machine's speed drifts by half within minutes, so rates taken at other times can
 * put the engine above its "limit". */
function profileSection(a, tracks, out) {
  say(a, `\nwhere a car-step's time goes (ns per car-step; phases run one after another over all cars)\n`);
  const phases = prof.PHASES.map((p) => p.padStart(12)).join('');
  say(a, `scenario    total  ${phases}   ray tests  MACs   limit car-steps/s  engine at\n`);
  out.profile = [];
  let slowest = null;
  for (const t of tracks) {
    const before = machineRates();
    const p = prof.profile(t, a);
    const after = machineRates();
    const rates = {
      testsPerSec: Math.max(before.testsPerSec, after.testsPerSec),
      macsPerSec: Math.max(before.macsPerSec, after.macsPerSec),
    };
    if (slowest === null || rates.testsPerSec < slowest.testsPerSec) slowest = rates;
    p.machineRates = { rayTestsPerSec: Math.round(rates.testsPerSec), macsPerSec: Math.round(rates.macsPerSec) };
    p.limitCarStepsPerSec = prof.limit(p, rates);
    p.engineShareOfLimit = +(1e9 / p.plainNsPerCarStep / p.limitCarStepsPerSec).toFixed(3);
    out.profile.push(p);
    const share = (ph) => `${p.phases[ph].nsPerCarStep.toFixed(0)} (${Math.round(p.phases[ph].share * 100)}%)`;
    const perPhase = prof.PHASES.map((ph) => share(ph).padStart(12)).join('');
    const tail = [
      [p.rayTestsPerCarStep.toFixed(1), 9],
      [p.macsPerCarStep, 4],
      [` ${fmt(p.limitCarStepsPerSec)}`, 18],
      [(p.engineShareOfLimit * 100).toFixed(0), 5],
    ];
    say(a, `${t.padEnd(11)} ${p.nsPerCarStep.toFixed(0).padStart(5)}  ${perPhase}   ${row(tail)} %\n`);
  }
  if (slowest === null) return;
  out.machineRates = { rayTestsPerSec: Math.round(slowest.testsPerSec), macsPerSec: Math.round(slowest.macsPerSec) };
  const machineLine = `${fmt(slowest.testsPerSec)} ray–segment tests/s, ${fmt(slowest.macsPerSec)} multiply-adds/s`;
  say(a, `machine, tight typed-array loops (the slowest scene's, beside its profile): ${machineLine}\n`);
}

/** The machine's tight-loop rates now. */
function machineRates() {
  return { testsPerSec: prof.machineRayTests().testsPerSec, macsPerSec: prof.machineMacs().macsPerSec };
}

/** Maps of empty space: memory follows the roads, not the box around them. */
function sparseSection(a, out) {
  say(a, '\nmaps that are mostly empty space (each in a fresh process; 150 cars × 300 steps)\n');
  say(a, 'map          box cells  stored cells  build s  drive s  peak RSS MB\n');
  out.sparse = sparseMaps();
  for (const r of out.sparse) {
    const cells = [
      [fmt(r.boxCells), 10],
      [fmt(r.storedCells), 12],
      [r.buildS.toFixed(2), 7],
      [r.driveS.toFixed(2), 7],
      [r.peakRssMB, 11],
    ];
    say(a, `${r.kind.padEnd(11)} ${row(cells)}\n`);
  }
}

cli.runMain(module, 'bench.js', main);
