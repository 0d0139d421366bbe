/* page/trackpicker.js — the Track selector: every shipped track, then the maps opened and the
 * tracks drawn in this visit; choosing one drives on it. Browser-only.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/trackpicker', [
  'page/dom',
  'page/session',
], function (dom, session) {
  'use strict';

  /** onChange (): after the session switched track (the camera and chart follow). */
  function attach(S, notices, onChange) {
    const select = dom.$('track');
    for (const name of Object.keys(S.tracks)) dom.addOption(select, name, S.tracks[name].title || name);
    select.value = S.trackName;
    select.addEventListener(
      'change',
      notices.guarded(() => {
        session.setTrack(S, select.value);
        onChange();
        select.blur();
      }),
    );

    /** Lists track `name` (registered in S.tracks) if it is not listed yet. */
    function add(name) {
      if ([...select.options].some((o) => o.value === name)) return;
      dom.addOption(select, name, S.tracks[name].title || name); // a title from a file: text only
    }

    /** Shows `name` as the current track (the session is already on it). */
    function show(name) {
      select.value = name;
    }

    return { add, show };
  }

  return { attach };
});
