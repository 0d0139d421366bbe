'use strict';
// Issue 14 in the page: one verdict with Node on the same bad files (the fuzz cases), nothing
// adopted before it is accepted, stored data that cannot brick the page, notices that do not
// cover the panel, Resume past a stop, training from a brain, the first visit's line.
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const network = require('../network.js');
const storage = require('../page/storage.js');
const fuzz = require('./fuzz.js');
const { pageTest } = require('./page.js');

const PER_KIND = 90; // of the fuzz cases; the Node test runs more
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'page-input-'));
const goodBrain = () => {
  const net = network.createNetwork('8-10-2');
  const genome = Array.from({ length: net.size }, (_, k) => Math.sin(k) * 0.5);
  return network.toJSON(net, genome, { sensor: { rayCount: 8, rayLengthPx: 150, raySpreadRad: Math.PI } });
};
const text = (id) => `document.getElementById(${JSON.stringify(id)}).textContent`;

/** The page's readers on one file (base64 bytes): its verdict, as fuzz.prefix reads a message. */
const PAGE_VERDICT = `async (kind, name, b64) => {
  const bytes = Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0));
  const file = new File([bytes], name);
  const get = define.get;
  try {
    if (kind === 'osm') {
      const r = await get('page/mapload').load(file);
      get('road').buildRoad(r.track, name);
    } else {
      const E = kind === 'brain' ? get('network').BrainError : get('formats/trackformat').TrackError;
      const t = await get('page/dom').readText(file, E);
      const value = get('formats/datafile').parseJSON(t, name, E);
      if (kind === 'brain') get('network').fromJSON(value, name);
      else get('road').buildRoad(value, name);
    }
    return 'ok';
  } catch (e) {
    return 'error: ' + e.message;
  }
}`;

const TITLE = 'bad input in the page: the same verdicts as Node, and nothing changes before a file is accepted';
pageTest(TITLE, async (t, page) => {
  const { c } = page;

  await t.test('the page reads the fuzz cases as Node does: the same accept / refuse, file and field', async () => {
    await c.eval(`window.__verdict = ${PAGE_VERDICT}`);
    for (const kind of fuzz.KINDS) {
      const differ = [];
      for (const cs of fuzz.cases(kind, PER_KIND, 14)) {
        const file = path.join(dir, cs.name);
        fs.writeFileSync(file, cs.bytes);
        const v = fuzz.nodeVerdict(kind, file, cs.name);
        const node = v.ok ? 'ok' : fuzz.prefix(v.error.message);
        const args = [kind, cs.name, cs.bytes.toString('base64')].map((x) => JSON.stringify(x)).join(', ');
        const shown = await c.eval(`window.__verdict(${args})`);
        const inPage = shown === 'ok' ? 'ok' : fuzz.prefix(shown.slice('error: '.length));
        if (inPage !== node) differ.push(`${cs.name} (${cs.what}): Node ${node}, page ${inPage} (${shown})`);
      }
      assert.deepEqual(differ, [], `${kind}: the page and Node disagree`);
    }
  });

  await t.test('a brain whose tracks field is not a list is refused on import, before anything switches', async () => {
    const b = goodBrain();
    b.tracks = 'oval';
    const file = path.join(dir, 'tracks-string.json');
    fs.writeFileSync(file, JSON.stringify(b));
    await page.setFile('#brain-import', file);
    await c.waitFor(`${text('notice-text')}.startsWith('tracks-string.json')`);
    const message = 'tracks-string.json: tracks: expected a list of track names, got "oval"';
    assert.equal(await c.eval(text('notice-text')), message);
    assert.equal(await c.eval('app.session.mode'), 'train', 'still training: nothing was adopted');
    assert.equal(await c.eval(`localStorage.getItem(${JSON.stringify(storage.KEYS.brain)})`), null);
  });

  await t.test('stored data that cannot be used does not stop the page: brain, population, drawing', async () => {
    const bad = goodBrain();
    bad.tracks = 'oval';
    const pop = { format: 'neuroevo-population', version: 1, settings: {}, shape: [8, 10, 2], generation: 3 };
    pop.population = new Array(150 * 112).fill(0.1);
    pop.history = 'x';
    const entries = {
      [storage.KEYS.brain]: JSON.stringify(bad),
      [storage.KEYS.population]: JSON.stringify(pop),
      'neuroevo.editor.v1': '{"nodes":[null]}',
    };
    for (const [k, v] of Object.entries(entries)) {
      await c.eval(`localStorage.setItem(${JSON.stringify(k)}, ${JSON.stringify(v)})`);
    }
    await page.reload();
    await c.waitFor('app.session.trainer.generation >= 0 && app.session.stepsDone > 0', 20000);
    assert.match(await c.eval(text('brain-status')), /unreadable .* tracks: expected a list of track names/);
    assert.match(await c.eval(text('population-status')), /unreadable .* history: expected a list of generations/);
    assert.equal(await c.eval("document.getElementById('pop-resume').disabled"), true);
    const drawing = /saved drawing could not be read \(localStorage neuroevo\.editor\.v1: name: expected text\)/;
    assert.match(await c.eval(text('notice-text')), drawing);
    await c.eval("document.getElementById('mode-edit').click()");
    assert.equal(await c.eval("document.getElementById('editor-section').hidden"), false, 'the editor opens');
    await c.eval("document.getElementById('editor-close').click()");
    for (const k of Object.keys(entries)) {
      assert.equal(await c.eval(`localStorage.getItem(${JSON.stringify(k)})`), entries[k], `${k} is kept`);
      await c.eval(`localStorage.removeItem(${JSON.stringify(k)})`);
    }
    await page.reload();
  });

  await t.test('at 1280 px a notice covers neither the panel nor the HUD, and goes with its track', async () => {
    const size = { width: 1280, height: 800, deviceScaleFactor: 1, mobile: false };
    await c.send('Emulation.setDeviceMetricsOverride', size);
    await c.eval("document.getElementById('brain-train').click()"); // an error notice: no brain to train from
    await c.waitFor("!document.getElementById('notice').hidden");
    const boxes = await c.eval(
      '(() => { const r = (id) => document.getElementById(id).getBoundingClientRect(); const n = r("notice"); ' +
        'const p = r("panel"); const h = r("hud"); return { n: [n.left, n.top, n.right, n.bottom], ' +
        'p: [p.left, p.top, p.right, p.bottom], h: [h.left, h.top, h.right, h.bottom] }; })()',
    );
    const overlap = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
    assert.ok(!overlap(boxes.n, boxes.p), `notice ${boxes.n} over the panel ${boxes.p}`);
    assert.ok(!overlap(boxes.n, boxes.h), `notice ${boxes.n} over the HUD ${boxes.h}`);
    await c.eval(
      "(()=>{const s=document.getElementById('track'); s.value='scurves'; s.dispatchEvent(new Event('change'));})()",
    );
    assert.equal(await c.eval("document.getElementById('notice').hidden"), true, 'the stale notice went');
    await c.send('Emulation.clearDeviceMetricsOverride');
  });

  await t.test('Resume after the mean-fitness target keeps evolving', async () => {
    // on this thread (16×; fast-forward trains in a worker with its own copy of the rules)
    await c.eval('document.querySelector(\'.speed[data-speed="2"]\').click()');
    await c.eval('app.session.trainer.ga.targetMeanFitness = -1e9'); // the next generation meets it
    await c.waitFor("app.session.paused && app.session.trainer.history.length > 0", 60000);
    await c.waitFor(`${text('notice-text')} !== ''`); // the panel shows the session's news on its next update
    const state = await c.eval(
      `({ notice: ${text('notice-text')}, stopped: app.session.trainer.stopped, label: ${text('mode-label')}, ` +
        'g: app.session.trainer.generation, s: app.session.notice, h: app.session.trainer.history.length })',
    );
    assert.match(state.notice, /mean fitness passed the target/, JSON.stringify(state));
    const g = await c.eval('app.session.trainer.generation');
    await c.eval("document.getElementById('pause').click()"); // Resume
    await c.waitFor(`app.session.trainer.generation >= ${g + 3}`, 60000);
    assert.equal(await c.eval('app.session.paused'), false);
  });

  await t.test('Train from it starts a population from the imported brain', async () => {
    const b = goodBrain();
    const file = path.join(dir, 'start.json');
    fs.writeFileSync(file, JSON.stringify(b));
    await page.setFile('#brain-import', file);
    await c.waitFor("app.session.mode === 'watch'");
    assert.equal(await c.eval("document.getElementById('mode-watch').getAttribute('aria-pressed')"), 'false');
    await c.eval("document.getElementById('brain-train').click()");
    assert.equal(await c.eval('app.session.mode'), 'train');
    const car0 = await c.eval('Array.from(app.session.trainer.population.slice(0, 112))');
    assert.deepEqual(car0, b.genome, 'car 0 drives the brain unchanged');
    assert.match(await c.eval(text('mode-label')), /from a brain/);
    await c.eval("document.getElementById('mode-train').click()");
    assert.equal(await c.eval('app.session.initFrom'), null, 'Train starts from random weights again');
  });

  await t.test('a person drives in real time, and the speed buttons say so', async () => {
    await c.eval('document.querySelector(\'.speed[data-speed="1"]\').click()');
    await c.eval("document.getElementById('mode-manual').click()");
    await page.frames(20); // the panel's next update
    const pressed = await c.eval("[...document.querySelectorAll('.speed')].map((b) => b.getAttribute('aria-pressed'))");
    assert.deepEqual(pressed, ['true', 'false', 'false', 'false']);
    await c.eval("document.getElementById('mode-train').click()");
  });

  await t.test('the first visit says what to try, and the line stays hidden once closed', async () => {
    await page.reload(); // a fresh visit: the tests before picked other tracks, which hides the line
    assert.equal(await c.eval("document.getElementById('start-here').hidden"), false);
    await c.eval("document.getElementById('start-close').click()");
    await page.reload();
    assert.equal(await c.eval("document.getElementById('start-here').hidden"), true);
    await c.eval("localStorage.removeItem('neuroevo-drive.seen.v1')");
  });

  await t.test('the first-visit line, which is about the Oval, goes once another track is picked', async () => {
    await page.reload();
    assert.equal(await c.eval("document.getElementById('start-here').hidden"), false);
    const pick = "const s = document.getElementById('track'); s.value = 'helsinki';";
    await c.eval(`(() => { ${pick} s.dispatchEvent(new Event('change')); })()`);
    assert.equal(await c.eval("document.getElementById('start-here').hidden"), true);
    assert.equal(await c.eval("localStorage.getItem('neuroevo-drive.seen.v1')"), null, 'hidden for this visit only');
  });
});
