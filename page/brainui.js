/* page/brainui.js — the page's stored brain and population: what is stored and whether it can drive
 * with the current settings, save / discard / export the best brain, import a brain file (chosen
 * or dropped), and save / resume / discard a whole population. Browser-only; the formats and
 * checks are page/storage.js and network.js, and a bad file or entry changes nothing and says why.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/brainui', [
  'formats/datafile',
  'page/dom',
  'page/session',
  'page/sessionbrains',
  'page/settings',
  'page/storage',
  'network',
], function (datafile, dom, session, sessionbrains, settings, storage, network) {
  'use strict';

  const $ = dom.$;
  const NO_BRAIN = 'No brain yet: the first generation has not finished.';

  /** store: localStorage or null. hooks: watch (brain) — drive it alone; onResume () — after a
   * stored population took over (settings form, track, camera and chart follow); onTrainFrom () —
   * after training from a brain began (camera and chart follow). */
  function attach(S, store, notices, hooks) {
    const ui = { S, store, notices, hooks };
    const actions = {
      watchStored: () => watchStored(ui),
      save: () => save(ui),
      discard: () => {
        storage.discardBrain(store);
        refreshStored(ui);
        notices.notify('Stored brain discarded.');
      },
      exportBrain: () => exportBrain(S),
      trainFrom: () => trainFrom(ui),
      popSave: () => popSave(ui),
      popResume: () => popResume(ui),
      popDiscard: () => {
        storage.discardPopulation(store);
        refreshStored(ui);
      },
    };
    const buttons = {
      'mode-watch': actions.watchStored,
      'brain-load': actions.watchStored,
      'brain-save': actions.save,
      'quick-save': actions.save,
      'brain-discard': actions.discard,
      'brain-export': actions.exportBrain,
      'brain-train': actions.trainFrom,
      'pop-save': actions.popSave,
      'pop-resume': actions.popResume,
      'pop-discard': actions.popDiscard,
    };
    for (const [id, fn] of Object.entries(buttons)) dom.on(id, 'click', notices.guarded(fn));
    const importFile = (file) => importBrain(ui, file);
    dom.on('brain-import', 'change', (e) => {
      if (e.target.files[0]) importFile(e.target.files[0]);
      e.target.value = '';
    });
    return { actions, refreshStored: () => refreshStored(ui), importFile, brainSummary };
  }

  /** One line on a brain: shape, sensor, generation, training tracks. */
  function brainSummary(b) {
    const m = b.meta;
    const s = m.sensor || {};
    const parts = [`[${b.net.shape.join('-')}]`];
    if (s.rayCount) parts.push(`${s.rayCount}${s.split ? ' split' : ''} rays × ${s.rayLengthPx} px`);
    if (s.route) parts.push('+ the route ahead');
    if (s.speed) parts.push('+ its own speed');
    if (m.generation !== undefined) parts.push(`generation ${m.generation + 1}`);
    if (m.tracks) parts.push(`trained on ${m.tracks.join(', ')}`);
    return parts.join(', ');
  }

  /** Reads the stored brain and population; says what they are, and disables Load and Resume
   * when they cannot be used. Returns the stored brain when it can drive, else null. */
  function refreshStored(ui) {
    const { S, store } = ui;
    if (!store) {
      $('brain-status').textContent = 'This browser gives the page no localStorage: saving is off.';
      return null;
    }
    const r = storage.readBrain(store);
    let usable = null;
    if (r.status === 'none') $('brain-status').textContent = 'Stored brain: none';
    else if (r.status === 'corrupt') {
      $('brain-status').textContent = `Stored brain unreadable — ${r.error}. It stays stored until you discard it.`;
    } else {
      const why = storage.incompatibility(r.brain, settings.shapeOf(S.settings), settings.sensorOf(S.settings));
      $('brain-status').textContent = why
        ? `Stored brain ${brainSummary(r.brain)} cannot drive: ${why}. Change the settings back, or discard it.`
        : `Stored brain: ${brainSummary(r.brain)}`;
      if (!why) usable = r.brain;
    }
    $('brain-load').disabled = !usable;
    $('mode-watch').disabled = !usable;
    const p = storage.readPopulation(store);
    $('population-status').textContent = populationText(p);
    $('pop-resume').disabled = p.status !== 'ok';
    return usable;
  }

  function populationText(p) {
    if (p.status === 'none') return 'Stored population: none';
    if (p.status === 'corrupt') {
      return `Stored population unreadable — ${p.error}. It stays stored until you discard it.`;
    }
    const cars = p.record.population.length / network.createNetwork(p.record.shape).size;
    return `Stored population: generation ${p.record.generation + 1} on ${p.record.track}, ${cars} cars`;
  }

  /** Drives the stored brain alone on this track (B). */
  function watchStored(ui) {
    const b = refreshStored(ui);
    if (!b) throw new Error($('brain-status').textContent);
    ui.hooks.watch(b, 'stored');
  }

  /** Training from a brain: the one being watched (stored or imported), else the stored one. */
  function trainFrom(ui) {
    const S = ui.S;
    const brain = S.mode === 'watch' ? S.watchBrain : refreshStored(ui);
    if (!brain) throw new Error(`No brain to train from: ${$('brain-status').textContent}`);
    const why = storage.incompatibility(brain, settings.shapeOf(S.settings), settings.sensorOf(S.settings));
    if (why) throw new Error(`This brain cannot be trained with the current settings: ${why}.`);
    const label = brainSummary(brain);
    sessionbrains.trainFrom(S, brain, label);
    ui.hooks.onTrainFrom();
    const how = 'car 0 drives it unchanged, the other cars are perturbed copies';
    ui.notices.notify(`Training from the brain ${label}: ${how}. Train starts from random weights again.`);
  }

  function save(ui) {
    const b = sessionbrains.bestBrain(ui.S);
    if (!b) throw new Error(NO_BRAIN);
    storage.saveBrain(ui.store, Object.assign(b, { savedAt: new Date().toISOString(), track: ui.S.trackName }));
    refreshStored(ui);
    ui.notices.notify('Best brain saved in this browser.');
  }

  function exportBrain(S) {
    const b = sessionbrains.bestBrain(S);
    if (!b) throw new Error(NO_BRAIN);
    dom.download(`brain-${S.trackName}-gen${(b.generation || 0) + 1}.json`, JSON.stringify(b, null, 1));
  }

  function popSave(ui) {
    const S = ui.S;
    if (S.mode !== 'train') throw new Error('Switch to training to save its population.');
    storage.savePopulation(ui.store, storage.populationRecord(S.trainer, S.settings, S.trackName));
    refreshStored(ui);
    ui.notices.notify(`Population of generation ${S.trainer.generation + 1} saved.`);
  }

  function popResume(ui) {
    const p = storage.readPopulation(ui.store);
    if (p.status !== 'ok') throw new Error(p.error || 'No stored population.');
    sessionbrains.resumePopulation(ui.S, p.record);
    ui.hooks.onResume();
    ui.notices.notify(`Resumed at generation ${ui.S.trainer.generation + 1}.`);
  }

  /** A brain file chosen or dropped by the user: validated, checked against the settings, then
   * watched. A bad file changes nothing and says why. */
  function importBrain(ui, file) {
    const S = ui.S;
    const adopt = ui.notices.guarded((text) => {
      const brain = network.fromJSON(datafile.parseJSON(text, file.name, network.BrainError), file.name);
      const why = storage.incompatibility(brain, settings.shapeOf(S.settings), settings.sensorOf(S.settings));
      if (why) throw new Error(`${file.name}: ${why}.`);
      const summary = brainSummary(brain); // everything that can fail comes before the switch
      ui.hooks.watch(brain, file.name);
      ui.notices.notify(`Imported ${file.name}: ${summary}. Save it to keep it.`, false, true);
    });
    const failed = (e) => ui.notices.notify(e.fileName ? e.message : `${file.name}: could not be read`, true);
    dom.readText(file, network.BrainError).then(adopt, failed);
  }

  return { attach, brainSummary };
});
