/* cli/parallel.js — evaluates a trainer's population on several worker_threads (worker.js), for
 * train.js --workers and bench.js. Node-only. Results are merged by car index, so they are the
 * same bit for bit for any number of workers.
 */
'use strict';
const path = require('path');
const { Worker } = require('worker_threads');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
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
  // held[w]: the roads (their places in pool.roads) worker w has built, as far as this thread knows
  const held = workers.map(() => new Set());
  const pool = { roads, workers, held, built: workers.map(() => 0), nextId: 1, failed: null, pending: new Map() };
  workers.forEach((w, k) => listen(pool, w, k));
  return {
    size: count,
    evaluate: (tr) => evaluate(pool, tr),
    evaluateGenomes: (population, n, size, generation, dropoutP) =>
      evaluateGenomes(pool, population, n, size, generation, dropoutP),
    setRoads: (roads) => setRoads(pool, roads),
    step: (tr) => step(pool, tr),
    finalBest: (tr) => finalBest(pool, tr),
    /** Roads the workers have built so far, all together (each builds a road when it first judges cars on it). */
    roadsBuilt: () => pool.built.reduce((a, b) => a + b, 0),
    close: () => Promise.all(workers.map((w) => w.terminate())),
  };
}

/** A worker's answers settle the requests waiting for them; an error or a bad exit fails them all
 * (and every later request). */
function listen(pool, w, k) {
  const failAll = (e) => {
    pool.failed = e;
    for (const p of pool.pending.values()) p.reject(e);
    pool.pending.clear();
  };
  w.on('message', (m) => {
    const p = pool.pending.get(m.id);
    if (!p) return;
    pool.pending.delete(m.id);
    if (m.built !== undefined) pool.built[k] = m.built;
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

// Units of work: road t and a slice of the population. A worker takes the next unit as soon as it is done with one,
// so a worker that drew the long-lived cars or the long roads, or that runs on the slower core (this VM's two have
// differed by 1.4–1.7×, docs/speed.md), does not keep the other waiting. A worker builds a road only when it first
// judges cars on it (cli/worker.js), and is handed first the roads it has built (pickUnit), so each fresh draw is
// built about once a generation, not once in every worker.
const UNITS_PER_WORKER = 4;

/** How many slices each road's population is cut into: at least one a worker, and enough units for
 * UNITS_PER_WORKER a worker when the roads are few; never slices of fewer than 2 cars. */
function slicesPerRoad(workers, roads, n) {
  const S = Math.max(workers, Math.ceil((UNITS_PER_WORKER * workers) / roads));
  return Math.max(1, Math.min(S, Math.floor(n / 2)));
}

/** The unit worker w takes next, { t, s }, or null when none is left. left[t]: slices of road t not yet handed out
 * (handed out in order s = S − left[t]). First a road w holds; then one no worker holds yet; then the road with the
 * most slices left. */
function pickUnit(pool, w, left, S) {
  const mine = pool.held[w];
  let pick = -1;
  for (let t = 0; t < left.length && pick < 0; t++) if (left[t] > 0 && mine.has(t)) pick = t;
  const heldByAny = (t) => pool.held.some((h) => h.has(t));
  for (let t = 0; t < left.length && pick < 0; t++) if (left[t] === S && !heldByAny(t)) pick = t;
  if (pick < 0) for (let t = 0; t < left.length; t++) if (left[t] > 0 && (pick < 0 || left[t] > left[pick])) pick = t;
  if (pick < 0) return null;
  const s = S - left[pick]--;
  mine.add(pick);
  return { t: pick, s };
}

/** Per-track results (trainer.createResults) of n genomes, evaluated in the workers. Slice s of S holds cars
 * s, s + S, s + 2S, …, so long-lived cars (the elites come first) spread out; the results are put back by road and
 * car index, so they are the same for any S, any number of workers and any order of the units. */
async function evaluateGenomes(pool, population, n, size, generation, dropoutP) {
  const T = pool.roads.length;
  const S = slicesPerRoad(pool.workers.length, T, n);
  const left = new Array(T).fill(S);
  const merged = pool.roads.map(() => trainer.createResults(n));
  const work = async (w) => {
    for (let u = pickUnit(pool, w, left, S); u; u = pickUnit(pool, w, left, S)) {
      const count = Math.ceil((n - u.s) / S);
      const genomes = new Float64Array(count * size);
      for (let i = 0; i < count; i++) {
        genomes.set(population.subarray((u.s + i * S) * size, (u.s + i * S + 1) * size), i * size);
      }
      const msg = { track: u.t, first: u.s, stride: S, count, generation, dropoutP, genomes: genomes.buffer };
      const r = await ask(pool, pool.workers[w], msg);
      const rd = pool.roads[u.t];
      if (rd.standIn) rd.totalCheckpoints = r.totalCheckpoints; // what the main thread reads of a road it did not build
      const out = merged[u.t];
      for (const key of Object.keys(out)) {
        const src = r[key];
        const dst = out[key];
        for (let i = 0; i < src.length; i++) dst[u.s + i * S] = src[i];
      }
    }
  };
  await Promise.all(pool.workers.map((_, w) => work(w)));
  return merged;
}

/** finalchoice.finalBest with the candidates re-run in the workers (same choice, bit for bit). */
async function finalBest(pool, tr) {
  const genomes = finalchoice.finalCandidates(tr);
  const count = genomes.length / tr.net.size;
  const merged = await evaluateGenomes(pool, genomes, count, tr.net.size, tr.generation, 0);
  return finalchoice.chooseFinal(tr, genomes, merged);
}

/** A new curriculum for every worker (fresh draws, eval/curriculum.js); resolves once all have it. A road of the
 * last curriculum goes as its place there ({ same: k }): a worker keeps it as it built it. */
async function setRoads(pool, roads) {
  if (roads === pool.roads) return;
  const was = new Map(pool.roads.map((rd, k) => [rd, k]));
  const tracks = roads.map((rd) => (was.has(rd) ? { same: was.get(rd) } : trackMessage(rd)));
  await Promise.all(pool.workers.map((w) => ask(pool, w, { type: 'roads', tracks })));
  pool.held = pool.held.map((h) => new Set(roads.map((rd, t) => (h.has(was.get(rd)) ? t : -1)).filter((t) => t >= 0)));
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

/** The roads of generation tr.generation (schedule.roadsFor, eval/curriculum.js) for tr and the pool's workers. With
 * a pool, each drawn road that a worker can build from its name (nodeio.isDrawnName) stays unbuilt here: tr gets a
 * stand-in ({ file, standIn: true }, no episode: trainer.setRoads), the workers build it when they first judge cars
 * on it, and once they have, it holds the road's totalCheckpoints (cli/experiment.js reads it). The main thread
 * built every draw before the workers could start (1.6 s of a 20-generation city run, both workers waiting), for
 * little but its name. The same results, bit for bit: the workers build by name as before. */
async function useDraws(tr, pool, schedule) {
  const g = tr.generation;
  const names = schedule.drawNames(g);
  if (!pool || !names.length) return useRoads(tr, pool, schedule.roadsFor(g));
  const stand = (name, k) =>
    nodeio.isDrawnName(name) ? { file: name, standIn: true } : schedule.roadAt(g, schedule.fixed.length + k);
  return useRoads(tr, pool, schedule.fixed.concat(names.map(stand)));
}

module.exports = { createPool, useRoads, useDraws };
