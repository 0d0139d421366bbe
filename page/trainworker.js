/* page/trainworker.js — the page's fast-forward training, inside a Web Worker. DOM-free.
 * main.js builds the worker from a Blob URL (new Worker('file.js') throws a SecurityError on
 * file:// pages; a Blob worker runs), whose source is the very module factories the page has
 * loaded (each registers itself in moduleFactories) followed by attach(self). It evolves
 * generation after generation with trainer.js — the same code and seeds as the page's own loop
 * and train.js — and posts each finished generation's state back.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/trainworker', [
  'road',
  'trainer',
], function (road, trainer) {
  'use strict';

  /** A trainer on one track restored to a state the page sent (population, counters, best). */
  function restore(msg) {
    const rd = road.buildRoad(msg.track, msg.trackFile);
    const tr = trainer.createTrainer([rd], msg.options);
    const st = msg.state;
    tr.population = new Float64Array(st.population);
    tr.generation = st.generation;
    tr.stagnant = st.stagnant;
    tr.ga = Object.assign({}, tr.ga, st.ga); // e.g. no generation cap once the user evolved past a stop
    if (st.best)
      tr.best = {
        fitness: st.best.fitness,
        generation: st.best.generation,
        genome: new Float64Array(st.best.genome),
      };
    return tr;
  }

  /** What the page needs to mirror after a generation: its record and the trainer's state. */
  function snapshot(tr, record) {
    let carSteps = 0;
    for (const ep of tr.episodes) for (let i = 0; i < ep.count; i++) carSteps += ep.steps[i];
    const ep = tr.episodes[0];
    const xs = [];
    const ys = [];
    for (let i = 0; i < ep.count; i++)
      if (ep.status[i] === 2 || ep.status[i] === 3) {
        xs.push(ep.cars.x[i]);
        ys.push(ep.cars.y[i]);
      } // where this generation crashed
    return {
      type: 'generation',
      record,
      carSteps,
      crashes: { xs: Float32Array.from(xs), ys: Float32Array.from(ys) },
      stopped: tr.stopped,
      generation: tr.generation,
      stagnant: tr.stagnant,
      population: tr.population.slice(),
      fitness: tr.fitness.slice(),
      best: { fitness: tr.best.fitness, generation: tr.best.generation, genome: tr.best.genome.slice() },
    };
  }

  /** Sets up the worker scope: 'start' begins evolving (one generation per task, so a 'stop'
   * is read between generations); the loop ends when a stopping rule is met. */
  function attach(scope) {
    let tr = null;
    let running = false;
    const next = () => {
      if (!running) return;
      try {
        const record = trainer.step(tr);
        scope.postMessage(snapshot(tr, record));
        if (tr.stopped) {
          running = false;
          return;
        }
        setTimeout(next, 0);
      } catch (e) {
        running = false;
        scope.postMessage({ type: 'error', message: e.message });
      }
    };
    scope.onmessage = (e) => {
      const msg = e.data;
      if (msg.type === 'start') {
        try {
          tr = restore(msg);
        } catch (err) {
          scope.postMessage({ type: 'error', message: err.message });
          return;
        }
        running = true;
        next();
      } else if (msg.type === 'stop') running = false;
    };
  }

  return { restore, snapshot, attach };
});
