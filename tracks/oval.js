/* tracks/oval.js — Oval: an ellipse 900 × 520 px, 140 px wide, the easiest circuit
 * A track is data: this wrapper registers it as TRACKS['oval'] in a page (loaded by <script>,
 * since file:// pages cannot fetch JSON) and exports it in Node. Format: docs/formats.md.
 */
(function (root, track) {
  if (typeof module === 'object' && module.exports) module.exports = track;
  else (root.TRACKS = root.TRACKS || {})[track.name] = track;
})(typeof self !== 'undefined' ? self : this, {
  "format": "neuroevo-track",
  "version": 1,
  "name": "oval",
  "title": "Oval",
  "description": "an ellipse 900 × 520 px, 140 px wide, the easiest circuit",
  "roads": [
    {
      "points": [
        [0, 260], [172, 240], [318, 184], [416, 99], [450, 0], [416, -99], [318, -184], [172, -240],
        [0, -260], [-172, -240], [-318, -184], [-416, -99], [-450, 0], [-416, 99], [-318, 184], [-172, 240]
      ],
      "closed": true,
      "smooth": 4,
      "width": 140,
      "lanes": 2
    }
  ],
  "route": {
    "checkpointSpacingPx": 100,
    "laps": 1
  },
  "start": {
    "along": 0,
    "lane": 0
  }
});
