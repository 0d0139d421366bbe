/* page/notice.js — the notice bar at the top of the page, and the guard every user action runs
 * in: an action that throws shows its message as an error notice instead of failing silently,
 * and after every action the panel is brought up to date and a notice about what is no longer
 * on screen goes away. Browser-only.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/notice', ['page/dom'], function (dom) {
  'use strict';

  const FADE_MS = 4000; // plain confirmations fade after this; errors and sticky notices stay

  /** context (): what a notice is about — the values whose change makes it stale (the track, the
   * mode, the settings object); a notice goes when they change, so none outlives its cause. */
  function createNotices(context) {
    const bar = dom.$('notice');
    const now = context || (() => []);
    let timer = 0;
    let after = () => {};
    let shownFor = [];

    /** Shows a notice (text only, never HTML); '' hides it. */
    function notify(text, isError, sticky) {
      clearTimeout(timer);
      dom.$('notice-text').textContent = text;
      bar.classList.toggle('error', !!isError);
      bar.hidden = !text;
      bar.dataset.kind = '';
      shownFor = now();
      if (text && !isError && !sticky) timer = setTimeout(() => (bar.hidden = true), FADE_MS);
    }

    /** Hides a notice whose context has changed since it was shown. */
    function dropStale() {
      const ctx = now();
      if (!bar.hidden && ctx.some((v, k) => v !== shownFor[k])) notify('');
    }

    /** fn wrapped for an event handler: errors become notices, then the panel is refreshed. */
    function guarded(fn) {
      return (...args) => {
        try {
          fn(...args);
        } catch (e) {
          notify(e.message, true);
        }
        dropStale();
        after();
      };
    }

    /** A sticky notice that goes away by itself when `kind` is cleared (the hidden-tab pause). */
    function notifyKind(text, kind) {
      notify(text, false, true);
      bar.dataset.kind = kind;
    }

    /** Hides the notice if it is still the one of this kind. */
    function clearKind(kind) {
      if (bar.dataset.kind === kind) notify('');
    }

    dom.on('notice-close', 'click', () => notify(''));
    return {
      notify,
      guarded,
      notifyKind,
      clearKind,
      afterEach: (fn) => {
        after = fn;
      },
    };
  }

  return { createNotices };
});
