/* city/osmxml.js — a small, strict reader of OpenStreetMap XML 0.6, for Node, the page and its Web
 * Worker: one reader, so one file gets one verdict. Owns: well-formedness checks with line numbers,
 * XML entities, duplicate ids, and the OSM object it produces: { version, bounds, nodes: Map id → [lat, lon],
 * ways: [{ id, refs: [id, …], tags: {} }] }. Relations are skipped. Must not import anything
 * but utils; never touches the browser.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/osmxml', ['utils'], function (utils) {
  'use strict';

  class OsmError extends utils.DataError {
    constructor(fileName, field, problem) {
      super(fileName, field, problem);
      this.name = 'OsmError';
    }
  }

  const ENTITIES = { amp: '&', lt: '<', gt: '>', quot: '"', apos: "'" };
  const ATTR = /\s*([A-Za-z_:][\w:.-]*)\s*=\s*(?:"([^"<]*)"|'([^'<]*)')/y;
  const NAME = /[A-Za-z_:][\w:.-]*/y;

  function lineOf(text, pos) {
    let line = 1;
    for (let i = text.indexOf('\n'); i >= 0 && i < pos; i = text.indexOf('\n', i + 1)) line++;
    return line;
  }

  function decode(v, fail) {
    if (v.indexOf('&') < 0) return v;
    return v.replace(/&(#x[0-9a-fA-F]+|#[0-9]+|[a-z]+);|&/g, (m, e) => {
      if (e === undefined) fail('a bare "&" in an attribute value (write &amp;)');
      if (e[0] === '#') {
        const code = e[1] === 'x' ? parseInt(e.slice(2), 16) : parseInt(e.slice(1), 10);
        if (!(code > 0 && code <= 0x10ffff)) fail(`the character reference &${e}; is not a character`);
        return String.fromCodePoint(code);
      }
      if (!(e in ENTITIES)) fail(`unknown entity &${e};`);
      return ENTITIES[e];
    });
  }

  const versionText = (v) => (v === undefined ? 'no version' : `version "${v}"`);
  const quoted = (v) => (v === undefined ? '(missing)' : `"${v}"`);

  /** Parses OSM XML text. Throws an OsmError naming the file and the line. */
  function parseOsm(text, fileName) {
    const file = fileName || 'map.osm';
    if (typeof text !== 'string') throw new OsmError(file, '(file)', 'expected the text of an .osm file');
    let pos = 0;
    const fail = (problem, at) => {
      throw new OsmError(file, `line ${lineOf(text, at === undefined ? pos : at)}`, problem);
    };
    const stack = [];
    const osm = { version: null, bounds: null, nodes: new Map(), ways: [] };
    let sawRoot = false;
    let rootClosed = false;
    let node = null;
    let way = null;
    const n = text.length;
    if (text.charCodeAt(0) === 0xfeff) pos = 1;
    while (pos < n) {
      const lt = text.indexOf('<', pos);
      const chunk = lt < 0 ? text.slice(pos) : text.slice(pos, lt);
      if (/\S/.test(chunk) && stack.length === 0)
        fail(sawRoot ? 'text after the end of the <osm> element' : 'this is not XML (text before the first element)');
      if (lt < 0) break;
      pos = lt;
      if (text.startsWith('<?', pos)) {
        const e = text.indexOf('?>', pos);
        if (e < 0) fail('unterminated <? … ?>');
        pos = e + 2;
        continue;
      }
      if (text.startsWith('<!--', pos)) {
        const e = text.indexOf('-->', pos);
        if (e < 0) fail('unterminated comment');
        pos = e + 3;
        continue;
      }
      if (text.startsWith('<![CDATA[', pos)) {
        const e = text.indexOf(']]>', pos);
        if (e < 0) fail('unterminated CDATA section');
        pos = e + 3;
        continue;
      }
      if (text.startsWith('<!', pos)) {
        if (/^<!DOCTYPE[^>]*\[/i.test(text.slice(pos, pos + 4096)))
          fail('a DOCTYPE with declarations ([ … ]) is not read: entities could change the data (remove it)');
        const e = text.indexOf('>', pos);
        if (e < 0) fail('unterminated declaration');
        pos = e + 1;
        continue;
      }
      if (text[pos + 1] === '/') {
        NAME.lastIndex = pos + 2;
        const m = NAME.exec(text);
        if (!m) fail('a closing tag without a name');
        const close = text.indexOf('>', NAME.lastIndex);
        if (close < 0 || /\S/.test(text.slice(NAME.lastIndex, close))) fail(`malformed closing tag </${m[0]}`);
        const open = stack.pop();
        if (open !== m[0]) fail(open ? `<${open}> is closed by </${m[0]}>` : `</${m[0]}> closes nothing`);
        if (m[0] === 'node') node = null;
        if (m[0] === 'way') {
          osm.ways.push(way);
          way = null;
        }
        if (stack.length === 0) rootClosed = true;
        pos = close + 1;
        continue;
      }
      NAME.lastIndex = pos + 1;
      const m = NAME.exec(text);
      if (!m) fail('a "<" that does not start a tag (write &lt;)');
      const name = m[0];
      const attrs = {};
      let p = NAME.lastIndex;
      let selfClosing = false;
      for (;;) {
        ATTR.lastIndex = p;
        const a = ATTR.exec(text);
        if (a && /\s/.test(text[p] || '')) {
          if (a[1] in attrs) fail(`attribute ${a[1]} appears twice in <${name}>`);
          attrs[a[1]] = decode(a[2] !== undefined ? a[2] : a[3], (problem) => fail(problem, p));
          p = ATTR.lastIndex;
          continue;
        }
        while (p < n && /\s/.test(text[p])) p++;
        if (text.startsWith('/>', p)) {
          selfClosing = true;
          p += 2;
          break;
        }
        if (text[p] === '>') {
          p += 1;
          break;
        }
        fail(p >= n ? `the file ends inside <${name}>` : `malformed attribute in <${name}>`, p);
      }
      if (rootClosed) fail('a second root element after </osm>');
      if (stack.length === 0) {
        if (name !== 'osm') fail(`the root element is <${name}>, not <osm>: not an OpenStreetMap file`);
        sawRoot = true;
        osm.version = attrs.version || null;
        if (osm.version !== '0.6')
          fail(`expected OSM XML version 0.6, got ${versionText(attrs.version)}`);
      } else element(name, attrs, stack[stack.length - 1]);
      if (!selfClosing) stack.push(name);
      else if (name === 'way') {
        osm.ways.push(way);
        way = null;
      } else if (name === 'node') node = null;
      else if (name === 'osm') rootClosed = true;
      pos = p;
    }
    if (stack.length) fail(`the file ends before </${stack[stack.length - 1]}> (truncated?)`, n);
    if (!sawRoot) fail('no <osm> element: not an OpenStreetMap file', n);
    return osm;

    function element(name, attrs, parent) {
      if (name === 'node' && parent === 'osm') {
        const lat = Number(attrs.lat);
        const lon = Number(attrs.lon);
        if (attrs.id === undefined) fail('a <node> without an id');
        const blank = (v) => v === undefined || v.trim() === '';
        if (!(Math.abs(lat) <= 90) || !(Math.abs(lon) <= 180) || blank(attrs.lat) || blank(attrs.lon))
          fail(`node ${attrs.id}: lat/lon ${quoted(attrs.lat)}, ${quoted(attrs.lon)} are not WGS84 degrees`);
        if (osm.nodes.has(attrs.id)) fail(`node ${attrs.id} appears twice: which position is it?`);
        node = [lat, lon];
        osm.nodes.set(attrs.id, node);
      } else if (name === 'way' && parent === 'osm') {
        if (attrs.id === undefined) fail('a <way> without an id');
        way = { id: attrs.id, refs: [], tags: {} };
      } else if (name === 'nd' && parent === 'way') {
        if (attrs.ref === undefined) fail(`way ${way.id}: an <nd> without a ref`);
        way.refs.push(attrs.ref);
      } else if (name === 'tag' && (parent === 'way' || parent === 'node' || parent === 'relation')) {
        if (attrs.k === undefined || attrs.v === undefined) fail('a <tag> without k and v');
        if (parent === 'way') way.tags[attrs.k] = attrs.v;
      } else if (name === 'bounds' && parent === 'osm') {
        osm.bounds = {
          minlat: Number(attrs.minlat),
          minlon: Number(attrs.minlon),
          maxlat: Number(attrs.maxlat),
          maxlon: Number(attrs.maxlon),
        };
      }
    }
  }

  return { OsmError, parseOsm };
});
