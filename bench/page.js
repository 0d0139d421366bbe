#!/usr/bin/env node
/* bench/page.js — `npm run bench:page`: the page's speed in headless Chromium, opened from
 * file://. Per track: ms per frame for simulation and drawing at 1× with 150 cars (cars whose
 * episode ends start again, so all 150 drive every frame), and fast-forward car-steps per second
 * on the page's own thread (the fallback: the same respawning scene in 8 ms slices between frames
 * that only draw), and fast-forward training from generation 0 in the Web Worker (car-steps the
 * worker reports per generation); each with the frame rate the page keeps meanwhile. Node-only driver; needs Chromium (CHROME_PATH or on the PATH).
 */
'use strict';
const path = require('path');
const cdp = require('../tools/cdp.js');
const cli = require('../cli/flags.js');

const SPEC = [
  { name: 'tracks', type: 'string', def: 'highway,oval', help: 'tracks to measure' },
  {
    name: 'tracks3d',
    type: 'string',
    def: 'helsinki,kamppi,highway',
    help: 'tracks measured in the 3D chase view (empty: none)',
  },
  { name: 'seconds', type: 'number', def: 4, min: 1, help: 'seconds of fast-forward per track' },
  { name: 'frames', type: 'int', def: 300, min: 10, help: 'frames measured at 1×' },
  { name: 'json', type: 'bool', help: 'print one JSON line' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

const MEASURE = (frames, seconds) => `new Promise((resolve) => {
  const S = app.session, perf = app.perf;
  S.episode.respawn = true;     // keep all cars driving, as bench.js does
  S.paused = false;
  S.speedIndex = 0;
  const sim = [], draw = [];
  let n = 0;
  const median = (a) => a.slice().sort((x, y) => x - y)[Math.floor(a.length / 2)];
  const p95 = (a) => a.slice().sort((x, y) => x - y)[Math.floor(a.length * 0.95)];
  // fps and the longest frame over a phase, while fn() says how many car-steps were done
  function phase(stepsDone, then) {
    const start = performance.now(), s0 = stepsDone();
    let frames = 0, worst = 0, last = start;
    function f(now) {
      worst = Math.max(worst, now - last); last = now; frames++;
      if (now - start < ${seconds * 1000}) { requestAnimationFrame(f); return; }
      const dt = (performance.now() - start) / 1000;
      then({ carStepsPerSec: (stepsDone() - s0) / dt, fps: frames / dt, worstFrameMs: worst });
    }
    requestAnimationFrame(f);
  }
  // 1×: the page's own loop steps and draws; read its per-frame timings (smoothed over 10 frames)
  function oneX() {
    if (n++ > 60) { sim.push(perf.simMs); draw.push(perf.drawMs); }
    if (sim.length < ${frames}) { requestAnimationFrame(oneX); return; }
    app.noWorker = true; S.speedIndex = 3;          // fast-forward on this thread (the fallback), same respawning scene
    phase(() => S.stepsDone, (pump) => {
      app.noWorker = false; S.speedIndex = 0;
      define.get('page/session').restart(S);                          // a real run from generation 0, trained in the Web Worker
      Object.assign(S.trainer.ga, { targetMeanFitness: Infinity, stagnationLimit: Infinity, maxGenerations: Infinity }); // keep evolving
      S.speedIndex = 3;
      const g0 = app.worker().generations;
      phase(() => app.worker().carSteps, (wk) => {
        S.speedIndex = 0;
        resolve({ cars: S.episode.count, simMsPerFrame: median(sim), drawMsPerFrame: median(draw), simMsP95: p95(sim), drawMsP95: p95(draw),
          pump, worker: Object.assign(wk, { generations: app.worker().generations - g0 }) });
      });
    });
  }
  requestAnimationFrame(oneX);
})`;

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    process.stdout.write(
      cli.help(
        "bench-page.js — the page's speed in headless Chromium",
        'node --experimental-websocket bench-page.js [options]',
        SPEC,
      ),
    );
    return 0;
  }
  const c = await cdp.launch('file://' + path.join(__dirname, '..', 'index.html'));
  const results = [];
  try {
    await c.waitFor('window.app && window.app.session');
    const browser = await c.eval('navigator.userAgent');
    for (const t of a.tracks.split(',')) {
      await c.eval(
        `(() => { const s = document.getElementById('track'); s.value = ${JSON.stringify(t)}; s.dispatchEvent(new Event('change')); })()`,
      );
      const r = Object.assign({ track: t }, await c.eval(MEASURE(a.frames, a.seconds)));
      results.push(r);
    }
    const view3d = [];
    for (const t of a.tracks3d.split(',').filter(Boolean)) {
      await c.eval(
        `(() => { const s = document.getElementById('track'); s.value = ${JSON.stringify(t)}; s.dispatchEvent(new Event('change')); })()`,
      );
      await c.eval(
        "app.session.episode.respawn = true; app.session.speedIndex = 0; if (app.view3d() !== 'chase') document.getElementById('view3d').click()",
      );
      const measure = () =>
        c.eval(`new Promise((resolve) => {
        const start = performance.now(), draw = [], scale = []; let frames = 0;
        const f = (now) => { frames++; draw.push(app.perf.drawMs); scale.push(app.res3d.scale); if (now - start < ${a.seconds * 1000}) requestAnimationFrame(f); else resolve({ fps: frames / ((performance.now() - start) / 1000), drawMs: draw.sort((x, y) => x - y)[draw.length >> 1], scale: scale.sort((x, y) => x - y)[scale.length >> 1], triangles: app.perf.triangles, cars: app.session.episode.count }); };
        requestAnimationFrame(f);
      })`);
      const auto = (on) =>
        c.eval(`(() => { const b = document.getElementById('res3d-auto'); if (b.checked !== ${on}) b.click(); })()`);
      await auto(false); // full resolution, after the first frames (mesh upload, shader compile)
      await cdp.sleep(3000);
      const full = await measure();
      await auto(true); // dynamic resolution (resolution.js), given time to settle
      await cdp.sleep(8000);
      const dyn = await measure();
      view3d.push(Object.assign({ track: t }, full, { auto: dyn }));
      await c.eval("while (app.view3d()) document.getElementById('view3d').click()");
    }
    const out = { date: new Date().toISOString().slice(0, 10), browser, results, view3d };
    if (a.json) process.stdout.write(JSON.stringify(out) + '\n');
    else {
      process.stdout.write(
        `${out.date} · ${browser.match(/(HeadlessChrome|Chrome)\/[\d.]+/)[0]} headless · file://index.html\n\n`,
      );
      process.stdout.write(
        'track      1× sim ms/frame (p95)  1× draw ms/frame (p95)   fast-forward, this thread: car-steps/s  fps    in the worker: car-steps/s  fps   generations\n',
      );
      if (view3d.length) {
        process.stdout.write(
          `\n3D chase view at 1× (150 cars drawn; the page's JavaScript per frame, and the frame rate the software GL of headless Chromium reaches)\n`,
        );
        for (const r of view3d)
          process.stdout.write(
            `${r.track.padEnd(9)} ${r.cars} cars  ${r.triangles} triangles  JavaScript ${r.drawMs.toFixed(2)} ms/frame  full resolution ${r.fps.toFixed(1)} fps · auto resolution ${r.auto.fps.toFixed(1)} fps at ${Math.round(r.auto.scale * 100)} %\n`,
          );
        process.stdout.write('\n');
      }
      for (const r of results) {
        process.stdout.write(
          `${r.track.padEnd(9)} ${r.simMsPerFrame.toFixed(2).padStart(8)} (${r.simMsP95.toFixed(2)})      ${r.drawMsPerFrame.toFixed(2).padStart(8)} (${r.drawMsP95.toFixed(2)})        ` +
            `${Math.round(r.pump.carStepsPerSec).toLocaleString('en-US').padStart(12)}  ${r.pump.fps.toFixed(1).padStart(5)}       ${Math.round(r.worker.carStepsPerSec).toLocaleString('en-US').padStart(12)}  ${r.worker.fps.toFixed(1).padStart(5)}  ${String(r.worker.generations).padStart(5)}\n`,
        );
      }
    }
  } finally {
    await c.close();
  }
  return 0;
}

main(process.argv.slice(2)).then(
  (code) => {
    process.exitCode = code;
  },
  (e) => {
    process.stderr.write(`bench-page.js: ${e.message}\n`);
    process.exitCode = 1;
  },
);
