/* page/loop.js — the page's animation loop: a fixed-timestep simulation and one draw per frame.
 * At 1×, 4× and 16× each animation frame steps the session, then draws. Fast-forward runs the
 * simulation in 8 ms slices as tasks of their own (a MessageChannel pump), so the frames in
 * between only draw: the page keeps painting and answering input while it trains. Fast-forward
 * *training* with the paper's GA runs in a Web Worker instead (page/pageworker.js), and the page
 * mirrors each generation it posts. Browser-only.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/loop', [
  'page/session',
  'page/pageworker',
  'page/picture',
  'page/panel',
  'trainer',
], function (session, pageworker, picture, panel, trainer) {
  'use strict';

  const BUDGET_MS = Object.freeze({ slice: 8, frame: 12 }); // simulation time per fast-forward task / per frame
  const PANEL_EVERY_MS = 150; // the panel's words and numbers are refreshed this often
  const REPLAY_AFTER_MS = 2000; // a watched brain's run starts again this long after it ended
  const RATE_EVERY_MS = 1000; // car-steps/s and frames/s are averaged over this
  const SMOOTHING = 0.1; // weight of the newest frame in the smoothed sim / draw times

  function createPerf() {
    return { simMs: 0, drawMs: 0, steps: 0, rateT0: performance.now(), rate: 0, frames: 0, fps: 0, sliceMs: 0 };
  }

  /** Fast-forward, running: steps as fast as the budget allows (a person never drives that fast). */
  function fastForward(S) {
    return session.SPEEDS[S.speedIndex] === Infinity && !S.paused && S.mode !== 'manual';
  }

  /** Starts the loop. pic: page/picture.js; pnl: page/panel.js; perf: createPerf(); notices shows
   * a failing worker. Only the paper's GA trains in the worker: a baseline's search state (ES
   * mean, CMA covariance) lives in its optimizer object, which the worker does not carry, so
   * baselines fast-forward on this thread. Returns the worker (its stats are in window.app). */
  function start(S, pic, pnl, perf, notices) {
    const lp = { S, pic, pnl, perf, pumping: false, lastPanel: 0, lastFrameAt: 0, ended: null, noWorker: false };
    lp.workerTraining = () =>
      fastForward(S) && S.mode === 'train' && S.settings.optimizer === 'ga' && !lp.worker.failed && !lp.noWorker;
    const onError = (text) => notices.notify(text, true);
    lp.worker = pageworker.create({ S, wanted: () => lp.workerTraining(), onError });
    lp.pump = new MessageChannel();
    lp.pump.port1.onmessage = () => slice(lp);
    requestAnimationFrame((now) => frame(lp, now));
    return lp;
  }

  /** One fast-forward task: 8 ms of simulation, then the next task is queued. */
  function slice(lp) {
    if (!fastForward(lp.S) || lp.workerTraining()) {
      lp.pumping = false;
      return;
    }
    const t0 = performance.now();
    session.frame(lp.S, BUDGET_MS.slice, () => performance.now());
    lp.perf.sliceMs = performance.now() - t0;
    lp.pump.port2.postMessage(0);
  }

  function frame(lp, now) {
    const S = lp.S;
    const t0 = performance.now();
    const before = S.stepsDone;
    simulate(lp);
    const t1 = performance.now();
    replayWatched(lp, now);
    picture.draw(lp.pic);
    const t2 = performance.now();
    // the 3D view's resolution follows the frame time drawing can change: the interval since the
    // last frame minus this frame's simulation (a slow simulation is not the renderer's fault)
    if (lp.lastFrameAt) picture.frameTime(lp.pic, now - lp.lastFrameAt - (t1 - t0), now);
    lp.lastFrameAt = now;
    const steps = (S.stepsDone >= before ? S.stepsDone - before : S.stepsDone) + lp.worker.takeSteps();
    measure(lp.perf, lp.pumping ? lp.perf.sliceMs : t1 - t0, t2 - t1, steps, now);
    if (now - lp.lastPanel > PANEL_EVERY_MS) {
      panel.update(lp.pnl);
      lp.lastPanel = now;
    }
    requestAnimationFrame((next) => frame(lp, next));
  }

  /** This frame's simulation: in the worker, in fast-forward tasks, or a frame's worth here. */
  function simulate(lp) {
    const S = lp.S;
    const worker = lp.worker;
    if (worker.running && worker.run !== S.trainer) worker.stop(); // restarted, new track or settings
    if (lp.workerTraining()) {
      worker.ensure();
      return;
    }
    if (worker.running) {
      worker.stop();
      if (S.mode === 'train') S.episode = trainer.startEpisode(S.trainer, 0); // go on from the last whole generation
    }
    if (!fastForward(S)) session.frame(S, BUDGET_MS.frame, () => performance.now());
    else if (!lp.pumping) {
      lp.pumping = true;
      lp.pump.port2.postMessage(0);
    }
  }

  /** A watched brain's run that ended starts again after a pause. */
  function replayWatched(lp, now) {
    const S = lp.S;
    if (S.mode !== 'watch' || S.episode.running !== 0) return;
    if (!lp.ended || lp.ended.episode !== S.episode) lp.ended = { episode: S.episode, at: now };
    else if (now - lp.ended.at > REPLAY_AFTER_MS) {
      session.restart(S);
      lp.ended = null;
    }
  }

  function measure(perf, simMs, drawMs, steps, now) {
    perf.simMs = perf.simMs * (1 - SMOOTHING) + simMs * SMOOTHING;
    perf.drawMs = perf.drawMs * (1 - SMOOTHING) + drawMs * SMOOTHING;
    perf.steps += steps;
    perf.frames++;
    if (now - perf.rateT0 <= RATE_EVERY_MS) return;
    perf.rate = (perf.steps * 1000) / (now - perf.rateT0);
    perf.fps = (perf.frames * 1000) / (now - perf.rateT0);
    perf.steps = 0;
    perf.frames = 0;
    perf.rateT0 = now;
  }

  return { createPerf, start };
});
