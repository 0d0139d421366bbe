'use strict';
// Race mode and the 3D view in a real browser (tests/page.js): WebGL 2 missing and present, a race clicked on Helsinki,
// driven, drawn in 3D and replayed.
const assert = require('node:assert/strict');
const { pageTest, sleep } = require('./page.js');

pageTest('race mode and the 3D view in the page', async (t, page) => {
  const { c } = page;
  await t.test(
    'the 3D view: without WebGL 2 a clear notice and the 2D view stays; with it, chase and first-person ' +
      'frames are drawn',
    async () => {
      await c.eval(
        "(()=>{const s=document.getElementById('track'); s.value='kamppi'; s.dispatchEvent(new Event('change'));})()",
      );
      await c.eval(
        "window.__getContext = HTMLCanvasElement.prototype.getContext; HTMLCanvasElement.prototype.getContext = " +
          "function (k, o) { return k === 'webgl2' ? null : window.__getContext.call(this, k, o); }",
      );
      await c.eval("document.getElementById('view3d').click()");
      assert.match(
        await c.eval("document.getElementById('notice-text').textContent"),
        /^No 3D view: the 3D view needs WebGL 2, which this browser does not offer here\. The 2D view stays\.$/,
      );
      assert.equal(await c.eval('app.view3d()'), null);
      assert.equal(await c.eval("document.getElementById('scene3d').hidden"), true);
      await c.eval('HTMLCanvasElement.prototype.getContext = window.__getContext');
      await c.key('c', 'KeyC', 'keyDown');
      await c.key('c', 'KeyC', 'keyUp');
      assert.equal(await c.eval('app.view3d()'), 'chase');
      await c.waitFor('app.perf.triangles > 5000', 15000).catch(() => {});
      assert.ok((await c.eval('app.perf.triangles')) > 5000, 'road, kerbs, buildings and cars are drawn');
      await page.frames();
      assert.ok((await page.colours()) > 40, 'the chase view is not blank');
      // dynamic resolution, wired: a controller told that every frame is slow lowers the backing
      // store to its minimum; unticking "auto 3D resolution" draws full size again
      const size =
        "(() => { const cv = document.getElementById('scene3d'); return [cv.width, Math.round(cv.clientWidth * " +
          "devicePixelRatio)]; })()";
      await c.eval(
        'app.res3d.o = Object.assign({}, app.res3d.o, { slowMs: 0, fastMs: -1, windowFrames: 2, gapMs: Infinity })',
      );
      await c.waitFor(`app.res3d.scale === ${require('../draw/resolution.js').DEFAULTS.minScale}`, 20000);
      await page.frames();
      const low = await c.eval(size);
      assert.ok(Math.abs(low[0] - low[1] * 0.5) <= 1, `drawn at half the width: ${low}`);
      await c.eval("document.getElementById('res3d-auto').click()");
      await page.frames();
      const full = await c.eval(size);
      assert.equal(full[0], full[1], 'unticked: full resolution');
      assert.equal(await c.eval('app.res3d.scale'), 1);
      await c.eval(
        "document.getElementById('res3d-auto').click(); app.res3d.o = define.get('draw/resolution').DEFAULTS",
      );
      await c.key('c', 'KeyC', 'keyDown');
      await c.key('c', 'KeyC', 'keyUp');
      assert.equal(await c.eval('app.view3d()'), 'first');
      await page.frames();
      assert.ok((await page.colours()) > 20, 'the first-person view is not blank');
      await c.key('c', 'KeyC', 'keyDown');
      await c.key('c', 'KeyC', 'keyUp');
      assert.equal(await c.eval('app.view3d()'), null);
      assert.equal(await c.eval("document.getElementById('scene').style.visibility"), '');
    },
  );

  await t.test(
    'a race on Helsinki: click a destination, race the evolved city brains and yourself, in 2D and 3D, and replay it',
    async () => {
      await c.eval(
        "(()=>{const s=document.getElementById('track'); s.value='helsinki'; s.dispatchEvent(new Event('change'));})()",
      );
      await c.eval("if (app.camera.mode !== 'whole') document.getElementById('view').click()");
      await page.frames();
      const target = await c.eval('app.session.road.city.route.nodes[app.session.road.city.route.nodes.length - 1]');
      const at = await c.eval(
        `(() => { const cv = document.getElementById('scene'), r = cv.getBoundingClientRect(), v = ` +
          `define.get('draw/render').fitView(app.session.road, r.width, r.height), p = ` +
          `app.session.road.city.g.nodes[${target}]; return [r.left + r.width / 2 + (p[0] - v.x) * v.zoom, r.top + ` +
          `r.height / 2 + (p[1] - v.y) * v.zoom]; })()`,
      );
      await page.clickScreen(at[0], at[1]);
      await c.waitFor("document.getElementById('notice-text').textContent.startsWith('Destination:')");
      const racers = await c.eval("[...document.querySelectorAll('#race-racers input:checked')].length");
      assert.equal(
        racers,
        1 + (await c.eval('window.DEMO_BRAINS.length')),
        'you and every shipped city brain are ticked',
      );
      await c.eval("document.getElementById('race-start').click()");
      assert.equal(await c.eval('app.session.mode'), 'race');
      assert.equal(await c.eval("document.getElementById('countdown').textContent"), '3');
      await c.waitFor('app.session.race.state === "racing"', 10000);
      await c.key('ArrowUp', 'ArrowUp', 'keyDown');
      await sleep(1000);
      await c.waitFor('app.session.race.ep.progress[0] > 0', 15000).catch(() => {}); // (a slow machine takes longer)
      await c.key('ArrowUp', 'ArrowUp', 'keyUp');
      const r = await c.eval(
        '({ you: app.session.race.ep.progress[0], step: app.session.race.step, rows: ' +
          'document.querySelectorAll("#race-table tr").length, hud: document.getElementById("hud").textContent })',
      );
      assert.ok(r.you > 0, 'the person drove with the arrow keys');
      assert.equal(r.rows, racers + 1);
      assert.equal(r.hud.split('\n').length, racers + 1);
      await c.key('c', 'KeyC', 'keyDown');
      await c.key('c', 'KeyC', 'keyUp');
      await page.frames();
      assert.ok((await page.colours()) > 40, 'the race in 3D is not blank');
      await c.key('c', 'KeyC', 'keyDown');
      await c.key('c', 'KeyC', 'keyUp');
      await c.key('c', 'KeyC', 'keyDown');
      await c.key('c', 'KeyC', 'keyUp');
      await c.eval("document.getElementById('pause').click()"); // stop the race where it is, and replay it
      const recorded = await c.eval('app.session.race.inputs.slice()');
      assert.ok(recorded.includes(1), 'the throttle was recorded');
      await c.eval("document.getElementById('race-replay').click()");
      assert.ok(await c.eval('!!app.session.race.replayOf'));
      await c.waitFor(`app.session.race.inputs.length >= ${recorded.length}`, 60000);
      assert.deepEqual(
        await c.eval(`app.session.race.inputs.slice(0, ${recorded.length})`),
        recorded,
        'the replay drives the recorded controls',
      );
      await c.key('t', 'KeyT', 'keyDown');
      await c.key('t', 'KeyT', 'keyUp');
      assert.equal(await c.eval('app.session.mode'), 'train');
    },
  );

  await t.test('the editor leaves the race behind; the adversary level and the heat map follow the route', async () => {
    await c.eval("document.getElementById('race-start').click()"); // the destination picked above
    assert.equal(await c.eval('app.session.mode'), 'race');
    await c.eval("document.getElementById('mode-edit').click()");
    assert.equal(await c.eval('app.session.mode'), 'train', 'no race under the drawing');
    await page.frames();
    assert.equal(await c.eval("document.getElementById('race-section').hidden"), true);
    await c.eval("document.getElementById('editor-close').click()");
    assert.equal(await c.eval("document.getElementById('heat-on').checked"), true, 'heat map on for a city map');
    await c.eval("(() => { const s = document.getElementById('route-adv'); s.value = '2'; " +
      "s.dispatchEvent(new Event('change')); })()");
    assert.match(await c.eval('app.session.trackName'), /^helsinki-r\d+-a2$/, 'the level applies at once');
    assert.ok((await c.eval('app.session.episode.adversaries.per')) > 0, 'adversaries on the route driven now');
    await c.eval(
      "(()=>{const s=document.getElementById('track'); s.value='kamppi'; s.dispatchEvent(new Event('change'));})()",
    );
    await page.frames();
    assert.equal(await c.eval("document.getElementById('route-adv').value"), '0', 'no level carried to another map');
    await c.eval(
      "(()=>{const s=document.getElementById('track'); s.value='oval'; s.dispatchEvent(new Event('change'));})()",
    );
    await page.frames();
    assert.equal(await c.eval("document.getElementById('heat-on').checked"), false, 'off on a circuit');
  });
});
