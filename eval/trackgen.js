/* eval/trackgen.js — seeded procedural circuits, for training on more layouts and for testing on
 * layouts never seen (MetaDrive's protocol: train on a few maps, test on many unseen ones).
 * Owns: the generator, its parameters and the disjoint seed ranges. DOM-free; a generated track
 * is an ordinary track object (formats/trackformat.js), so everything else treats it like a shipped one.
 *
 * A circuit: n control points at evenly spaced angles (jittered), radius R·(1 + Σ bumps), a
 * Catmull–Rom centre line, a width that varies between control points, and obstacles placed along
 * the route in random lanes. A layout whose border crosses itself, or whose tightest bend is
 * sharper than the car can take, is redrawn from the next sub-seed (deterministically).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/trackgen', [
  'utils',
  'road',
  'roadpath',
], function (utils, road, roadpath) {
  'use strict';

  const RANGES = Object.freeze({
    train: [0, 1000000], // seeds a training curriculum may use
    test: [1000000, 2000000], // seeds only evaluation uses: no test track is ever trained on
    validation: [2000000, 3000000], // seeds design choices are measured on, so the test pool stays untouched
  });

  const DEFAULTS = Object.freeze({
    points: [9, 14], // control points (inclusive range)
    radiusPx: [380, 560], // mean radius
    bumpiness: [0.08, 0.28], // amplitude of the radius noise, as a fraction of the radius
    widthPx: [105, 165], // road width, drawn per control point
    obstacles: [0, 6], // obstacles on the route
    obstacleSizePx: [26, 40],
    minBendRadiusPx: 95, // tightest centre-line bend accepted (the car turns on a 60 px radius)
    lanes: 2,
    traffic: [0, 0], // slow cars keeping their lane round the circuit (drawn last: none, no draw)
    trafficSpeedPx: [1, 2], // px/step, as a city route's traffic (the learner's top speed is 3)
  });

  // layout families: the generator with another setting. dense: two to three times the obstacles
  // on narrower roads, never used in training (track adaptation, Table 3); busy: the default roads
  // with 3–9 obstacles, a training family for fresh draws (eval/curriculum.js); three: 3-lane roads
  // (50–63 px lanes, as the shipped obstacles track's 57) with 1–7 blocks in any lane, the middle
  // one too, so a block can have road on both sides; traffic: 2–5 slow cars in random lanes (and
  // 0–3 blocks), to overtake or follow, as on the highway and in the city; follow: one narrow lane
  // with 1–3 slower cars ahead (1.5–2.5 px/step) and no room to pass: brake and follow, as behind
  // a city route's traffic.
  const FAMILIES = Object.freeze({
    dense: Object.freeze({ obstacles: [8, 12], widthPx: [110, 140], name: 'dense' }),
    busy: Object.freeze({ obstacles: [3, 9], name: 'busy' }),
    three: Object.freeze({ lanes: 3, widthPx: [150, 190], obstacles: [1, 7], name: 'three' }),
    traffic: Object.freeze({ obstacles: [0, 3], traffic: [2, 5], name: 'traffic' }),
    follow: Object.freeze({
      lanes: 1,
      widthPx: [60, 80],
      obstacles: [0, 0],
      traffic: [1, 3],
      trafficSpeedPx: [1.5, 2.5],
      name: 'follow',
    }),
  });

  const between = (rng, [lo, hi]) => lo + (hi - lo) * rng();
  const intBetween = (rng, [lo, hi]) => lo + Math.floor((hi - lo + 1) * rng());

  function tightestBend(path) {
    let min = Infinity;
    for (let i = 0; i < path.n; i++) {
      const a = (i - 1 + path.n) % path.n;
      const b = (i + 1) % path.n;
      const ax = path.x[a];
      const ay = path.y[a];
      const bx = path.x[i];
      const by = path.y[i];
      const cx = path.x[b];
      const cy = path.y[b];
      const A = Math.hypot(bx - ax, by - ay);
      const B = Math.hypot(cx - bx, cy - by);
      const C = Math.hypot(cx - ax, cy - ay);
      const cross = Math.abs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax));
      if (cross > 1e-9) min = Math.min(min, (A * B * C) / (2 * cross));
    }
    return min;
  }

  function draw(seed, sub, o) {
    const rng = utils.createRng(utils.deriveSeed(seed, 71, sub));
    const n = intBetween(rng, o.points);
    const R = between(rng, o.radiusPx);
    const amp = between(rng, o.bumpiness);
    const phase = [rng() * 6.283, rng() * 6.283, rng() * 6.283];
    const freq = [2, 3, 5].map((f) => f);
    const wt = [rng(), rng() * 0.6, rng() * 0.3];
    const aspect = 0.55 + 0.45 * rng();
    const points = [];
    const widths = [];
    for (let k = 0; k < n; k++) {
      const th = (2 * Math.PI * (k + (rng() - 0.5) * 0.35)) / n;
      let r = 1;
      for (let j = 0; j < 3; j++) r += amp * wt[j] * Math.sin(freq[j] * th + phase[j]);
      points.push([Math.round(R * r * Math.sin(th)), Math.round(R * aspect * r * Math.cos(th))]);
      widths.push(Math.round(between(rng, o.widthPx)));
    }
    const track = {
      format: 'neuroevo-track',
      version: 1,
      name: `${o.name || 'gen'}-${seed}`,
      title: `Generated ${seed}${o.name ? ` (${o.name})` : ''}`,
      description: `procedural circuit, seed ${seed}`,
      roads: [{ points, closed: true, smooth: 4, widths, lanes: o.lanes }],
      route: { checkpointSpacingPx: 100, laps: 1 },
      start: { along: 0, lane: 0 },
      obstacles: [],
    };
    const built = road.buildRoad(track, `generated seed ${seed}`); // throws if a border crosses itself
    if (tightestBend(built.path) < o.minBendRadiusPx) throw new Error('bend too tight');
    const count = intBetween(rng, o.obstacles);
    const L = built.path.length;
    const tmp = new Float64Array(5);
    for (let k = 0; k < count; k++) {
      const along = Math.round(L * (0.12 + (0.85 * (k + rng() * 0.6)) / Math.max(1, count)));
      roadpath.pointAt(built.path, along, tmp, 0);
      const lane = intBetween(rng, [0, o.lanes - 1]);
      const size = Math.round(between(rng, o.obstacleSizePx));
      track.obstacles.push({
        along,
        offsetPx: Math.round(built.laneOffset(lane, tmp[4])),
        w: size,
        h: Math.round(size * 0.8),
      });
    }
    if (o.traffic[1] > 0) track.traffic = drawTraffic(rng, o, L);
    road.buildRoad(track, `generated seed ${seed}`);
    return track;
  }

  /** Slow cars spread over the lap from 150 px ahead of the start, each in a random lane. */
  function drawTraffic(rng, o, L) {
    const count = intBetween(rng, o.traffic);
    const out = [];
    for (let k = 0; k < count; k++) {
      const along = Math.round(150 + ((L - 300) * (k + rng() * 0.6)) / count);
      const lane = intBetween(rng, [0, o.lanes - 1]);
      out.push({ along, lane, speed: Math.round(between(rng, o.trafficSpeedPx) * 100) / 100 });
    }
    return out;
  }

  /** The circuit of a seed (a track object). The same seed always gives the same track. */
  function generate(seed, options) {
    if (!Number.isInteger(seed) || seed < 0)
      throw new Error(`trackgen: seed must be a whole number ≥ 0, got ${seed}`);
    const o = Object.assign({}, DEFAULTS, options || {});
    for (let sub = 0; sub < 200; sub++) {
      try {
        return draw(seed, sub, o);
      } catch (e) {
        /* redraw from the next sub-seed */
      }
    }
    throw new Error(`trackgen: no valid circuit for seed ${seed} in 200 draws`);
  }

  /** `count` seeds of a split ('train' or 'test'), from its start (plus offset). */
  function seeds(split, count, offset) {
    const r = RANGES[split];
    if (!r) throw new Error(`trackgen: split must be train, test or validation, got ${JSON.stringify(split)}`);
    const out = [];
    for (let k = 0; k < count; k++) {
      const s = r[0] + (offset || 0) + k;
      if (s >= r[1]) throw new Error(`trackgen: the ${split} range ends at ${r[1]}`);
      out.push(s);
    }
    return out;
  }

  function splitOf(seed) {
    for (const [split, [lo, hi]] of Object.entries(RANGES)) if (seed >= lo && seed < hi) return split;
    return null;
  }

  return { RANGES, DEFAULTS, FAMILIES, generate, seeds, splitOf, tightestBend };
});
