'use strict';
// The page's settings panel in a real browser (tests/page.js): a baseline optimizer, and each choice beyond the paper
// (route inputs, the speed input, the throttle as a target speed, emergency braking, backing out, straight or
// turning, brakes that look along the turn) trains in the page as Node trains with the same settings, or is refused
// with a notice, nothing changed, when it needs another.
const assert = require('node:assert/strict');
const nodeio = require('../cli/nodeio.js');
const trainer = require('../trainer.js');
const pageSettings = require('../page/settings.js');
const { pageTest } = require('./page.js');

pageTest('the settings panel in headless Chromium', async (t, page) => {
  const { c } = page;
  await t.test('a baseline optimizer can be chosen in the settings and trains', async () => {
    await c.eval(
      "(() => { const f = document.getElementById('settings-form'); f.elements.optimizer.value = 'cma-es'; " +
        'f.requestSubmit(); })()',
    );
    assert.equal(await c.eval('app.session.trainer.fitness.length'), 18); // CMA-ES's standard λ for 112 genes
    await c.eval('document.querySelector(\'.speed[data-speed="3"]\').click()');
    await c.waitFor('app.session.trainer.generation >= 3', 30000);
    assert.equal(await c.eval('app.worker().running'), false); // baselines fast-forward on the page's thread
    await c.eval("document.getElementById('settings-reset').click()");
    assert.equal(await c.eval('app.session.trainer.fitness.length'), 150);
  });

  await t.test('route inputs (beyond the paper) chosen in the settings train as in Node', async () => {
    await c.eval(
      "(() => { const f = document.getElementById('settings-form'); f.elements.sensorKind.value = 'route'; " +
        'f.requestSubmit(); })()',
    );
    assert.deepEqual(await c.eval('app.session.trainer.net.shape'), [10, 10, 2]);
    assert.equal(await c.eval('app.session.trainer.sensor.route'), true);
    await c.eval('document.querySelector(\'.speed[data-speed="2"]\').click()'); // the page's own loop
    await c.waitFor('app.session.trainer.history.length >= 1', 60000);
    const inPage = await c.eval('app.session.trainer.history[0].best');
    const route = Object.assign({}, pageSettings.DEFAULT_SETTINGS, { sensorKind: 'route' });
    const tr = trainer.createTrainer([nodeio.loadTrack('oval')], pageSettings.trainerOptions(route));
    const node = trainer.step(tr).best;
    assert.ok(Object.is(inPage, node), `page ${inPage} vs node ${node}`);
    // the route on the car's lane (sensor.js routeLane): the same network, the sensor says so
    await c.eval(
      "(() => { const f = document.getElementById('settings-form'); f.elements.sensorKind.value = 'route-lane'; " +
        'f.requestSubmit(); })()',
    );
    assert.deepEqual(await c.eval('app.session.trainer.net.shape'), [10, 10, 2]);
    assert.equal(await c.eval('app.session.trainer.sensor.routeLane'), true);
    // bends read 4 × as strong (sensor.js routeGain)
    await c.eval(
      "(() => { const f = document.getElementById('settings-form'); f.elements.sensorKind.value = 'route-steep'; " +
        'f.requestSubmit(); })()',
    );
    assert.deepEqual(await c.eval('app.session.trainer.net.shape'), [10, 10, 2]);
    assert.equal(await c.eval('app.session.trainer.sensor.routeGain'), 4);
    assert.equal(await c.eval('app.session.trainer.sensor.routeLane'), false);
    // and nearer points, 20 and 90 px ahead (sensor.js routeAheadPx)
    await c.eval(
      "(() => { const f = document.getElementById('settings-form'); f.elements.sensorKind.value = 'route-near'; " +
        'f.requestSubmit(); })()',
    );
    assert.deepEqual(await c.eval('app.session.trainer.net.shape'), [10, 10, 2]);
    assert.deepEqual(await c.eval('Array.from(app.session.trainer.sensor.routeAheadPx)'), [20, 90]);
    assert.equal(await c.eval('app.session.trainer.sensor.routeGain'), 4);
    await c.eval("document.getElementById('settings-reset').click()");
    assert.deepEqual(await c.eval('app.session.trainer.net.shape'), [8, 10, 2]);
    assert.equal(await c.eval('app.session.trainer.sensor.routeLane'), false);
  });

  /** Sets the settings form's `field` to "true" and submits it; generation 1 in the page (at 16×)
   * must be Node's with those settings. Resolves to that best fitness. */
  const trainsAsNode = async (field) => {
    await c.eval(
      `(() => { const f = document.getElementById('settings-form'); f.elements.${field}.value = 'true'; ` +
        'f.requestSubmit(); })()',
    );
    await c.eval('document.querySelector(\'.speed[data-speed="2"]\').click()');
    await c.waitFor('app.session.trainer.history.length >= 1', 60000);
    const inPage = await c.eval('app.session.trainer.history[0].best');
    const chosen = Object.assign({}, pageSettings.DEFAULT_SETTINGS, { [field]: true });
    const tr = trainer.createTrainer([nodeio.loadTrack('oval')], pageSettings.trainerOptions(chosen));
    const node = trainer.step(tr).best;
    assert.ok(Object.is(inPage, node), `page ${inPage} vs node ${node}`);
    return node;
  };

  await t.test('the speed input (beyond the paper) chosen in the settings trains as in Node', async () => {
    await trainsAsNode('speedInput');
    assert.deepEqual(await c.eval('app.session.trainer.net.shape'), [9, 10, 2]);
    assert.equal(await c.eval('app.session.trainer.sensor.speed'), true);
    await c.eval("document.getElementById('settings-reset').click()");
    assert.deepEqual(await c.eval('app.session.trainer.net.shape'), [8, 10, 2]);
    assert.equal(await c.eval("document.getElementById('settings-form').elements.speedInput.value"), 'false');
  });

  const sameShape = [
    ['cruise', 'the throttle as a target speed'],
    ['emergencyBrake', 'emergency braking'],
  ];
  for (const [field, what] of sameShape) {
    await t.test(`${what} (beyond the paper), chosen in the settings, trains as in Node`, async () => {
      const node = await trainsAsNode(field);
      assert.deepEqual(await c.eval('app.session.trainer.net.shape'), [8, 10, 2]);
      assert.equal(await c.eval(`app.session.trainer.sensor.${field}`), true);
      const paper = trainer.step(trainer.createTrainer([nodeio.loadTrack('oval')], pageSettings.trainerOptions(
        pageSettings.DEFAULT_SETTINGS))).best;
      assert.ok(!Object.is(paper, node), 'the paper\'s setting trains otherwise');
      await c.eval("document.getElementById('settings-reset').click()");
      assert.equal(await c.eval(`app.session.trainer.sensor.${field}`), false);
      assert.equal(await c.eval(`document.getElementById('settings-form').elements.${field}.value`), 'false');
    });
  }

  // each with what it needs: given all but the last of them it is refused, naming that one
  const NEEDS = {
    backOut: ['emergencyBrake'],
    brakeArc: ['emergencyBrake'],
    backOutTurn: ['emergencyBrake', 'backOut'],
  };
  for (const [field, needs] of Object.entries(NEEDS)) {
    const need = needs[needs.length - 1];
    const others = Object.fromEntries(needs.slice(0, -1).map((k) => [k, 'true']));
    await t.test(`${field} (beyond the paper): refused with a notice without ${need}, kept with it`, async () => {
      const submit = (fields) =>
        c.eval(
          "(() => { const f = document.getElementById('settings-form'); " +
            Object.entries(fields).map(([k, v]) => `f.elements.${k}.value = '${v}'; `).join('') +
            'f.requestSubmit(); })()',
        );
      await submit({ ...others, [field]: 'true' });
      await c.waitFor(`document.getElementById('notice-text').textContent.includes('${field}')`);
      const notice = await c.eval("document.getElementById('notice-text').textContent");
      assert.match(notice, new RegExp(`needs sensor\\.${need}`));
      assert.equal(await c.eval(`app.session.trainer.sensor.${field}`), false, 'nothing changed');
      await submit({ ...others, [field]: 'true', [need]: 'true' });
      assert.equal(await c.eval(`app.session.trainer.sensor.${field}`), true);
      for (const k of needs) assert.equal(await c.eval(`app.session.trainer.sensor.${k}`), true);
      await c.eval("document.getElementById('settings-reset').click()");
      assert.equal(await c.eval(`app.session.trainer.sensor.${field}`), false);
      assert.equal(await c.eval(`document.getElementById('settings-form').elements.${field}.value`), 'false');
    });
  }

});
