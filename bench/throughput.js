/* bench/throughput.js — single-thread car-steps/s of a scene, with the heap growth and GC count
 * over the timed runs (the proof that the step allocates nothing). Node-only.
 */
'use strict';
const v8 = require('v8');
const vm = require('vm');
const { PerformanceObserver, performance } = require('perf_hooks');
const { createScene, run, standingShare } = require('./scene.js');

v8.setFlagsFromString('--expose-gc');
const gc = vm.runInNewContext('gc');
const gcEntries = [];
const observer = new PerformanceObserver((list) => {
  for (const e of list.getEntries()) gcEntries.push(e.startTime);
});
const tick = () => new Promise((res) => setImmediate(res)); // lets the GC observer deliver its entries

/** driving: the scene of cars that drive (scene.js createScene). */
async function throughput(track, a, driving) {
  observer.observe({ entryTypes: ['gc'] });
  const scene = createScene(track, a.cars, a.seed, 0, driving);
  run(scene, a.warmup); // JIT warm-up, untimed
  const rates = [];
  let gcCount = 0;
  let heapDelta = 0;
  for (let r = 0; r < a.runs; r++) {
    scene.reset(); // every timed run is the same steps from the start
    gc();
    await tick();
    const before = process.memoryUsage().heapUsed;
    const p0 = performance.now();
    const t0 = process.hrtime.bigint();
    const carSteps = run(scene, a.steps);
    const ns = Number(process.hrtime.bigint() - t0);
    const p1 = performance.now();
    heapDelta = process.memoryUsage().heapUsed - before; // the last run: earlier ones may include JIT tiering
    await tick();
    gcCount += gcEntries.filter((t) => t >= p0 && t <= p1).length;
    rates.push(carSteps / (ns / 1e9));
  }
  observer.disconnect();
  const standing = standingShare(scene, a.steps);
  rates.sort((x, y) => x - y);
  return {
    track,
    driving: !!driving,
    cars: a.cars,
    steps: a.steps,
    borderSegments: scene.rd.segs.length / 4,
    traffic: scene.rd.traffic.length,
    city: !!scene.rd.city,
    carStepsPerSec: Math.round(rates[Math.floor(rates.length / 2)]),
    bestCarStepsPerSec: Math.round(rates[rates.length - 1]),
    heapDeltaBytes: heapDelta,
    gcDuringTimedRuns: gcCount,
    standingShare: +standing.toFixed(3), // of the car-steps: cars standing where they stood (scene.js)
  };
}

module.exports = { throughput };
