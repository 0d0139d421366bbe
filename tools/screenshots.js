#!/usr/bin/env node
/* tools/screenshots.js — regenerates the README's screenshots of the page (headless Chromium,
 * file://index.html): training on the oval after a few generations, and a brain being watched.
 * Run: node --experimental-websocket tools/screenshots.js
 */
'use strict';
const path = require('path');
const cdp = require('../tests/cdp.js');

(async () => {
  const c = await cdp.launch('file://' + path.join(__dirname, '..', 'index.html'), { width: 1400, height: 860 });
  try {
    await c.waitFor('window.app && window.app.session');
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
  } finally {
    await c.close();
  }
})().catch((e) => { console.error(e); process.exit(1); });
