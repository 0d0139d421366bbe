/* tracks/highway.js — Highway: the classic Phase 1 scene, a straight 3-lane road 180 px wide with 7 slow traffic cars ahead
 * A track is data: this wrapper registers it as TRACKS['highway'] in a page (loaded by <script>,
 * since file:// pages cannot fetch JSON) and exports it in Node. Format: docs/formats.md.
 */
(function (root, track) {
  if (typeof module === 'object' && module.exports) module.exports = track;
  else (root.TRACKS = root.TRACKS || {})[track.name] = track;
})(typeof self !== 'undefined' ? self : this, {
  "format": "neuroevo-track",
  "version": 1,
  "name": "highway",
  "title": "Highway",
  "description": "the classic Phase 1 scene, a straight 3-lane road 180 px wide with 7 slow traffic cars ahead",
  "roads": [
    {
      "points": [
        [0, 300], [0, -30000]
      ],
      "closed": false,
      "width": 180,
      "lanes": 3
    }
  ],
  "route": {
    "checkpointSpacingPx": 100
  },
  "start": {
    "along": 200,
    "lane": 1
  },
  "traffic": [
    {
      "along": 400,
      "lane": 1,
      "speed": 2
    },
    {
      "along": 600,
      "lane": 0,
      "speed": 2
    },
    {
      "along": 600,
      "lane": 2,
      "speed": 2
    },
    {
      "along": 800,
      "lane": 0,
      "speed": 2
    },
    {
      "along": 800,
      "lane": 1,
      "speed": 2
    },
    {
      "along": 1000,
      "lane": 1,
      "speed": 2
    },
    {
      "along": 1000,
      "lane": 2,
      "speed": 2
    }
  ],
  "maxSteps": 3000
});
