/* page/osmdom.js — the page's OSM reader: an XML Document from DOMParser → the OSM object osmxml.js
 * gives in Node ({ version, bounds, nodes: Map id → [lat, lon], ways: [{ id, refs, tags }] }).
 * Owns: DOMParser's error report turned into one message naming the file. Browser-only (needs
 * DOMParser), loaded by the page alone; big files go to osmxml.js in a worker (mapload.js).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/osmdom', [
  'city/osmxml',
], function (osmxml) {
  'use strict';

  /** Parses OSM XML text with the browser's DOMParser. Throws an OsmError naming the file. */
  function parseOsmText(text, fileName, DOMParserImpl) {
    const doc = new (DOMParserImpl || DOMParser)().parseFromString(text, 'application/xml');
    const err = doc.getElementsByTagName('parsererror')[0];
    if (err) {
      const detail = (err.textContent || '').replace(/\s+/g, ' ').trim();
      const line = /line (\d+)/i.exec(detail);
      throw new osmxml.OsmError(
        fileName,
        line ? `line ${line[1]}` : '(file)',
        `not well-formed XML: ${detail
          .replace(/^This page contains the following errors:\s*/i, '')
          .replace(/Below is a rendering.*$/i, '')
          .slice(0, 200)}`,
      );
    }
    return fromDocument(doc, fileName);
  }

  /** The OSM object of a parsed document. */
  function fromDocument(doc, fileName) {
    const root = doc.documentElement;
    const fail = (problem) => {
      throw new osmxml.OsmError(fileName, '(file)', problem);
    };
    if (!root || root.nodeName !== 'osm')
      fail(`the root element is <${root ? root.nodeName : '?'}>, not <osm>: not an OpenStreetMap file`);
    const version = root.getAttribute('version');
    if (version !== '0.6')
      fail(`expected OSM XML version 0.6, got ${version === null ? 'no version' : `version "${version}"`}`);
    const osm = { version, bounds: null, nodes: new Map(), ways: [] };
    for (let el = root.firstElementChild; el; el = el.nextElementSibling) {
      const tag = el.nodeName;
      if (tag === 'node') {
        const id = el.getAttribute('id');
        const lat = Number(el.getAttribute('lat'));
        const lon = Number(el.getAttribute('lon'));
        if (id === null) fail('a <node> without an id');
        if (!(Math.abs(lat) <= 90) || !(Math.abs(lon) <= 180))
          fail(`node ${id}: lat/lon ${el.getAttribute('lat')}, ${el.getAttribute('lon')} are not WGS84 degrees`);
        osm.nodes.set(id, [lat, lon]);
      } else if (tag === 'way') {
        const w = { id: el.getAttribute('id'), refs: [], tags: {} };
        if (w.id === null) fail('a <way> without an id');
        for (let c = el.firstElementChild; c; c = c.nextElementSibling) {
          if (c.nodeName === 'nd') {
            const r = c.getAttribute('ref');
            if (r === null) fail(`way ${w.id}: an <nd> without a ref`);
            w.refs.push(r);
          } else if (c.nodeName === 'tag') {
            const k = c.getAttribute('k');
            const v = c.getAttribute('v');
            if (k === null || v === null) fail('a <tag> without k and v');
            w.tags[k] = v;
          }
        }
        osm.ways.push(w);
      } else if (tag === 'bounds') {
        osm.bounds = {
          minlat: Number(el.getAttribute('minlat')),
          minlon: Number(el.getAttribute('minlon')),
          maxlat: Number(el.getAttribute('maxlat')),
          maxlon: Number(el.getAttribute('maxlon')),
        };
      }
    }
    return osm;
  }

  return { parseOsmText, fromDocument };
});
