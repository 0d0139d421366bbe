/* main.js — the page, as the list of what it is made of. Each part is a module of page/ (state
 * and UI) or draw/ (drawing only); this file makes them, in the order they need each other, and
 * starts the animation loop. The simulation itself is the root's modules, run through the
 * session (page/session.js), which knows nothing of the page.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('main', [
  'page/dom',
  'page/notice',
  'page/session',
  'page/camera',
  'page/trackpicker',
  'page/brainui',
  'page/cityui',
  'page/raceui',
  'page/editui',
  'page/picture',
  'page/actions',
  'page/settingsform',
  'page/panel',
  'page/input',
  'page/loop',
], function (dom, notice, session, camera, trackpicker, brainui, cityui, raceui, editui, picture, actions,
  settingsform, panel, input, loop) {
  'use strict';

  const S = session.createSession(window.TRACKS, { track: 'oval' }); // what runs: mode, track, trainer, episode
  const store = dom.localStore(); // the browser's localStorage, or null: then nothing is saved
  // the notice bar; every action runs guarded by it; a notice goes when the track, mode or settings change
  const notices = notice.createNotices(() => [S.trackName, S.mode, S.settings, S.watchBrain]);
  const cam = camera.createCamera(); // where the 2D view looks
  const perf = loop.createPerf(); // frame times and speed, for the panel
  const parts = { cam, perf }; // the UI parts, as they are made; the hooks below reach them late
  const followTrack = () => {
    camera.aim(cam, S);
    camera.reset(cam);
    picture.redrawChart(parts.pic);
  };

  parts.tracks = trackpicker.attach(S, notices, followTrack); // the Track selector
  parts.brains = brainui.attach(S, store, notices, {
    watch: (brain, source) => parts.actions.watch(brain, source),
    onResume: () => {
      parts.tracks.show(S.trackName);
      parts.settings.fill();
      camera.aim(cam, S);
      picture.redrawChart(parts.pic);
    },
    onTrainFrom: () => {
      camera.aim(cam, S);
      picture.redrawChart(parts.pic);
    },
  });
  parts.city = cityui.attach(S, notices, parts.tracks, followTrack); // routes, maps, crash heat map
  const onRace = () => {
    cam.mode = 'follow';
    camera.recentre(cam);
    picture.redrawChart(parts.pic);
  };
  parts.racing = raceui.attach(S, store, notices, window.DEMO_BRAINS, onRace, window.ROUTE_BRAINS);
  parts.editor = editui.attach(S, store, notices, {
    onTrain: (name) => {
      parts.tracks.add(name);
      session.setMode(S, 'train');
      session.setTrack(S, name);
      parts.tracks.show(name);
      followTrack();
      notices.notify(`Training on ${S.tracks[name].title}. Edit track (Y) goes back to the drawing.`);
    },
    onExit: () => {
      S.paused = false;
    },
  });
  parts.pic = picture.createPicture(S, cam, perf, { editor: parts.editor, race: parts.racing, city: parts.city });
  parts.actions = actions.createActions(S, cam, parts.pic, parts, notices); // buttons and shortcuts
  parts.settings = settingsform.attach(S, notices, {
    afterApply: () => {
      if (S.mode !== 'train') parts.actions.train();
      picture.redrawChart(parts.pic);
      parts.brains.refreshStored();
    },
    afterReset: () => {
      picture.redrawChart(parts.pic);
      parts.brains.refreshStored();
    },
  });
  dom.on('res3d-auto', 'change', (e) => picture.setAutoResolution(parts.pic, e.target.checked));
  input.attach(S, parts, notices); // keys, zoom and pan, map clicks, dropped files, hidden tab
  const pnl = panel.createPanel(S, parts, notices, store);
  notices.afterEach(() => panel.update(pnl));

  parts.settings.fill();
  parts.brains.refreshStored();
  const lp = loop.start(S, parts.pic, pnl, perf, notices);
  parts.worker = lp.worker;
  panel.update(pnl);

  // for the browser tests, bench/page.js and the curious: the live state, read-only but for noWorker
  window.app = {
    session: S,
    camera: cam,
    perf,
    editor: parts.editor,
    res3d: parts.pic.res3d,
    draw: () => picture.draw(parts.pic),
    view3d: () => parts.pic.mode3d,
    plan: () => parts.city.plan(), // open streets: the followed car's plan as drawn
    worker: () => lp.worker.stats(),
    get noWorker() {
      return lp.noWorker;
    },
    set noWorker(v) {
      lp.noWorker = !!v; // bench/page.js measures fast-forward on the page thread
    },
  };
});
