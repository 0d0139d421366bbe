#!/usr/bin/env node
/* bench-page.js — `npm run bench:page`: the page's speed in headless Chromium, opened from
 * file://. Per track: ms per frame for simulation and drawing at 1× with 150 cars (cars whose
 * episode ends start again, so all 150 drive every frame), and fast-forward car-steps per second
 * (the same respawning scene, the page's own fast-forward: 8 ms simulation slices between
 * frames that only draw), with the frame rate the page keeps meanwhile. Node-only driver; needs Chromium (CHROME_PATH or on the PATH).
 */
'use strict';
const path = require('path');
const cdp = require('./tests/cdp.js');
const cli = require('./cli.js');

const SPEC = [
  { name: 'tracks', type: 'string', def: 'highway,oval', help: 'tracks to measure' },
  { name: 'seconds', type: 'number', def: 4, min: 1, help: 'seconds of fast-forward per track' },
  { name: 'frames', type: 'int', def: 300, min: 10, help: 'frames measured at 1×' },
  { name: 'json', type: 'bool', help: 'print one JSON line' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

const MEASURE = (frames, seconds) => `new Promise((resolve) => {
  const S = app.session, ep = S.episode, perf = app.perf;
  ep.respawn = true;            // keep all cars driving, as bench.js does
  S.paused = false;
  S.speedIndex = 0;
  const sim = [], draw = [];
  let n = 0;
  // 1×: the page's own loop steps and draws; read its per-frame timings (smoothed over 10 frames)
  function oneX() {
    if (n++ > 60) { sim.push(perf.simMs); draw.push(perf.drawMs); }
    if (sim.length < ${frames}) requestAnimationFrame(oneX); else fast();
  }
  function fast() {
    S.speedIndex = 3;
    const start = performance.now(), steps0 = S.stepsDone;
    let frames = 0, worst = 0, last = start;
    function ff(now) {
      worst = Math.max(worst, now - last); last = now; frames++;
      if (now - start < ${seconds * 1000}) { requestAnimationFrame(ff); return; }
      const dt = (performance.now() - start) / 1000;
      S.speedIndex = 0;
      resolve({ cars: ep.count, simMsPerFrame: median(sim), drawMsPerFrame: median(draw), simMsP95: p95(sim), drawMsP95: p95(draw),
        fastForwardCarStepsPerSec: (S.stepsDone - steps0) / dt, fastForwardFps: frames / dt, worstFrameMs: worst });
    }
    requestAnimationFrame(ff);
  }
  const median = (a) => a.slice().sort((x, y) => x - y)[Math.floor(a.length / 2)];
  const p95 = (a) => a.slice().sort((x, y) => x - y)[Math.floor(a.length * 0.95)];
  requestAnimationFrame(oneX);
})`;

async function main(argv) {
  const a = cli.parse(SPEC, argv);
  if (a.help) { process.stdout.write(cli.help('bench-page.js — the page\'s speed in headless Chromium', 'node --experimental-websocket bench-page.js [options]', SPEC)); return 0; }
  const c = await cdp.launch('file://' + path.join(__dirname, 'index.html'));
  const results = [];
  try {
    await c.waitFor('window.app && window.app.session');
    const browser = await c.eval('navigator.userAgent');
    for (const t of a.tracks.split(',')) {
      await c.eval(`(() => { const s = document.getElementById('track'); s.value = ${JSON.stringify(t)}; s.dispatchEvent(new Event('change')); })()`);
      const r = Object.assign({ track: t }, await c.eval(MEASURE(a.frames, a.seconds)));
      results.push(r);
    }
    const out = { date: new Date().toISOString().slice(0, 10), browser, results };
    if (a.json) process.stdout.write(JSON.stringify(out) + '\n');
    else {
      process.stdout.write(`${out.date} · ${browser.match(/(HeadlessChrome|Chrome)\/[\d.]+/)[0]} headless · file://index.html\n\n`);
      process.stdout.write('track     cars  1× sim ms/frame (p95)  1× draw ms/frame (p95)  fast-forward car-steps/s  fps while fast-forwarding  worst frame ms\n');
      for (const r of results) {
        process.stdout.write(`${r.track.padEnd(9)} ${String(r.cars).padStart(4)}  ${r.simMsPerFrame.toFixed(2).padStart(8)} (${r.simMsP95.toFixed(2)})      ${r.drawMsPerFrame.toFixed(2).padStart(8)} (${r.drawMsP95.toFixed(2)})       ${Math.round(r.fastForwardCarStepsPerSec).toLocaleString('en-US').padStart(12)}              ${r.fastForwardFps.toFixed(1).padStart(5)}                ${r.worstFrameMs.toFixed(1)}\n`);
      }
    }
  } finally {
    await c.close();
  }
  return 0;
}

main(process.argv.slice(2)).then((code) => { process.exitCode = code; }, (e) => { process.stderr.write(`bench-page.js: ${e.message}\n`); process.exitCode = 1; });
