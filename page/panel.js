/* page/panel.js — the words and numbers the page shows about what runs: the mode, the generation
 * and fitness statistics, speed and frame times, the HUD over the scene (the followed car's
 * speed, checkpoints, status, street) and its ray readings; then each UI part's own section.
 * Reads state only. Browser-only.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/panel', [
  'page/dom',
  'simulation',
], function (dom, simulation) {
  'use strict';

  const $ = dom.$;
  const STATUS_TEXT = Object.freeze({
    [simulation.STATUS.RUNNING]: 'driving',
    [simulation.STATUS.FINISHED]: 'finished',
    [simulation.STATUS.CRASHED]: 'crashed',
    [simulation.STATUS.OFFROAD]: 'off-road',
    [simulation.STATUS.TIMEOUT]: 'timed out',
  });
  const MODE_TEXT = Object.freeze({
    watch: 'watching the brain',
    manual: 'you drive',
    expert: 'the expert drives',
    race: 'race',
  });
  const STEPS_PER_S = 60; // the simulation's fixed timestep

  const SEEN_KEY = 'neuroevo-drive.seen.v1'; // localStorage: the start-here line was dismissed

  /** parts: { cam, perf, pic, worker, city, racing, editor }; notices shows the session's news;
   * store (localStorage or null) remembers that the first visit's start-here line was hidden. */
  function createPanel(S, parts, notices, store) {
    startHere(store);
    return { S, parts, notices };
  }

  /** The first visit's one line on what is happening and what to try first, until hidden; it is
   * about the first track, so picking another hides it for the visit (not for good). */
  function startHere(store) {
    let seen = false;
    try {
      seen = !!(store && store.getItem(SEEN_KEY));
    } catch (e) {
      seen = false; // a store that cannot be read: show the line
    }
    $('start-here').hidden = seen;
    dom.on('track', 'change', () => {
      $('start-here').hidden = true;
    });
    dom.on('start-close', 'click', () => {
      $('start-here').hidden = true;
      try {
        if (store) store.setItem(SEEN_KEY, '1');
      } catch (e) {
        // a full or refused store: the line is hidden for this visit only
      }
    });
  }

  function update(panel) {
    const { S, parts } = panel;
    if (S.notice) {
      panel.notices.notify(S.notice, false, true); // the session's own news (e.g. a stopped run)
      S.notice = '';
    }
    const training = S.mode === 'train' ? `training (${S.settings.optimizer})` : '';
    const watched = S.mode === 'watch' && S.watchSource !== 'stored' ? ` (${S.watchSource})` : '';
    const from = training && S.initFrom ? ' from a brain' : '';
    $('mode-label').textContent = (training || MODE_TEXT[S.mode]) + from + watched + (S.paused ? ' · paused' : '');
    const demos = S.demos.targets.length / 2;
    $('demo-count').textContent = demos ? `${demos} samples of your driving` : 'no driving recorded';
    $('pause').textContent = S.paused ? 'Resume' : 'Pause';
    $('view').textContent = parts.cam.mode === 'whole' ? 'Follow car' : 'Whole track';
    document.querySelectorAll('.speed').forEach((b) => {
      const realTime = S.mode === 'manual'; // a person drives at 1×, whatever is chosen
      b.setAttribute('aria-pressed', String(Number(b.dataset.speed) === (realTime ? 0 : S.speedIndex)));
    });
    for (const m of ['train', 'watch', 'manual', 'expert']) {
      const pressed = S.mode === m && (m !== 'watch' || S.watchSource === 'stored'); // Watch *stored* brain
      $(`mode-${m}`).setAttribute('aria-pressed', String(pressed));
    }
    updateStats(S, parts);
    parts.city.update();
    parts.racing.update();
    parts.editor.update();
    $('mode-edit').setAttribute('aria-pressed', String(parts.editor.active));
    if (parts.editor.active) $('mode-label').textContent = 'editing a track';
    updateHud(S, parts);
  }

  function updateStats(S, parts) {
    const ep = S.episode;
    let alive = 0;
    let finished = 0;
    for (let i = 0; i < ep.count; i++) {
      if (ep.status[i] === simulation.STATUS.RUNNING) alive++;
      else if (ep.status[i] === simulation.STATUS.FINISHED) finished++;
    }
    const dash = ['stat-best', 'stat-mean', 'stat-best-ever'];
    if (S.mode === 'train') {
      const tr = S.trainer;
      const last = tr.history[tr.history.length - 1];
      $('stat-generation').textContent = String(tr.generation + 1);
      $('stat-best').textContent = last ? last.best.toFixed(1) : '–';
      $('stat-mean').textContent = last ? last.mean.toFixed(1) : '–';
      const bestEver = `${tr.best.fitness.toFixed(1)} (gen ${tr.best.generation + 1})`;
      $('stat-best-ever').textContent = tr.best.genome ? bestEver : '–';
    } else {
      const gen = S.mode === 'watch' ? S.watchBrain.meta.generation : undefined;
      $('stat-generation').textContent = gen !== undefined ? `brain of gen ${gen + 1}` : '–';
      for (const id of dash) $(id).textContent = '–';
    }
    $('stat-alive').textContent = `${alive} / ${ep.count}`;
    $('stat-finished').textContent = String(finished);
    const perf = parts.perf;
    $('stat-rate').textContent = `${Math.round(perf.rate).toLocaleString('en-US')} car-steps/s`;
    const pic = parts.pic;
    const fps3d = pic.mode3d && perf.fps;
    const at3d = ` · 3D ${Math.round(perf.fps)} fps at ${Math.round(pic.res3d.scale * 100)} % resolution`;
    const frame3d = fps3d ? at3d : '';
    $('stat-frame').textContent = `sim ${perf.simMs.toFixed(1)} ms · draw ${perf.drawMs.toFixed(1)} ms${frame3d}`;
  }

  /** The text over the scene: race places, the worker's note, or the followed car's numbers. */
  function updateHud(S, parts) {
    if (S.mode === 'race') {
      $('hud').textContent = parts.racing.hud();
      $('readings').textContent = '';
      return;
    }
    if (S.mode === 'train') {
      const note = 'fast-forward: training in a background worker\nthe picture waits; the panel and the chart follow';
      $('hud').textContent = parts.worker.running ? `${note} each generation` : '';
      $('readings').textContent = '';
      return;
    }
    const ep = S.episode;
    const i = S.focus;
    const lines = [
      `speed        ${(ep.status[i] === 0 ? ep.cars.speed[i] * STEPS_PER_S : 0).toFixed(0)} px/s`, // 0: stopped
      `checkpoints  ${ep.checkpoints[i]} / ${S.road.totalCheckpoints}`,
      `time         ${(ep.steps[i] / STEPS_PER_S).toFixed(1)} s`,
      `violations   ${ep.violations[i]}`,
      `status       ${STATUS_TEXT[ep.status[i]]}`,
    ];
    if (S.road.city) {
      lines.push(`street       ${parts.city.street(i) || '(unnamed)'}`); // a street name is text: textContent
      lines.push(`near misses  ${ep.nearMisses[i]}`);
      if (S.road.nav) lines.push(`wrong turns  ${ep.wrongTurns[i]}`);
    }
    $('hud').textContent = lines.join('\n');
    const nr = ep.sensor.rayCount;
    const rows = [];
    for (let r = 0; r < nr; r++) {
      const d = ep.dists[i * nr + r].toFixed(0).padStart(4);
      const reading = ep.readings[i * ep.sensor.inputs + r]; // a split sensor: the border reading
      rows.push(`ray ${r + 1}  ${d} px  reading ${reading.toFixed(2).padStart(5)}`);
    }
    $('readings').textContent = rows.join('\n');
  }

  return { createPanel, update };
});
