'use strict';
// City maps in a real browser (tests/page.js): both shared OSM files opened as Node reads them, bad and big map files,
// names as text, training on a Helsinki route with the crash heat map.
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const nodeio = require('../cli/nodeio.js');
const trainer = require('../trainer.js');
const osm = require('../city/osm.js');
const osmxml = require('../city/osmxml.js');

const SHARED = path.join(__dirname, '..', 'data', 'osm'); // copies of ../shared/osm (data/osm/README.md)
const { pageTest } = require('./page.js');

// what the page was doing, for the message of a failing assertion
const PAGE_STATE =
  "JSON.stringify({ paused: app.session.paused, mode: app.session.mode, w: app.worker(), " +
  "notice: document.getElementById('notice-text').textContent })";
const osmNode = (id, lat, lon) => `<node id="${id}" lat="${lat.toFixed(7)}" lon="${lon.toFixed(7)}"/>`;

pageTest('city maps in the page', async (t, page) => {
  const { c } = page;
  await t.test(
    'both shared OSM files open in the page (DOMParser) into the very tracks Node makes, and drive at once',
    async () => {
      for (const f of ['helsinki-kamppi-raw.osm', 'helsinki-center.osm']) {
        const file = path.join(SHARED, f);
        const name = f.replace(/\.osm$/, '');
        await page.setFile('#map-import', file);
        await c.waitFor(`app.session.trackName === ${JSON.stringify(name)}`, 30000);
        assert.match(
          await c.eval("document.getElementById('notice-text').textContent"),
          new RegExp(`^Opened ${f.replace('.', '\\.')}: \\d+ streets.*© OpenStreetMap contributors`),
        );
        const inPage = await c.eval(`JSON.stringify(app.session.tracks[${JSON.stringify(name)}])`);
        const node = osm.toTrack(osmxml.parseOsm(fs.readFileSync(file, 'utf8'), f), {
          file: f,
          name,
          title: name,
          maxNodes: 20000,
        }).track;
        assert.deepEqual(
          JSON.parse(inPage),
          JSON.parse(JSON.stringify(node)),
          `${f}: the page's DOMParser import = the Node reader's`,
        );
        assert.equal(await c.eval("document.getElementById('attribution').textContent"), osm.ATTRIBUTION);
        assert.ok((await c.eval('app.session.road.segs.length')) > 400);
      }
      await c.eval('document.querySelector(\'.speed[data-speed="1"]\').click()');
      const steps = await c.eval('app.session.stepsDone');
      await c.waitFor(`app.session.stepsDone > ${steps}`, 10000).catch(() => {}); // a busy machine may take a moment
      assert.ok(
        (await c.eval('app.session.stepsDone')) > steps,
        `the cars drive on the imported map ${await c.eval(PAGE_STATE)}`,
      );
      assert.ok(
        await c.eval("[...document.getElementById('track').options].some((o) => o.value === 'helsinki-center')"),
      );
    },
  );

  await t.test('a malformed map shows a notice naming the file and the line, and loses nothing', async () => {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'map-'));
    const before = await c.eval('({ track: app.session.trackName, tracks: Object.keys(app.session.tracks).length })');
    const bad = path.join(dir, 'broken.osm');
    fs.writeFileSync(
      bad,
      '<?xml version="1.0"?>\n<osm version="0.6">\n<node id="1" lat="60" lon="24">\n</way>\n</osm>\n',
    );
    await page.setFile('#map-import', bad);
    await c.waitFor(
      "document.getElementById('notice').classList.contains('error') && " +
        "document.getElementById('notice-text').textContent.startsWith('broken.osm')",
    );
    let nodeVerdict = '';
    try {
      osmxml.parseOsm(fs.readFileSync(bad, 'utf8'), 'broken.osm');
    } catch (e) {
      nodeVerdict = e.message;
    }
    assert.match(nodeVerdict, /^broken\.osm: line 4: <node> is closed by <\/way>$/);
    assert.equal(await c.eval("document.getElementById('notice-text').textContent"), nodeVerdict, 'one verdict');
    const empty = path.join(dir, 'paths.osm');
    fs.writeFileSync(
      empty,
      '<osm version="0.6"><node id="1" lat="60" lon="24"/><node id="2" lat="60.001" lon="24"/><way id="3"><nd ' +
        'ref="1"/><nd ref="2"/><tag k="highway" v="footway"/></way></osm>',
    );
    await page.setFile('#map-import', empty);
    await c.waitFor("document.getElementById('notice-text').textContent.startsWith('paths.osm')");
    assert.match(
      await c.eval("document.getElementById('notice-text').textContent"),
      /^paths\.osm: \(file\): no drivable roads/,
    );
    assert.deepEqual(
      await c.eval('({ track: app.session.trackName, tracks: Object.keys(app.session.tracks).length })'),
      before,
    );
  });

  await t.test('a map of tens of megabytes is read in a worker while the page keeps drawing', async () => {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'map-'));
    const big = path.join(dir, 'big-city.osm');
    const lines = ['<?xml version="1.0"?>', '<osm version="0.6">'];
    const n = 20;
    for (let i = 0; i < n; i++)
      for (let j = 0; j < n; j++)
        lines.push(
          osmNode(1 + i * n + j, 60.17 + i * 0.0009, 24.94 + j * 0.0018),
        );
    for (let k = 0; k < 220000; k++)
      lines.push(
        `<node id="${100000 + k}" lat="${(60.17 + (k % 300) * 0.00006).toFixed(7)}" ` +
          `lon="${(24.94 + Math.floor(k / 300) * 0.00005).toFixed(7)}"><tag k="amenity" v="bench"/></node>`,
      );
    let w = 1;
    for (let i = 0; i < n; i++) {
      lines.push(
        `<way id="${w++}">${Array.from({ length: n }, (_, j) => `<nd ref="${1 + i * n + j}"/>`).join('')}<tag ` +
          `k="highway" v="residential"/></way>`,
      );
      lines.push(
        `<way id="${w++}">${Array.from({ length: n }, (_, j) => `<nd ref="${1 + j * n + i}"/>`).join('')}<tag ` +
          `k="highway" v="residential"/></way>`,
      );
    }
    lines.push('</osm>');
    fs.writeFileSync(big, lines.join('\n'));
    assert.ok(fs.statSync(big).size > 18 * 1048576);
    // count what reads it: the page's main thread (osmxml) must not, a worker must be started
    await c.eval(
      'window.__dom = 0; window.__workers = 0; window.__W = window.Worker; window.Worker = function (u, o) { ' +
        'window.__workers++; return new window.__W(u, o); }; window.__parse = ' +
        'define.get("city/osmxml").parseOsm; define.get("city/osmxml").parseOsm = function () { ' +
        'window.__dom++; return window.__parse.apply(this, arguments); };',
    );
    await c.eval(
      'window.__frames = 0; window.__gap = 0; window.__count = true; window.__t0 = window.__last = ' +
        'performance.now(); (function f() { if (window.__count) { const now = performance.now(); window.__gap = ' +
        'Math.max(window.__gap, now - window.__last); window.__last = now; window.__frames++; ' +
        'requestAnimationFrame(f); } })();',
    );
    await page.setFile('#map-import', big);
    await c.waitFor("app.session.trackName === 'big-city'", 60000);
    const r = await c.eval(
      '(() => { window.__count = false; window.Worker = window.__W; define.get("city/osmxml").parseOsm = ' +
        'window.__parse; return { frames: window.__frames, gap: window.__gap, ms: performance.now() - window.__t0, ' +
        'dom: window.__dom, workers: window.__workers }; })()',
    );
    assert.equal(r.dom, 0, 'the 18 MB file was not read on the page\'s main thread');
    assert.ok(r.workers >= 1, 'a worker read it');
    // and the page kept drawing meanwhile (the frame rate itself is npm run bench:page's business)
    assert.ok(
      r.frames >= 10,
      `${r.frames} frames in ${r.ms.toFixed(0)} ms while importing, longest gap ${r.gap.toFixed(0)} ms`,
    );
    assert.match(
      await c.eval("document.getElementById('notice-text').textContent"),
      /^Opened big-city\.osm: 40 streets|^Opened big-city\.osm: \d+ streets/,
    );
  });

  await t.test('street names from a map reach the page only as text', async () => {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'map-'));
    const evil = path.join(dir, 'evil.osm');
    const name = '<img src=x onerror="window.__pwned=1">&amp;<b>bold</b>';
    const nodes = [];
    const n = 6;
    for (let i = 0; i < n; i++)
      for (let j = 0; j < n; j++)
        nodes.push(
          osmNode(1 + i * n + j, 60.17 + i * 0.0012, 24.94 + j * 0.0024),
        );
    const ways = [];
    for (let i = 0; i < n; i++) {
      const escaped = name.replace(/&(?!amp;)/g, '&amp;').replace(/</g, '&lt;').replace(/"/g, '&quot;');
      const tags = `<tag k="highway" v="residential"/><tag k="name" v="${escaped}"/>`;
      const refs = (ref) => Array.from({ length: n }, (_, j) => `<nd ref="${ref(j)}"/>`).join('');
      ways.push(`<way id="${2 * i + 1}">${refs((j) => 1 + i * n + j)}${tags}</way>`);
      ways.push(`<way id="${2 * i + 2}">${refs((j) => 1 + j * n + i)}${tags}</way>`);
    }
    fs.writeFileSync(evil, `<osm version="0.6">${nodes.join('')}${ways.join('')}</osm>`);
    await page.setFile('#map-import', evil);
    await c.waitFor("app.session.trackName === 'evil'", 30000);
    await c.key('k', 'KeyK', 'keyDown');
    await c.key('k', 'KeyK', 'keyUp'); // manual mode shows the street in the HUD
    await c.waitFor("document.getElementById('hud').textContent.includes('bold')", 10000).catch(() => {});
    const hud = await c.eval("document.getElementById('hud').textContent");
    assert.ok(hud.includes('<img src=x onerror="window.__pwned=1">&<b>bold</b>'), hud);
    assert.equal(await c.eval("document.querySelectorAll('#hud *, #notice-text *, #panel img, #panel b').length"), 0);
    assert.equal(await c.eval('window.__pwned === undefined'), true);
    await c.key('t', 'KeyT', 'keyDown');
    await c.key('t', 'KeyT', 'keyUp');
  });

  await t.test(
    "training on a Helsinki route: the worker gives Node's generations, and the crash heat map follows them",
    async () => {
      await c.eval(
        "(()=>{const s=document.getElementById('track'); s.value='helsinki'; s.dispatchEvent(new Event('change'));})()",
      );
      await c.eval("document.getElementById('route-pool').value = 'train'");
      await c.eval("document.getElementById('route-next').click()");
      await c.waitFor("app.session.trackName === 'helsinki-r0'");
      const workerBefore = await c.eval('app.worker().generations');
      await c.eval('document.querySelector(\'.speed[data-speed="3"]\').click()');
      await c.waitFor('app.session.trainer.history.length >= 3', 90000);
      assert.ok(
        (await c.eval('app.worker().generations')) >= workerBefore + 2,
        `generations came from the worker ${await c.eval(PAGE_STATE)}`,
      );
      const inPage = await c.eval('app.session.trainer.history.slice(0, 3).map((h) => [h.best, h.crashed])');
      const tr = trainer.createTrainer([nodeio.loadTrack('helsinki-r0')], { seed: 1 });
      const node = [0, 1, 2].map(() => {
        const r = trainer.step(tr);
        return [r.best, r.crashed];
      });
      assert.deepEqual(inPage, node);
      const crashes = await c.eval('app.session.crashes.generations.slice(0, 3).map((g) => g.xs.length)');
      assert.deepEqual(
        crashes,
        node.map((r) => r[1]),
        'one crash point per crashed car, from the worker',
      );
      await c.eval('document.querySelector(\'.speed[data-speed="1"]\').click()');
      await page.frames();
      assert.match(await c.eval("document.getElementById('heat-label').textContent"), /^generation \d+: \d+ crashes$/);
      assert.match(
        await c.eval("document.getElementById('crash-trend').textContent"),
        /^crashes per generation: \d+( → \d+)+/,
      );
    },
  );
});
