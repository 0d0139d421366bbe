'use strict';
// The page in a real browser (tests/page.js): loading from file://, training in the page and in its worker, brains
// stored, exported and imported, manual driving, cloning (the settings panel: tests/browser-settings.test.js).
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const nodeio = require('../cli/nodeio.js');
const network = require('../network.js');
const ppoRollout = require('../optimizers/ppo-rollout.js');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const measure = require('../eval/measure.js');
const { decodePng } = require('./png.js');
const { pageTest, sleep } = require('./page.js');

pageTest('the page in headless Chromium', async (t, page) => {
  const { c, problems } = page;
  await t.test('loads from file:// with no console error or warning', async () => {
    await sleep(500);
    assert.deepEqual(problems, []);
    assert.equal(await c.eval('location.protocol'), 'file:');
  });

  await t.test('the page scores generation 1 on its own thread exactly as Node does', async () => {
    await c.eval('document.querySelector(\'.speed[data-speed="2"]\').click()'); // 16×: the page's own loop
    await c.waitFor('app.session.trainer.history.length >= 1', 60000);
    const inPage = await c.eval('app.session.trainer.history[0].best');
    const tr = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 1 });
    const node = trainer.step(tr).best;
    assert.ok(Object.is(inPage, node), `page ${inPage} vs node ${node}`);
    assert.equal(await c.eval('app.worker().running'), false);
  });

  await t.test(
    'fast-forward trains in a Web Worker from file://, same results, the page keeps drawing meanwhile',
    async () => {
      await c.eval('document.querySelector(\'.speed[data-speed="3"]\').click()');
      await c.waitFor('app.worker().running');
      // the page is not blocked while the worker trains: frames keep coming, none waits half a second
      // (a generation on the main thread would; the frame rate itself is measured by npm run bench:page,
      // not asserted here, since a loaded test machine sets it)
      const r = await c.eval(
        'new Promise((res) => { let n = 0, gap = 0, last = performance.now(); const t0 = last; const f = () => { ' +
          'const now = performance.now(); n++; gap = Math.max(gap, now - last); last = now; if (now - t0 < 1500) ' +
          'requestAnimationFrame(f); else res({ n, gap, fps: n * 1000 / (now - t0) }); }; requestAnimationFrame(f); })',
      );
      assert.ok(
        r.n >= 10 && r.gap < 500,
        `${r.n} frames (${r.fps.toFixed(1)} fps), longest gap ${r.gap.toFixed(0)} ms while training`,
      );
      await c.waitFor('app.session.trainer.history.length >= 4', 60000);
      assert.ok((await c.eval('app.worker().generations')) >= 2, 'generations came from the worker');
      const inPage = await c.eval('app.session.trainer.history.slice(0, 4).map((h) => h.best)');
      const tr = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 1 });
      const node = [0, 1, 2, 3].map(() => trainer.step(tr).best);
      assert.deepEqual(inPage, node);
      // the crash section counts the crashes of a circuit too, where the heat map is off until ticked
      // (it said "no crashes recorded yet" under a trend of 38 → 93 crashes)
      await page.frames();
      assert.equal(await c.eval("document.getElementById('heat-on').checked"), false);
      const label = await c.eval("document.getElementById('heat-label').textContent");
      const [, gen, count] = /^generation (\d+): (\d+) crashes$/.exec(label) || [label];
      const record = `app.session.crashes.generations.find((g) => g.generation === ${gen - 1}).xs.length`;
      const recorded = await c.eval(record);
      assert.equal(Number(count), recorded, label);
    },
  );

  await t.test('fast-forward advances the generation counter shown on the page', async () => {
    await c.eval(
      "(()=>{const s=document.getElementById('track'); s.value='hairpins'; s.dispatchEvent(new Event('change'));})()",
    );
    await page.frames();
    const before = Number(await c.eval("document.getElementById('stat-generation').textContent"));
    const shown = "Number(document.getElementById('stat-generation').textContent)";
    await c.waitFor(`${shown} >= ${before + 2}`, 30000).catch(() => {}); // (how soon is the machine's business)
    const after = Number(await c.eval(shown));
    assert.ok(after >= before + 2, `generation ${before} → ${after}`);
  });

  let saved;
  await t.test('a saved brain survives a reload and is identical', async () => {
    await c.eval("document.getElementById('brain-discard').click()");
    await c.eval("document.getElementById('brain-save').click()");
    saved = await c.eval(`localStorage.getItem(${JSON.stringify(require('../page/storage.js').KEYS.brain)})`);
    assert.ok(saved, 'stored');
    await page.reload();
    const again = await c.eval(`localStorage.getItem(${JSON.stringify(require('../page/storage.js').KEYS.brain)})`);
    assert.equal(again, saved);
    assert.match(
      await c.eval("document.getElementById('brain-status').textContent"),
      /^Stored brain: \[8-10-2\], 8 rays × 150 px, generation \d+/,
    );
    await c.eval("document.getElementById('brain-load').click()");
    assert.equal(await c.eval('app.session.mode'), 'watch');
    const inPage = await c.eval('Array.from(app.session.watchBrain.genome)');
    assert.deepEqual(inPage, JSON.parse(saved).genome);
  });

  await t.test('a brain exported by the page is accepted by the Node tools', async () => {
    const exported = await c.eval('JSON.stringify(define.get("page/sessionbrains").bestBrain(app.session))');
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'page-brain-'));
    fs.writeFileSync(path.join(dir, 'b.json'), exported);
    const b = nodeio.readBrain(path.join(dir, 'b.json'), '8-10-2');
    assert.deepEqual(Array.from(b.genome), JSON.parse(saved).genome);
  });

  await t.test(
    'a brain file from Node imports and drives exactly as in Node; a malformed one shows a notice',
    async () => {
      const net = network.createNetwork('8-10-2');
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'import-'));
      // a trained brain, from the Node trainer
      const tr = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 2, populationSize: 60, maxGenerations: 6 });
      while (!tr.stopped) trainer.step(tr);
      const best = finalchoice.finalBest(tr);
      const good = path.join(dir, 'good.json');
      fs.writeFileSync(
        good,
        JSON.stringify(
          network.toJSON(net, best.genome, {
            sensor: require('../sensor.js').sensorSettings(tr.sensor),
            generation: 5,
          }),
        ),
      );
      const nodeRun = measure.scoreBrain(net, best.genome, [nodeio.loadTrack('oval')]).perTrack[0];
      const input = (file) => page.setFile('#brain-import', file);
      await c.eval(
        "(()=>{const s=document.getElementById('track'); s.value='oval'; s.dispatchEvent(new Event('change'));})()",
      );
      await input(good);
      await c.waitFor("app.session.mode === 'watch' && app.session.watchBrain.meta.generation === 5");
      assert.match(await c.eval("document.getElementById('notice-text').textContent"), /^Imported good\.json/);
      await c.waitFor('app.session.episode.running === 0', 60000);
      const pageRun = await c.eval(
        '({ steps: app.session.episode.steps[0], checkpoints: app.session.episode.checkpoints[0], status: ' +
          'app.session.episode.status[0] })',
      );
      assert.equal(pageRun.steps, nodeRun.steps);
      assert.equal(pageRun.checkpoints, nodeRun.checkpoints);
      const bad = path.join(dir, 'bad.json');
      const broken = JSON.parse(fs.readFileSync(good, 'utf8'));
      broken.genome[4] = 'x';
      fs.writeFileSync(bad, JSON.stringify(broken));
      await input(bad);
      await c.waitFor("document.getElementById('notice-text').textContent.startsWith('bad.json')");
      assert.equal(
        await c.eval("document.getElementById('notice-text').textContent"),
        'bad.json: genome[4]: expected a finite number, got "x"',
      );
      assert.equal(await c.eval("document.getElementById('notice').classList.contains('error')"), true);
      assert.equal(await c.eval('app.session.watchBrain.meta.generation'), 5); // the good brain is still loaded
      // a PPO policy (issue 19) is an ordinary brain: the page drives its mean action as Node does
      const R = ppoRollout.createRunner([nodeio.loadTrack('oval')], { seed: 3 });
      for (let k = 0; k < 15; k++) ppoRollout.iterate(R);
      const policy = Array.from(R.learner.params.subarray(0, net.size));
      const ppoFile = path.join(dir, 'ppo.json');
      const meta = { sensor: require('../sensor.js').sensorSettings(R.sensor), optimizer: 'ppo' };
      fs.writeFileSync(ppoFile, JSON.stringify(network.toJSON(net, policy, meta)));
      const ppoNode = measure.scoreBrain(net, policy, [nodeio.loadTrack('oval')]).perTrack[0];
      assert.ok(ppoNode.checkpoints > 0, 'the policy drives');
      await input(ppoFile);
      await c.waitFor("app.session.mode === 'watch' && app.session.watchBrain.meta.optimizer === 'ppo'");
      await c.waitFor('app.session.episode.running === 0', 60000);
      const ppoPage = await c.eval('[app.session.episode.steps[0], app.session.episode.checkpoints[0]]');
      assert.deepEqual(ppoPage, [ppoNode.steps, ppoNode.checkpoints]);
    },
  );

  await t.test('a corrupt stored brain shows a notice and stays stored until discarded', async () => {
    const key = JSON.stringify(require('../page/storage.js').KEYS.brain);
    await c.eval(
      `localStorage.setItem(${key}, '{"format":"neuroevo-brain","version":1,"shape":[8,10,2],"genome":[1,2]}')`,
    );
    await page.reload();
    assert.match(
      await c.eval("document.getElementById('brain-status').textContent"),
      /unreadable .* genome: expected 112 numbers .* stays stored until you discard it/,
    );
    assert.equal(await c.eval("document.getElementById('brain-load').disabled"), true);
    await c.eval('document.querySelector(\'.speed[data-speed="3"]\').click()');
    await c.waitFor('app.session.trainer.best.genome');
    await c.eval("document.getElementById('brain-save').click()");
    assert.match(await c.eval("document.getElementById('notice-text').textContent"), /discard it before saving/);
    assert.match(await c.eval(`localStorage.getItem(${key})`), /"genome":\[1,2\]/);
    await c.eval("document.getElementById('brain-discard').click()");
    assert.equal(await c.eval(`localStorage.getItem(${key})`), null);
  });

  await t.test('changing the sensor count makes a stored brain visibly unusable, without a crash', async () => {
    await c.eval('document.querySelector(\'.speed[data-speed="3"]\').click()');
    await c.waitFor('app.session.trainer.best.genome');
    await c.eval("document.getElementById('brain-save').click()");
    await c.eval(
      "(()=>{const f=document.getElementById('settings-form'); f.elements.rayCount.value='6'; f.requestSubmit();})()",
    );
    assert.match(
      await c.eval("document.getElementById('brain-status').textContent"),
      /cannot drive: the brain is \[8-10-2\] but the current settings make \[6-10-2\]/,
    );
    assert.equal(await c.eval("document.getElementById('brain-load').disabled"), true);
    assert.equal(await c.eval('app.session.trainer.net.nIn'), 6);
    await c.eval("document.getElementById('settings-reset').click()");
    assert.equal(await c.eval("document.getElementById('brain-load').disabled"), false);
  });

  await t.test('arrow keys drive the manual car, and its readings are shown', async () => {
    await c.eval(
      "(()=>{const s=document.getElementById('track'); s.value='oval'; s.dispatchEvent(new Event('change'));})()",
    );
    await c.key('k', 'KeyK', 'keyDown');
    await c.key('k', 'KeyK', 'keyUp');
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
    await c.waitFor(`app.session.episode.cars.angle[0] > ${p1.angle}`, 10000).catch(() => {}); // held until it turns
    await c.key('w', 'KeyW', 'keyUp');
    await c.key('ArrowLeft', 'ArrowLeft', 'keyUp');
    const p2 = await pose();
    assert.ok(p2.angle > p1.angle, `turned left: ${p1.angle} → ${p2.angle}`);
    await page.frames();
    assert.match(await c.eval("document.getElementById('readings').textContent"), /^ray 1 .* reading/);
    assert.match(
      await c.eval("document.getElementById('hud').textContent"),
      /speed .*\ncheckpoints .*\ntime .*\nviolations/,
    );
  });

  await t.test("a person's driving is recorded and cloned into a brain; the expert can be watched", async () => {
    assert.equal(await c.eval('app.session.mode'), 'manual');
    await c.eval(
      'app.session.demos.inputs.length = 0; app.session.demos.targets.length = 0; ' +
        'define.get("page/session").restart(app.session)',
    );
    await c.eval("document.getElementById('bc-clone').click()");
    assert.match(
      await c.eval("document.getElementById('notice-text').textContent"),
      /^Drive a little longer first: \d+ samples recorded, 200 needed/,
    );
    await c.key('ArrowUp', 'ArrowUp', 'keyDown');
    await c.waitFor('app.session.demos.targets.length >= 2 * 220', 20000);
    await c.key('ArrowUp', 'ArrowUp', 'keyUp');
    // one read of both (the page keeps recording between two reads): 8 readings per control pair
    assert.ok(await c.eval('app.session.demos.inputs.length === app.session.demos.targets.length / 2 * 8'));
    await c.eval("document.getElementById('bc-clone').click()");
    await c.waitFor("app.session.mode === 'watch'", 20000);
    assert.equal(await c.eval('app.session.watchBrain.meta.optimizer'), 'bc');
    assert.match(
      await c.eval("document.getElementById('notice-text').textContent"),
      /^Cloned \d+ samples of your driving/,
    );
    await c.key('e', 'KeyE', 'keyDown');
    await c.key('e', 'KeyE', 'keyUp');
    assert.equal(await c.eval('app.session.mode'), 'expert');
    await c.waitFor('app.session.episode.checkpoints[0] >= 3', 20000); // the expert drives round the oval
  });

  await t.test('a screenshot of the training page is not blank', async () => {
    await c.key('t', 'KeyT', 'keyDown');
    await c.key('t', 'KeyT', 'keyUp');
    assert.equal(await c.eval('app.session.mode'), 'train');
    await c.eval('document.querySelector(\'.speed[data-speed="2"]\').click()');
    await sleep(3000);
    const png = decodePng(await c.screenshot(process.env.SCREENSHOT || null));
    const colours = new Set();
    for (let k = 0; k < png.pixels.length; k += png.channels * 97)
      colours.add((png.pixels[k] << 16) | (png.pixels[k + 1] << 8) | png.pixels[k + 2]);
    assert.ok(png.width >= 800 && png.height >= 500);
    assert.ok(colours.size > 50, `${colours.size} colours`);
  });
});
