'use strict';
// Small hand-built worlds for the tests.
const road = require('../road.js');

/** A straight open road going up from (0, 0), width w, with optional traffic and obstacles. */
function straightRoad(extra) {
  return road.buildRoad(
    Object.assign(
      {
        format: 'neuroevo-track',
        version: 1,
        name: 'straight',
        roads: [
          {
            points: [
              [0, 0],
              [0, -2000],
            ],
            width: 100,
            lanes: 1,
          },
        ],
        start: { along: 200 },
      },
      extra || {},
    ),
    'straight.json',
  );
}

module.exports = { straightRoad };
