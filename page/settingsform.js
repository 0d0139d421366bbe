/* page/settingsform.js — the Settings form: the paper's defaults (Table 2, page/settings.js), applied
 * with a restart of training, or reset. A value the owning module refuses changes nothing and
 * says why. Browser-only.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/settingsform', [
  'page/dom',
  'page/session',
  'page/settings',
], function (dom, session, settings) {
  'use strict';

  /** hooks: afterApply () and afterReset () — the settings changed (training restarted; the
   * stored brain may no longer fit them). */
  function attach(S, notices, hooks) {
    const form = dom.$('settings-form');
    const fill = () => fillForm(S, form);
    form.addEventListener('submit', notices.guarded((e) => {
      e.preventDefault();
      session.applySettings(S, readForm(form));
      hooks.afterApply();
    }));
    dom.on('settings-reset', 'click', notices.guarded(() => {
      session.applySettings(S, settings.DEFAULT_SETTINGS);
      fill();
      hooks.afterReset();
    }));
    return { fill };
  }

  function fillForm(S, form) {
    for (const [k, v] of Object.entries(S.settings)) if (form.elements[k]) form.elements[k].value = String(v);
  }

  /** The form's settings, numbers where the defaults are numbers (a field that is not one throws),
   * true or false where they are booleans (a select of "true" / "false"). */
  function readForm(form) {
    const next = {};
    for (const k of Object.keys(settings.DEFAULT_SETTINGS)) {
      const el = form.elements[k];
      if (!el) continue;
      const type = typeof settings.DEFAULT_SETTINGS[k];
      next[k] = type === 'number' ? Number(el.value) : type === 'boolean' ? el.value === 'true' : el.value;
      if (typeof next[k] === 'number' && !Number.isFinite(next[k])) {
        throw new Error(`Setting "${k}": expected a number, got "${el.value}"`);
      }
    }
    return next;
  }

  return { attach };
});
