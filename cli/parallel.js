/* cli/parallel.js — evaluates a trainer's population on several worker_threads (worker.js), for
 * train.js --workers and bench.js. Node-only. Results are merged by car index, so they are the
 * same bit for bit for any number of workers.
 */
'use strict';
const path = require('path');
const { Worker } = require('worker_threads');
const trainer = require('../trainer.js');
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

/** Per-track results (trainer.createResults) of n genomes, evaluated in the workers.
 * Worker k takes cars k, k + N, k + 2N, …, so long-lived cars (the elites come first) spread out. */
async function evaluateGenomes(pool, population, n, size, generation, dropoutP) {
  const N = Math.min(pool.workers.length, n);
  const jobs = [];
  for (let k = 0; k < N; k++) {
    const count = Math.ceil((n - k) / N);
    const genomes = new Float64Array(count * size);
    for (let i = 0; i < count; i++) {
      genomes.set(population.subarray((k + i * N) * size, (k + i * N + 1) * size), i * size);
    }
    const msg = { first: k, stride: N, count, generation, dropoutP, genomes: genomes.buffer };
    jobs.push(ask(pool, pool.workers[k], msg).then((results) => ({ k, results })));
  }
  const parts = await Promise.all(jobs);
  const merged = pool.roads.map(() => trainer.createResults(n));
  for (const { k, results } of parts) {
    results.forEach((r, t) => {
      const out = merged[t];
      for (const key of Object.keys(out)) {
        const src = r[key];
        const dst = out[key];
        for (let i = 0; i < src.length; i++) dst[k + i * N] = src[i];
      }
    });
  }
  return merged;
}

/** trainer.finalBest with the candidates re-run in the workers (same choice, bit for bit). */
async function finalBest(pool, tr) {
  const genomes = trainer.finalCandidates(tr);
  const count = genomes.length / tr.net.size;
  const merged = await evaluateGenomes(pool, genomes, count, tr.net.size, tr.generation, 0);
  return trainer.chooseFinal(
    tr,
    genomes,
    merged.map((r) => r.fitness),
  );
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
