/* page/importworker.js — converts a big .osm file inside a Web Worker, so the page keeps drawing and
 * answering while tens of megabytes are read (mapload.js starts it; DOMParser does not exist in
 * workers, so osmxml.js reads the text). DOM-free.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/importworker', [
  'city/osmxml',
  'city/osm',
], function (osmxml, osm) {
  'use strict';

  /** { type: 'map', track, report } or { type: 'error', message } for one import request. */
  function convert(msg) {
    try {
      const data = osmxml.parseOsm(msg.text, msg.file);
      const r = osm.toTrack(data, Object.assign({ file: msg.file }, msg.options || {}));
      return { type: 'map', track: r.track, report: r.report };
    } catch (e) {
      return { type: 'error', message: e.message };
    }
  }

  function attach(scope) {
    scope.onmessage = (e) => {
      if (e.data && e.data.type === 'import') scope.postMessage(convert(e.data));
    };
  }

  return { convert, attach };
});
