/* page/input.js — the person's input outside the buttons: keyboard shortcuts and the car's keys,
 * zooming and panning the 2D view, a click on a city map (the race destination), files dropped
 * on the page, and the pause when the tab is hidden. Browser-only.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/input', [
  'page/dom',
  'page/camera',
  'page/actions',
  'controls',
  'draw/render',
], function (dom, camera, actions, controls, render) {
  'use strict';

  const CLICK_PX = 5; // pointer travel below which a press on the scene is a click, not a pan
  const HIDDEN_NOTICE =
    'Paused because the tab was hidden (browsers stop animation frames in hidden tabs). ' +
    'Press Space or Resume to go on.';

  /** parts: { cam, actions, editor, racing, brains, city }. */
  function attach(S, parts, notices) {
    bindKeys(S, parts, notices);
    bindScene(S, parts, notices);
    bindDrop(parts);
    document.addEventListener('visibilitychange', () => {
      if (!document.hidden || S.paused) return;
      S.paused = true;
      notices.notifyKind(HIDDEN_NOTICE, 'hidden');
    });
  }

  function bindKeys(S, parts, notices) {
    window.addEventListener('keydown', (e) => {
      if (dom.typing(e)) return;
      if (parts.editor.active && e.key.toLowerCase() !== 'y') return; // the editor has its own keys
      const driving = S.mode === 'manual' || S.mode === 'race';
      if (driving && controls.setKey(S.keys, e.code, true)) {
        e.preventDefault();
        return;
      }
      const a = actions.SHORTCUTS[e.key.toLowerCase()];
      if (a === undefined || e.ctrlKey || e.metaKey || e.altKey) return;
      e.preventDefault();
      notices.guarded(() => (typeof a === 'number' ? parts.actions.speed(a) : parts.actions[a]()))();
    });
    window.addEventListener('keyup', (e) => {
      if (controls.setKey(S.keys, e.code, false)) e.preventDefault();
    });
  }

  /** Wheel zooms, a drag pans, a click picks the race destination on a city map. */
  function bindScene(S, parts, notices) {
    const scene = dom.$('scene');
    const cam = parts.cam;
    let drag = null;
    scene.addEventListener('wheel', (e) => {
      e.preventDefault();
      if (!parts.editor.active) camera.zoomBy(cam, e.deltaY);
    }, { passive: false });
    scene.addEventListener('pointerdown', (e) => {
      if (parts.editor.active) return;
      drag = { x: e.clientX, y: e.clientY, moved: 0 };
      scene.classList.add('dragging');
      scene.setPointerCapture(e.pointerId);
    });
    scene.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x;
      const dy = e.clientY - drag.y;
      camera.panBy(cam, S, scene.clientWidth, scene.clientHeight, dx, dy);
      drag = { x: e.clientX, y: e.clientY, moved: drag.moved + Math.abs(dx) + Math.abs(dy) };
    });
    scene.addEventListener('pointerup', (e) => {
      const click = drag && drag.moved < CLICK_PX;
      drag = null;
      scene.classList.remove('dragging');
      if (!click) return;
      const r = scene.getBoundingClientRect();
      const view = camera.viewOf(cam, S, r.width, r.height);
      const p = render.toWorld(view, r.width, r.height, e.clientX - r.left, e.clientY - r.top);
      notices.guarded(() => parts.racing.actions.click(p.x, p.y, e.shiftKey))();
    });
  }

  /** A dropped .osm / .xml file is a map to drive on; anything else is read as a brain file. */
  function bindDrop(parts) {
    const hint = dom.$('drop-hint');
    const open = (file) => {
      if (/\.(osm|xml)$/i.test(file.name)) parts.city.actions.importMap(file);
      else parts.brains.importFile(file);
    };
    window.addEventListener('dragover', (e) => {
      e.preventDefault();
      hint.hidden = false;
    });
    window.addEventListener('dragleave', () => {
      hint.hidden = true;
    });
    window.addEventListener('drop', (e) => {
      e.preventDefault();
      hint.hidden = true;
      if (e.dataTransfer.files[0]) open(e.dataTransfer.files[0]);
    });
  }

  return { attach };
});
