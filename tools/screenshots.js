#!/usr/bin/env node
/* tools/screenshots.js — regenerates the screenshots in docs/ of the page (headless Chromium,
 * file://index.html): training on the oval after a few generations, a brain being watched, and
 * (with reports/city/city-brain.json from `npm run city`) training on a Helsinki route with the
 * crash heat map, the city brain driving a route in the held-out north of the map, and a race
 * in 3D and 2D (reports/city/city-brain-1.json and demos/city-brains.js from `npm run city`), and
 * the track editor, and a real race on open streets (demos/route-brains.js from `npm run navigate`).
 * Run: node --experimental-websocket tools/screenshots.js [--city-only | --real-race-only]
 */
'use strict';
const path = require('path');
const cdp = require('./cdp.js');

(async () => {
  const c = await cdp.launch('file://' + path.join(__dirname, '..', 'index.html'), { width: 1400, height: 860 });
  c.on((method, p) => {
    if (method !== 'Runtime.exceptionThrown') return;
    const d = p.exceptionDetails;
    console.error('page:', d.exception ? d.exception.description : d.text);
  });
  await c.send('Runtime.enable');
  try {
    await c.waitFor('window.app && window.app.session');
    // pictures at full resolution: headless Chromium's software GL would otherwise lower the 3D
    // view's (resolution.js) to keep its frame rate
    await c.eval("document.getElementById('res3d-auto').click()");
    const only = process.argv.includes('--city-only') || process.argv.includes('--real-race-only');
    if (!only) await circuits(c);
    else await c.eval("document.getElementById('start-close').click()");
    if (process.argv.includes('--real-race-only')) await realRace(c);
    else await city(c);
  } finally {
    await c.close();
  }
})().catch((e) => {
  console.error(e);
  process.exit(1);
});

const DOCS = path.join(__dirname, '..', 'docs');
const selectTrack = (name) => `(() => {
  const s = document.getElementById('track');
  s.value = ${JSON.stringify(name)};
  s.dispatchEvent(new Event('change'));
})()`;

const routePool = (name) =>
  `document.getElementById('route-pool').value = '${name}'; document.getElementById('route-next').click()`;

async function city(c) {
  await cityTraining(c);
  await race(c);
  await kamppi(c);
  await editor(c);
  await realRace(c);
}

/** A real race on open streets: the six shipped racers on a starting grid, the followed one's plan. */
async function realRace(c) {
  await c.key('t', 'KeyT', 'keyDown');
  await c.key('t', 'KeyT', 'keyUp');
  await c.eval(selectTrack('helsinki'));
  await c.eval("document.getElementById('route-open').checked || document.getElementById('route-open').click()");
  await c.eval(routePool('test'));
  await c.eval("document.getElementById('race-open').checked || document.getElementById('race-open').click()");
  await c.eval("if (app.camera.mode !== 'whole') document.getElementById('view').click()");
  await cdp.sleep(300);
  const at = await c.eval(`(() => {
    const cv = document.getElementById('scene');
    const r = cv.getBoundingClientRect();
    const rd = app.session.road;
    const v = define.get('draw/render').fitView(rd, r.width, r.height);
    const p = rd.city.g.nodes[rd.nav.to];
    return [r.left + r.width / 2 + (p[0] - v.x) * v.zoom, r.top + r.height / 2 + (p[1] - v.y) * v.zoom];
  })()`);
  for (const type of ['mousePressed', 'mouseReleased']) {
    await c.send('Input.dispatchMouseEvent', { type, x: at[0], y: at[1], button: 'left', clickCount: 1 });
  }
  await c.eval("document.querySelector('#race-racers input[value=\"you\"]').click()");
  await c.eval("document.getElementById('race-start').click(); document.getElementById('notice-close').click()");
  await c.waitFor("app.session.race.state === 'racing'", 10000);
  await cdp.sleep(4500);
  await c.eval('app.camera.zoom = 0.7');
  await cdp.sleep(500);
  await c.screenshot(path.join(DOCS, 'real-race.png'));
}

/** Training on a Helsinki route with the crash heat map; the city brain on a held-out route. */
async function cityTraining(c) {
  await c.eval("document.getElementById('mode-train').click()"); // the circuit pictures end watching a brain
  await c.eval(selectTrack('helsinki'));
  await c.eval(routePool('train'));
  await c.eval('document.querySelector(\'.speed[data-speed="3"]\').click()');
  await c.waitFor('app.session.trainer.generation >= 10', 180000);
  await c.eval(
    "document.querySelector('.speed[data-speed=\"1\"]').click(); document.getElementById('heat-window').value = 'all'",
  );
  await cdp.sleep(2500);
  await c.eval('app.camera.zoom = 0.45');
  await cdp.sleep(500);
  await c.screenshot(path.join(DOCS, 'city-train.png'));
  const brain = path.join(__dirname, '..', 'reports', 'city', 'city-brain-1.json');
  await c.setFile('#brain-import', brain);
  await c.waitFor("app.session.mode === 'watch'");
  await c.eval(routePool('heldout'));
  await c.eval(
    "document.querySelector('.speed[data-speed=\"0\"]').click(); document.getElementById('notice-close').click(); " +
      'app.camera.zoom = 0.8',
  );
  await cdp.sleep(9000);
  await c.screenshot(path.join(DOCS, 'city-watch.png'));
}

/** A race: you (standing still for the picture) and the three shipped city brains, in 3D and 2D. */
async function race(c) {
  await c.eval(selectTrack('helsinki'));
  await c.eval("if (app.camera.mode !== 'whole') document.getElementById('view').click()");
  await cdp.sleep(300);
  const at = await c.eval(`(() => {
    const cv = document.getElementById('scene');
    const r = cv.getBoundingClientRect();
    const v = define.get('draw/render').fitView(app.session.road, r.width, r.height);
    const rd = app.session.road;
    const p = rd.city.g.nodes[rd.city.route.nodes[rd.city.route.nodes.length - 1]];
    return [r.left + r.width / 2 + (p[0] - v.x) * v.zoom, r.top + r.height / 2 + (p[1] - v.y) * v.zoom];
  })()`);
  for (const type of ['mousePressed', 'mouseReleased']) {
    await c.send('Input.dispatchMouseEvent', { type, x: at[0], y: at[1], button: 'left', clickCount: 1 });
  }
  await c.eval(
    "document.getElementById('race-adv').value = '1'; document.getElementById('race-start').click(); " +
      "document.getElementById('notice-close').click()",
  );
  await c.waitFor("app.session.race.state === 'racing'", 10000);
  await c.key('ArrowUp', 'ArrowUp', 'keyDown');
  await cdp.sleep(4000);
  await c.key('ArrowUp', 'ArrowUp', 'keyUp');
  await c.eval("document.getElementById('view3d').click()");
  await cdp.sleep(1500);
  await c.screenshot(path.join(DOCS, 'race-3d.png'));
  await c.eval("while (app.view3d()) document.getElementById('view3d').click(); app.camera.zoom = 0.6");
  await cdp.sleep(1500);
  await c.screenshot(path.join(DOCS, 'race-2d.png'));
}

/** Kamppi's extruded buildings, training, chase camera. */
async function kamppi(c) {
  await c.key('t', 'KeyT', 'keyDown');
  await c.key('t', 'KeyT', 'keyUp');
  await c.eval(selectTrack('kamppi'));
  await c.eval('document.querySelector(\'.speed[data-speed="0"]\').click()');
  await cdp.sleep(5000);
  await c.eval("document.getElementById('view3d').click()");
  await cdp.sleep(1500);
  await c.screenshot(path.join(DOCS, 'kamppi-3d.png'));
  await c.eval("while (app.view3d()) document.getElementById('view3d').click()");
}

/** The track editor: a circuit with a curve, a block and one problem shown where it is. */
async function editor(c) {
  await c.key('y', 'KeyY', 'keyDown');
  await c.key('y', 'KeyY', 'keyUp');
  await c.eval(`(() => {
    const E = define.get('page/editor');
    const ed = app.editor.ed;
    E.edit(ed, (d) => Object.assign(d, E.emptyDoc()));
    const ids = [[0, 0], [700, 0], [900, 400], [500, 700], [-100, 500]].map(([x, y]) => E.addNode(ed, x, y));
    ids.forEach((id, k) => E.connect(ed, id, ids[(k + 1) % ids.length]));
    const before = JSON.stringify(ed.doc);
    E.drag(ed, { edge: 3 }, 140, 720);
    E.commit(ed, before);
    E.setEdge(ed, 1, { width: 160 });
    E.addObstacle(ed, 340, 20);
    E.addObstacle(ed, 400, 340);
    E.setStart(ed, 0);
  })()`);
  // re-enter: fits the view
  await c.eval("document.getElementById('editor-close').click(); document.getElementById('mode-edit').click()");
  await cdp.sleep(800);
  await c.screenshot(path.join(DOCS, 'editor.png'));
  await c.eval("document.getElementById('editor-close').click()");
}

async function circuits(c) {
  {
    await c.eval('document.querySelector(\'.speed[data-speed="3"]\').click()');
    await c.waitFor('app.session.trainer.generation >= 6', 60000);
    await c.eval('document.querySelector(\'.speed[data-speed="0"]\').click()');
    await cdp.sleep(2500); // the new generation is on its way round
    await c.screenshot(path.join(__dirname, '..', 'docs', 'training.png')); // a first visit, with its line
    await c.eval("document.getElementById('start-close').click()"); // the other pictures without it
    await c.eval("document.getElementById('brain-save').click()");
    await c.eval(
      "(() => { const s = document.getElementById('track'); s.value = 'obstacles'; s.dispatchEvent(new " +
        "Event('change')); })()",
    );
    await c.eval('document.querySelector(\'.speed[data-speed="3"]\').click()');
    await c.waitFor('app.session.trainer.generation >= 25', 120000);
    await c.eval("document.getElementById('brain-save').click()");
    await c.eval("document.getElementById('brain-load').click()");
    await c.eval('document.querySelector(\'.speed[data-speed="0"]\').click()');
    await cdp.sleep(6000);
    await c.screenshot(path.join(__dirname, '..', 'docs', 'watch.png'));
  }
}
