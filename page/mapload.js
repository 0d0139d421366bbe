/* page/mapload.js — an .osm file the user picked or dropped → a city track, without freezing the
 * page: read by osmxml.js, the reader Node uses (one file, one verdict), small files on the page,
 * big ones in a Web Worker built like the training worker (pageworker.js). Browser-only; no DOM writes —
 * page/cityui.js shows the result or the message.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/mapload', [
  'page/dom',
  'city/osmxml',
  'city/osm',
  'page/importworker', // runs in the worker: define.source reads its code and its dependencies
], function (dom, osmxml, osm, importworker) {
  'use strict';

  const LIMITS = Object.freeze({
    mainThreadBytes: 4 * 1024 * 1024, // bigger files are read in the worker
    maxBytes: 256 * 1024 * 1024, // refused before reading
    maxRoadNodes: 20000, // drivable nodes the page drives on (node cli/osm2track.js --bbox crops bigger maps)
  });

  const MB = (n) => `${(n / 1048576).toFixed(1)} MB`;

  /** Resolves with { track, report } or rejects with an Error whose message names the file. */
  function load(file) {
    const name = file.name || 'map.osm';
    const opts = { name: trackName(name), title: name.replace(/\.osm$/i, ''), maxNodes: LIMITS.maxRoadNodes };
    if (file.size > LIMITS.maxBytes)
      return Promise.reject(
        new Error(
          `${name}: (file): ${MB(file.size)} is more than the page reads (${MB(LIMITS.maxBytes)}); cut an extract ` +
            `with node cli/osm2track.js --bbox …`,
        ),
      );
    return dom.readText(file, osmxml.OsmError).then((text) => {
      if (file.size <= LIMITS.mainThreadBytes) {
        const data = osmxml.parseOsm(text, name);
        return osm.toTrack(data, Object.assign({ file: name }, opts));
      }
      return inWorker({ type: 'import', text, file: name, options: opts });
    });
  }

  function inWorker(msg) {
    return new Promise((resolve, reject) => {
      const url = URL.createObjectURL(new Blob([define.source('page/importworker')], { type: 'text/javascript' }));
      const w = new Worker(url);
      const done = () => {
        w.terminate();
        URL.revokeObjectURL(url);
      };
      w.onmessage = (e) => {
        done();
        if (e.data.type === 'map') resolve({ track: e.data.track, report: e.data.report });
        else reject(new Error(e.data.message));
      };
      w.onerror = (e) => {
        e.preventDefault();
        done();
        reject(new Error(`${msg.file}: the import worker failed (${e.message})`));
      };
      w.postMessage(msg);
    });
  }

  function trackName(fileName) {
    const base = fileName
      .replace(/\.[^.]*$/, '')
      .toLowerCase()
      .replace(/[^a-z0-9_-]+/g, '-')
      .replace(/^[^a-z0-9]+/, '');
    return base || 'osm-map';
  }

  return { LIMITS, load, trackName };
});
