'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const envelope = require('../city/envelope.js');
const utils = require('../utils.js');

const edge = (pts, width) => ({
  xs: Float64Array.from(pts, (p) => p[0]),
  ys: Float64Array.from(pts, (p) => p[1]),
  halfWidth: width / 2,
});
const arm = (angleDeg, len) => [
  Math.round(Math.cos((angleDeg * Math.PI) / 180) * len * 1e6) / 1e6,
  Math.round(Math.sin((angleDeg * Math.PI) / 180) * len * 1e6) / 1e6,
];

/** Junction layouts: every arm starts at the junction node (0, 0). */
const LAYOUTS = {
  T: [
    edge(
      [
        [-400, 0],
        [0, 0],
      ],
      100,
    ),
    edge(
      [
        [0, 0],
        [400, 0],
      ],
      100,
    ),
    edge(
      [
        [0, 0],
        [0, 400],
      ],
      70,
    ),
  ],
  X: [
    edge(
      [
        [0, 0],
        [0, -400],
      ],
      100,
    ),
    edge(
      [
        [0, 0],
        [400, 0],
      ],
      80,
    ),
    edge(
      [
        [0, 0],
        [0, 400],
      ],
      100,
    ),
    edge(
      [
        [0, 0],
        [-400, 0],
      ],
      80,
    ),
  ],
  'five-way': [0, 72, 144, 216, 288].map((a, k) => edge([[0, 0], arm(a, 420)], 60 + 10 * k)),
  curved: [
    edge(
      [
        [0, 0],
        [120, -20],
        [230, -70],
        [320, -150],
        [380, -250],
      ],
      90,
    ), // a bending arm
    edge(
      [
        [0, 0],
        [-150, 30],
        [-280, 100],
        [-360, 200],
      ],
      90,
    ),
    edge(
      [
        [0, 0],
        [10, 200],
        [60, 380],
      ],
      60,
    ),
  ],
};

/** Distance from point (x, y) to an edge's centre line, minus its half-width (< 0: inside). */
function signedClearance(e, x, y) {
  let d = Infinity;
  for (let i = 0; i + 1 < e.xs.length; i++)
    d = Math.min(d, utils.pointSegmentDistance(x, y, e.xs[i], e.ys[i], e.xs[i + 1], e.ys[i + 1]));
  return d - e.halfWidth;
}

for (const [name, edges] of Object.entries(LAYOUTS)) {
  test(`${name} junction: the borders are closed loops on the union's boundary, none across a mouth`, () => {
    const pieces = envelope.buildPieces(edges);
    const b = envelope.unionBorders(pieces);
    assert.ok(b.length / 4 > 10, 'there are borders');
    // closed: after welding, every endpoint is shared by exactly two segments
    const degree = new Map();
    for (let i = 0; i < b.length; i += 2) {
      const k = `${b[i]},${b[i + 1]}`;
      degree.set(k, (degree.get(k) || 0) + 1);
    }
    for (const [k, d] of degree)
      assert.equal(d, 2, `endpoint ${k} is on ${d} segments: a border is missing or doubled`);
    // on the boundary: a border midpoint is outside every envelope (clearance ≥ 0, up to the
    // disc polygon's sagitta) and on one of them — never inside another road's envelope, which
    // is what a segment left across a junction mouth would be
    const sagitta = 1 - Math.cos(Math.PI / envelope.DEFAULTS.discSides);
    for (let i = 0; i < b.length; i += 4) {
      const mx = (b[i] + b[i + 2]) / 2;
      const my = (b[i + 1] + b[i + 3]) / 2;
      let min = Infinity;
      let minRel = Infinity;
      for (const e of edges) {
        const c = signedClearance(e, mx, my);
        if (c < min) {
          min = c;
          minRel = c / e.halfWidth;
        }
      }
      assert.ok(
        minRel > -sagitta - 1e-9,
        `${name}: border midpoint (${mx.toFixed(1)}, ${my.toFixed(1)}) lies ${(-min).toFixed(2)} px inside a road`,
      );
      assert.ok(
        min < 1e-6,
        `${name}: border midpoint (${mx.toFixed(1)}, ${my.toFixed(1)}) is ${min.toFixed(2)} px off every road`,
      );
    }
    // open mouths: driving along each arm's centre line from the junction crosses no border
    for (const e of edges) {
      for (let k = 0; k + 1 < e.xs.length; k++) {
        for (let s = 0; s + 4 <= b.length; s += 4) {
          assert.ok(
            utils.segmentHit(e.xs[k], e.ys[k], e.xs[k + 1], e.ys[k + 1], b[s], b[s + 1], b[s + 2], b[s + 3]) < 0,
            `${name}: a border cuts an arm's centre line`,
          );
        }
      }
    }
    // walls present: from the middle of each arm's first segment, a sideways probe meets a border
    // at the road's half-width
    for (const e of edges) {
      const ax = e.xs[0];
      const ay = e.ys[0];
      const bx = e.xs[1];
      const by = e.ys[1];
      const len = Math.hypot(bx - ax, by - ay);
      const mx = ax + (bx - ax) * 0.8;
      const my = ay + (by - ay) * 0.8;
      const nx = -(by - ay) / len;
      const ny = (bx - ax) / len;
      for (const side of [1, -1]) {
        let best = Infinity;
        for (let s = 0; s < b.length; s += 4) {
          const t = utils.segmentHit(
            mx,
            my,
            mx + side * nx * 1000,
            my + side * ny * 1000,
            b[s],
            b[s + 1],
            b[s + 2],
            b[s + 3],
          );
          if (t >= 0) best = Math.min(best, t * 1000);
        }
        assert.ok(
          best <= e.halfWidth + 1e-6,
          `${name}: no wall beside an arm (nearest ${best.toFixed(1)} px, half-width ${e.halfWidth})`,
        );
      }
    }
  });
}

test('a dead end is capped, and a width change is joined without a gap', () => {
  const edges = [
    edge(
      [
        [0, 0],
        [300, 0],
      ],
      120,
    ),
    edge(
      [
        [300, 0],
        [600, 0],
      ],
      60,
    ),
  ];
  const b = envelope.unionBorders(envelope.buildPieces(edges));
  const hits = (x1, y1, x2, y2) => {
    for (let s = 0; s < b.length; s += 4)
      if (utils.segmentHit(x1, y1, x2, y2, b[s], b[s + 1], b[s + 2], b[s + 3]) >= 0) return true;
    return false;
  };
  assert.ok(hits(550, 0, 700, 0), 'the narrow end is capped');
  assert.ok(hits(50, 0, -100, 0), 'the wide end is capped');
  assert.ok(!hits(10, 0, 590, 0), 'the road is open along its length');
  assert.ok(hits(320, 0, 320, 100) && hits(320, 0, 320, -100), 'the narrow part has walls on both sides');
});

test('no solid sliver inside a junction of the shipped maps: every small closed border is a road of its own', () => {
  const cityroad = require('../city/cityroad.js');
  const nodeio = require('../cli/nodeio.js');
  for (const name of ['helsinki', 'kamppi']) {
    const m = cityroad.buildCity(require(`../tracks/${name}.js`), name);
    const b = m.borders;
    // closed chains of border segments, by shared endpoints
    const n = b.length / 4;
    const parent = Array.from({ length: n }, (_, i) => i);
    const find = (i) => (parent[i] === i ? i : (parent[i] = find(parent[i])));
    const at = new Map();
    for (let s = 0; s < n; s++) {
      for (const k of [0, 2]) {
        const key = `${b[4 * s + k]},${b[4 * s + k + 1]}`;
        if (at.has(key)) parent[find(s)] = find(at.get(key));
        else at.set(key, s);
      }
    }
    const boxes = new Map();
    for (let s = 0; s < n; s++) {
      const r = find(s);
      const box = boxes.get(r) || [Infinity, Infinity, -Infinity, -Infinity];
      for (const k of [0, 2]) {
        box[0] = Math.min(box[0], b[4 * s + k]);
        box[1] = Math.min(box[1], b[4 * s + k + 1]);
        box[2] = Math.max(box[2], b[4 * s + k]);
        box[3] = Math.max(box[3], b[4 * s + k + 1]);
      }
      boxes.set(r, box);
    }
    for (const box of boxes.values()) {
      const size = Math.hypot(box[2] - box[0], box[3] - box[1]);
      if (size >= 60) continue; // smaller than a car's length is no place a car can be
      const cx = (box[0] + box[2]) / 2;
      const cy = (box[1] + box[3]) / 2;
      const r = size / 2 + 1;
      const ring = [
        [cx - r, cy],
        [cx + r, cy],
        [cx, cy - r],
        [cx, cy + r],
      ];
      const roadAllRound = ring.every(([x, y]) => envelope.containsPoint(m.pieces, x, y));
      assert.ok(!roadAllRound, `${name}: a ${size.toFixed(1)} px border in the carriageway at (${cx | 0}, ${cy | 0})`);
    }
    assert.ok(nodeio.loadTrack(name).segs.length > 0);
  }
});

test('no border lies inside the road however far the map reaches (a far street moved the index cells)', () => {
  // a junction of wide streets, and a street that runs 400 000 px away: the piece index then lost pieces a
  // box met off its box's diagonal, and disc arcs across street mouths stayed borders (26 segments here)
  const S = 1800;
  for (const far of [5000, 400000, 1600000]) {
    const nodes = [[S, 0], [0, 0], [-S, 0], [-S, -S], [0, -S], [0, S], [-far, -far]];
    const ends = [[0, 1, 128], [1, 2, 128], [2, 3, 128], [3, 4, 128], [4, 1, 128], [1, 5, 128], [3, 6, 72]];
    const pieces = envelope.buildPieces(ends.map(([a, b, w]) => edge([nodes[a], nodes[b]], w)));
    const flat = envelope.unionBorders(pieces);
    const deep = (x, y) =>
      pieces.some((p) => p.box[0] < x && x < p.box[2] && p.box[1] < y && y < p.box[3] &&
        envelope.insideInterval(p.poly, x, y, x, y, 0.5, p.sign) !== null);
    const inside = [];
    for (let s = 0; s < flat.length; s += 4) {
      const x = (flat[s] + flat[s + 2]) / 2;
      const y = (flat[s + 1] + flat[s + 3]) / 2;
      if (deep(x, y)) inside.push(`(${x.toFixed(0)}, ${y.toFixed(0)})`);
    }
    assert.deepEqual(inside, [], `far ${far}: border segments half a px or more inside a street`);
  }
});

test('a car starts clear of the road on a map that reaches far: its route is driven, not ended at once', () => {
  const road = require('../road.js');
  const simulation = require('../simulation.js');
  const network = require('../network.js');
  const car = require('../car.js');
  const S = 1800;
  const data = {
    format: 'neuroevo-track',
    version: 1,
    name: 'block',
    graph: {
      // a square block west of junction 1, a street east of it, one-way streets in from the north and
      // out to the south, and a one-way street from the block's far corner 1.6 million px away
      nodes: [[S, 0], [0, 0], [-S, 0], [-S, -S], [0, -S], [0, S], [-1.6e6, -1.6e6]],
      edges: [
        { a: 0, b: 1, width: 128, lanes: 2 },
        { a: 1, b: 2, width: 128, lanes: 2 },
        { a: 2, b: 3, width: 128, lanes: 2 },
        { a: 3, b: 4, width: 128, lanes: 2 },
        { a: 4, b: 1, width: 128, lanes: 2, oneway: true },
        { a: 1, b: 5, width: 128, lanes: 2, oneway: true },
        { a: 3, b: 6, width: 72, lanes: 1, oneway: true },
      ],
    },
    route: { from: 1, to: 4 },
  };
  const rd = road.buildRoad(data, 'block.json');
  const net = network.createNetwork('8-10-2');
  const ep = simulation.createEpisode(rd, { count: 1, net });
  simulation.resetEpisode(ep, new Float64Array(net.size), null);
  assert.equal(car.collideCar(ep.cars, 0, ep.world, ep.spec), car.HIT.NONE, 'it started across a border');
});
