/* page/actions.js — what the page's mode and playback buttons and its keyboard shortcuts do:
 * train, watch a brain, drive yourself, watch the expert, clone your driving, pause, one step,
 * restart, follow / whole track, the 3D views, the speeds, and the editor, city and race actions
 * the other parts offer. Browser-only; every action runs inside notices.guarded.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/actions', [
  'page/dom',
  'page/session',
  'page/sessionbrains',
  'page/camera',
  'page/picture',
], function (dom, session, sessionbrains, camera, picture) {
  'use strict';

  /** key (lower case) → action name, or a speed index for the number keys. */
  const SHORTCUTS = Object.freeze({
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
  });

  /** parts: { brains, city, racing, editor } — the UI parts whose actions the shortcuts reach. */
  function createActions(S, cam, pic, parts, notices) {
    const mode = (m, camMode) => {
      session.setMode(S, m);
      cam.mode = camMode;
    };
    const actions = {
      train: () => {
        S.initFrom = null; // from random weights (Train from brain starts from one)
        session.setMode(S, 'train');
        camera.aim(cam, S);
      },
      watch: (brain, source) => {
        session.setMode(S, 'watch', brain);
        S.watchSource = source || 'a brain';
        cam.mode = 'follow';
      },
      manual: () => mode('manual', 'follow'),
      expert: () => mode('expert', 'follow'),
      clone: () => clone(S, actions, notices),
      pause: () => {
        S.paused = !S.paused;
        if (!S.paused) notices.clearKind('hidden');
      },
      step: () => {
        S.paused = true;
        session.stepOnce(S);
        picture.draw(pic);
      },
      restart: () => {
        session.restart(S);
        picture.redrawChart(pic);
      },
      view: () => camera.toggle(cam),
      camera3d: () => picture.next3d(pic),
      speed: (k) => {
        S.speedIndex = k;
        if (S.mode === 'manual') notices.notify('You drive in real time; the speed applies when the brains drive.');
        else if (S.paused) notices.notify('Paused: Resume (P) to run at this speed.');
      },
      edit: () => edit(pic, parts.editor),
      watchStored: () => parts.brains.actions.watchStored(),
      newRoute: () => parts.city.actions.newRoute(),
      toggleHeat: () => parts.city.actions.toggleHeat(),
      startRace: () => parts.racing.actions.start(),
    };
    bindButtons(actions, notices);
    return actions;
  }

  /** Behaviour cloning of the person's recorded driving, then watching the clone. */
  function clone(S, actions, notices) {
    const brain = sessionbrains.cloneDemos(S);
    actions.watch(brain, 'your cloned driving');
    const loss = brain.meta.finalLoss.toFixed(4);
    const text = `Cloned ${brain.meta.demonstrations} samples of your driving (final loss ${loss}); watching it.`;
    notices.notify(`${text} Save it to keep it.`, false, true);
  }

  /** Opens the track editor (in the 2D view), or closes it. */
  function edit(pic, trackEditor) {
    if (trackEditor.active) {
      trackEditor.actions.exit();
      return;
    }
    picture.leave3d(pic);
    trackEditor.actions.enter();
  }

  function bindButtons(actions, notices) {
    const buttons = {
      'mode-train': actions.train,
      'mode-manual': actions.manual,
      'mode-expert': actions.expert,
      'mode-edit': actions.edit,
      'bc-clone': actions.clone,
      pause: actions.pause,
      step: actions.step,
      restart: actions.restart,
      view: actions.view,
      view3d: actions.camera3d,
    };
    for (const [id, fn] of Object.entries(buttons)) dom.on(id, 'click', notices.guarded(fn));
    document.querySelectorAll('.speed').forEach((b) => {
      b.addEventListener('click', notices.guarded(() => actions.speed(Number(b.dataset.speed))));
    });
  }

  return { SHORTCUTS, createActions };
});
