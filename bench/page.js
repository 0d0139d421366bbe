#!/usr/bin/env node
/* bench/page.js — `npm run bench:page`: the page's speed in headless Chromium, opened from
 * file://. Per track: ms per frame for simulation and drawing at 1× with 150 cars (cars whose
 * episode ends start again, so all 150 drive every frame), and fast-forward car-steps per second
 * on the page's own thread (the fallback: the same respawning scene in 8 ms slices between frames
 * that only draw), and fast-forward training from generation 0 in the Web Worker (car-steps the
 * worker reports per generation); each with the frame rate the page keeps meanwhile. Node-only
 * driver; needs Chromium (CHROME_PATH or on the PATH).
 */
'use strict';
const path = require('path');
const cdp = require('../tools/cdp.js');
const cli = require('../cli/flags.js');
const nodeio = require('../cli/nodeio.js');
const trainer = require('../trainer.js');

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
      // a real run from generation 0, trained in the Web Worker
      define.get('page/session').restart(S);
      // keep evolving
      Object.assign(S.trainer.ga, { targetMeanFitness: Infinity, stagnationLimit: Infinity, maxGenerations: Infinity });
      S.speedIndex = 3;
      const g0 = app.worker().generations;
      phase(() => app.worker().carSteps, (wk) => {
        S.speedIndex = 0;
        const worker = Object.assign(wk, { generations: app.worker().generations - g0 });
        resolve({ cars: S.episode.count, simMsPerFrame: median(sim), drawMsPerFrame: median(draw),
          simMsP95: p95(sim), drawMsP95: p95(draw), pump, worker });
      });
    });
  }
  requestAnimationFrame(oneX);
})`;

/** The 3D view's frame rate, the page's JavaScript per frame and the resolution scale, medians
 * over `seconds`. */
const MEASURE_3D = (seconds) => `new Promise((resolve) => {
  const start = performance.now(), draw = [], scale = [];
  const median = (a) => a.sort((x, y) => x - y)[a.length >> 1];
  let frames = 0;
  const f = (now) => {
    frames++;
    draw.push(app.perf.drawMs);
    scale.push(app.res3d.scale);
    if (now - start < ${seconds * 1000}) { requestAnimationFrame(f); return; }
    const fps = frames / ((performance.now() - start) / 1000);
    resolve({ fps, drawMs: median(draw), scale: median(scale), triangles: app.perf.triangles,
      cars: app.session.episode.count });
  };
  requestAnimationFrame(f);
})`;

const SELECT_TRACK = (t) => `(() => {
  const s = document.getElementById('track');
  s.value = ${JSON.stringify(t)};
  s.dispatchEvent(new Event('change'));
})()`;

const CHASE_VIEW = `app.session.episode.respawn = true;
app.session.speedIndex = 0;
if (app.view3d() !== 'chase') document.getElementById('view3d').click();`;

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) {
    const usage = 'node --experimental-websocket bench/page.js [options]';
    process.stdout.write(cli.help("bench-page.js — the page's speed in headless Chromium", usage, SPEC));
    return 0;
  }
  const c = await cdp.launch('file://' + path.join(__dirname, '..', 'index.html'));
  try {
    await c.waitFor('window.app && window.app.session');
    const browser = await c.eval('navigator.userAgent');
    const results = [];
    for (const t of a.tracks.split(',')) {
      await c.eval(SELECT_TRACK(t));
      const r = Object.assign({ track: t }, await c.eval(MEASURE(a.frames, a.seconds)));
      const options = await c.eval("define.get('page/settings').trainerOptions(app.session.settings)");
      r.node = nodeTraining(t, options, r.worker.generations); // the same job in Node, right after
      results.push(r);
    }
    const view3d = [];
    for (const t of a.tracks3d.split(',').filter(Boolean)) view3d.push(await measure3d(c, t, a));
    const out = { date: new Date().toISOString().slice(0, 10), browser, results, view3d };
    process.stdout.write(a.json ? JSON.stringify(out) + '\n' : report(out));
  } finally {
    await c.close();
  }
  return 0;
}

/** The worker's job in Node, on this thread: the page's trainer options, generations 0 .. g − 1 on
 * track t, never stopping early (as the page's measure sets it). Car-steps per second, and the
 * car-steps done (the same as the worker's when both ran the same generations). */
function nodeTraining(t, options, g) {
  const tr = trainer.createTrainer([nodeio.loadTrack(t)], options);
  Object.assign(tr.ga, { targetMeanFitness: Infinity, stagnationLimit: Infinity, maxGenerations: Infinity });
  let carSteps = 0;
  const t0 = process.hrtime.bigint();
  for (let k = 0; k < g; k++) {
    trainer.step(tr);
    for (const ep of tr.episodes) for (let i = 0; i < ep.count; i++) carSteps += ep.steps[i];
  }
  const s = Number(process.hrtime.bigint() - t0) / 1e9;
  return { carStepsPerSec: carSteps / s, carSteps };
}

/** Track t in the 3D chase view: at full resolution, then with dynamic resolution settled. */
async function measure3d(c, t, a) {
  await c.eval(SELECT_TRACK(t));
  await c.eval(CHASE_VIEW);
  const auto = (on) => {
    return c.eval(`(() => { const b = document.getElementById('res3d-auto'); if (b.checked !== ${on}) b.click(); })()`);
  };
  await auto(false); // full resolution, after the first frames (mesh upload, shader compile)
  await cdp.sleep(3000);
  const full = await c.eval(MEASURE_3D(a.seconds));
  await auto(true); // dynamic resolution (draw/resolution.js), given time to settle
  await cdp.sleep(8000);
  const dyn = await c.eval(MEASURE_3D(a.seconds));
  await c.eval("while (app.view3d()) document.getElementById('view3d').click()");
  return Object.assign({ track: t }, full, { auto: dyn });
}

/** The tables bench:page prints. */
function report(out) {
  const browser = out.browser.match(/(HeadlessChrome|Chrome)\/[\d.]+/)[0];
  const lines = [`${out.date} · ${browser} headless · file://index.html`, ''];
  if (out.view3d.length) {
    const what = "150 cars drawn; the page's JavaScript per frame, and the frame rate the software GL of headless";
    lines.push(`3D chase view at 1× (${what} Chromium reaches)`);
    for (const r of out.view3d) {
      const cost = `${r.cars} cars  ${r.triangles} triangles  JavaScript ${r.drawMs.toFixed(2)} ms/frame`;
      const auto = `auto resolution ${r.auto.fps.toFixed(1)} fps at ${Math.round(r.auto.scale * 100)} %`;
      lines.push(`${r.track.padEnd(9)} ${cost}  full resolution ${r.fps.toFixed(1)} fps · ${auto}`);
    }
    lines.push('');
  }
  const ff = 'fast-forward, this thread: car-steps/s  fps    in the worker: car-steps/s  fps   generations' +
    '   Node, one thread, the same job: car-steps/s  worker/Node';
  lines.push(`track      1× sim ms/frame (p95)  1× draw ms/frame (p95)   ${ff}`);
  const rate = (x) => Math.round(x).toLocaleString('en-US').padStart(12);
  for (const r of out.results) {
    const sim = `${r.simMsPerFrame.toFixed(2).padStart(8)} (${r.simMsP95.toFixed(2)})`;
    const draw = `${r.drawMsPerFrame.toFixed(2).padStart(8)} (${r.drawMsP95.toFixed(2)})`;
    const pump = `${rate(r.pump.carStepsPerSec)}  ${r.pump.fps.toFixed(1).padStart(5)}`;
    const worker = `${rate(r.worker.carStepsPerSec)}  ${r.worker.fps.toFixed(1).padStart(5)}`;
    const generations = String(r.worker.generations).padStart(5);
    const node = `${rate(r.node.carStepsPerSec)}  ${(r.worker.carStepsPerSec / r.node.carStepsPerSec).toFixed(2)}`;
    lines.push(`${r.track.padEnd(9)} ${sim}      ${draw}        ${pump}       ${worker}  ${generations}   ${node}`);
  }
  return lines.join('\n') + '\n';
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
