/* cli/parallel.js — evaluates a trainer's population on several worker_threads (worker.js), for
 * train.js --workers and bench.js. Node-only. Results are merged by car index, so they are the
 * same bit for bit for any number of workers.
 */
'use strict';
const path = require('path');
const { Worker } = require('worker_threads');
const trainer = require('../trainer.js');
const finalchoice = require('../finalchoice.js');
const nodeio = require('./nodeio.js');

/** What a worker needs to build road rd: its name when cli/nodeio.js loads it by name (a drawn
 * circuit or route: the worker keeps its own copy of the map), else its data and file name. */
function trackMessage(rd) {
  return nodeio.isDrawnName(rd.file) ? { name: rd.file } : { data: rd.source, file: rd.file };
}

/** Starts `count` workers for the roads (built by road.buildRoad, which keeps each track's data
 * and file name) and the trainer options. */
function createPool(roads, options, count) {
  const tracks = roads.map(trackMessage);
  const workers = [];
  for (let k = 0; k < count; k++) {
    workers.push(new Worker(path.join(__dirname, 'worker.js'), { workerData: { tracks, options } }));
  }
  const pool = { roads, workers, nextId: 1, failed: null, pending: new Map() };
  for (const w of workers) listen(pool, w);
  return {
    size: count,
    evaluate: (tr) => evaluate(pool, tr),
    evaluateGenomes: (population, n, size, generation, dropoutP) =>
      evaluateGenomes(pool, population, n, size, generation, dropoutP),
    setRoads: (roads) => setRoads(pool, roads),
    step: (tr) => step(pool, tr),
    finalBest: (tr) => finalBest(pool, tr),
    close: () => Promise.all(workers.map((w) => w.terminate())),
  };
}

/** A worker's answers settle the requests waiting for them; an error or a bad exit fails them all
 * (and every later request). */
function listen(pool, w) {
  const failAll = (e) => {
    pool.failed = e;
    for (const p of pool.pending.values()) p.reject(e);
    pool.pending.clear();
  };
  w.on('message', (m) => {
    const p = pool.pending.get(m.id);
    if (!p) return;
    pool.pending.delete(m.id);
    if (m.error) p.reject(new Error(`worker: ${m.error}`));
    else p.resolve(m.results);
  });
  w.on('error', failAll);
  w.on('exit', (code) => {
    if (code !== 0 && !pool.failed) failAll(new Error(`a worker exited with code ${code}`));
  });
}

/** Sends msg to worker w; resolves with its results. */
function ask(pool, w, msg) {
  return new Promise((resolve, reject) => {
    if (pool.failed) {
      reject(pool.failed);
      return;
    }
    const id = pool.nextId++;
    pool.pending.set(id, { resolve, reject });
    w.postMessage(Object.assign({ id }, msg));
  });
}

/** Evaluates tr's population on every track in the workers and writes tr.results, as
 * trainer.evaluate does in one thread. */
async function evaluate(pool, tr) {
  const n = tr.fitness.length;
  const merged = await evaluateGenomes(pool, tr.population, n, tr.net.size, tr.generation, tr.options.dropoutP);
  merged.forEach((r, t) => {
    const out = tr.results[t];
    for (const key of Object.keys(out)) out[key].set(r[key]);
  });
}

// Slices of the population per worker and generation. Each worker takes the next slice as soon
// as it is done with one, so a worker that drew the long-lived cars, or whose machine code came out
// slower (V8 settles on one of two shapes per thread), does not keep the other waiting.
const SLICES_PER_WORKER = 4;

/** Per-track results (trainer.createResults) of n genomes, evaluated in the workers. Slice k of
 * M holds cars k, k + M, k + 2M, …, so long-lived cars (the elites come first) spread out; the
 * results are put back by car index, so they are the same for any M and any order of the slices. */
async function evaluateGenomes(pool, population, n, size, generation, dropoutP) {
  const M = Math.max(1, Math.min(pool.workers.length * SLICES_PER_WORKER, Math.floor(n / 2))); // 2 cars or more
  const parts = [];
  let next = 0;
  const work = async (w) => {
    while (next < M) {
      const k = next++;
      const count = Math.ceil((n - k) / M);
      const genomes = new Float64Array(count * size);
      for (let i = 0; i < count; i++) {
        genomes.set(population.subarray((k + i * M) * size, (k + i * M + 1) * size), i * size);
      }
      const msg = { first: k, stride: M, count, generation, dropoutP, genomes: genomes.buffer };
      parts.push({ k, results: await ask(pool, w, msg) });
    }
  };
  await Promise.all(pool.workers.slice(0, Math.min(pool.workers.length, M)).map(work));
  const merged = pool.roads.map(() => trainer.createResults(n));
  for (const { k, results } of parts) {
    results.forEach((r, t) => {
      const out = merged[t];
      for (const key of Object.keys(out)) {
        const src = r[key];
        const dst = out[key];
        for (let i = 0; i < src.length; i++) dst[k + i * M] = src[i];
      }
    });
  }
  return merged;
}

/** finalchoice.finalBest with the candidates re-run in the workers (same choice, bit for bit). */
async function finalBest(pool, tr) {
  const genomes = finalchoice.finalCandidates(tr);
  const count = genomes.length / tr.net.size;
  const merged = await evaluateGenomes(pool, genomes, count, tr.net.size, tr.generation, 0);
  return finalchoice.chooseFinal(tr, genomes, merged);
}

/** A new curriculum for every worker (fresh draws, eval/curriculum.js); resolves once all have it. */
async function setRoads(pool, roads) {
  if (roads === pool.roads) return;
  const tracks = roads.map(trackMessage);
  await Promise.all(pool.workers.map((w) => ask(pool, w, { type: 'roads', tracks })));
  pool.roads = roads;
}

/** One generation with parallel evaluation (evaluate, score, breed). */
async function step(pool, tr) {
  await evaluate(pool, tr);
  return trainer.finishGeneration(tr);
}

/** Judges tr (and the pool's workers, if any) on roads from the next generation on. */
async function useRoads(tr, pool, roads) {
  if (roads === tr.roads) return;
  trainer.setRoads(tr, roads);
  if (pool) await pool.setRoads(roads);
}

module.exports = { createPool, useRoads };
