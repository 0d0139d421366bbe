/* cli/worker.js — a worker_threads evaluator for train.js --workers: it keeps the curriculum's track messages,
 * builds a road the first time it is asked to evaluate cars on it, then evaluates slices of the population on one
 * road at a time on request (cli/parallel.js hands each worker the roads it has built first). Node-only.
 * Each car draws from its own stream (seed, generation, track, global index), so a slice gives
 * exactly what the same cars give in one thread.
 */
'use strict';
const { parentPort, workerData } = require('worker_threads');
const road = require('../road.js');
const nodeio = require('./nodeio.js');
const trainer = require('../trainer.js');

const build = (t) => (t.name ? nodeio.loadTrack(t.name) : road.buildRoad(t.data, t.file));
let built = 0; // roads this worker has built: each answer says so (cli/parallel.js roadsBuilt)

// Road t of the curriculum: its track message, the road once built (else null), and its trainers, one per slice
// size (slices differ by one car at most), each judging cars on that road alone.
let held = workerData.tracks.map((message) => ({ message, rd: null, trainers: new Map() }));

/** A new curriculum (fresh draws, eval/curriculum.js): a track given as { same: k } is road k of the last one,
 * kept as built; the others are built when first asked for. */
function setTracks(tracks) {
  const last = held;
  const fresh = (message) => ({ message, rd: null, trainers: new Map() });
  held = tracks.map((message) => (message.same !== undefined ? last[message.same] : fresh(message)));
}

/** Evaluates the slice of msg (cars first, first + stride, … of the population) on road msg.track; its results, and
 * the road's totalCheckpoints (a stand-in in the main thread learns it so: cli/parallel.js). */
function evaluate(msg) {
  const h = held[msg.track];
  if (!h.rd) {
    h.rd = build(h.message);
    built++;
  }
  if (!h.trainers.has(msg.count)) {
    const options = Object.assign({}, workerData.options, { populationSize: msg.count, optimizer: 'ga' });
    h.trainers.set(msg.count, trainer.createTrainer([h.rd], options)); // it only evaluates
  }
  const tr = h.trainers.get(msg.count);
  tr.episodes[0].dropoutP = msg.dropoutP; // 0 when the final candidates are re-run
  trainer.restore(tr, { population: new Float64Array(msg.genomes), generation: msg.generation });
  trainer.takeSlice(tr, msg.first, msg.stride, msg.track);
  trainer.evaluate(tr);
  return Object.assign({ totalCheckpoints: h.rd.totalCheckpoints }, tr.results[0]);
}

parentPort.on('message', (msg) => {
  try {
    if (
      process.env.NEUROEVO_TEST_WORKER_THROW !== undefined &&
      Number(process.env.NEUROEVO_TEST_WORKER_THROW) === msg.generation
    ) {
      // lets the tests prove a failing worker ends the run cleanly
      throw new Error(`test failure requested at generation ${msg.generation}`);
    }
    if (msg.type === 'roads') {
      setTracks(msg.tracks);
      parentPort.postMessage({ id: msg.id, results: null, built });
      return;
    }
    const results = evaluate(msg);
    parentPort.postMessage({ id: msg.id, results, built });
  } catch (e) {
    parentPort.postMessage({ id: msg.id, error: e.stack || e.message });
  }
});
