/* importworker.js — converts a big .osm file inside a Web Worker, so the page keeps drawing and
 * answering while tens of megabytes are read (mapload.js starts it; DOMParser does not exist in
 * workers, so osmxml.js reads the text). DOM-free.
 */
(function (root, factory) {
  if (typeof module === 'object' && module.exports) module.exports = factory(require('./osmxml.js'), require('./osm.js'));
  else {
    root.importworker = factory(root.osmxml, root.osm);
    (root.moduleFactories = root.moduleFactories || []).push({ name: 'importworker', deps: ['osmxml', 'osm'], factory }); // lets the page rebuild it in a Web Worker
  }
})(typeof self !== 'undefined' ? self : this, function (osmxml, osm) {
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
    scope.onmessage = (e) => { if (e.data && e.data.type === 'import') scope.postMessage(convert(e.data)); };
  }

  return { convert, attach };
});
