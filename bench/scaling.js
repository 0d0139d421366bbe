/* bench/scaling.js — the same scene split over W worker threads running at once (each takes
 * cars/W cars), started together; total car-steps over the wall time. Node-only.
 */
'use strict';
const { Worker, isMainThread, parentPort, workerData } = require('worker_threads');

if (!isMainThread && workerData && workerData.benchScaling) {
  const { createScene, run } = require('./scene.js');
  const { track, cars, seed, skip, warmup, steps } = workerData;
  const scene = createScene(track, cars, seed, skip);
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
async function oneRound(track, W, a) {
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
          warmup: a.warmup,
          steps: a.steps,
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

/** Median car-steps/s on 1 and on W workers (each round in fresh isolates), and the ratio. */
async function scaling(track, W, a) {
  const one = [];
  const many = [];
  for (let r = 0; r < a.runs; r++) {
    one.push(await oneRound(track, 1, a));
    many.push(await oneRound(track, W, a));
  }
  const median = (v) => v.sort((x, y) => x - y)[Math.floor(v.length / 2)];
  const r1 = median(one);
  const rw = median(many);
  return {
    track,
    workers: W,
    oneWorkerCarStepsPerSec: Math.round(r1),
    carStepsPerSec: Math.round(rw),
    ratio: +(rw / r1).toFixed(2),
  };
}

module.exports = { scaling };
