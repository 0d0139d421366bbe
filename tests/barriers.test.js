'use strict';
// Corridor barriers (city/envelope.js routeBarriers): what closes the streets a route does not take
const test = require('node:test');
const assert = require('node:assert/strict');
const envelope = require('../city/envelope.js');
const utils = require('../utils.js');

const edge = (pts, width) => ({
  xs: Float64Array.from(pts, (p) => p[0]),
  ys: Float64Array.from(pts, (p) => p[1]),
  halfWidth: width / 2,
});
// an X junction at (0, 0): streets 100 px wide north and south, 80 px east and west
const X = [
  edge([[0, 0], [0, -400]], 100),
  edge([[0, 0], [400, 0]], 80),
  edge([[0, 0], [0, 400]], 100),
  edge([[0, 0], [-400, 0]], 80),
];

test('a route through an X junction gets barriers across exactly the two arms it does not take', () => {
  const edges = X; // 0 north, 1 east, 2 south, 3 west
  const pieces = envelope.buildPieces(edges);
  const bars = envelope.routeBarriers(pieces, new Set([0, 2]));
  assert.ok(bars.length > 0);
  const crosses = (x1, y1, x2, y2) => {
    for (let s = 0; s < bars.length; s += 4)
      if (utils.segmentHit(x1, y1, x2, y2, bars[s], bars[s + 1], bars[s + 2], bars[s + 3]) >= 0) return true;
    return false;
  };
  assert.equal(crosses(0, 300, 0, -300), false, 'the route (south → north) is open');
  assert.equal(crosses(0, 0, 300, 0), true, 'the east arm is closed');
  assert.equal(crosses(0, 0, -300, 0), true, 'the west arm is closed');
  for (let s = 0; s < bars.length; s += 4) {
    // flush with the route road's kerb lines (x = ±50)
    assert.ok(
      Math.abs(Math.abs(bars[s]) - 50) < 1e-6 && Math.abs(Math.abs(bars[s + 2]) - 50) < 1e-6,
      `barrier at x ${bars[s].toFixed(2)}…${bars[s + 2].toFixed(2)}`,
    );
  }
  const turn = envelope.routeBarriers(pieces, new Set([2, 1])); // south → east
  const crossesT = (x1, y1, x2, y2) => {
    for (let s = 0; s < turn.length; s += 4)
      if (utils.segmentHit(x1, y1, x2, y2, turn[s], turn[s + 1], turn[s + 2], turn[s + 3]) >= 0) return true;
    return false;
  };
  assert.equal(crossesT(0, 300, 0, 0) || crossesT(0, 0, 300, 0), false, 'the turn is open');
  assert.equal(crossesT(0, 0, 0, -300), true, 'straight on is closed');
});

test(
  'two roads that cross without a junction node make one open crossing, and a route past it closes the ' +
    'other',
  () => {
  const edges = [
    edge(
      [
        [0, 300],
        [0, -300],
      ],
      80,
    ),
    edge(
      [
        [-300, 0],
        [300, 0],
      ],
      80,
    ),
  ];
  const pieces = envelope.buildPieces(edges);
  const b = envelope.unionBorders(pieces);
  for (let s = 0; s < b.length; s += 4)
    assert.ok(
      utils.segmentHit(0, 300, 0, -300, b[s], b[s + 1], b[s + 2], b[s + 3]) < 0,
      'no border across the crossing',
    );
  const bars = envelope.routeBarriers(pieces, new Set([0]));
  let closed = false;
  for (let s = 0; s < bars.length; s += 4)
    if (utils.segmentHit(0, 0, 250, 0, bars[s], bars[s + 1], bars[s + 2], bars[s + 3]) >= 0) closed = true;
  assert.ok(closed);
});

test('a route past a sliver island that touches a side street stays closed: the island gets a barrier', () => {
  // the main road (edges 0–2) along y = 0, and a side street that leaves it at x = ±60 in a V and
  // goes on north: between the V and the main road lies a 42 × 38 px island, smaller than a car, so
  // unionBorders makes it road. Before 2026-12-24 the route along the main road lost its wall there,
  // and the corridor opened through the island into the side street (helsinki-r2000005 had one).
  const edges = [
    edge([[-300, 0], [-60, 0]], 60),
    edge([[-60, 0], [60, 0]], 60),
    edge([[60, 0], [300, 0]], 60),
    edge([[-60, 0], [0, -110]], 40),
    edge([[60, 0], [0, -110]], 40),
    edge([[0, -110], [0, -400]], 40),
  ];
  const pieces = envelope.buildPieces(edges);
  const slivers = [];
  const borders = envelope.unionBorders(pieces, undefined, slivers);
  assert.equal(slivers.length, 1, 'the island is dropped as a sliver');
  const walls = (flat) => (x1, y1, x2, y2) => {
    for (let s = 0; s < flat.length; s += 4)
      if (utils.segmentHit(x1, y1, x2, y2, flat[s], flat[s + 1], flat[s + 2], flat[s + 3]) >= 0) return true;
    return false;
  };
  const bars = envelope.routeBarriers(pieces, new Set([0, 1, 2]), undefined, slivers);
  const closed = (x1, y1, x2, y2) => walls(borders)(x1, y1, x2, y2) || walls(bars)(x1, y1, x2, y2);
  // from the main road, through the island, into the side street's left leg
  assert.ok(closed(0, -10, -40, -60), 'the corridor is closed where the island was');
  assert.equal(closed(-250, 0, 250, 0), false, 'the route itself is open');
  // without the slivers, as before: the hole
  const before = envelope.routeBarriers(pieces, new Set([0, 1, 2]));
  assert.equal(walls(borders)(0, -10, -40, -60) || walls(before)(0, -10, -40, -60), false, 'the hole it closes');
  // a route that takes the V too bounds the island all round with its own streets: it stays road
  const all = envelope.routeBarriers(pieces, new Set([0, 1, 2, 3, 4, 5]), undefined, slivers);
  assert.equal(walls(all)(0, -10, 0, -60), false, 'an island inside the route is no barrier');
});

test('no corridor of the held-out north has a hole: its edge is a border or a barrier all round', () => {
  // the route's own boundary where no piece covers it must be a map border, or a barrier where a
  // sliver was made road (5 of these 30 routes had a hole before the fix, helsinki-r2000005 two)
  const nodeio = require('../cli/nodeio.js');
  const pieces = require('../city/pieces.js');
  const cityroutes = require('../city/cityroutes.js');
  const holes = [];
  for (const seed of cityroutes.seeds('heldout', 30)) {
    const c = nodeio.loadTrack(`helsinki-r${seed}`).city;
    const P = c.pieces;
    const near = pieces.pieceIndex(P);
    const route = new Set(c.route.arcs.map((a) => a.edge));
    const walls = [c.borders, c.barriers];
    const walled = (x, y) =>
      walls.some((w) => {
        for (let k = 0; k < w.length; k += 4)
          if (utils.pointSegmentDistance(x, y, w[k], w[k + 1], w[k + 2], w[k + 3]) < 0.05) return true;
        return false;
      });
    P.forEach((p, i) => {
      if (!p.owners.some((e) => route.has(e))) return;
      pieces.forEachOutline(p, (ax, ay, bx, by) => {
        const list = near(Math.min(ax, bx), Math.min(ay, by), Math.max(ax, bx), Math.max(ay, by));
        for (const [t0, t1] of pieces.uncovered(P, list, i, ax, ay, bx, by, 1e-7)) {
          if ((t1 - t0) * Math.hypot(bx - ax, by - ay) < 0.5) continue;
          const t = (t0 + t1) / 2;
          if (!walled(ax + (bx - ax) * t, ay + (by - ay) * t)) holes.push(seed);
        }
      });
    });
  }
  assert.deepEqual([...new Set(holes)], [], 'routes whose corridor has a hole');
});
