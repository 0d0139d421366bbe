/* bench/scaling.js — the same scene split over W worker threads running at once (each takes
 * cars/W cars), started together; total car-steps over the wall time. A round is long
 * (--scaling-steps, 5000 steps: 0.25–0.45 s): rounds of 1000 steps lasted 25–60 ms, and in some of them one of two
 * fresh isolates ran 20–40 % slow, so the same code measured 1.44–2.04× from run to run. Each isolate first drives
 * --scaling-warmup steps (10000) from the start it is then timed from: with 2000, V8 was still compiling code the
 * timed steps reached for the first time (a car's first crash into a vehicle, say), on a thread of its own that one
 * worker alone runs on the idle second core and two workers must share theirs with, so the rounds timed the
 * compiler, not the step (docs/speed.md). Node-only.
 */
'use strict';
const { Worker, isMainThread, parentPort, workerData } = require('worker_threads');

if (!isMainThread && workerData && workerData.benchScaling) {
  const { createScene, run } = require('./scene.js');
  const { track, cars, seed, skip, warmup, steps, driving } = workerData;
  const scene = createScene(track, cars, seed, skip, driving);
  run(scene, warmup);
  parentPort.postMessage({ ready: true });
  parentPort.on('message', () => {
    scene.reset();
    const t0 = process.hrtime.bigint();
    const carSteps = run(scene, steps);
    parentPort.postMessage({ carSteps, ns: Number(process.hrtime.bigint() - t0) });
  });
}

/** One timed round on W workers: { carStepsPerSec }. */
async function round(workers, a) {
  const results = workers.map((w) => new Promise((res) => w.once('message', res)));
  const t0 = process.hrtime.bigint();
  workers.forEach((w) => w.postMessage('go'));
  const r = await Promise.all(results);
  const ns = Number(process.hrtime.bigint() - t0);
  return r.reduce((s, x) => s + x.carSteps, 0) / (ns / 1e9);
}

/** Fresh workers for one round: V8 settles each isolate's machine code its own way (the same
 * scene runs at one of two speeds from process to process here), so every round gets new
 * isolates and the median is taken over independent draws. */
async function oneRound(track, W, a, driving) {
  const per = Math.ceil(a.cars / W);
  const workers = [];
  for (let k = 0; k < W; k++) {
    workers.push(
      new Worker(__filename, {
        workerData: {
          benchScaling: true,
          track,
          cars: Math.min(per, a.cars - k * per),
          seed: a.seed,
          skip: k * per,
          warmup: a['scaling-warmup'],
          steps: a['scaling-steps'],
          driving: !!driving,
        },
      }),
    );
  }
  await Promise.all(
    workers.map(
      (w) =>
        new Promise((res, rej) => {
          w.once('message', res);
          w.once('error', rej);
        }),
    ),
  );
  const rate = await round(workers, a);
  await Promise.all(workers.map((w) => w.terminate()));
  return rate;
}

/** Median car-steps/s on 1 and on W workers (each round in fresh isolates; driving: the scene of cars that drive,
 * scene.js createScene), and the ratio: the
 * median of the rounds' own ratios, each W-worker round over the 1-worker round just before it,
 * with their range (a slow spell of this machine's second core shows as a low end, not a median). */
async function scaling(track, W, a, driving) {
  const one = [];
  const many = [];
  const ratios = [];
  for (let r = 0; r < a.runs; r++) {
    one.push(await oneRound(track, 1, a, driving));
    many.push(await oneRound(track, W, a, driving));
    ratios.push(many[r] / one[r]);
  }
  const median = (v) => v.slice().sort((x, y) => x - y)[Math.floor(v.length / 2)];
  return {
    track,
    workers: W,
    oneWorkerCarStepsPerSec: Math.round(median(one)),
    carStepsPerSec: Math.round(median(many)),
    ratio: +median(ratios).toFixed(2),
    ratioLow: +Math.min(...ratios).toFixed(2),
    ratioHigh: +Math.max(...ratios).toFixed(2),
  };
}

module.exports = { scaling };
