/* cli/trackfile.js — writes a track object as a shipped track script (tracks/*.js: the wrapper that
 * registers it in a page and exports it in Node) or as .json, one list item per line so a diff
 * of a map stays readable. Node-only helper of osm2track.js and tools; DOM-free.
 */
'use strict';

const LISTS = new Set(['nodes', 'edges', 'obstacles', 'traffic', 'buildings', 'roads']);

/** JSON text with each item of the long lists on a line of its own. */
function formatTrack(track, indent) {
  const pad = indent || '';
  const lines = ['{'];
  const keys = Object.keys(track).filter((k) => track[k] !== undefined);
  keys.forEach((k, i) => {
    const v = track[k];
    const comma = i < keys.length - 1 ? ',' : '';
    if (k === 'graph') {
      lines.push(`${pad}  "graph": {`);
      const gk = Object.keys(v);
      gk.forEach((g, j) =>
        lines.push(`${pad}    ${JSON.stringify(g)}: ${list(v[g], `${pad}    `)}${j < gk.length - 1 ? ',' : ''}`),
      );
      lines.push(`${pad}  }${comma}`);
    } else if (LISTS.has(k) && Array.isArray(v))
      lines.push(`${pad}  ${JSON.stringify(k)}: ${list(v, `${pad}  `)}${comma}`);
    else lines.push(`${pad}  ${JSON.stringify(k)}: ${JSON.stringify(v)}${comma}`);
  });
  lines.push(`${pad}}`);
  return lines.join('\n');
}

function list(arr, pad) {
  if (!arr.length) return '[]';
  return `[\n${arr.map((x) => `${pad}  ${JSON.stringify(x)}`).join(',\n')}\n${pad}]`;
}

/** Text that can sit in a block comment and only be read: no comment end, no line break. */
function commentText(text) {
  return String(text)
    .replace(/\*\//g, '*\\/')
    .replace(/[\r\n\u2028\u2029]+/g, ' ');
}

/** The text of tracks/NAME.js for track (with a header naming what it is and where it is from).
 * The track itself is JSON; the header is comment text (commentText), so no title runs as code. */
function trackScript(track, header) {
  const name = commentText(track.name);
  return `/* tracks/${name}.js — ${commentText(header || track.title)}
 * A track is data: this wrapper registers it as TRACKS['${name}'] in a page (loaded by <script>,
 * since file:// pages cannot fetch JSON) and exports it in Node. Format: docs/formats.md.
 */
(function (root, track) {
  if (typeof module === 'object' && module.exports) module.exports = track;
  else (root.TRACKS = root.TRACKS || {})[track.name] = track;
})(typeof self !== 'undefined' ? self : this, ${formatTrack(track)});
`;
}

module.exports = { formatTrack, trackScript };
