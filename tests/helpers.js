'use strict';
// Small hand-built worlds for the tests.
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const road = require('../road.js');

/** A straight open road going up from (0, 0), width w, with optional traffic and obstacles. */
function straightRoad(extra) {
  return road.buildRoad(
    Object.assign(
      {
        format: 'neuroevo-track',
        version: 1,
        name: 'straight',
        roads: [
          {
            points: [
              [0, 0],
              [0, -2000],
            ],
            width: 100,
            lanes: 1,
          },
        ],
        start: { along: 200 },
      },
      extra || {},
    ),
    'straight.json',
  );
}

/** A plus-shaped city track: centre 0, arms north 1, east 2, south 3, west 4, each `arm` px long, 2 lanes
 * 120 px wide but the east arm, which is `east` (an edge's fields without a and b); its route runs from the
 * south arm to the north. */
function plusTrack(arm, east) {
  return {
    format: 'neuroevo-track',
    version: 1,
    name: 'plus',
    graph: {
      nodes: [
        [0, 0],
        [0, -arm],
        [arm, 0],
        [0, arm],
        [-arm, 0],
      ],
      edges: [
        { a: 3, b: 0, width: 120, lanes: 2 },
        { a: 0, b: 1, width: 120, lanes: 2 },
        Object.assign({ a: 0, b: 2 }, east),
        { a: 4, b: 0, width: 120, lanes: 2 },
      ],
    },
    route: { from: 3, to: 1 },
  };
}

/** The plus with 1500 px arms, all alike. */
const PLUS_MAP = Object.freeze(plusTrack(1500, { width: 120, lanes: 2 }));

/** The plus with 900 px arms, the east one a one-way street out of the centre, 80 px wide; extra: fields to
 * replace. */
const cityPlus = (extra) => Object.assign(plusTrack(900, { width: 80, lanes: 1, oneway: true }), extra || {});

/** An [8-10-2] brain that ignores its rays: throttle tanh(accel), steering tanh(steer). */
function constantBrain(accel, steer) {
  const g = new Float64Array(112);
  g[110] = accel;
  g[111] = steer || 0;
  return g;
}

/** One car on rd with sensor settings s, driven by the keys: full throttle, the wheel at `steer` once the brakes have
 * slowed it (backing out's tests). Returns each step's { v, y, angle, status } and its status name at the end. */
function driveIntoBrakes(rd, s, steer, steps) {
  const sensor = require('../sensor.js');
  const simulation = require('../simulation.js');
  const car = require('../car.js');
  const ep = simulation.createEpisode(rd, { count: 1, sensor: sensor.createSensor(s), dropoutP: 0, stallSteps: 1e6 });
  simulation.resetEpisode(ep, constantBrain(3, 0));
  ep.overrideIndex = 0;
  const trail = [];
  let braked = false;
  for (let t = 0; t < steps && ep.running > 0; t++) {
    ep.override[0] = 1;
    ep.override[1] = braked ? steer : 0;
    simulation.stepEpisode(ep);
    const v = ep.cars.speed[0];
    if (t > 10 && v < 0.5) braked = true;
    trail.push({ v, y: ep.cars.y[0], angle: ep.cars.angle[0], status: ep.status[0] });
  }
  return { trail, status: car.statusName(ep.status[0]) };
}

/** An [8-10-2] brain file of zeros whose sensor is s (a sensor.createSensor), read back as `name`: { file, back, with
 * (extra): the file with those sensor fields changed }, for the brain-file checks of the options beyond the paper. */
function brainFileOf(s, name) {
  const sensor = require('../sensor.js');
  const network = require('../network.js');
  const net = network.createNetwork('8-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  const changed = (extra) => Object.assign({}, file, { sensor: Object.assign({}, file.sensor, extra) });
  return { file, back: network.fromJSON(file, name), with: changed };
}

/** A brain (network, genome, meta, as eval/measure.js and eval/diagnose.js take) of the paper's
 * [8-10-2] whose outputs are constant: tanh(throttle bias), tanh(steer bias). */
function constantDriver(throttleBias, steerBias) {
  const network = require('../network.js');
  return { net: network.createNetwork('8-10-2'), genome: constantBrain(throttleBias, steerBias), meta: {} };
}

/** Trains on roads with one thread and with two workers (trainer options opts, to its stop); resolves
 * to both final populations, which must be equal. */
async function bothWays(roads, opts) {
  const trainer = require('../trainer.js');
  const parallel = require('../cli/parallel.js');
  const one = trainer.createTrainer(roads, opts);
  while (!one.stopped) trainer.step(one);
  const two = trainer.createTrainer(roads, opts);
  const pool = parallel.createPool(roads, opts, 2);
  try {
    while (!two.stopped) await pool.step(two);
  } finally {
    await pool.close();
  }
  return { one: Array.from(one.population), two: Array.from(two.population) };
}

/** For an option beyond the paper (extra: its sensor fields) added to the car of `sensor`: 12 cars of an [10-10-2]
 * brain, seed 4, trained 2 generations on roads with one thread and with two workers give the same populations, and
 * each generation's best and mean fitness differ from those without it (the drives the GA scores are others). */
async function optionTrainsAlike(roads, sensor, extra) {
  const trainer = require('../trainer.js');
  const opts = (more) => ({
    seed: 4,
    populationSize: 12,
    maxGenerations: 2,
    shape: [10, 10, 2],
    sensor: Object.assign({}, sensor, more),
  });
  const both = await bothWays(roads, opts(extra));
  assert.deepEqual(both.two, both.one);
  const scores = (more) => {
    const tr = trainer.createTrainer(roads, opts(more));
    while (!tr.stopped) trainer.step(tr);
    return tr.history.map((h) => [h.best, h.mean]);
  };
  assert.notDeepEqual(scores(extra), scores({}), 'the drives the GA scores differ');
}

/** Runs a command's main(argv) with its progress and report kept off the test output; resolves to
 * its exit code. */
async function quietMain(main, argv) {
  const write = process.stdout.write;
  // the test runner's own reports (Buffers, written whenever main awaits) must pass, or they are lost
  process.stdout.write = (chunk, ...rest) =>
    typeof chunk === 'string' ? true : write.call(process.stdout, chunk, ...rest);
  try {
    return await main(argv);
  } finally {
    process.stdout.write = write;
  }
}

/** A script of this repository (args after node) run in a child process: spawnSync's result. */
function runCli(args) {
  const { spawnSync } = require('child_process');
  return spawnSync(process.execPath, args, { cwd: path.join(__dirname, '..'), encoding: 'utf8' });
}

/** Runs a command (runCli's args) that must refuse its flags: exit 2, stderr matching `message`, and nothing at
 * `out` (a path it was told to write), as the guide asks of bad input. */
function refusedCli(args, message, out) {
  const r = runCli(args);
  assert.equal(r.status, 2, r.stderr);
  assert.match(r.stderr, message);
  assert.equal(fs.existsSync(out), false, 'nothing written');
}

/** train.js with opt-in flags (--cruise, --emergency-brake): one generation of 4 cars on the oval,
 * written to a fresh temporary file. Asserts the run succeeded; returns the file and its brain. */
function trainWith(...flags) {
  const nodeio = require('../cli/nodeio.js');
  const out = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'opt-in-')), 'b.json');
  const r = runCli(['cli/train.js', ...flags, '--tracks', 'oval', '--fresh', '0', '--generations', '1',
    '--population', '4', '--workers', '1', '--out', out]);
  assert.equal(r.status, 0, r.stderr);
  return { out, brain: nodeio.readBrain(out) };
}

/** train.js with `flag` and --optimizer bc, then ppo, into out (which must not exist): asserts each
 * is refused without writing it; returns their error output, { bc, ppo }. */
function refusedOptimizers(flag, out) {
  const stderr = {};
  for (const optimizer of ['bc', 'ppo']) {
    const refused = runCli(['cli/train.js', flag, '--optimizer', optimizer, '--tracks', 'oval', '--out', out]);
    assert.notEqual(refused.status, 0);
    assert.equal(fs.existsSync(out), false, 'nothing written');
    stderr[optimizer] = refused.stderr;
  }
  return stderr;
}

module.exports = {
  straightRoad,
  plusTrack,
  PLUS_MAP,
  cityPlus,
  constantBrain,
  driveIntoBrakes,
  brainFileOf,
  constantDriver,
  bothWays,
  optionTrainsAlike,
  quietMain,
  runCli,
  refusedCli,
  trainWith,
  refusedOptimizers,
};
