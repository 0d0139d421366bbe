/* tracks/scurves.js — S-curves: a loop with an S-bend on each straight, 120 px wide
 * A track is data: this wrapper registers it as TRACKS['scurves'] in a page (loaded by <script>,
 * since file:// pages cannot fetch JSON) and exports it in Node. Format: docs/formats.md.
 */
(function (root, track) {
  if (typeof module === 'object' && module.exports) module.exports = track;
  else (root.TRACKS = root.TRACKS || {})[track.name] = track;
})(typeof self !== 'undefined' ? self : this, {
  "format": "neuroevo-track",
  "version": 1,
  "name": "scurves",
  "title": "S-curves",
  "description": "a loop with an S-bend on each straight, 120 px wide",
  "roads": [
    {
      "points": [
        [0, 300], [75, 300], [150, 300], [230, 279], [289, 220], [333, 171], [394, 143], [460, 143],
        [521, 171], [566, 220], [624, 279], [704, 300], [804, 300], [875, 289], [939, 256], [990, 205],
        [1023, 141], [1034, 70], [1023, -1], [990, -65], [939, -116], [875, -149], [804, -160], [729, -160],
        [654, -160], [574, -139], [516, -80], [471, -31], [410, -3], [344, -3], [283, -31], [239, -80],
        [180, -139], [100, -160], [0, -160], [-71, -149], [-135, -116], [-186, -65], [-219, -1], [-230, 70],
        [-219, 141], [-186, 205], [-135, 256], [-71, 289]
      ],
      "closed": true,
      "smooth": 2,
      "width": 120,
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
