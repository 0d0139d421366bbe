'use strict';
// Open streets and the real race in a real browser (tests/page.js): the route rebuilt with its side
// streets open, the followed car's plan drawn, and a real race of the route-aware racers run to
// its end (issue 17).
const assert = require('node:assert/strict');
const { pageTest } = require('./page.js');
const trainer = require('../trainer.js');
const nodeio = require('../cli/nodeio.js');
const pageSettings = require('../page/settings.js');

const pickTrack = (name) =>
  `(()=>{const s=document.getElementById('track'); s.value='${name}'; s.dispatchEvent(new Event('change'));})()`;

pageTest('open streets and the real race in the page', async (t, page) => {
  const { c } = page;
  await t.test('open streets: the route rebuilt without barriers, the car followed with its plan', async () => {
    await c.eval(pickTrack('helsinki'));
    await c.eval("document.getElementById('route-open').click()");
    assert.match(await c.eval('app.session.trackName'), /^helsinki-r\d+-open$/);
    assert.equal(await c.eval('app.session.road.nav !== null'), true);
    assert.equal(await c.eval('app.session.road.segKind.some((k) => k === 2)'), false, 'no barriers');
    await c.key('e', 'KeyE', 'keyDown'); // watch the expert drive it
    await c.key('e', 'KeyE', 'keyUp');
    await page.frames(10);
    const plan = await c.eval(
      '(() => { const p = app.plan(); return p && { n: p.xs.length, x: p.xs[p.xs.length - 1], ' +
        'y: p.ys[p.ys.length - 1] }; })()',
    );
    assert.ok(plan && plan.n > 2, `the plan is drawn: ${JSON.stringify(plan)}`);
    const to = await c.eval('app.session.road.city.g.nodes[app.session.road.nav.to]');
    assert.ok(Math.hypot(plan.x - to[0], plan.y - to[1]) < 1e-6, 'it ends at the destination');
    assert.match(await c.eval("document.getElementById('hud').textContent"), /wrong turns {2}0/);
    await c.eval("document.getElementById('route-open').click()");
    assert.match(await c.eval('app.session.trackName'), /^helsinki-r\d+$/, 'unticked: the corridor again');
    assert.equal(await c.eval('app.session.road.nav'), null);
    await c.eval("document.getElementById('route-yield').click()");
    assert.match(await c.eval('app.session.trackName'), /^helsinki-r\d+-y$/, 'traffic that yields: the -y route');
    const kinds = await c.eval('[...new Set(app.session.road.source.traffic.map((v) => v.behaviour))]');
    assert.deepEqual(kinds, ['yield']);
    await c.eval("document.getElementById('route-yield').click()");
    assert.match(await c.eval('app.session.trackName'), /^helsinki-r\d+$/, 'unticked: the classic traffic again');
  });

  await t.test('a route-aware driver trained on open streets in the page: generation 1 as in Node', async () => {
    await c.key('t', 'KeyT', 'keyDown');
    await c.key('t', 'KeyT', 'keyUp');
    await c.eval("document.getElementById('route-open').click()");
    await c.eval(
      "(() => { const f = document.getElementById('settings-form'); f.elements.sensorKind.value = 'route'; " +
        'f.requestSubmit(); })()',
    );
    const name = await c.eval('app.session.trackName');
    assert.match(name, /-open$/);
    assert.deepEqual(await c.eval('app.session.trainer.net.shape'), [10, 10, 2]);
    await c.eval('document.querySelector(\'.speed[data-speed="2"]\').click()'); // 16×, the page's own loop
    await c.waitFor('app.session.trainer.history.length >= 1', 120000);
    const inPage = await c.eval('app.session.trainer.history[0].best');
    const route = Object.assign({}, pageSettings.DEFAULT_SETTINGS, { sensorKind: 'route' });
    const tr = trainer.createTrainer([nodeio.loadTrack(name)], pageSettings.trainerOptions(route));
    const node = trainer.step(tr).best;
    assert.ok(Object.is(inPage, node), `page ${inPage} vs node ${node}`);
    await c.eval('document.querySelector(\'.speed[data-speed="1"]\').click()');
    await c.eval("document.getElementById('settings-reset').click()");
    await c.eval("document.getElementById('route-open').click()");
  });

  await t.test('a real race: the route-aware racers join, are solid, and the race is run to its end', async () => {
    await c.eval("document.getElementById('route-open').click()");
    await c.key('t', 'KeyT', 'keyDown');
    await c.key('t', 'KeyT', 'keyUp');
    await c.eval("document.getElementById('race-open').click()");
    await c.eval("if (app.camera.mode !== 'whole') document.getElementById('view').click()");
    await page.frames();
    const at = await c.eval(
      `(() => { const cv = document.getElementById('scene'), r = cv.getBoundingClientRect(), rd = app.session.road, ` +
        `v = define.get('draw/render').fitView(rd, r.width, r.height), p = rd.city.g.nodes[rd.nav.to]; ` +
        `return [r.left + r.width / 2 + (p[0] - v.x) * v.zoom, r.top + r.height / 2 + (p[1] - v.y) * v.zoom]; })()`,
    );
    await page.clickScreen(at[0], at[1]);
    await c.waitFor("document.getElementById('notice-text').textContent.startsWith('Destination:')");
    const ticked = await c.eval("[...document.querySelectorAll('#race-racers input:checked')].map((i) => i.value)");
    const routeBrains = await c.eval('window.ROUTE_BRAINS.length');
    const firstTicked = ['you'].concat(Array.from({ length: routeBrains }, (_, k) => `route${k}`));
    const why = 'you and the shipped route-aware brains; the city brains, which drive corridors, not';
    assert.deepEqual(ticked, firstTicked, why);
    const offered = await c.eval("[...document.querySelectorAll('#race-racers label')].map((l) => l.textContent)");
    assert.ok(offered.some((l) => /corridor driver: does not know the way/.test(l)), `offered: ${offered}`);
    await c.eval("document.querySelectorAll('#race-racers input[value^=\"corridor\"]').forEach((i) => i.click())");
    const shipped = await c.eval('window.DEMO_BRAINS.length + window.ROUTE_BRAINS.length');
    await c.eval("document.querySelector('#race-racers input[value=\"you\"]').click()"); // the brains race alone
    await c.eval("document.getElementById('race-start').click()");
    const r = await c.eval('({ open: app.session.race.options.open, solid: app.session.race.ep.world.peerSolid, ' +
      'nIn: app.session.race.ep.net.nIn, grid: app.session.race.grid.length })');
    assert.deepEqual(r, { open: true, solid: 1, nIn: 10, grid: shipped });
    // each racer senses with the fan and reads the route points in its brain file, and brakes as it says: the shipped
    // route-aware ones look 20 and 90 px ahead and brake, the city brains neither
    const degrees = '.map((s) => Math.round((s.raySpreadRad * 180) / Math.PI))';
    const fans = await c.eval(`app.session.race.ep.carSensors${degrees}`);
    const want = await c.eval('window.DEMO_BRAINS.concat(window.ROUTE_BRAINS).map((b) => ' +
      'Math.round(((b.sensor.raySpreadRad === undefined ? Math.PI : b.sensor.raySpreadRad) * 180) / Math.PI))');
    assert.deepEqual(fans, want);
    const points = await c.eval('app.session.race.ep.carSensors.map((s) => Array.from(s.routeAheadPx).join(","))');
    const wantPoints = await c.eval('window.DEMO_BRAINS.concat(window.ROUTE_BRAINS).map((b) => ' +
      '(b.sensor.routeAheadPx || [60, 180]).join(","))');
    assert.deepEqual(points, wantPoints);
    assert.ok(wantPoints.includes('20,90') && wantPoints.includes('60,180'), `both look-aheads race: ${wantPoints}`);
    const brakes = await c.eval('app.session.race.ep.carSensors.map((s) => s.emergencyBrake)');
    assert.deepEqual(brakes, wantPoints.map((p) => p === '20,90'));
    await c.key('3', 'Digit3', 'keyDown'); // 16×
    await c.key('3', 'Digit3', 'keyUp');
    await c.waitFor('app.session.race.state === "done"', 120000);
    // the panel (and its table) follows a few times a second
    const over = '![...document.querySelectorAll("#race-table tr")].some((tr) => /running/.test(tr.textContent))';
    await c.waitFor(over, 5000);
    const rows = await c.eval('[...document.querySelectorAll("#race-table tr")].map((tr) => tr.textContent)');
    assert.equal(rows.length, shipped + 1);
    assert.ok(rows.slice(1).every((x) => !/running/.test(x)), `every racer's race is over: ${rows}`);
    await c.key('1', 'Digit1', 'keyDown');
    await c.key('1', 'Digit1', 'keyUp');
    await c.eval("document.getElementById('race-open').click()");
    await c.eval("document.getElementById('route-open').click()");
  });
});
