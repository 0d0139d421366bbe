/* tracks/obstacles.js — Obstacles: a 3-lane loop, 170 px wide, with seven blocks to weave around
 * A track is data: this wrapper registers it as TRACKS['obstacles'] in a page (loaded by <script>,
 * since file:// pages cannot fetch JSON) and exports it in Node. Format: docs/formats.md.
 */
(function (root, track) {
  if (typeof module === 'object' && module.exports) module.exports = track;
  else (root.TRACKS = root.TRACKS || {})[track.name] = track;
})(typeof self !== 'undefined' ? self : this, {
  "format": "neuroevo-track",
  "version": 1,
  "name": "obstacles",
  "title": "Obstacles",
  "description": "a 3-lane loop, 170 px wide, with seven blocks to weave around",
  "roads": [
    {
      "points": [
        [0, 320], [214, 296], [396, 226], [517, 122], [560, 0], [517, -122], [396, -226], [214, -296],
        [0, -320], [-214, -296], [-396, -226], [-517, -122], [-560, 0], [-517, 122], [-396, 226], [-214, 296]
      ],
      "closed": true,
      "smooth": 4,
      "width": 170,
      "lanes": 3
    }
  ],
  "route": {
    "checkpointSpacingPx": 100,
    "laps": 1
  },
  "start": {
    "along": 0,
    "lane": 1
  },
  "obstacles": [
    {
      "along": 400,
      "offsetPx": -57,
      "w": 40,
      "h": 30
    },
    {
      "along": 750,
      "offsetPx": 57,
      "w": 40,
      "h": 30
    },
    {
      "along": 1100,
      "offsetPx": 0,
      "w": 40,
      "h": 30
    },
    {
      "along": 1450,
      "offsetPx": -57,
      "w": 40,
      "h": 30
    },
    {
      "along": 1800,
      "offsetPx": 57,
      "w": 40,
      "h": 30
    },
    {
      "along": 2150,
      "offsetPx": 0,
      "w": 40,
      "h": 30
    },
    {
      "along": 2500,
      "offsetPx": -57,
      "w": 40,
      "h": 30
    }
  ]
});
