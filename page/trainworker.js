/* page/trainworker.js — the page's fast-forward training, inside a Web Worker. DOM-free.
 * page/pageworker.js builds the worker from a Blob URL (new Worker('file.js') throws a
 * SecurityError on file:// pages; a Blob worker runs), whose source is the modules this file
 * needs as the page loaded them (define.source) followed by attach(self). It evolves generation
 * after generation with trainer.js — the same code and seeds as the page's own loop and
 * cli/train.js — and posts each finished generation's state back.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/trainworker', [
  'road',
  'trainer',
  'eval/crashmap',
], function (road, trainer, crashmap) {
  'use strict';

  /** A trainer on one track, restored to the state the page sent (trainer.snapshot). */
  function restore(msg) {
    const rd = road.buildRoad(msg.track, msg.trackFile);
    return trainer.restore(trainer.createTrainer([rd], msg.options), msg.state);
  }

  /** What the page needs to mirror after a generation: its record, where the cars crashed, the
   * car-steps done, and the trainer's state. */
  function snapshot(tr, record) {
    let carSteps = 0;
    for (const ep of tr.episodes) for (let i = 0; i < ep.count; i++) carSteps += ep.steps[i];
    const ep = tr.episodes[0];
    const crashes = crashmap.crashPoints(ep.status, ep.cars.x, ep.cars.y); // where this generation crashed
    return { type: 'generation', record, carSteps, crashes, state: trainer.snapshot(tr) };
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
