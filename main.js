/* main.js — the page: wires the canvas, input, the animation loop and storage to the session.
 * The one browser-only place that touches the DOM, localStorage and files; everything it shows
 * comes from session.js (state) through render.js, chart.js and netview.js (drawing).
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('main', [
  'page/session',
  'page/storage',
  'network',
  'draw/render',
  'draw/chart',
  'draw/netview',
  'controls',
  'draw/resolution',
  'draw/render3d',
  'page/brainui',
  'page/cityui',
  'page/raceui',
  'page/editui',
  'page/pageworker',
  'trainer',
  'city/cityroutes',
  'eval/crashmap',
  'city/cityroad',
  'page/mapload',
  'city/race',
  'city/graph',
  'page/editor',
], function (
  Session,
  storage,
  network,
  render,
  chart,
  netview,
  controls,
  resolution,
  render3d,
  brainui,
  cityui,
  raceui,
  editui,
  pageworker,
  trainer,
  cityroutes,
  crashmap,
  cityroad,
  mapload,
  race,
  graph,
  editor,
) {
  'use strict';
  const $ = (id) => document.getElementById(id);
  const store = (() => {
    try {
      return window.localStorage;
    } catch (e) {
      return null;
    }
  })();

  const S = Session.createSession(window.TRACKS, { track: 'oval' });
  const camera = { mode: 'whole', zoom: 1, panX: 0, panY: 0 }; // mode: 'follow' | 'whole'
  const perf = { simMs: 0, drawMs: 0, steps: 0, rateT0: performance.now(), rate: 0, frames: 0 };
  let lastPanel = 0;
  let chartLength = -1;
  let watchEndedAt = 0;
  window.app = { session: S, camera, perf, draw: () => draw() }; // for the browser test, bench-page.js and the curious

  // ---- notices -------------------------------------------------------------------------------
  let noticeTimer = 0;
  /** Shows a notice (text only, never HTML). Errors and sticky notices stay until dismissed;
   * plain confirmations fade after 4 s. */
  function notify(text, isError, sticky) {
    clearTimeout(noticeTimer);
    $('notice-text').textContent = text;
    $('notice').classList.toggle('error', !!isError);
    $('notice').hidden = !text;
    $('notice').dataset.kind = '';
    if (text && !isError && !sticky)
      noticeTimer = setTimeout(() => {
        $('notice').hidden = true;
      }, 4000);
  }
  $('notice-close').addEventListener('click', () => notify(''));

  // ---- canvases: fill their boxes, sharp on high-DPI screens ---------------------------------
  function fit(canvas) {
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    return { ctx, w, h };
  }

  function currentView(w, h) {
    const ep = S.episode;
    const f = S.focus;
    if (camera.mode === 'whole') {
      const v = render.fitView(S.road, w, h);
      return { x: v.x + camera.panX, y: v.y + camera.panY, zoom: v.zoom * camera.zoom };
    }
    return { x: ep.cars.x[f] + camera.panX, y: ep.cars.y[f] + camera.panY, zoom: camera.zoom };
  }

  let view3d = null;
  let r3 = null; // 3D camera: null (2D), 'chase' or 'first'
  const res3d = resolution.createResolution(); // the 3D view's dynamic resolution
  const editing = () => !!(trackEditor && trackEditor.active);
  function draw() {
    if (editing()) {
      const { ctx, w, h } = fit($('scene'));
      trackEditor.draw(ctx, w, h);
      return;
    }
    const rs = racing.scene();
    const sceneState = {
      road: S.road,
      episode: S.episode,
      focus: S.focus,
      heat: city.heat(),
      marks: rs.marks,
      racers: rs.racers,
    };
    if (view3d) {
      const st = $('stage');
      const r = r3.draw(st.clientWidth, st.clientHeight, sceneState, view3d, res3d.scale);
      perf.triangles = r.triangles;
      perf.pixels3d = r.pixels;
      perf.scale3d = res3d.scale;
    } else {
      const { ctx, w, h } = fit($('scene'));
      render.drawScene(ctx, w, h, currentView(w, h), sceneState);
    }
    const ep = S.episode;
    const f = S.focus;
    const nr = ep.sensor.rayCount;
    const n = fit($('net'));
    netview.drawNetwork(n.ctx, n.w, n.h, ep.net, ep.genomes, f * ep.genomeStride, ep.readings, f * nr);
    const hist = S.mode === 'train' ? S.trainer.history : [];
    if (hist.length !== chartLength || S.mode !== 'train') {
      const c = fit($('chart'));
      chart.drawChart(c.ctx, c.w, c.h, hist);
      chartLength = hist.length;
    }
  }

  // ---- the panel ------------------------------------------------------------------------------
  function statusText(code) {
    return ['driving', 'finished', 'crashed', 'off-road', 'timed out'][code];
  }

  function updatePanel() {
    if (S.notice) {
      notify(S.notice, false, true);
      S.notice = '';
    } // the session's own news (e.g. a stopped run)
    const ep = S.episode;
    let alive = 0;
    let finished = 0;
    for (let i = 0; i < ep.count; i++) {
      if (ep.status[i] === 0) alive++;
      else if (ep.status[i] === 1) finished++;
    }
    $('mode-label').textContent =
      {
        train: `training (${S.settings.optimizer})`,
        watch: 'watching the brain',
        manual: 'you drive',
        expert: 'the expert drives',
        race: 'race',
      }[S.mode] + (S.paused ? ' · paused' : '');
    const demos = S.demos.targets.length / 2;
    $('demo-count').textContent = demos ? `${demos} samples of your driving` : 'no driving recorded';
    $('pause').textContent = S.paused ? 'Resume' : 'Pause';
    $('view').textContent = camera.mode === 'whole' ? 'Follow car' : 'Whole track';
    document
      .querySelectorAll('.speed')
      .forEach((b) => b.setAttribute('aria-pressed', String(Number(b.dataset.speed) === S.speedIndex)));
    ['train', 'watch', 'manual', 'expert'].forEach((m) =>
      $(`mode-${m}`).setAttribute('aria-pressed', String(S.mode === m)),
    );
    if (S.mode === 'train') {
      const tr = S.trainer;
      const last = tr.history[tr.history.length - 1];
      $('stat-generation').textContent = String(tr.generation + 1);
      $('stat-best').textContent = last ? last.best.toFixed(1) : '–';
      $('stat-mean').textContent = last ? last.mean.toFixed(1) : '–';
      $('stat-best-ever').textContent = tr.best.genome
        ? `${tr.best.fitness.toFixed(1)} (gen ${tr.best.generation + 1})`
        : '–';
    } else {
      $('stat-generation').textContent =
        S.mode === 'watch' && S.watchBrain.meta.generation !== undefined
          ? `brain of gen ${S.watchBrain.meta.generation + 1}`
          : '–';
      ['stat-best', 'stat-mean', 'stat-best-ever'].forEach((id) => {
        $(id).textContent = '–';
      });
    }
    $('stat-alive').textContent = `${alive} / ${ep.count}`;
    $('stat-finished').textContent = String(finished);
    $('stat-rate').textContent = `${Math.round(perf.rate).toLocaleString('en-US')} car-steps/s`;
    $('stat-frame').textContent =
      `sim ${perf.simMs.toFixed(1)} ms · draw ${perf.drawMs.toFixed(1)} ms${view3d && perf.fps ? ` · 3D ${Math.round(perf.fps)} fps at ${Math.round(res3d.scale * 100)} % resolution` : ''}`;
    city.update();
    racing.update();
    trackEditor.update();
    $('mode-edit').setAttribute('aria-pressed', String(editing()));
    if (editing()) $('mode-label').textContent = 'editing a track';
    updateHud();
  }

  function updateHud() {
    const ep = S.episode;
    const i = S.focus;
    if (S.mode === 'race') {
      $('hud').textContent = racing.hud();
      $('readings').textContent = '';
      return;
    }
    if (S.mode === 'train') {
      $('hud').textContent = trainingWorker.running
        ? 'fast-forward: training in a background worker\nthe picture waits; the panel and the chart follow each generation'
        : '';
      $('readings').textContent = '';
      return;
    }
    const lines = [
      `speed        ${(ep.cars.speed[i] * 60).toFixed(0)} px/s`,
      `checkpoints  ${ep.checkpoints[i]} / ${S.road.totalCheckpoints}`,
      `time         ${(ep.steps[i] / 60).toFixed(1)} s`,
      `violations   ${ep.violations[i]}`,
      `status       ${statusText(ep.status[i])}`,
    ];
    if (S.road.city) lines.push(`street       ${city.street(i) || '(unnamed)'}`, `near misses  ${ep.nearMisses[i]}`); // a street name is text, set by textContent
    $('hud').textContent = lines.join('\n');
    const nr = ep.sensor.rayCount;
    const rows = [];
    for (let r = 0; r < nr; r++)
      rows.push(
        `ray ${r + 1}  ${ep.dists[i * nr + r].toFixed(0).padStart(4)} px  reading ${ep.readings[i * nr + r].toFixed(2).padStart(5)}`,
      );
    $('readings').textContent = rows.join('\n');
  }

  function guarded(fn) {
    return (...args) => {
      try {
        fn(...args);
      } catch (e) {
        notify(e.message, true);
      }
      updatePanel();
    };
  }

  function watch(brain) {
    Session.setMode(S, 'watch', brain);
    camera.mode = 'follow';
    watchEndedAt = 0;
  }

  const actions = {
    train: () => {
      Session.setMode(S, 'train');
      camera.mode = S.road.path.closed ? 'whole' : 'follow';
    },
    watchStored: () => {
      const b = refreshStored();
      if (!b) throw new Error($('brain-status').textContent);
      watch(b);
    },
    manual: () => {
      Session.setMode(S, 'manual');
      camera.mode = 'follow';
    },
    expert: () => {
      Session.setMode(S, 'expert');
      camera.mode = 'follow';
    },
    clone: () => {
      const brain = Session.cloneDemos(S);
      watch(brain);
      notify(
        `Cloned ${brain.meta.demonstrations} samples of your driving (final loss ${brain.meta.finalLoss.toFixed(4)}); watching it. Save it to keep it.`,
        false,
        true,
      );
    },
    pause: () => {
      S.paused = !S.paused;
      if (!S.paused && $('notice').dataset.kind === 'hidden') notify('');
    },
    step: () => {
      S.paused = true;
      Session.stepOnce(S);
      draw();
    },
    restart: () => {
      Session.restart(S);
      watchEndedAt = 0;
      chartLength = -1;
    },
    view: () => {
      camera.mode = camera.mode === 'whole' ? 'follow' : 'whole';
      camera.panX = camera.panY = 0;
      camera.zoom = 1;
    },
    camera3d: () => {
      // 2D → 3D chase → 3D first person → 2D
      const next = { 2: 'chase', chase: 'first', first: null }[view3d || 2];
      if (next && !r3) {
        r3 = render3d.create($('scene3d'));
        if (!r3.ok) {
          const why = r3.reason;
          r3 = null;
          throw new Error(`No 3D view: ${why}. The 2D view stays.`);
        }
      }
      view3d = next;
      $('scene3d').hidden = !view3d;
      $('scene').style.visibility = view3d ? 'hidden' : '';
      $('view3d').textContent = { chase: '3D: first person', first: '2D view' }[view3d] || '3D view';
    },
    speed: (k) => {
      S.speedIndex = k;
    },
  };
  const brains = brainui.attach({
    S,
    Session,
    storage,
    network,
    store,
    $,
    notify,
    guarded,
    watch: (b) => watch(b),
    fillSettings: () => fillSettings(),
    onResume: () => {
      chartLength = -1;
      camera.mode = S.road.path.closed ? 'whole' : 'follow';
    },
  });
  const refreshStored = brains.refreshStored;
  const importFile = brains.importFile;
  Object.assign(actions, brains.actions);

  // ---- settings form --------------------------------------------------------------------------
  const form = $('settings-form');
  function fillSettings() {
    for (const [k, v] of Object.entries(S.settings)) if (form.elements[k]) form.elements[k].value = String(v);
  }
  form.addEventListener(
    'submit',
    guarded((e) => {
      e.preventDefault();
      const next = {};
      for (const k of Object.keys(Session.DEFAULT_SETTINGS)) {
        const el = form.elements[k];
        if (!el) continue;
        next[k] = typeof Session.DEFAULT_SETTINGS[k] === 'number' ? Number(el.value) : el.value;
        if (typeof next[k] === 'number' && !Number.isFinite(next[k]))
          throw new Error(`Setting "${k}": expected a number, got "${el.value}"`);
      }
      Session.applySettings(S, next);
      if (S.mode !== 'train') actions.train();
      chartLength = -1;
      refreshStored();
    }),
  );
  $('settings-reset').addEventListener(
    'click',
    guarded(() => {
      Session.applySettings(S, Session.DEFAULT_SETTINGS);
      fillSettings();
      chartLength = -1;
      refreshStored();
    }),
  );

  // ---- buttons, track selector, files ---------------------------------------------------------
  const on = (id, fn) => $(id).addEventListener('click', guarded(fn));
  on('mode-train', actions.train);
  on('mode-watch', actions.watchStored);
  on('mode-manual', actions.manual);
  on('mode-expert', actions.expert);
  on('bc-clone', actions.clone);
  on('mode-edit', () => actions.edit());
  on('pause', actions.pause);
  on('step', actions.step);
  on('restart', actions.restart);
  on('view', actions.view);
  on('view3d', () => actions.camera3d());
  window.app.view3d = () => view3d;
  window.app.res3d = res3d;
  $('res3d-auto').addEventListener('change', (e) => resolution.setEnabled(res3d, e.target.checked));
  on('brain-save', actions.save);
  on('brain-load', actions.watchStored);
  on('brain-discard', actions.discard);
  on('brain-export', actions.exportBrain);
  on('pop-save', actions.popSave);
  on('pop-resume', actions.popResume);
  on('pop-discard', actions.popDiscard);
  document.querySelectorAll('.speed').forEach((b) =>
    b.addEventListener(
      'click',
      guarded(() => actions.speed(Number(b.dataset.speed))),
    ),
  );
  const trackSelect = $('track');
  for (const name of Object.keys(window.TRACKS)) {
    const opt = document.createElement('option');
    opt.value = name;
    opt.textContent = window.TRACKS[name].title || name;
    trackSelect.appendChild(opt);
  }
  trackSelect.value = S.trackName;
  function afterTrackChange() {
    camera.mode = S.road.path.closed && S.mode === 'train' ? 'whole' : 'follow';
    camera.panX = camera.panY = 0;
    camera.zoom = 1;
    chartLength = -1;
  }
  trackSelect.addEventListener(
    'change',
    guarded(() => {
      Session.setTrack(S, trackSelect.value);
      afterTrackChange();
      trackSelect.blur();
    }),
  );
  const city = cityui.attach({
    S,
    Session,
    cityroutes: cityroutes,
    crashmap: crashmap,
    cityroad: cityroad,
    mapload: mapload,
    $,
    notify,
    guarded,
    afterTrackChange,
  });
  const racing = raceui.attach({
    S,
    Session,
    race: race,
    graph: graph,
    storage,
    store,
    $,
    notify,
    guarded,
    demoBrains: window.DEMO_BRAINS,
    onStart: () => {
      camera.mode = 'follow';
      camera.panX = camera.panY = 0;
      chartLength = -1;
    },
  });
  actions.startRace = racing.actions.start;
  var trackEditor = editui.attach({
    S,
    Session,
    editor: editor,
    render,
    store,
    $,
    notify,
    guarded, // var: draw() may ask before this line ran
    onTrain: (name) => {
      if (![...trackSelect.options].some((o) => o.value === name)) {
        const opt = document.createElement('option');
        opt.value = name;
        opt.textContent = S.tracks[name].title;
        trackSelect.appendChild(opt);
      }
      Session.setMode(S, 'train');
      Session.setTrack(S, name);
      trackSelect.value = name;
      afterTrackChange();
      notify(`Training on ${S.tracks[name].title}. Edit track (Y) goes back to the drawing.`);
    },
    onExit: () => {
      S.paused = false;
    },
  });
  window.app.editor = trackEditor;
  actions.edit = () => {
    if (editing()) {
      trackEditor.actions.exit();
      return;
    }
    if (view3d) {
      view3d = 'first';
      actions.camera3d();
    }
    trackEditor.actions.enter();
  };
  actions.newRoute = city.actions.newRoute;
  actions.toggleHeat = city.actions.toggleHeat;
  const openFile = (file) => (/\.(osm|xml)$/i.test(file.name) ? city.actions.importMap(file) : importFile(file));
  $('brain-import').addEventListener('change', (e) => {
    if (e.target.files[0]) importFile(e.target.files[0]);
    e.target.value = '';
  });
  window.addEventListener('dragover', (e) => {
    e.preventDefault();
    $('drop-hint').hidden = false;
  });
  window.addEventListener('dragleave', () => {
    $('drop-hint').hidden = true;
  });
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    $('drop-hint').hidden = true;
    if (e.dataTransfer.files[0]) openFile(e.dataTransfer.files[0]);
  });

  // ---- keyboard and mouse ---------------------------------------------------------------------
  const SHORTCUTS = {
    ' ': 'pause',
    '.': 'step',
    r: 'restart',
    v: 'view',
    t: 'train',
    b: 'watchStored',
    k: 'manual',
    e: 'expert',
    n: 'newRoute',
    h: 'toggleHeat',
    g: 'startRace',
    c: 'camera3d',
    y: 'edit',
    1: 0,
    2: 1,
    3: 2,
    4: 3,
  };
  window.addEventListener('keydown', (e) => {
    if (e.target.closest && e.target.closest('input, select, textarea')) return;
    if (editing() && e.key.toLowerCase() !== 'y') return; // the editor has its own keys
    if ((S.mode === 'manual' || S.mode === 'race') && controls.setKey(S.keys, e.code, true)) {
      e.preventDefault();
      return;
    }
    const a = SHORTCUTS[e.key.toLowerCase()];
    if (a === undefined || e.ctrlKey || e.metaKey || e.altKey) return;
    e.preventDefault();
    guarded(() => (typeof a === 'number' ? actions.speed(a) : actions[a]()))();
  });
  window.addEventListener('keyup', (e) => {
    if (controls.setKey(S.keys, e.code, false)) e.preventDefault();
  });
  const scene = $('scene');
  scene.addEventListener(
    'wheel',
    (e) => {
      e.preventDefault();
      if (editing()) return;
      camera.zoom = Math.min(20, Math.max(0.05, camera.zoom * Math.exp(-e.deltaY * 0.0015)));
    },
    { passive: false },
  );
  let drag = null;
  scene.addEventListener('pointerdown', (e) => {
    if (editing()) return;
    drag = { x: e.clientX, y: e.clientY, moved: 0 };
    scene.classList.add('dragging');
    scene.setPointerCapture(e.pointerId);
  });
  scene.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const v = currentView(scene.clientWidth, scene.clientHeight);
    camera.panX -= (e.clientX - drag.x) / v.zoom;
    camera.panY -= (e.clientY - drag.y) / v.zoom;
    drag = {
      x: e.clientX,
      y: e.clientY,
      moved: drag.moved + Math.abs(e.clientX - drag.x) + Math.abs(e.clientY - drag.y),
    };
  });
  scene.addEventListener('pointerup', (e) => {
    const click = drag && drag.moved < 5;
    drag = null;
    scene.classList.remove('dragging');
    if (!click) return;
    const r = scene.getBoundingClientRect();
    const p = render.toWorld(
      currentView(r.width, r.height),
      r.width,
      r.height,
      e.clientX - r.left,
      e.clientY - r.top,
    );
    guarded(() => racing.actions.click(p.x, p.y, e.shiftKey))(); // a click on a city map picks the race destination
  });

  // ---- hidden tab: pause cleanly and say so ---------------------------------------------------
  document.addEventListener('visibilitychange', () => {
    if (document.hidden && !S.paused) {
      S.paused = true;
      notify(
        'Paused because the tab was hidden (browsers stop animation frames in hidden tabs). Press Space or Resume to go on.',
        false,
        true,
      );
      $('notice').dataset.kind = 'hidden';
    }
  });

  // ---- the loop: fixed-timestep simulation, one draw per frame --------------------------------
  // At 1×, 4× and 16× each animation frame steps the simulation, then draws. Fast-forward runs
  // the simulation in 8 ms slices as tasks of their own (a MessageChannel pump), so the frames
  // in between only draw: the page keeps painting and answering input while it trains.
  const pump = new MessageChannel();
  let pumping = false;
  const fastForward = () => Session.SPEEDS[S.speedIndex] === Infinity && !S.paused && S.mode !== 'manual';
  pump.port1.onmessage = () => {
    if (!fastForward() || workerTraining()) {
      pumping = false;
      return;
    }
    const t0 = performance.now();
    Session.frame(S, 8, () => performance.now());
    perf.sliceMs = performance.now() - t0;
    pump.port2.postMessage(0);
  };

  // Fast-forward *training* runs in a Web Worker (pageworker.js + trainworker.js) so the page
  // stays at 60 fps; the page mirrors each generation it posts. Only the paper's GA trains there:
  // a baseline's search state (ES mean, CMA covariance) lives in its optimizer object, which the
  // worker does not carry, so baselines fast-forward on this thread (the task pump above).
  const workerTraining = () =>
    fastForward() &&
    S.mode === 'train' &&
    S.settings.optimizer === 'ga' &&
    !trainingWorker.failed &&
    !window.app.noWorker; // app.noWorker: bench-page.js measures the fallback
  const trainingWorker = pageworker.create({
    S,
    Session,
    wanted: () => workerTraining(),
    onError: (text) => notify(text, true),
  });
  window.app.worker = () => trainingWorker.stats();

  let lastFrameAt = 0;
  function loop(now) {
    const t0 = performance.now();
    const before = S.stepsDone;
    if (trainingWorker.running && trainingWorker.run !== S.trainer) trainingWorker.stop(); // restarted, new track or settings
    if (workerTraining()) {
      trainingWorker.ensure();
    } else {
      if (trainingWorker.running) {
        trainingWorker.stop();
        if (S.mode === 'train') S.episode = trainer.startEpisode(S.trainer, 0); // go on from the last whole generation
      }
      if (fastForward()) {
        if (!pumping) {
          pumping = true;
          pump.port2.postMessage(0);
        }
      } else Session.frame(S, 12, () => performance.now());
    }
    const t1 = performance.now();
    if (S.mode === 'watch' && S.episode.running === 0) {
      if (!watchEndedAt) watchEndedAt = now;
      else if (now - watchEndedAt > 2000) {
        Session.restart(S);
        watchEndedAt = 0;
      } // replay after 2 s
    }
    draw();
    const t2 = performance.now();
    // the 3D view's resolution follows the frame time drawing can change: the interval since the
    // last frame minus this frame's simulation (a slow simulation is not the renderer's fault)
    if (view3d && lastFrameAt) resolution.frame(res3d, now - lastFrameAt - (t1 - t0), now);
    lastFrameAt = now;
    perf.simMs = perf.simMs * 0.9 + (pumping ? perf.sliceMs || 0 : t1 - t0) * 0.1;
    perf.drawMs = perf.drawMs * 0.9 + (t2 - t1) * 0.1;
    perf.steps += (S.stepsDone >= before ? S.stepsDone - before : S.stepsDone) + trainingWorker.takeSteps();
    perf.frames++;
    if (now - perf.rateT0 > 1000) {
      perf.rate = (perf.steps * 1000) / (now - perf.rateT0);
      perf.fps = (perf.frames * 1000) / (now - perf.rateT0);
      perf.steps = 0;
      perf.frames = 0;
      perf.rateT0 = now;
    }
    if (now - lastPanel > 150) {
      updatePanel();
      lastPanel = now;
    }
    requestAnimationFrame(loop);
  }

  fillSettings();
  refreshStored();
  updatePanel();
  requestAnimationFrame(loop);
});
