'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const path = require('path');
const { execFileSync } = require('child_process');
const graphlib = require('../city/graph.js');
const road = require('../road.js');
const car = require('../car.js');
const simulation = require('../simulation.js');
const fitness = require('../fitness.js');
const network = require('../network.js');
const nodeio = require('../cli/nodeio.js');
const cityroutes = require('../city/cityroutes.js');
const trainer = require('../trainer.js');
const metrics = require('../eval/metrics.js');
const utils = require('../utils.js');
const { straightRoad } = require('./helpers.js');

/** A plus: centre 0, arms north 1, east 2 (one-way out of the centre), south 3, west 4. */
function plus(extra) {
  return Object.assign(
    {
      format: 'neuroevo-track',
      version: 1,
      name: 'plus',
      graph: {
        nodes: [
          [0, 0],
          [0, -900],
          [900, 0],
          [0, 900],
          [-900, 0],
        ],
        edges: [
          { a: 3, b: 0, width: 120, lanes: 2 },
          { a: 0, b: 1, width: 120, lanes: 2 },
          { a: 0, b: 2, width: 80, lanes: 1, oneway: true },
          { a: 4, b: 0, width: 120, lanes: 2 },
        ],
      },
      route: { from: 3, to: 1 },
    },
    extra || {},
  );
}

test('Dijkstra finds the shortest route and keeps to one-way streets', () => {
  const g = graphlib.createGraph({
    nodes: [
      [0, 0],
      [100, 0],
      [200, 0],
      [100, 100],
    ],
    edges: [
      { a: 0, b: 1, width: 50 },
      { a: 1, b: 2, width: 50 },
      { a: 0, b: 3, width: 50 },
      { a: 3, b: 2, width: 50, oneway: true },
    ],
  });
  const r = graphlib.shortestRoute(g, 0, 2);
  assert.deepEqual(r.nodes, [0, 1, 2]);
  assert.equal(r.lengthPx, 200);
  const back = graphlib.shortestRoute(g, 2, 3);
  assert.deepEqual(back.nodes, [2, 1, 0, 3], 'the one-way 3 → 2 is not driven backwards');
  const line = graphlib.routePolyline(g, back);
  assert.deepEqual(line.xs, [200, 100, 0, 100]);
  const bad = plus({ route: { from: 1, to: 2 } });
  assert.ok(road.buildRoad(bad, 'plus.json').routeLengthPx > 0, 'into the one-way arm');
  assert.throws(
    () => road.buildRoad(plus({ route: { from: 2, to: 3 } }), 'plus.json'),
    /plus\.json: route: there is no drivable route from node 2 to node 3/,
  );
});

test('a city route starts on the right half of a two-way street, has no gate in a junction, and is walled off from ' +
  'the other arms', () => {
  const rd = road.buildRoad(plus(), 'plus.json');
  assert.equal(rd.start.x, 30, 'a quarter of 120 px right of the centre line, driving north');
  for (const [a, b] of rd.city.zones)
    for (let g = 1; g < rd.gateCount - 1; g++)
      assert.ok(
        !(rd.gateAt[g] + rd.startAlong > a && rd.gateAt[g] + rd.startAlong < b),
        `gate ${g} is inside a junction zone`,
      );
  assert.equal(rd.city.zones.length, 1);
  assert.ok(Math.abs(rd.routeLengthPx - (1800 - 2 * road.DEFAULTS.endGapPx)) < 1e-9);
  const barrierCrossed = (x1, y1, x2, y2) => {
    for (let i = 0; i < rd.segKind.length; i++)
      if (
        rd.segKind[i] === 2 &&
        utils.segmentHit(x1, y1, x2, y2, rd.segs[i * 4], rd.segs[i * 4 + 1], rd.segs[i * 4 + 2], rd.segs[i * 4 + 3]) >=
          0
      )
        return true;
    return false;
  };
  assert.ok(barrierCrossed(0, 0, 400, 0) && barrierCrossed(0, 0, -400, 0), 'east and west are closed');
  assert.ok(!barrierCrossed(30, 860, 30, -860), 'the route is open');
  const open = road.buildRoad(plus({ route: { from: 3, to: 1, closeSideStreets: false } }), 'plus.json');
  assert.equal(open.segKind.filter((k) => k === 2).length, 0);
});

test('a city car that cuts past a gate is credited with both, and progress follows uneven gates', () => {
  const rd = road.buildRoad(plus(), 'plus.json');
  const ep = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  const k = 3;
  const mid = (g) => [(rd.gates[g * 4] + rd.gates[g * 4 + 2]) / 2, (rd.gates[g * 4 + 1] + rd.gates[g * 4 + 3]) / 2];
  ep.checkpoints[0] = k;
  const [x1, y1] = mid(k + 1);
  const [x2, y2] = mid(k + 2);
  ep.cars.px[0] = x1;
  ep.cars.py[0] = y1 - 5; // beyond gate k + 1, which it went round …
  ep.cars.x[0] = x2;
  ep.cars.y[0] = y2 - 5; // … to just past gate k + 2
  simulation.scoreCar(ep, 0);
  assert.equal(ep.checkpoints[0], k + 2);
  assert.ok(
    Math.abs(ep.progress[0] - (rd.gateAt[k + 2] + 5)) < 1e-6,
    `progress ${ep.progress[0]} at gate ${rd.gateAt[k + 2]}`,
  );
});

test('traffic on a city map follows a route of its own on the right half and starts it again at the end', () => {
  const rd = road.buildRoad(plus({ traffic: [{ from: 4, to: 1, along: 0, speed: 10 }] }), 'plus.json');
  const ep = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  const t = ep.traffic;
  assert.deepEqual([t.x[0], t.y[0]], [-900, 30], 'eastbound on the west arm: right is south (+y)');
  for (let s = 0; s < 100; s++) simulation.stepEpisode(ep); // 1000 px: past the centre, heading north
  assert.ok(Math.abs(t.x[0] - 30) < 1e-9 && t.y[0] < 0, `at ${t.x[0]}, ${t.y[0]}`);
  for (let s = 0; s < 90; s++) simulation.stepEpisode(ep); // 1800 px is the end: started again
  assert.ok(t.x[0] < -800, `started again at ${t.x[0]}`);
});

test('near misses count steps with an obstacle or traffic car within nearMissPx of the body along a ray', () => {
  const run = (offsetPx) => {
    const rd = straightRoad({
      roads: [
        {
          points: [
            [0, 0],
            [0, -2000],
          ],
          width: 200,
          lanes: 1,
        },
      ],
      obstacles: [{ along: 500, offsetPx, w: 30, h: 30 }],
    });
    const ep = simulation.createEpisode(rd, { count: 1, maxSteps: 200 });
    simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
    ep.overrideIndex = 0;
    ep.override[0] = 1;
    ep.override[1] = 0; // straight ahead at full throttle
    simulation.runEpisode(ep);
    return ep;
  };
  const close = run(38);
  const far = run(80);
  assert.equal(close.status[0], simulation.STATUS.TIMEOUT, 'it passes without touching');
  assert.ok(close.nearMisses[0] > 0, 'passing 8 px from an obstacle is a near miss');
  assert.equal(far.nearMisses[0], 0, 'passing 50 px away is not');
  assert.ok(close.violations[0] === far.violations[0], 'obstacles are not boundary violations');
});

test('tailgating (beyond the paper): steps with a vehicle in the path nearer than headwaySteps at the speed', () => {
  // one stopped car 300 px ahead, in the driven lane or in the next one (2 lanes of 50 px)
  const run = (lane, throttle) => {
    const points = [
      [0, 0],
      [0, -2000],
    ];
    const roads = [{ points, width: 100, lanes: 2 }];
    const rd = straightRoad({ roads, traffic: [{ along: 500, lane, speed: 0 }], start: { along: 200, lane: 0 } });
    const ep = simulation.createEpisode(rd, { count: 1, maxSteps: 400 });
    simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
    ep.overrideIndex = 0;
    ep.override[0] = throttle;
    ep.override[1] = 0; // straight ahead
    const seen = [];
    while (ep.running > 0 && ep.time < ep.maxSteps) {
      simulation.stepEpisode(ep);
      seen.push(ep.tailgating[0]);
    }
    return { ep, seen };
  };
  const ahead = run(0, 1);
  assert.equal(ahead.ep.status[0], simulation.STATUS.CRASHED, 'it drives into the stopped car');
  const n = ahead.ep.tailgating[0];
  assert.ok(n > 0 && n < 40, `a few steps before the crash are tailgating (${n})`);
  assert.equal(ahead.seen.indexOf(1), ahead.seen.length - n - 1, 'on every step from the first to the crash');
  const beside = run(1, 1);
  assert.equal(beside.ep.tailgating[0], 0, 'passing a car in the next lane is not tailgating');
  const parked = run(0, 0);
  assert.equal(parked.ep.tailgating[0], 0, 'standing still behind it is not');
});

test('collision feedback takes crashPenalty from a crash and weighs near-miss steps per mille of the budget', () => {
  const T = simulation.STATUS.TIMEOUT;
  const ep = {
    count: 4,
    road: { totalCheckpoints: 10, routeLengthPx: 1000 },
    maxSteps: 1000,
    stallSteps: 300,
    checkpoints: [5, 5, 5, 5],
    disciplined: [500, 500, 500, 500],
    steps: [200, 200, 200, 200],
    violations: [0, 0, 0, 0],
    status: [T, simulation.STATUS.CRASHED, T, T],
    nearMisses: [0, 0, 50, 0],
    sinceCheckpoint: [20, 0, 20, 300],
  };
  const plain = fitness.scoreEpisode(ep, new Float64Array(4), 0);
  const fb = fitness.scoreEpisode(ep, new Float64Array(4), 0, { collisionFeedback: true });
  assert.equal(plain[0], plain[1], 'Eq. 7 alone does not see the crash');
  assert.equal(fb[0], plain[0], 'a car that ran out of budget while still scoring pays nothing');
  assert.ok(Math.abs(plain[1] - fb[1] - fitness.DEFAULTS.crashPenalty) < 1e-9);
  assert.ok(Math.abs(plain[2] - fb[2] - (fitness.DEFAULTS.nearMissWeight * 1000 * 50) / 1000) < 1e-9);
  assert.ok(
    Math.abs(plain[3] - fb[3] - fitness.DEFAULTS.crashPenalty) < 1e-9,
    'a stalled car pays as a crash (stallIsCrash)',
  );
  ep.tailgating = [0, 0, 0, 40];
  const weight0 = fitness.scoreEpisode(ep, new Float64Array(4), 0, { collisionFeedback: true });
  assert.deepEqual(weight0, fb, 'weight 0: no term');
  const tail = fitness.scoreEpisode(ep, new Float64Array(4), 0, { collisionFeedback: true, headwayWeight: 2 });
  assert.ok(Math.abs(fb[3] - tail[3] - (2 * 1000 * 40) / 1000) < 1e-9, 'headwayWeight · 1000 · steps / budget');
  assert.deepEqual(tail.slice(0, 3), fb.slice(0, 3));
  const noStall = fitness.scoreEpisode(ep, new Float64Array(4), 0, { collisionFeedback: true, stallIsCrash: false });
  assert.equal(noStall[3], plain[3]);
  const rd = road.buildRoad(plus(), 'plus.json');
  assert.equal(trainer.feedbackOn(trainer.DEFAULTS, rd), true, 'on for city tracks by default');
  assert.equal(trainer.feedbackOn(trainer.DEFAULTS, straightRoad()), false, 'off on circuits (Eq. 7 as written)');
});

test('route pools: training and test routes stay out of the held-out north, held-out routes stay in it', () => {
  const data = require('../tracks/helsinki.js');
  const m = cityroutes.mapInfo(data);
  const pools = {
    train: cityroutes.seeds('train', 5),
    test: cityroutes.seeds('test', 5),
    heldout: cityroutes.seeds('heldout', 5),
  };
  for (const [pool, seeds] of Object.entries(pools)) {
    for (const seed of seeds) {
      const v = cityroutes.variant(data, seed);
      const r = graphlib.shortestRoute(m.g, v.route.from, v.route.to);
      for (const n of r.nodes)
        assert.equal(
          cityroutes.inArea(m, pool === 'heldout' ? 'heldout' : 'train', n),
          true,
          `${pool} route ${seed} leaves its area at node ${n}`,
        );
      const metres = r.lengthPx / data.osm.pxPerMetre;
      assert.ok(metres >= cityroutes.DEFAULTS.minRouteM && metres <= cityroutes.DEFAULTS.maxRouteM, `${metres} m`);
      assert.equal(v.graph, data.graph, "a route shares its map's graph (its borders are built once)");
    }
  }
  assert.notDeepEqual(cityroutes.variant(data, 0).route, cityroutes.variant(data, 1000000).route);
  assert.deepEqual(nodeio.expandTracks('helsinki:train:2,helsinki:heldout:1'), [
    'helsinki-r0',
    'helsinki-r1',
    'helsinki-r2000000',
  ]);
  assert.throws(() => nodeio.loadTrack('oval-r3'), /oval-r3: tracks\/oval\.js is not a city map/);
});

test('a route with more traffic (MAP-rSEED-tN) is the same route, blocks and adversaries, with N traffic cars', () => {
  const data = require('../tracks/helsinki.js');
  const own = cityroutes.DEFAULTS.traffic;
  for (const level of [0, 2]) {
    const plain = cityroutes.variant(data, 7, level);
    const busy = cityroutes.variant(data, 7, level, false, own + 6);
    assert.deepEqual(busy.route, plain.route);
    assert.deepEqual(busy.obstacles, plain.obstacles, 'the same blocks');
    const first = busy.traffic.slice(0, plain.traffic.length);
    assert.deepEqual(first, plain.traffic, 'its own traffic and adversaries first');
    const extra = busy.traffic.slice(plain.traffic.length);
    assert.equal(extra.length, 6);
    assert.ok(extra.every((t) => t.behaviour === undefined && t.speed >= 1 && t.speed <= 2), 'ordinary traffic cars');
  }
  assert.equal(cityroutes.variant(data, 7, 2, false, own + 6).name, `${data.name}-r7-a2-t${own + 6}`);
  assert.equal(cityroutes.variant(data, 7, 0, false, own).name, `${data.name}-r7`, 'the default count is not named');
  assert.deepEqual(cityroutes.parseName('helsinki-r7-a2-t9-open'), {
    map: 'helsinki',
    seed: 7,
    level: 2,
    open: true,
    traffic: 9,
    yielding: false,
  });
  const loaded = nodeio.loadTrack('helsinki-r7-t9');
  assert.equal(loaded.source.traffic.length, 9);
  assert.equal(nodeio.isDrawnName('helsinki-r7-a2-t9'), true, 'workers rebuild it by name');
  assert.equal(nodeio.isDrawnName('helsinki-r7-a2-t9-y-open'), true, 'and one whose traffic yields');
  const few = /helsinki-r7-t2: a route's traffic must be a whole number ≥ 3/;
  assert.throws(() => nodeio.loadTrack('helsinki-r7-t2'), few);
});

test('a malformed road graph is refused naming the field', () => {
  const bad = (mutate, re) => {
    const t = plus();
    mutate(t);
    assert.throws(() => road.buildRoad(t, 'plus.json'), re);
  };
  bad((t) => {
    t.graph.edges[1].b = 9;
  }, /plus\.json: graph\.edges\[1\]\.b: must be at most 4, got 9/);
  bad((t) => {
    t.graph.edges[0].width = 5;
  }, /graph\.edges\[0\]\.width: must be at least 20/);
  bad((t) => {
    t.graph.edges[0].points = [[0, 900]];
  }, /graph\.edges\[0\]\.points: two consecutive points are the same/);
  bad((t) => {
    t.route = { from: 3 };
  }, /route\.to: expected a finite number/);
  bad((t) => {
    t.roads = [];
  }, /roads: a track has either roads or a graph, not both/);
  bad((t) => {
    t.traffic = [{ from: 0, to: 0, along: 0, speed: 1 }];
  }, /traffic\[0\]\.to: the destination is the start node/);
  bad((t) => {
    t.buildings = [
      [
        [0, 0],
        [1, 1],
      ],
    ];
  }, /buildings\[0\]: expected a polygon of at least 3/);
});

test('an urban evaluation: the metrics of Table 3 on held-out Helsinki routes, through evaluate.js', () => {
  const dir = require('fs').mkdtempSync(path.join(require('os').tmpdir(), 'city-'));
  const net = network.createNetwork('8-10-2');
  const genome = network.initGenome(net, utils.createRng(5));
  const file = path.join(dir, 'brain.json');
  require('fs').writeFileSync(file, JSON.stringify(network.toJSON(net, genome, {})));
  const out = JSON.parse(
    execFileSync(
      process.execPath,
      [
        path.join(__dirname, '..', 'cli', 'evaluate.js'),
        '--brain',
        file,
        '--tracks',
        'helsinki:test:2,helsinki:heldout:1',
        '--json',
      ],
      { encoding: 'utf8' },
    ),
  );
  assert.deepEqual(
    out.perTrack.map((t) => t.track),
    ['helsinki-r1000000', 'helsinki-r1000001', 'helsinki-r2000000'],
  );
  for (const t of out.perTrack) {
    assert.ok(t.totalCheckpoints > 10);
    assert.ok(t.successRate >= 0 && t.successRate <= 100);
    assert.ok(t.navigationScore >= 0 && t.navigationScore <= 1);
  }
  assert.equal(out.summary.episodes, 3);
});

test('cars learn to drive a Helsinki route from a brain evolved on the oval (curriculum)', () => {
  const oval = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 3, maxGenerations: 10 });
  while (!oval.stopped) trainer.step(oval);
  const rd = nodeio.loadTrack('helsinki-r1');
  const city = trainer.createTrainer([rd], { seed: 3, maxGenerations: 12, initGenome: oval.best.genome });
  const first = trainer.step(city);
  let last = first;
  while (!city.stopped) last = trainer.step(city);
  assert.ok(
    first.maxCheckpoints < rd.totalCheckpoints / 2,
    `the oval brain alone gets ${first.maxCheckpoints} of ${rd.totalCheckpoints} checkpoints`,
  );
  assert.equal(last.maxCheckpoints, rd.totalCheckpoints);
  assert.ok(last.finished >= 10, `${last.finished} cars finish the route in generation 12`);
  const ep = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(ep, trainer.finalBest(city).genome, [0]);
  const m = metrics.runAndMeasure(ep)[0];
  assert.equal(m.status, 'finished', 'the saved brain drives the route to its destination');
});

test('a car that keeps moving through a junction zone, whose gates are dropped, is not timed out as stalled', () => {
  // the zone round the junction drops the gates within 72 px of it (cityroad.js zoneMarginPx), so two
  // checkpoints lie 3 spacings apart: 600 steps at 0.5 px/step, beyond the 300-step stall limit
  const rd = road.buildRoad(plus(), 'plus.json');
  const gaps = Array.from(rd.gateLen.slice(0, rd.gateCount - 1));
  assert.ok(Math.max(...gaps) > 300 && Math.min(...gaps) < 102, `gaps ${gaps}`);
  const drive = (speedShare) => {
    const ep = simulation.createEpisode(rd, { count: 1, stallSteps: 300, maxSteps: 20000 });
    simulation.resetEpisode(ep, new Float64Array(ep.net.size), [1]);
    ep.overrideIndex = 0;
    ep.override[1] = 0; // the route runs straight north
    while (ep.running > 0) {
      ep.override[0] = speedShare;
      car.holdSpeed(ep.cars, 0, ep.override, 0, ep.spec);
      simulation.stepEpisode(ep);
    }
    return ep;
  };
  const slow = drive(0.5 / 3);
  const ended = `ended ${car.statusName(slow.status[0])} at ${slow.progress[0]} px`;
  assert.equal(slow.status[0], simulation.STATUS.FINISHED, ended);
  assert.ok(slow.steps[0] > 3000, `${slow.steps[0]} steps: it drove at 0.5 px/step`);
  const parked = drive(0);
  assert.equal(parked.status[0], simulation.STATUS.TIMEOUT, 'a car that stands still is still timed out');
  assert.equal(parked.steps[0], 300);
});
