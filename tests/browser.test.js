'use strict';
// The page in a real browser: headless Chromium on file://…/index.html, driven over the
// DevTools protocol. Skips when no browser is found, unless REQUIRE_BROWSER=1 (CI sets it).
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const cdp = require('./cdp.js');
const { decodePng } = require('./png.js');
const nodeio = require('../nodeio.js');
const network = require('../network.js');
const trainer = require('../trainer.js');
const utils = require('../utils.js');

const PAGE = 'file://' + path.join(__dirname, '..', 'index.html');
const browser = cdp.findBrowser();
const why = !browser ? 'no Chromium found (set CHROME_PATH, or install chromium)' : typeof WebSocket === 'undefined' ? 'this Node has no WebSocket (run through npm test, which passes --experimental-websocket)' : '';
if (why && process.env.REQUIRE_BROWSER === '1') throw new Error(`REQUIRE_BROWSER=1 but ${why}`);
const opts = why ? { skip: why } : { timeout: 120000 };

test('the page in headless Chromium', opts, async (t) => {
  const c = await cdp.launch(PAGE);
  const problems = [];
  c.on((method, p) => {
    if (method === 'Runtime.consoleAPICalled' && ['error', 'warning', 'assert'].includes(p.type)) problems.push(`console.${p.type}: ${p.args.map((a) => a.value || a.description).join(' ')}`);
    if (method === 'Runtime.exceptionThrown') problems.push(`exception: ${p.exceptionDetails.exception ? p.exceptionDetails.exception.description : p.exceptionDetails.text}`);
    // (the test's own screenshots of the software-GL 3D canvas make Chromium log "GPU stall due to
    // ReadPixels" performance notes: not the page's doing, so they are not counted)
    if (method === 'Log.entryAdded' && ['error', 'warning'].includes(p.entry.level) && !/GL Driver Message \(OpenGL, Performance.*GPU stall due to ReadPixels/.test(p.entry.text)) problems.push(`log ${p.entry.level}: ${p.entry.text}`);
  });
  await c.send('Runtime.enable');
  await c.send('Log.enable');
  await c.send('Page.enable');
  await c.send('DOM.enable');
  const reload = async () => { await c.send('Page.reload', { ignoreCache: true }); await cdp.sleep(300); await c.waitFor('window.app && window.app.session'); };
  try {
    await reload();

    await t.test('loads from file:// with no console error or warning', async () => {
      await cdp.sleep(500);
      assert.deepEqual(problems, []);
      assert.equal(await c.eval('location.protocol'), 'file:');
    });

    await t.test('the page scores generation 1 on its own thread exactly as Node does', async () => {
      await c.eval("document.querySelector('.speed[data-speed=\"2\"]').click()"); // 16×: the page's own loop
      await c.waitFor('app.session.trainer.history.length >= 1', 60000);
      const page = await c.eval('app.session.trainer.history[0].best');
      const tr = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 1 });
      const node = trainer.step(tr).best;
      assert.ok(Object.is(page, node), `page ${page} vs node ${node}`);
      assert.equal(await c.eval('app.worker().running'), false);
    });

    await t.test('fast-forward trains in a Web Worker from file://, same results, 60 fps meanwhile', async () => {
      await c.eval("document.querySelector('.speed[data-speed=\"3\"]').click()");
      await c.waitFor('app.worker().running');
      const fps = await c.eval('new Promise((res) => { let n = 0; const t0 = performance.now(); const f = () => { n++; if (performance.now() - t0 < 1500) requestAnimationFrame(f); else res(n * 1000 / (performance.now() - t0)); }; requestAnimationFrame(f); })');
      assert.ok(fps >= 30, `${fps.toFixed(1)} fps while training`);
      await c.waitFor('app.session.trainer.history.length >= 4', 60000);
      assert.ok((await c.eval('app.worker().generations')) >= 2, 'generations came from the worker');
      const page = await c.eval('app.session.trainer.history.slice(0, 4).map((h) => h.best)');
      const tr = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 1 });
      const node = [0, 1, 2, 3].map(() => trainer.step(tr).best);
      assert.deepEqual(page, node);
    });

    await t.test('fast-forward advances the generation counter shown on the page', async () => {
      await c.eval("(()=>{const s=document.getElementById('track'); s.value='hairpins'; s.dispatchEvent(new Event('change'));})()");
      await cdp.sleep(300);
      const before = Number(await c.eval("document.getElementById('stat-generation').textContent"));
      await cdp.sleep(3000);
      const after = Number(await c.eval("document.getElementById('stat-generation').textContent"));
      assert.ok(after >= before + 2, `generation ${before} → ${after}`);
    });

    let saved;
    await t.test('a saved brain survives a reload and is identical', async () => {
      await c.eval("document.getElementById('brain-discard').click()");
      await c.eval("document.getElementById('brain-save').click()");
      saved = await c.eval(`localStorage.getItem(${JSON.stringify(require('../storage.js').KEYS.brain)})`);
      assert.ok(saved, 'stored');
      await reload();
      const again = await c.eval(`localStorage.getItem(${JSON.stringify(require('../storage.js').KEYS.brain)})`);
      assert.equal(again, saved);
      assert.match(await c.eval("document.getElementById('brain-status').textContent"), /^Stored brain: \[8-10-2\], 8 rays × 150 px, generation \d+/);
      await c.eval("document.getElementById('brain-load').click()");
      assert.equal(await c.eval('app.session.mode'), 'watch');
      const inPage = await c.eval('Array.from(app.session.watchBrain.genome)');
      assert.deepEqual(inPage, JSON.parse(saved).genome);
    });

    await t.test('a brain exported by the page is accepted by the Node tools', async () => {
      const exported = await c.eval('JSON.stringify(session.bestBrain(app.session))');
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'page-brain-'));
      fs.writeFileSync(path.join(dir, 'b.json'), exported);
      const b = nodeio.readBrain(path.join(dir, 'b.json'), '8-10-2');
      assert.deepEqual(Array.from(b.genome), JSON.parse(saved).genome);
    });

    await t.test('a brain file from Node imports and drives exactly as in Node; a malformed one shows a notice', async () => {
      const net = network.createNetwork('8-10-2');
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'import-'));
      // a trained brain, from the Node trainer
      const tr = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 2, populationSize: 60, maxGenerations: 6 });
      while (!tr.stopped) trainer.step(tr);
      const best = trainer.finalBest(tr);
      const good = path.join(dir, 'good.json');
      fs.writeFileSync(good, JSON.stringify(network.toJSON(net, best.genome, { sensor: require('../sensor.js').sensorSettings(tr.sensor), generation: 5 })));
      const nodeRun = trainer.evaluateBrain(net, best.genome, [nodeio.loadTrack('oval')]).perTrack[0];
      const input = async (file) => {
        const { root } = await c.send('DOM.getDocument');
        const { nodeId } = await c.send('DOM.querySelector', { nodeId: root.nodeId, selector: '#brain-import' });
        await c.send('DOM.setFileInputFiles', { nodeId, files: [file] });
      };
      await c.eval("(()=>{const s=document.getElementById('track'); s.value='oval'; s.dispatchEvent(new Event('change'));})()");
      await input(good);
      await c.waitFor("app.session.mode === 'watch' && app.session.watchBrain.meta.generation === 5");
      assert.match(await c.eval("document.getElementById('notice-text').textContent"), /^Imported good\.json/);
      await c.waitFor('app.session.episode.running === 0', 60000);
      const pageRun = await c.eval('({ steps: app.session.episode.steps[0], checkpoints: app.session.episode.checkpoints[0], status: app.session.episode.status[0] })');
      assert.equal(pageRun.steps, nodeRun.steps);
      assert.equal(pageRun.checkpoints, nodeRun.checkpoints);
      const bad = path.join(dir, 'bad.json');
      const broken = JSON.parse(fs.readFileSync(good, 'utf8'));
      broken.genome[4] = 'x';
      fs.writeFileSync(bad, JSON.stringify(broken));
      await input(bad);
      await c.waitFor("document.getElementById('notice-text').textContent.startsWith('bad.json')");
      assert.equal(await c.eval("document.getElementById('notice-text').textContent"), 'bad.json: genome[4]: expected a finite number, got "x"');
      assert.equal(await c.eval("document.getElementById('notice').classList.contains('error')"), true);
      assert.equal(await c.eval('app.session.watchBrain.meta.generation'), 5); // the good brain is still loaded
    });

    await t.test('a corrupt stored brain shows a notice and stays stored until discarded', async () => {
      const key = JSON.stringify(require('../storage.js').KEYS.brain);
      await c.eval(`localStorage.setItem(${key}, '{"format":"neuroevo-brain","version":1,"shape":[8,10,2],"genome":[1,2]}')`);
      await reload();
      assert.match(await c.eval("document.getElementById('brain-status').textContent"), /unreadable .* genome: expected 112 numbers .* stays stored until you discard it/);
      assert.equal(await c.eval("document.getElementById('brain-load').disabled"), true);
      await c.eval("document.querySelector('.speed[data-speed=\"3\"]').click()");
      await c.waitFor('app.session.trainer.best.genome');
      await c.eval("document.getElementById('brain-save').click()");
      assert.match(await c.eval("document.getElementById('notice-text').textContent"), /discard it before saving/);
      assert.match(await c.eval(`localStorage.getItem(${key})`), /"genome":\[1,2\]/);
      await c.eval("document.getElementById('brain-discard').click()");
      assert.equal(await c.eval(`localStorage.getItem(${key})`), null);
    });

    await t.test('changing the sensor count makes a stored brain visibly unusable, without a crash', async () => {
      await c.eval("document.querySelector('.speed[data-speed=\"3\"]').click()");
      await c.waitFor('app.session.trainer.best.genome');
      await c.eval("document.getElementById('brain-save').click()");
      await c.eval("(()=>{const f=document.getElementById('settings-form'); f.elements.rayCount.value='6'; f.requestSubmit();})()");
      assert.match(await c.eval("document.getElementById('brain-status').textContent"), /cannot drive: the brain is \[8-10-2\] but the current settings make \[6-10-2\]/);
      assert.equal(await c.eval("document.getElementById('brain-load').disabled"), true);
      assert.equal(await c.eval('app.session.trainer.net.nIn'), 6);
      await c.eval("document.getElementById('settings-reset').click()");
      assert.equal(await c.eval("document.getElementById('brain-load').disabled"), false);
    });

    await t.test('arrow keys drive the manual car, and its readings are shown', async () => {
      await c.eval("(()=>{const s=document.getElementById('track'); s.value='oval'; s.dispatchEvent(new Event('change'));})()");
      await c.key('k', 'KeyK', 'keyDown'); await c.key('k', 'KeyK', 'keyUp');
      assert.equal(await c.eval('app.session.mode'), 'manual');
      const pose = () => c.eval('({ x: app.session.episode.cars.x[0], angle: app.session.episode.cars.angle[0] })');
      const p0 = await pose(); // the oval's start, heading right (+x)
      await c.key('ArrowUp', 'ArrowUp', 'keyDown');
      await c.waitFor(`app.session.episode.cars.x[0] > ${p0.x + 20}`, 5000); // throttle held: it drives off
      await c.key('ArrowUp', 'ArrowUp', 'keyUp');
      const p1 = await pose();
      assert.equal(p1.angle, p0.angle);
      await c.key('ArrowLeft', 'ArrowLeft', 'keyDown');
      await c.key('w', 'KeyW', 'keyDown');
      await cdp.sleep(300);
      await c.key('w', 'KeyW', 'keyUp'); await c.key('ArrowLeft', 'ArrowLeft', 'keyUp');
      const p2 = await pose();
      assert.ok(p2.angle > p1.angle, `turned left: ${p1.angle} → ${p2.angle}`);
      await cdp.sleep(200);
      assert.match(await c.eval("document.getElementById('readings').textContent"), /^ray 1 .* reading/);
      assert.match(await c.eval("document.getElementById('hud').textContent"), /speed .*\ncheckpoints .*\ntime .*\nviolations/);
    });

    await t.test('a person\'s driving is recorded and cloned into a brain; the expert can be watched', async () => {
      assert.equal(await c.eval('app.session.mode'), 'manual');
      await c.eval('app.session.demos.inputs.length = 0; app.session.demos.targets.length = 0; session.restart(app.session)');
      await c.eval("document.getElementById('bc-clone').click()");
      assert.match(await c.eval("document.getElementById('notice-text').textContent"), /^Drive a little longer first: \d+ samples recorded, 200 needed/);
      await c.key('ArrowUp', 'ArrowUp', 'keyDown');
      await c.waitFor('app.session.demos.targets.length >= 2 * 220', 20000);
      await c.key('ArrowUp', 'ArrowUp', 'keyUp');
      // one read of both (the page keeps recording between two reads): 8 readings per control pair
      assert.ok(await c.eval('app.session.demos.inputs.length === app.session.demos.targets.length / 2 * 8'));
      await c.eval("document.getElementById('bc-clone').click()");
      await c.waitFor("app.session.mode === 'watch'", 20000);
      assert.equal(await c.eval('app.session.watchBrain.meta.optimizer'), 'bc');
      assert.match(await c.eval("document.getElementById('notice-text').textContent"), /^Cloned \d+ samples of your driving/);
      await c.key('e', 'KeyE', 'keyDown'); await c.key('e', 'KeyE', 'keyUp');
      assert.equal(await c.eval('app.session.mode'), 'expert');
      await c.waitFor('app.session.episode.checkpoints[0] >= 3', 20000); // the expert drives round the oval
    });

    await t.test('a baseline optimizer can be chosen in the settings and trains', async () => {
      await c.eval("(()=>{const f=document.getElementById('settings-form'); f.elements.optimizer.value='cma-es'; f.requestSubmit();})()");
      assert.equal(await c.eval('app.session.trainer.fitness.length'), 18); // CMA-ES's standard λ for 112 genes
      await c.eval("document.querySelector('.speed[data-speed=\"3\"]').click()");
      await c.waitFor('app.session.trainer.generation >= 3', 30000);
      assert.equal(await c.eval('app.worker().running'), false); // baselines fast-forward on the page's thread
      await c.eval("document.getElementById('settings-reset').click()");
      assert.equal(await c.eval('app.session.trainer.fitness.length'), 150);
    });

    const setFile = async (selector, file) => {
      const { root } = await c.send('DOM.getDocument');
      const { nodeId } = await c.send('DOM.querySelector', { nodeId: root.nodeId, selector });
      await c.send('DOM.setFileInputFiles', { nodeId, files: [file] });
    };
    const SHARED = path.join(__dirname, '..', 'data', 'osm'); // copies of ../shared/osm (data/osm/README.md)
    const osm = require('../osm.js'), osmxml = require('../osmxml.js');

    await t.test('both shared OSM files open in the page (DOMParser) into the very tracks Node makes, and drive at once', async () => {
      for (const f of ['helsinki-kamppi-raw.osm', 'helsinki-center.osm']) {
        const file = path.join(SHARED, f), name = f.replace(/\.osm$/, '');
        await setFile('#map-import', file);
        await c.waitFor(`app.session.trackName === ${JSON.stringify(name)}`, 30000);
        assert.match(await c.eval("document.getElementById('notice-text').textContent"), new RegExp(`^Opened ${f.replace('.', '\\.')}: \\d+ streets.*© OpenStreetMap contributors`));
        const page = await c.eval(`JSON.stringify(app.session.tracks[${JSON.stringify(name)}])`);
        const node = osm.toTrack(osmxml.parseOsm(fs.readFileSync(file, 'utf8'), f), { file: f, name, title: name, maxNodes: 20000 }).track;
        assert.deepEqual(JSON.parse(page), JSON.parse(JSON.stringify(node)), `${f}: the page's DOMParser import = the Node reader's`);
        assert.equal(await c.eval("document.getElementById('attribution').textContent"), osm.ATTRIBUTION);
        assert.ok((await c.eval('app.session.road.segs.length')) > 400);
      }
      await c.eval("document.querySelector('.speed[data-speed=\"1\"]').click()");
      const steps = await c.eval('app.session.stepsDone');
      await cdp.sleep(500);
      assert.ok((await c.eval('app.session.stepsDone')) > steps, `the cars drive on the imported map ${await c.eval("JSON.stringify({ paused: app.session.paused, mode: app.session.mode, w: app.worker(), notice: document.getElementById('notice-text').textContent })")}`);
      assert.ok(await c.eval("[...document.getElementById('track').options].some((o) => o.value === 'helsinki-center')"));
    });

    await t.test('a malformed map shows a notice naming the file and the line, and loses nothing', async () => {
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'map-'));
      const before = await c.eval('({ track: app.session.trackName, tracks: Object.keys(app.session.tracks).length })');
      const bad = path.join(dir, 'broken.osm');
      fs.writeFileSync(bad, '<?xml version="1.0"?>\n<osm version="0.6">\n<node id="1" lat="60" lon="24">\n</way>\n</osm>\n');
      await setFile('#map-import', bad);
      await c.waitFor("document.getElementById('notice').classList.contains('error') && document.getElementById('notice-text').textContent.startsWith('broken.osm')");
      assert.match(await c.eval("document.getElementById('notice-text').textContent"), /^broken\.osm: line 4: not well-formed XML/);
      const empty = path.join(dir, 'paths.osm');
      fs.writeFileSync(empty, '<osm version="0.6"><node id="1" lat="60" lon="24"/><node id="2" lat="60.001" lon="24"/><way id="3"><nd ref="1"/><nd ref="2"/><tag k="highway" v="footway"/></way></osm>');
      await setFile('#map-import', empty);
      await c.waitFor("document.getElementById('notice-text').textContent.startsWith('paths.osm')");
      assert.match(await c.eval("document.getElementById('notice-text').textContent"), /^paths\.osm: \(file\): no drivable roads/);
      assert.deepEqual(await c.eval('({ track: app.session.trackName, tracks: Object.keys(app.session.tracks).length })'), before);
    });

    await t.test('a map of tens of megabytes is read in a worker while the page keeps drawing', async () => {
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'map-'));
      const big = path.join(dir, 'big-city.osm');
      const lines = ['<?xml version="1.0"?>', '<osm version="0.6">'];
      const n = 20;
      for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) lines.push(`<node id="${1 + i * n + j}" lat="${(60.17 + i * 0.0009).toFixed(7)}" lon="${(24.94 + j * 0.0018).toFixed(7)}"/>`);
      for (let k = 0; k < 220000; k++) lines.push(`<node id="${100000 + k}" lat="${(60.17 + (k % 300) * 0.00006).toFixed(7)}" lon="${(24.94 + Math.floor(k / 300) * 0.00005).toFixed(7)}"><tag k="amenity" v="bench"/></node>`);
      let w = 1;
      for (let i = 0; i < n; i++) {
        lines.push(`<way id="${w++}">${Array.from({ length: n }, (_, j) => `<nd ref="${1 + i * n + j}"/>`).join('')}<tag k="highway" v="residential"/></way>`);
        lines.push(`<way id="${w++}">${Array.from({ length: n }, (_, j) => `<nd ref="${1 + j * n + i}"/>`).join('')}<tag k="highway" v="residential"/></way>`);
      }
      lines.push('</osm>');
      fs.writeFileSync(big, lines.join('\n'));
      assert.ok(fs.statSync(big).size > 18 * 1048576);
      await c.eval('window.__frames = 0; window.__count = true; (function f() { if (window.__count) { window.__frames++; requestAnimationFrame(f); } })(); window.__t0 = performance.now();');
      await setFile('#map-import', big);
      await c.waitFor("app.session.trackName === 'big-city'", 60000);
      const r = await c.eval('(() => { window.__count = false; return { frames: window.__frames, ms: performance.now() - window.__t0 }; })()');
      assert.ok(r.frames / (r.ms / 1000) >= 20, `${r.frames} frames in ${r.ms.toFixed(0)} ms while importing`);
      assert.match(await c.eval("document.getElementById('notice-text').textContent"), /^Opened big-city\.osm: 40 streets|^Opened big-city\.osm: \d+ streets/);
    });

    await t.test('street names from a map reach the page only as text', async () => {
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'map-'));
      const evil = path.join(dir, 'evil.osm');
      const name = '<img src=x onerror="window.__pwned=1">&amp;<b>bold</b>';
      const nodes = [], n = 6;
      for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) nodes.push(`<node id="${1 + i * n + j}" lat="${(60.17 + i * 0.0012).toFixed(7)}" lon="${(24.94 + j * 0.0024).toFixed(7)}"/>`);
      const ways = [];
      for (let i = 0; i < n; i++) {
        ways.push(`<way id="${2 * i + 1}">${Array.from({ length: n }, (_, j) => `<nd ref="${1 + i * n + j}"/>`).join('')}<tag k="highway" v="residential"/><tag k="name" v="${name.replace(/&(?!amp;)/g, '&amp;').replace(/</g, '&lt;').replace(/"/g, '&quot;')}"/></way>`);
        ways.push(`<way id="${2 * i + 2}">${Array.from({ length: n }, (_, j) => `<nd ref="${1 + j * n + i}"/>`).join('')}<tag k="highway" v="residential"/><tag k="name" v="${name.replace(/&(?!amp;)/g, '&amp;').replace(/</g, '&lt;').replace(/"/g, '&quot;')}"/></way>`);
      }
      fs.writeFileSync(evil, `<osm version="0.6">${nodes.join('')}${ways.join('')}</osm>`);
      await setFile('#map-import', evil);
      await c.waitFor("app.session.trackName === 'evil'", 30000);
      await c.key('k', 'KeyK', 'keyDown'); await c.key('k', 'KeyK', 'keyUp'); // manual mode shows the street in the HUD
      await cdp.sleep(400);
      const hud = await c.eval("document.getElementById('hud').textContent");
      assert.ok(hud.includes('<img src=x onerror="window.__pwned=1">&<b>bold</b>'), hud);
      assert.equal(await c.eval("document.querySelectorAll('#hud *, #notice-text *, #panel img, #panel b').length"), 0);
      assert.equal(await c.eval('window.__pwned === undefined'), true);
      await c.key('t', 'KeyT', 'keyDown'); await c.key('t', 'KeyT', 'keyUp');
    });

    await t.test('training on a Helsinki route: the worker gives Node\'s generations, and the crash heat map follows them', async () => {
      await c.eval("(()=>{const s=document.getElementById('track'); s.value='helsinki'; s.dispatchEvent(new Event('change'));})()");
      await c.eval("document.getElementById('route-pool').value = 'train'");
      await c.eval("document.getElementById('route-next').click()");
      await c.waitFor("app.session.trackName === 'helsinki-r0'");
      const workerBefore = await c.eval('app.worker().generations');
      await c.eval("document.querySelector('.speed[data-speed=\"3\"]').click()");
      await c.waitFor('app.session.trainer.history.length >= 3', 90000);
      assert.ok((await c.eval('app.worker().generations')) >= workerBefore + 2, `generations came from the worker ${await c.eval("JSON.stringify({ paused: app.session.paused, w: app.worker(), notice: document.getElementById('notice-text').textContent })")}`);
      const page = await c.eval('app.session.trainer.history.slice(0, 3).map((h) => [h.best, h.crashed])');
      const tr = trainer.createTrainer([nodeio.loadTrack('helsinki-r0')], { seed: 1 });
      const node = [0, 1, 2].map(() => { const r = trainer.step(tr); return [r.best, r.crashed]; });
      assert.deepEqual(page, node);
      const crashes = await c.eval('app.session.crashes.generations.slice(0, 3).map((g) => g.xs.length)');
      assert.deepEqual(crashes, node.map((r) => r[1]), 'one crash point per crashed car, from the worker');
      await c.eval("document.querySelector('.speed[data-speed=\"1\"]').click()");
      await cdp.sleep(300);
      assert.match(await c.eval("document.getElementById('heat-label').textContent"), /^generation \d+: \d+ crashes$/);
      assert.match(await c.eval("document.getElementById('crash-trend').textContent"), /^crashes per generation: \d+( → \d+)+/);
    });

    const colours = async () => {
      const png = decodePng(await c.screenshot(null));
      const set = new Set();
      for (let k = 0; k < png.pixels.length; k += png.channels * 97) set.add((png.pixels[k] << 16) | (png.pixels[k + 1] << 8) | png.pixels[k + 2]);
      return set.size;
    };

    await t.test('the 3D view: without WebGL 2 a clear notice and the 2D view stays; with it, chase and first-person frames are drawn', async () => {
      await c.eval("(()=>{const s=document.getElementById('track'); s.value='kamppi'; s.dispatchEvent(new Event('change'));})()");
      await c.eval("window.__getContext = HTMLCanvasElement.prototype.getContext; HTMLCanvasElement.prototype.getContext = function (k, o) { return k === 'webgl2' ? null : window.__getContext.call(this, k, o); }");
      await c.eval("document.getElementById('view3d').click()");
      assert.match(await c.eval("document.getElementById('notice-text').textContent"), /^No 3D view: the 3D view needs WebGL 2, which this browser does not offer here\. The 2D view stays\.$/);
      assert.equal(await c.eval('app.view3d()'), null);
      assert.equal(await c.eval("document.getElementById('scene3d').hidden"), true);
      await c.eval('HTMLCanvasElement.prototype.getContext = window.__getContext');
      await c.key('c', 'KeyC', 'keyDown'); await c.key('c', 'KeyC', 'keyUp');
      assert.equal(await c.eval('app.view3d()'), 'chase');
      await cdp.sleep(800);
      assert.ok((await c.eval('app.perf.triangles')) > 5000, 'road, kerbs, buildings and cars are drawn');
      assert.ok((await colours()) > 40, 'the chase view is not blank');
      await c.key('c', 'KeyC', 'keyDown'); await c.key('c', 'KeyC', 'keyUp');
      assert.equal(await c.eval('app.view3d()'), 'first');
      await cdp.sleep(500);
      assert.ok((await colours()) > 20, 'the first-person view is not blank');
      await c.key('c', 'KeyC', 'keyDown'); await c.key('c', 'KeyC', 'keyUp');
      assert.equal(await c.eval('app.view3d()'), null);
      assert.equal(await c.eval("document.getElementById('scene').style.visibility"), '');
    });

    await t.test('a race on Helsinki: click a destination, race the evolved city brains and yourself, in 2D and 3D, and replay it', async () => {
      await c.eval("(()=>{const s=document.getElementById('track'); s.value='helsinki'; s.dispatchEvent(new Event('change'));})()");
      await c.eval("if (app.camera.mode !== 'whole') document.getElementById('view').click()");
      await cdp.sleep(300);
      const target = await c.eval('app.session.road.city.route.nodes[app.session.road.city.route.nodes.length - 1]');
      const at = await c.eval(`(() => { const cv = document.getElementById('scene'), r = cv.getBoundingClientRect(), v = window.render.fitView(app.session.road, r.width, r.height), p = app.session.road.city.g.nodes[${target}]; return [r.left + r.width / 2 + (p[0] - v.x) * v.zoom, r.top + r.height / 2 + (p[1] - v.y) * v.zoom]; })()`);
      for (const type of ['mousePressed', 'mouseReleased']) await c.send('Input.dispatchMouseEvent', { type, x: at[0], y: at[1], button: 'left', clickCount: 1 });
      await c.waitFor("document.getElementById('notice-text').textContent.startsWith('Destination:')");
      const racers = await c.eval("[...document.querySelectorAll('#race-racers input:checked')].length");
      assert.equal(racers, 1 + (await c.eval('window.DEMO_BRAINS.length')), 'you and every shipped city brain are ticked');
      await c.eval("document.getElementById('race-start').click()");
      assert.equal(await c.eval('app.session.mode'), 'race');
      assert.equal(await c.eval("document.getElementById('countdown').textContent"), '3');
      await c.waitFor('app.session.race.state === "racing"', 10000);
      await c.key('ArrowUp', 'ArrowUp', 'keyDown');
      await cdp.sleep(1500);
      await c.key('ArrowUp', 'ArrowUp', 'keyUp');
      const r = await c.eval('({ you: app.session.race.ep.progress[0], step: app.session.race.step, rows: document.querySelectorAll("#race-table tr").length, hud: document.getElementById("hud").textContent })');
      assert.ok(r.you > 0, 'the person drove with the arrow keys');
      assert.equal(r.rows, racers + 1);
      assert.equal(r.hud.split('\n').length, racers + 1);
      await c.key('c', 'KeyC', 'keyDown'); await c.key('c', 'KeyC', 'keyUp');
      await cdp.sleep(600);
      assert.ok((await colours()) > 40, 'the race in 3D is not blank');
      await c.key('c', 'KeyC', 'keyDown'); await c.key('c', 'KeyC', 'keyUp');
      await c.key('c', 'KeyC', 'keyDown'); await c.key('c', 'KeyC', 'keyUp');
      await c.eval("document.getElementById('pause').click()"); // stop the race where it is, and replay it
      const recorded = await c.eval('app.session.race.inputs.slice()');
      assert.ok(recorded.includes(1), 'the throttle was recorded');
      await c.eval("document.getElementById('race-replay').click()");
      assert.ok(await c.eval('!!app.session.race.replayOf'));
      await c.waitFor(`app.session.race.inputs.length >= ${recorded.length}`, 60000);
      assert.deepEqual(await c.eval(`app.session.race.inputs.slice(0, ${recorded.length})`), recorded, 'the replay drives the recorded controls');
      await c.key('t', 'KeyT', 'keyDown'); await c.key('t', 'KeyT', 'keyUp');
      assert.equal(await c.eval('app.session.mode'), 'train');
    });

    await t.test('the track editor: a circuit drawn with the mouse, undo, an obstacle, a generation trained on it, and the exported file valid in Node', async () => {
      await c.key('y', 'KeyY', 'keyDown'); await c.key('y', 'KeyY', 'keyUp');
      assert.equal(await c.eval('app.editor.active'), true);
      await c.eval("document.getElementById('editor-new').click(); document.querySelector('#editor-tools [data-tool=\"road\"]').click()");
      const clickAt = async (x, y) => {
        const p = await c.eval(`(() => { const cv = document.getElementById('scene'), r = cv.getBoundingClientRect(), v = app.editor.view; return [r.left + r.width / 2 + (${x} - v.x) * v.zoom, r.top + r.height / 2 + (${y} - v.y) * v.zoom]; })()`);
        for (const type of ['mousePressed', 'mouseReleased']) await c.send('Input.dispatchMouseEvent', { type, x: p[0], y: p[1], button: 'left', clickCount: 1 });
        await cdp.sleep(40);
      };
      for (const [x, y] of [[0, 0], [700, 0], [900, 400], [500, 700], [-100, 500], [-300, 300]]) await clickAt(x, y);
      assert.equal(await c.eval('app.editor.doc.edges.length'), 5);
      // Ctrl+Z twice: the last segment, then its point, go
      await c.send('Input.dispatchKeyEvent', { type: 'keyDown', key: 'z', code: 'KeyZ', modifiers: 2, windowsVirtualKeyCode: 90 });
      await c.send('Input.dispatchKeyEvent', { type: 'keyUp', key: 'z', code: 'KeyZ', modifiers: 2, windowsVirtualKeyCode: 90 });
      await c.send('Input.dispatchKeyEvent', { type: 'keyDown', key: 'z', code: 'KeyZ', modifiers: 2, windowsVirtualKeyCode: 90 });
      await c.send('Input.dispatchKeyEvent', { type: 'keyUp', key: 'z', code: 'KeyZ', modifiers: 2, windowsVirtualKeyCode: 90 });
      assert.deepEqual(await c.eval('[app.editor.doc.nodes.length, app.editor.doc.edges.length]'), [5, 4]);
      await c.eval("document.querySelector('#editor-tools [data-tool=\"road\"]').click()");
      await clickAt(-100, 500); await clickAt(0, 0); // close the circuit
      await c.eval("document.querySelector('#editor-tools [data-tool=\"obstacle\"]').click()");
      await clickAt(340, 20);
      await cdp.sleep(200);
      assert.match(await c.eval("document.getElementById('editor-status').textContent"), /^drivable: \d+ checkpoints, \d+ m, a closed circuit$/);
      assert.equal(await c.eval("document.getElementById('editor-problems').children.length"), 0);
      await c.eval("document.querySelector('#editor-tools [data-tool=\"obstacle\"]').click()");
      await clickAt(400, 350); // off the road: shown as a problem
      await cdp.sleep(200);
      assert.equal(await c.eval("document.getElementById('editor-problems').textContent"), 'this obstacle is off the road');
      await c.send('Input.dispatchKeyEvent', { type: 'keyDown', key: 'z', code: 'KeyZ', modifiers: 2, windowsVirtualKeyCode: 90 });
      await c.send('Input.dispatchKeyEvent', { type: 'keyUp', key: 'z', code: 'KeyZ', modifiers: 2, windowsVirtualKeyCode: 90 });
      await cdp.sleep(200);
      assert.equal(await c.eval("document.getElementById('editor-problems').children.length"), 0);
      await c.eval("document.getElementById('editor-train').click()");
      assert.equal(await c.eval('app.session.trackName'), 'edit-my-track');
      await c.eval("document.querySelector('.speed[data-speed=\"2\"]').click()");
      await c.waitFor('app.session.trainer.history.length >= 1', 60000);
      const text = await c.eval('app.editor.actions.exportText()');
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'editor-')), file = path.join(dir, 'my-track.json');
      fs.writeFileSync(file, text);
      const rd = nodeio.loadTrack(file);
      assert.equal(rd.obstacles.length, 1);
      const node = trainer.createTrainer([rd], { seed: 1 });
      assert.equal(await c.eval('app.session.trainer.history[0].best'), trainer.step(node).best, 'the page trained on the very track the file holds');
      await c.key('y', 'KeyY', 'keyDown'); await c.key('y', 'KeyY', 'keyUp'); // and back to the drawing
      assert.equal(await c.eval('app.editor.active && app.editor.doc.edges.length'), 5);
      await c.key('y', 'KeyY', 'keyDown'); await c.key('y', 'KeyY', 'keyUp');
      assert.equal(await c.eval('app.editor.active'), false);
    });

    await t.test('a screenshot of the training page is not blank', async () => {
      await c.key('t', 'KeyT', 'keyDown'); await c.key('t', 'KeyT', 'keyUp');
      assert.equal(await c.eval('app.session.mode'), 'train');
      await c.eval("document.querySelector('.speed[data-speed=\"2\"]').click()");
      await cdp.sleep(3000);
      const png = decodePng(await c.screenshot(process.env.SCREENSHOT || null));
      const colours = new Set();
      for (let k = 0; k < png.pixels.length; k += png.channels * 97) colours.add((png.pixels[k] << 16) | (png.pixels[k + 1] << 8) | png.pixels[k + 2]);
      assert.ok(png.width >= 800 && png.height >= 500);
      assert.ok(colours.size > 50, `${colours.size} colours`);
    });

    await t.test('no console error or warning after all of it', () => {
      assert.deepEqual(problems, []);
    });
  } finally {
    await c.close();
  }
});
void utils;
