/* page/pageworker.js — the page's training Web Worker, seen from the page: it builds the worker
 * from a Blob URL of the modules page/trainworker.js needs, as the page loaded them
 * (define.source; new Worker('x.js') is refused on file:// pages, a Blob worker runs), starts it
 * on the session's run, and mirrors each generation it posts back. Browser-only, but no DOM: page/loop.js
 * decides when it runs.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/pageworker', [
  'page/session',
  'page/trainworker', // runs in the worker: define.source reads its code and its dependencies
], function (session, trainworker) {
  'use strict';

  /** o: { S (the session state), wanted () → bool, onError (text) }. */
  function create(o) {
    let url = null;
    let worker = null;
    let failed = false;
    let generations = 0;
    let carSteps = 0;
    let pendingSteps = 0;
    const stop = () => {
      if (worker) {
        worker.terminate();
        worker = null;
      }
    };
    function start() {
      if (!url) url = URL.createObjectURL(new Blob([define.source('page/trainworker')], { type: 'text/javascript' }));
      const w = new Worker(url);
      const run = o.S.trainer;
      w.run = run;
      w.onmessage = (e) => {
        if (w !== worker) return; // a stopped worker's last word
        if (o.S.trainer !== run || !o.wanted()) {
          stop();
          return;
        } // another mode, speed or run by now
        const m = e.data;
        if (m.type === 'generation') {
          generations++;
          carSteps += m.carSteps;
          pendingSteps += m.carSteps;
          session.adoptGeneration(o.S, m);
          if (o.S.paused) stop();
        } else if (m.type === 'error') {
          stop();
          o.S.paused = true;
          o.onError(`Training worker: ${m.message}`);
        }
      };
      w.onerror = (e) => {
        e.preventDefault();
        stop();
        failed = true;
        o.onError(`The training worker failed (${e.message}); fast-forward trains on the page instead.`);
      };
      worker = w;
      w.postMessage(session.workerStart(o.S));
    }
    return {
      get running() {
        return !!worker;
      },
      get failed() {
        return failed;
      },
      get run() {
        return worker ? worker.run : null;
      },
      /** Starts the worker if it is not running; false when no worker can be made here. */
      ensure() {
        if (worker || failed) return !failed;
        try {
          start();
        } catch (e) {
          failed = true;
          worker = null;
        }
        return !failed;
      },
      stop,
      /** Car-steps the worker did since the last call (for the page's speed figure). */
      takeSteps() {
        const s = pendingSteps;
        pendingSteps = 0;
        return s;
      },
      stats: () => ({ running: !!worker, generations, carSteps }),
    };
  }

  return { create };
});
