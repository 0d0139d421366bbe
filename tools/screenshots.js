#!/usr/bin/env node
/* tools/screenshots.js — regenerates the README's screenshots of the page (headless Chromium,
 * file://index.html): training on the oval after a few generations, a brain being watched, and
 * (with reports/city/city-brain.json from `npm run city`) training on a Helsinki route with the
 * crash heat map, and the city brain driving a route in the held-out north of the map.
 * Run: node --experimental-websocket tools/screenshots.js [--city-only]
 */
'use strict';
const path = require('path');
const cdp = require('../tests/cdp.js');

(async () => {
  const c = await cdp.launch('file://' + path.join(__dirname, '..', 'index.html'), { width: 1400, height: 860 });
  try {
    await c.waitFor('window.app && window.app.session');
    if (!process.argv.includes('--city-only')) await circuits(c);
    await city(c);
  } finally {
    await c.close();
  }
})().catch((e) => { console.error(e); process.exit(1); });

async function city(c) {
  const docs = path.join(__dirname, '..', 'docs');
  await c.eval("(() => { const s = document.getElementById('track'); s.value = 'helsinki'; s.dispatchEvent(new Event('change')); })()");
  await c.eval("document.getElementById('route-pool').value = 'train'; document.getElementById('route-next').click()");
  await c.eval("document.querySelector('.speed[data-speed=\"3\"]').click()");
  await c.waitFor('app.session.trainer.generation >= 10', 180000);
  await c.eval("document.querySelector('.speed[data-speed=\"1\"]').click(); document.getElementById('heat-window').value = 'all'");
  await cdp.sleep(2500);
  await c.eval('app.camera.zoom = 0.45');
  await cdp.sleep(500);
  await c.screenshot(path.join(docs, 'city-train.png'));
  const brain = path.join(__dirname, '..', 'reports', 'city', 'city-brain.json');
  const { root } = await c.send('DOM.getDocument');
  const { nodeId } = await c.send('DOM.querySelector', { nodeId: root.nodeId, selector: '#brain-import' });
  await c.send('DOM.setFileInputFiles', { nodeId, files: [brain] });
  await c.waitFor("app.session.mode === 'watch'");
  await c.eval("document.getElementById('route-pool').value = 'heldout'; document.getElementById('route-next').click()");
  await c.eval("document.querySelector('.speed[data-speed=\"0\"]').click(); document.getElementById('notice-close').click(); app.camera.zoom = 0.8");
  await cdp.sleep(9000);
  await c.screenshot(path.join(docs, 'city-watch.png'));
}

async function circuits(c) {
  {
    await c.eval("document.querySelector('.speed[data-speed=\"3\"]').click()");
    await c.waitFor('app.session.trainer.generation >= 6', 60000);
    await c.eval("document.querySelector('.speed[data-speed=\"0\"]').click()");
    await cdp.sleep(2500); // the new generation is on its way round
    await c.screenshot(path.join(__dirname, '..', 'docs', 'training.png'));
    await c.eval("document.getElementById('brain-save').click()");
    await c.eval("(() => { const s = document.getElementById('track'); s.value = 'obstacles'; s.dispatchEvent(new Event('change')); })()");
    await c.eval("document.querySelector('.speed[data-speed=\"3\"]').click()");
    await c.waitFor('app.session.trainer.generation >= 25', 120000);
    await c.eval("document.getElementById('brain-save').click()");
    await c.eval("document.getElementById('brain-load').click()");
    await c.eval("document.querySelector('.speed[data-speed=\"0\"]').click()");
    await cdp.sleep(6000);
    await c.screenshot(path.join(__dirname, '..', 'docs', 'watch.png'));
  }
}
