/* cli/worker.js — a worker_threads evaluator for train.js --workers: it rebuilds the curriculum from
 * the track data it is sent, then evaluates slices of the population on request. Node-only.
 * Each car draws from its own stream (seed, generation, track, global index), so a slice gives
 * exactly what the same cars give in one thread.
 */
'use strict';
const { parentPort, workerData } = require('worker_threads');
const road = require('../road.js');
const nodeio = require('./nodeio.js');
const trainer = require('../trainer.js');

const build = (tracks) => tracks.map((t) => (t.name ? nodeio.loadTrack(t.name) : road.buildRoad(t.data, t.file)));
let roads = build(workerData.tracks);
const trainers = new Map(); // one per slice size (slices differ by one car at most), built once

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
      // fresh draws: the next generations' curriculum (eval/curriculum.js)
      roads = build(msg.tracks);
      for (const tr of trainers.values()) trainer.setRoads(tr, roads);
      parentPort.postMessage({ id: msg.id, results: null });
      return;
    }
    if (!trainers.has(msg.count)) {
      const options = Object.assign({}, workerData.options, { populationSize: msg.count, optimizer: 'ga' });
      trainers.set(msg.count, trainer.createTrainer(roads, options)); // it only evaluates
    }
    const tr = trainers.get(msg.count);
    for (const ep of tr.episodes) ep.dropoutP = msg.dropoutP; // 0 when the final candidates are re-run
    trainer.restore(tr, { population: new Float64Array(msg.genomes), generation: msg.generation });
    trainer.takeSlice(tr, msg.first, msg.stride);
    trainer.evaluate(tr);
    parentPort.postMessage({ id: msg.id, results: tr.results });
  } catch (e) {
    parentPort.postMessage({ id: msg.id, error: e.stack || e.message });
  }
});
