/* page/brainui.js — the page's stored brain and population: what is stored and whether it can drive
 * with the current settings, save / discard / export the best brain, import a brain file (chosen
 * or dropped), and save / resume / discard a whole population. Browser-only wiring like main.js
 * (which hands it the session and its helpers); the formats and checks are storage.js and
 * network.js, and a bad file or entry changes nothing and says why.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/brainui', [], function () {
  'use strict';

  /** o: { S, Session, storage, network, store, $, notify, guarded, watch (brain), fillSettings (), onResume () }. */
  function attach(o) {
    const { S, Session, storage, network, store, $, notify, guarded } = o;

    function brainSummary(b) {
      const m = b.meta;
      const s = m.sensor || {};
      const parts = [`[${b.net.shape.join('-')}]`];
      if (s.rayCount) parts.push(`${s.rayCount} rays × ${s.rayLengthPx} px`);
      if (m.generation !== undefined) parts.push(`generation ${m.generation + 1}`);
      if (m.tracks) parts.push(`trained on ${m.tracks.join(', ')}`);
      return parts.join(', ');
    }

    /** Reads the stored brain; says what it is, and disables Load when it cannot drive. */
    function refreshStored() {
      if (!store) {
        $('brain-status').textContent = 'This browser gives the page no localStorage: saving is off.';
        return null;
      }
      const r = storage.readBrain(store);
      let usable = null;
      if (r.status === 'none') $('brain-status').textContent = 'Stored brain: none';
      else if (r.status === 'corrupt')
        $('brain-status').textContent = `Stored brain unreadable — ${r.error}. It stays stored until you discard it.`;
      else {
        const why = storage.incompatibility(r.brain, Session.shapeOf(S.settings), Session.sensorOf(S.settings));
        $('brain-status').textContent = why
          ? `Stored brain ${brainSummary(r.brain)} cannot drive: ${why}. Change the settings back, or discard it.`
          : `Stored brain: ${brainSummary(r.brain)}`;
        if (!why) usable = r.brain;
      }
      $('brain-load').disabled = !usable;
      $('mode-watch').disabled = !usable;
      const p = storage.readPopulation(store);
      $('population-status').textContent =
        p.status === 'none'
          ? 'Stored population: none'
          : p.status === 'corrupt'
            ? `Stored population unreadable — ${p.error}. It stays stored until you discard it.`
            : `Stored population: generation ${p.record.generation + 1} on ${p.record.track}, ${p.record.population.length / network.createNetwork(p.record.shape).size} cars`;
      $('pop-resume').disabled = p.status !== 'ok';
      return usable;
    }

    const actions = {
      save: () => {
        const b = Session.bestBrain(S);
        if (!b) throw new Error('No brain yet: the first generation has not finished.');
        storage.saveBrain(store, Object.assign(b, { savedAt: new Date().toISOString(), track: S.trackName }));
        refreshStored();
        notify('Best brain saved in this browser.');
      },
      discard: () => {
        storage.discardBrain(store);
        refreshStored();
        notify('Stored brain discarded.');
      },
      exportBrain: () => {
        const b = Session.bestBrain(S);
        if (!b) throw new Error('No brain yet: the first generation has not finished.');
        const url = URL.createObjectURL(new Blob([JSON.stringify(b, null, 1)], { type: 'application/json' }));
        const a = document.createElement('a');
        a.href = url;
        a.download = `brain-${S.trackName}-gen${(b.generation || 0) + 1}.json`;
        document.body.appendChild(a);
        a.click();
        a.remove();
        setTimeout(() => URL.revokeObjectURL(url), 1000);
      },
      popSave: () => {
        if (S.mode !== 'train') throw new Error('Switch to training to save its population.');
        storage.savePopulation(store, storage.populationRecord(S.trainer, S.settings, S.trackName));
        refreshStored();
        notify(`Population of generation ${S.trainer.generation + 1} saved.`);
      },
      popResume: () => {
        const p = storage.readPopulation(store);
        if (p.status !== 'ok') throw new Error(p.error || 'No stored population.');
        Session.resumePopulation(S, p.record);
        $('track').value = S.trackName;
        o.fillSettings();
        o.onResume();
        notify(`Resumed at generation ${S.trainer.generation + 1}.`);
      },
      popDiscard: () => {
        storage.discardPopulation(store);
        refreshStored();
      },
    };

    /** A brain file chosen or dropped by the user: validated, checked against the settings, then
     * watched. A bad file changes nothing and says why. */
    function importFile(file) {
      const reader = new FileReader();
      reader.onload = guarded(() => {
        let obj;
        try {
          obj = JSON.parse(reader.result);
        } catch (e) {
          throw new Error(`${file.name}: (file): not valid JSON: ${e.message}`);
        }
        const brain = network.fromJSON(obj, file.name);
        const why = storage.incompatibility(brain, Session.shapeOf(S.settings), Session.sensorOf(S.settings));
        if (why) throw new Error(`${file.name}: ${why}.`);
        o.watch(brain);
        notify(`Imported ${file.name}: ${brainSummary(brain)}. Save it to keep it.`, false, true);
      });
      reader.onerror = () => notify(`${file.name}: could not be read`, true);
      reader.readAsText(file);
    }

    return { actions, refreshStored, importFile, brainSummary };
  }

  return { attach };
});
