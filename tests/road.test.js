'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const road = require('../road.js');
const roadpath = require('../roadpath.js');
const grid = require('../grid.js');
const utils = require('../utils.js');
const { validateTrack, TrackError } = require('../formats/trackformat.js');
const nodeio = require('../cli/nodeio.js');
const helpers = require('./helpers.js');

const base = () => ({
  format: 'neuroevo-track',
  version: 1,
  name: 't',
  roads: [
    {
      points: [
        [0, 0],
        [0, -1000],
      ],
      width: 100,
      lanes: 2,
    },
  ],
});

test('the segment grid returns every segment that touches a box, once, and none far away', () => {
  const r = utils.createRng(11);
  const segs = new Float64Array(400 * 4);
  for (let i = 0; i < segs.length; i += 4) {
    segs[i] = r() * 1000;
    segs[i + 1] = r() * 1000;
    segs[i + 2] = segs[i] + (r() - 0.5) * 200;
    segs[i + 3] = segs[i + 1] + (r() - 0.5) * 200;
  }
  const g = grid.buildSegmentGrid(segs, { cellSizePx: 50 });
  const out = new Int32Array(400);
  for (let q = 0; q < 200; q++) {
    const x0 = r() * 1000;
    const y0 = r() * 1000;
    const box = [x0, y0, x0 + r() * 150, y0 + r() * 150];
    const n = grid.collectSegments(g, box, out);
    const got = new Set(Array.from(out.subarray(0, n)));
    assert.equal(got.size, n, 'no duplicates');
    for (let s = 0; s < 400; s++) {
      const p = s * 4;
      const bx0 = Math.min(segs[p], segs[p + 2]);
      const bx1 = Math.max(segs[p], segs[p + 2]);
      const by0 = Math.min(segs[p + 1], segs[p + 3]);
      const by1 = Math.max(segs[p + 1], segs[p + 3]);
      const overlaps = bx0 <= box[2] && bx1 >= box[0] && by0 <= box[3] && by1 >= box[1];
      if (overlaps) assert.ok(got.has(s), `segment ${s} overlaps the box but was not returned`);
      const far = bx0 > box[2] + 100 || bx1 < box[0] - 100 || by0 > box[3] + 100 || by1 < box[1] - 100;
      if (far) assert.ok(!got.has(s), `segment ${s} is two cells away but was returned`);
    }
  }
});

test('a straight open road has two borders at ± width / 2, end caps and evenly spaced gates', () => {
  const t = base();
  t.route = { checkpointSpacingPx: 100 };
  t.start = { along: 100, lane: 1 };
  const rd = road.buildRoad(t, 't.json');
  assert.equal(rd.segs.length / 4, 4); // left, right, two caps
  const xs = new Set();
  for (let i = 0; i < 2; i++) {
    xs.add(rd.segs[i * 4]);
    xs.add(rd.segs[i * 4 + 2]);
  }
  assert.deepEqual(
    [...xs].sort((a, b) => a - b),
    [-50, 50],
  );
  assert.equal(rd.start.x, 25); // lane 1 of 2 is right of centre by a quarter width
  assert.equal(rd.start.y, -100);
  assert.equal(rd.start.angleRad + 0, 0); // heading up the screen
  // (1000 − 40 end gap − 100 start) / 100 ≈ 9 checkpoints, gate 0 at the start line
  assert.equal(rd.totalCheckpoints, 9);
  assert.equal(rd.gateCount, 10);
  assert.ok(Math.abs(rd.gateY[0] + 100) < 1e-9);
  assert.ok(Math.abs(rd.gateLen[0] - 860 / 9) < 1e-9);
});

test('a closed circuit has gates all round it, and its last checkpoint is the start line', () => {
  const rd = nodeio.loadTrack('oval');
  assert.equal(rd.gateCount, rd.totalCheckpoints);
  assert.ok(Math.abs(rd.routeLengthPx - rd.path.length) < 1e-6);
  for (let g = 0; g < rd.gateCount; g++) {
    const w = Math.hypot(rd.gates[g * 4 + 2] - rd.gates[g * 4], rd.gates[g * 4 + 3] - rd.gates[g * 4 + 1]);
    assert.ok(Math.abs(w - 140) < 1e-6, `gate ${g} spans the 140 px road`);
  }
});

test('every shipped track builds, starts on its road and inside its borders', () => {
  const names = nodeio.listTracks();
  assert.deepEqual(names, ['hairpins', 'helsinki', 'highway', 'kamppi', 'obstacles', 'oval', 'scurves']);
  for (const n of names) {
    const rd = nodeio.loadTrack(n);
    let min = Infinity;
    for (let s = 0; s < rd.segs.length; s += 4)
      min = Math.min(
        min,
        utils.pointSegmentDistance(rd.start.x, rd.start.y, rd.segs[s], rd.segs[s + 1], rd.segs[s + 2], rd.segs[s + 3]),
      );
    assert.ok(min > 30, `${n}: the start is ${min.toFixed(1)} px from the nearest solid edge`);
  }
  assert.equal(nodeio.loadTrack('highway').traffic.length, 7);
  assert.equal(nodeio.loadTrack('obstacles').obstacles.length, 7);
});

test('pointAt walks a path by arc length, with tangent and width', () => {
  const p = roadpath.makePath([0, 100, 100], [0, 0, 100], [10, 20, 30], false);
  const out = new Float64Array(5);
  roadpath.pointAt(p, 150, out, 0);
  assert.deepEqual(Array.from(out), [100, 50, 0, 1, 25]);
  roadpath.pointAt(p, 50, out, 1);
  assert.deepEqual(Array.from(out), [50, 0, 1, 0, 15]);
});

function rejects(mutate, field, pattern) {
  const t = base();
  mutate(t);
  assert.throws(
    () => validateTrack(t, 'my-track.json'),
    (e) => {
      assert.ok(e instanceof TrackError);
      assert.equal(e.field, field);
      assert.ok(e.message.startsWith(`my-track.json: ${field}: `), e.message);
      if (pattern) assert.match(e.message, pattern);
      return true;
    },
  );
}

test('a malformed track is rejected with one message naming the file and the field', () => {
  rejects((t) => {
    t.format = 'other';
  }, 'format');
  rejects((t) => {
    t.version = 2;
  }, 'version');
  rejects((t) => {
    delete t.name;
  }, 'name');
  rejects((t) => {
    t.roads = [];
  }, 'roads');
  rejects(
    (t) => {
      t.roads[0].points = [[0, 0]];
    },
    'roads[0].points',
    /at least 2/,
  );
  rejects(
    (t) => {
      t.roads[0].points[1] = [0, 'x'];
    },
    'roads[0].points[1]',
    /finite numbers/,
  );
  rejects(
    (t) => {
      t.roads[0].points.push([0, -1000]);
    },
    'roads[0].points[1]',
    /length 0/,
  );
  rejects(
    (t) => {
      t.roads[0].width = -5;
    },
    'roads[0].width',
    /at least 20/,
  );
  rejects(
    (t) => {
      t.roads[0].widths = [100];
    },
    'roads[0].widths',
    /one width per point/,
  );
  rejects(
    (t) => {
      t.roads[0].lanes = 1.5;
    },
    'roads[0].lanes',
    /whole number/,
  );
  rejects(
    (t) => {
      t.route = { laps: 2 };
    },
    'route.laps',
    /closed road/,
  );
  rejects((t) => {
    t.start = { lane: 5 };
  }, 'start.lane');
  rejects((t) => {
    t.obstacles = [{ along: 100, w: 10 }];
  }, 'obstacles[0].h');
  // a misspelt field is refused, not ignored: `offset` for `offsetPx` put the block in the middle of the road
  rejects(
    (t) => {
      t.obstacles = [{ along: 100, w: 10, h: 20 }, { along: 300, w: 10, h: 20, offset: 40 }];
    },
    'obstacles[1].offset',
    /no such field \(an obstacle has x, y, along, offsetPx, angleRad, w, h, block\)/,
  );
  rejects((t) => {
    t.obstacles = [{ along: 100, w: 10, h: 20, block: 'yes' }];
  }, 'obstacles[0].block');
  // a road with widths took no notice of a width beside them
  rejects((t) => {
    t.roads[0].widths = t.roads[0].points.map(() => 120);
  }, 'roads[0].width', /a road takes width or widths \(one per point\), not both/);
  // a block placed by x, y was placed there, and an along or offsetPx beside them was ignored
  const byXY = /an obstacle placed by x, y takes no along or offsetPx/;
  rejects((t) => {
    t.obstacles = [{ x: 10, y: 20, offsetPx: 40, w: 10, h: 20 }];
  }, 'obstacles[0].offsetPx', byXY);
  rejects((t) => {
    t.obstacles = [{ along: 300, x: 10, y: 20, w: 10, h: 20 }];
  }, 'obstacles[0].along', byXY);
  // a block placed by along / offsetPx wholly off its road (570 for 57) was accepted, and stood beyond the wall
  const reach = 'the road reaches at most 50 px either side of its centre line, the block is 40 px';
  const offRoad = `570 px puts the block off the road (${reach}): at most ±70; a block meant to stand off the road`;
  rejects((t) => {
    t.obstacles = [{ along: 100, offsetPx: 570, w: 40, h: 30 }];
  }, 'obstacles[0].offsetPx', new RegExp(`: ${offRoad.replace(/[()]/g, '\\$&')} is placed by x, y$`));
  rejects((t) => {
    t.obstacles = [{ along: 100, offsetPx: -1e300, w: 40, h: 30 }];
  }, 'obstacles[0].offsetPx', /must be at least -10000000/);
  const touching = Object.assign(base(), { obstacles: [{ along: 100, offsetPx: -70, w: 40, h: 30 }] });
  assert.ok(validateTrack(touching), 'a block whose side touches the road is on it');
  rejects((t) => {
    t.traffic = [{ along: 100, lane: 0, speed: NaN }];
  }, 'traffic[0].speed');
  rejects((t) => {
    t.traffic = {};
  }, 'traffic');
});

test('a misspelt field anywhere in a track is refused, naming it, not ignored', () => {
  // each would have been ignored: the default used instead of what the file meant
  rejects((t) => {
    t.maxStep = 500;
  }, 'maxStep', /no such field \(a track of roads has format, version, name, .*maxSteps\)/);
  rejects((t) => {
    t.route = { checkpointSpacing: 50 };
  }, 'route.checkpointSpacing', /no such field \(a circuit's route has road, checkpointSpacingPx, laps\)/);
  rejects((t) => {
    t.start = { alongPx: 100 };
  }, 'start.alongPx', /no such field \(the start has along, lane\)/);
  rejects((t) => {
    t.roads[0].lane = 3;
  }, 'roads[0].lane', /no such field \(a road has points, closed, smooth, width, widths, lanes\)/);
  rejects((t) => {
    t.traffic = [{ along: 100, lane: 0, speed: 2, lvl: 2 }];
  }, 'traffic[0].lvl', /no such field \(a traffic car on a circuit has along, lane, speed, behaviour, level\)/);
  rejects((t) => {
    t.buildings = [];
  }, 'buildings', /no such field \(a track of roads has/);
  rejects((t) => {
    t.title = ['Oval'];
  }, 'title', /expected a text/);
  rejects((t) => {
    t.description = 7;
  }, 'description', /expected a text/);
  const city = (mutate) => {
    const t = helpers.plusTrack(600, { width: 120, lanes: 2 });
    mutate(t);
    return () => validateTrack(t, 'my-map.json');
  };
  const refused = (mutate, field, pattern) =>
    assert.throws(city(mutate), (e) => e.field === field && e.message.startsWith(`my-map.json: ${field}: `) &&
      pattern.test(e.message));
  assert.doesNotThrow(city(() => {}));
  refused((t) => {
    t.route.closeSideStreet = true;
  }, 'route.closeSideStreet', /a city track's route has from, to, via, checkpointSpacingPx, closeSideStreets, open/);
  refused((t) => {
    t.route.laps = 2;
  }, 'route.laps', /no such field/);
  refused((t) => {
    t.graph.node = [];
  }, 'graph.node', /a road graph has nodes, edges/);
  refused((t) => {
    t.graph.edges[1].one_way = true;
  }, 'graph.edges[1].one_way', /a street has a, b, points, width, lanes, oneway, name, highway/);
  refused((t) => {
    t.graph.edges[1].highway = 3;
  }, 'graph.edges[1].highway', /expected a text/);
  refused((t) => {
    t.traffic = [{ from: 3, to: 1, along: 0, speed: 1, lane: 1 }];
  }, 'traffic[0].lane', /a traffic car on a city map has from, to, via, along, speed, behaviour, level/);
  refused((t) => {
    t.roads = [];
  }, 'roads', /either roads or a graph/);
  refused((t) => {
    t.maxsteps = 10;
  }, 'maxsteps', /a city track \(a road graph\) has .*attribution, osm, buildings, maxSteps/);
  // what a city map records about where it came from is not checked field by field
  assert.doesNotThrow(city((t) => (t.osm = { file: 'x.osm', anything: 1 })));
});

test('a curve too tight for its width is rejected where it happens', () => {
  const t = {
    format: 'neuroevo-track',
    version: 1,
    name: 'tight',
    roads: [
      {
        points: [
          [0, 0],
          [60, 0],
          [60, 60],
          [0, 60],
        ],
        closed: true,
        width: 100,
      },
    ],
  };
  assert.throws(() => road.buildRoad(t, 'tight.json'), /tight\.json: roads\[0\]: the road border crosses itself/);
});

test('a block or a traffic car placed past the end of an open road is refused, where a closed one goes round', () => {
  // both used to stand at the road's end (2000 px), wherever the file put them
  const line = { points: [[0, 0], [0, -2000]], width: 100, lanes: 2 };
  const open = (extra) => Object.assign(base(), { roads: [line] }, extra);
  const past = (extra, field) =>
    assert.throws(
      () => road.buildRoad(open(extra), 'end.json'),
      (e) => {
        assert.equal(e.field, field);
        assert.equal(e.message, `end.json: ${field}: 5000 px is past the end of the road (road length 2000 px)`);
        return true;
      },
    );
  past({ obstacles: [{ along: 900, w: 20, h: 20 }, { along: 5000, w: 20, h: 20 }] }, 'obstacles[1].along');
  past({ traffic: [{ along: 5000, lane: 0, speed: 1 }] }, 'traffic[0].along');
  const atTheEnd = road.buildRoad(open({ obstacles: [{ along: 2000, w: 20, h: 20 }] }), 'end.json');
  assert.equal(atTheEnd.obstacles[0].y, -2000, 'at the end itself: accepted');
  const square = { points: [[0, 0], [1000, 0], [1000, 1000], [0, 1000]], closed: true, smooth: 4, width: 140 };
  const loop = Object.assign(base(), { roads: [square], obstacles: [{ along: 5000, w: 20, h: 20 }] });
  assert.equal(road.buildRoad(loop, 'loop.json').obstacles.length, 1, 'a closed road goes round');
});

test("a block placed along a city map's route past its end is refused; it used to stand at the destination", () => {
  const { PLUS_MAP } = require('./helpers.js');
  const blocked = (along) => Object.assign({}, PLUS_MAP, { obstacles: [{ along, w: 20, h: 20 }] });
  assert.throws(
    () => road.buildRoad(blocked(99999), 'plus.json'),
    (e) => {
      assert.equal(e.field, 'obstacles[0].along');
      const says = 'obstacles[0].along: 99999 px is past the end of the route (route length 3000 px)';
      assert.equal(e.message, `plus.json: ${says}`);
      return true;
    },
  );
  const on = road.buildRoad(blocked(1000), 'plus.json');
  assert.deepEqual([on.obstacles[0].x, on.obstacles[0].y], [0, 500], 'one along the route is placed on it');
});

test('loadTrack names a missing track, bad JSON and a bad field by file', () => {
  const fs = require('fs');
  const os = require('os');
  const path = require('path');
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'track-'));
  assert.throws(
    () => nodeio.loadTrack('nosuch'),
    /tracks\/nosuch\.js: no such track \(shipped tracks: hairpins, helsinki, highway/,
  );
  const bad = path.join(dir, 'bad.json');
  fs.writeFileSync(bad, '{"format": ');
  assert.throws(
    () => nodeio.loadTrack(bad),
    (e) => e.message.startsWith(`${bad}: (file): not valid JSON`),
  );
  const wrong = path.join(dir, 'wrong.json');
  fs.writeFileSync(wrong, JSON.stringify(Object.assign(base(), { start: { along: 'far' } })));
  assert.throws(
    () => nodeio.loadTrack(wrong),
    (e) => e.message === `${wrong}: start.along: expected a finite number, got "far"`,
  );
});
