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

/** Runs a command's main(argv) with its progress and report kept off the test output; resolves to
 * its exit code. */
async function quietMain(main, argv) {
  const write = process.stdout.write;
  process.stdout.write = () => true;
  try {
    return await main(argv);
  } finally {
    process.stdout.write = write;
  }
}

module.exports = { straightRoad, quietMain };
