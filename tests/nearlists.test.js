'use strict';
// Each car's list of the segments near it (grid.createNearCache, issue 18): the sensor and the
// collision test read it instead of the grid's cells, and keep it while the car moves less than
// the margin. It must never change a result: every reading, what each ray hit, the collision and
// the clearance are the same, bit for bit, as a test of every segment of the map against every
// ray, whether a list is fresh, kept from earlier steps, or too short to hold them all.
const test = require('node:test');
const assert = require('node:assert/strict');
const nodeio = require('../cli/nodeio.js');
const grid = require('../grid.js');
const car = require('../car.js');
const sensor = require('../sensor.js');
const raycast = require('../raycast.js');
const simulation = require('../simulation.js');
const utils = require('../utils.js');

const N = 60;

/** An episode on rd, or on rd with one grid cell holding every segment and no near lists (every
 * ray tested against every segment of the map). */
function episodeOn(rd, brute) {
  const road = brute ? Object.assign({}, rd, { grid: grid.buildSegmentGrid(rd.segs, { cellSizePx: 1e9 }) }) : rd;
  const ep = simulation.createEpisode(road, { count: N });
  if (brute) {
    const m = rd.segs.length / 4;
    ep.world.rayNear = grid.createNearCache(N, m, ep.sensor.rayLengthPx, 24, 0); // capacity 0: ask the grid
    ep.world.bodyNear = grid.createNearCache(N, m, ep.spec.radius + ep.spec.violationMarginPx, 24, 0);
  }
  return ep;
}

/** Every car's readings, ray kinds, collision and clearance. */
function look(ep) {
  const out = { readings: [], kinds: [], hits: [], clear: [] };
  for (let i = 0; i < N; i++) {
    raycast.castRays(ep.sensor, ep.world, ep.cars, i, ep.readings, i * 8, ep.dists, ep.rayKinds);
    out.hits.push(car.collideCar(ep.cars, i, ep.world, ep.spec));
    out.clear.push(ep.cars.borderDist[i]);
  }
  out.readings = Array.from(ep.readings);
  out.kinds = Array.from(ep.rayKinds);
  return out;
}

function sameBits(a, b, what) {
  for (const k of Object.keys(a)) {
    assert.equal(a[k].length, b[k].length);
    for (let j = 0; j < a[k].length; j++) assert.ok(Object.is(a[k][j], b[k][j]), `${what}: ${k}[${j}]`);
  }
}

for (const track of ['kamppi', 'obstacles', 'highway']) {
  test(`${track}: near lists give every reading, hit and clearance of a test against every segment`, () => {
    const rd = nodeio.loadTrack(track);
    const fast = episodeOn(rd, false);
    const brute = episodeOn(rd, true);
    const small = episodeOn(rd, false);
    const m = rd.segs.length / 4;
    small.world.rayNear = grid.createNearCache(N, m, small.sensor.rayLengthPx, 24, 3); // most lists overflow
    const rng = utils.createRng(7);
    // cars near random border points, any heading: some touching, some across a border
    for (let i = 0; i < N; i++) {
      const s = Math.floor(rng() * m) * 4;
      const x = rd.segs[s] + (rng() - 0.5) * 80;
      const y = rd.segs[s + 1] + (rng() - 0.5) * 80;
      const a = rng() * 2 * Math.PI;
      for (const ep of [fast, brute, small]) car.placeCar(ep.cars, i, x, y, a, ep.spec);
    }
    let kept = 0;
    for (let step = 0; step < 40; step++) {
      const made = fast.world.rayNear.made;
      const want = look(brute);
      sameBits(look(fast), want, `step ${step}`);
      sameBits(look(small), want, `step ${step}, short lists`);
      if (fast.world.rayNear.made === made) kept++;
      // every car moves up to 3 px and turns a little; every 15th step one jumps far
      for (let i = 0; i < N; i++) {
        const far = step % 15 === 14 && i % 7 === 0;
        const dx = far ? 500 * (rng() - 0.5) : 6 * (rng() - 0.5);
        const dy = far ? 500 * (rng() - 0.5) : 6 * (rng() - 0.5);
        const a = fast.cars.angle[i] + 0.04 * (rng() - 0.5); // at most 0.02 rad: full lock at top speed is 0.05
        const x = fast.cars.x[i] + dx;
        const y = fast.cars.y[i] + dy;
        for (const ep of [fast, brute, small]) car.placeCar(ep.cars, i, x, y, a, ep.spec);
      }
    }
    assert.ok(kept > 10, `the lists were kept across steps (${kept} of 40 steps remade none)`);
    assert.ok(fast.world.rayNear.made > N, 'and remade when the cars left their margins');
  });
}

test('a list of what is ahead leaves out what is behind, and is remade past its margin or a turn of 0.1 rad', () => {
  // roads 100 px ahead of a car heading up (−y), and 100 px and 40 px behind it; reach 150, margin 12
  const segs = Float64Array.from([0, -100, 100, -100, 0, 100, 100, 100, 0, 40, 100, 40]);
  const g = grid.buildSegmentGrid(segs);
  const c = grid.createNearCache(1, 3, 150, 12, 8, true);
  const xs = Float64Array.from([50]);
  const ys = Float64Array.from([0]);
  const list = () => Array.from(c.items.subarray(0, c.count[0])).sort();
  // the road 100 px behind is more than 12 + 150 × 0.1 + 1 = 28 px behind: left out; the one 40 px behind kept
  const sins = Float64Array.from([0]);
  const coss = Float64Array.from([1]);
  assert.equal(grid.nearSegmentsAhead(c, g, xs, ys, sins, coss, 0), 1);
  assert.deepEqual(list(), [0]);
  assert.equal(grid.nearSegments(grid.createNearCache(1, 3, 150, 12, 8), g, xs, ys, 0), 3, 'a plain list has all');
  const turned = (a) => {
    sins[0] = Math.sin(a);
    coss[0] = Math.cos(a);
    return grid.nearSegmentsAhead(c, g, xs, ys, sins, coss, 0);
  };
  turned(0.09); // kept while it turns less than 0.1 rad
  assert.equal(c.made, 1);
  turned(Math.PI / 2 + 0.2); // turned to face the side: remade, and what is now ahead of it is in the list
  assert.equal(c.made, 2);
  assert.deepEqual(list(), [0, 1, 2]);
  ys[0] = 13; // 13 px on: remade
  turned(Math.PI / 2 + 0.2);
  assert.equal(c.made, 3);
});

test('a list holds the segments within its reach of where it was made, and is remade past its margin', () => {
  const segs = Float64Array.from([0, 0, 100, 0, 0, 300, 100, 300, 500, 0, 500, 100]);
  const g = grid.buildSegmentGrid(segs);
  const c = grid.createNearCache(1, 3, 150, 24, 8);
  const xs = Float64Array.from([50]);
  const ys = Float64Array.from([100]);
  assert.equal(grid.nearSegments(c, g, xs, ys, 0), 1); // (0,0)–(100,0) is 100 px away; the others 200 and 400
  assert.deepEqual(Array.from(c.items.subarray(0, 1)), [0]);
  ys[0] = 120; // 20 px on: the same list
  assert.equal(grid.nearSegments(c, g, xs, ys, 0), 1);
  assert.equal(c.made, 1);
  ys[0] = 130; // 30 px from where it was made: remade, and the top road (170 px) is now within 175
  assert.equal(grid.nearSegments(c, g, xs, ys, 0), 2);
  assert.equal(c.made, 2);
  const tiny = grid.createNearCache(1, 3, 1000, 24, 2);
  assert.equal(grid.nearSegments(tiny, g, xs, ys, 0), -1, 'more segments near than the list holds');
});
