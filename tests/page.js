'use strict';
// The browser tests' shared set-up: headless Chromium on file://…/index.html, driven over the
// DevTools protocol, with every console error, warning and exception collected. A browser test
// file skips when no browser is found, unless REQUIRE_BROWSER=1 (CI sets it).
const test = require('node:test');
const assert = require('node:assert/strict');
const path = require('path');
const cdp = require('../tools/cdp.js');
const { decodePng } = require('./png.js');

const exceptionText = (d) => (d.exception ? d.exception.description : d.text);
const PAGE = 'file://' + path.join(__dirname, '..', 'index.html');
const browser = cdp.findBrowser();
const why = !browser
  ? 'no Chromium found (set CHROME_PATH, or install chromium)'
  : typeof WebSocket === 'undefined'
    ? 'this Node has no WebSocket (run through npm test, which passes --experimental-websocket)'
    : '';
if (why && process.env.REQUIRE_BROWSER === '1') throw new Error(`REQUIRE_BROWSER=1 but ${why}`);

/** Registers test `name`: body(t, page) runs its subtests on one freshly loaded page, and a last
 * subtest asserts that none of it logged an error or warning. page: { c (cdp client), problems,
 * reload (), setFile (selector, file), frames (k), colours () (distinct colours in a screenshot sample),
 * clickScreen (x, y) }. */
function pageTest(name, body) {
  test(name, why ? { skip: why } : { timeout: 180000 }, async (t) => {
    const c = await cdp.launch(PAGE);
    const problems = [];
    c.on((method, p) => {
      if (method === 'Runtime.consoleAPICalled' && ['error', 'warning', 'assert'].includes(p.type))
        problems.push(`console.${p.type}: ${p.args.map((a) => a.value || a.description).join(' ')}`);
      if (method === 'Runtime.exceptionThrown')
        problems.push(`exception: ${exceptionText(p.exceptionDetails)}`);
      // (the test's own screenshots of the software-GL 3D canvas make Chromium log "GPU stall due to
      // ReadPixels" performance notes: not the page's doing, so they are not counted)
      if (
        method === 'Log.entryAdded' &&
        ['error', 'warning'].includes(p.entry.level) &&
        !/GL Driver Message \(OpenGL, Performance.*GPU stall due to ReadPixels/.test(p.entry.text)
      )
        problems.push(`log ${p.entry.level}: ${p.entry.text}`);
    });
    await c.send('Runtime.enable');
    await c.send('Log.enable');
    await c.send('Page.enable');
    await c.send('DOM.enable');
    const page = {
      c,
      problems,
      async reload() {
        // waits for this reload's own load event, so no later step talks to the document before it
        const loaded = new Promise((res) => {
          const off = c.on((method) => {
            if (method === 'Page.loadEventFired') {
              off();
              res();
            }
          });
        });
        await c.send('Page.reload', { ignoreCache: true });
        await Promise.race([loaded, cdp.sleep(20000)]);
        await c.waitFor('window.app && window.app.session');
      },
      setFile: (selector, file) => c.setFile(selector, file),
      /** Resolves after k more animation frames of the page (the page draws in each). */
      frames: (k = 3) =>
        c.eval(
          `new Promise((res) => { let n = 0; const f = () => (++n >= ${k} ? res(true) : requestAnimationFrame(f)); ` +
            `requestAnimationFrame(f); })`,
        ),
      async colours() {
        const png = decodePng(await c.screenshot(null));
        const set = new Set();
        for (let k = 0; k < png.pixels.length; k += png.channels * 97)
          set.add((png.pixels[k] << 16) | (png.pixels[k + 1] << 8) | png.pixels[k + 2]);
        return set.size;
      },
      async clickScreen(x, y) {
        for (const type of ['mousePressed', 'mouseReleased'])
          await c.send('Input.dispatchMouseEvent', { type, x, y, button: 'left', clickCount: 1 });
      },
    };
    try {
      // the launch's own navigation first
      await c.waitFor("location.protocol === 'file:' && document.readyState === 'complete'", 30000);
      await page.reload();
      await body(t, page);
      await t.test('no console error or warning after all of it', () => {
        assert.deepEqual(problems, []);
      });
    } finally {
      await c.close();
    }
  });
}

module.exports = { pageTest, sleep: cdp.sleep };
