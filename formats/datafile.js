/* formats/datafile.js — the bytes of a brain, track or OSM file → its text, and JSON text → a value, the
 * same way in Node and in the page, so that one file gets one verdict in both.
 * Owns: the encodings accepted (UTF-8, with or without a byte-order mark; UTF-16 is refused), the
 * deepest JSON nesting read, and the messages naming the file. DOM-free (TextDecoder is in both).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('formats/datafile', [
  'utils',
], function (utils) {
  'use strict';

  // deeper JSON is refused before parsing: no brain or track nests past a few levels, and a
  // 100,000-deep file overflows the parser's stack in a browser but not in Node
  const MAX_JSON_DEPTH = 64;

  /** Text of a file's bytes (Uint8Array): UTF-8, a leading byte-order mark dropped. Throws a
   * DataError (or `ErrorClass`) naming the file for UTF-16 or bytes that are not UTF-8. */
  function decodeText(bytes, fileName, ErrorClass) {
    const E = ErrorClass || utils.DataError;
    const b0 = bytes[0];
    const b1 = bytes[1];
    if ((b0 === 0xff && b1 === 0xfe) || (b0 === 0xfe && b1 === 0xff))
      throw new E(fileName, '(file)', 'UTF-16 text: save it as UTF-8');
    const start = b0 === 0xef && b1 === 0xbb && bytes[2] === 0xbf ? 3 : 0;
    try {
      return new TextDecoder('utf-8', { fatal: true }).decode(bytes.subarray(start));
    } catch (e) {
      throw new E(fileName, '(file)', 'not UTF-8 text');
    }
  }

  /** The value of JSON text. Throws a DataError (or `ErrorClass`) naming the file for text that is
   * not JSON or nests deeper than MAX_JSON_DEPTH. A leading byte-order mark is ignored. */
  function parseJSON(text, fileName, ErrorClass) {
    const E = ErrorClass || utils.DataError;
    const body = text.charCodeAt(0) === 0xfeff ? text.slice(1) : text;
    const depth = nesting(body);
    if (depth > MAX_JSON_DEPTH) throw new E(fileName, '(file)', `JSON nested deeper than ${MAX_JSON_DEPTH} levels`);
    try {
      return JSON.parse(body);
    } catch (e) {
      throw new E(fileName, '(file)', `not valid JSON: ${e.message}`);
    }
  }

  /** The deepest [ / { nesting of JSON text, strings skipped (stops counting past the limit). */
  function nesting(text) {
    let depth = 0;
    let deepest = 0;
    for (let i = 0; i < text.length; i++) {
      const c = text.charCodeAt(i);
      if (c === 0x22) {
        for (i++; i < text.length && text.charCodeAt(i) !== 0x22; i++) if (text.charCodeAt(i) === 0x5c) i++;
      } else if (c === 0x5b || c === 0x7b) {
        depth++;
        if (depth > deepest) deepest = depth;
        if (deepest > MAX_JSON_DEPTH) return deepest;
      } else if (c === 0x5d || c === 0x7d) depth--;
    }
    return deepest;
  }

  return { MAX_JSON_DEPTH, decodeText, parseJSON };
});
