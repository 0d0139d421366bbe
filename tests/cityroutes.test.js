'use strict';
// City routes: Dijkstra on the road graph, a route's start, gates and barriers, the stall clock in a
// junction zone, the route pools and their variants, and a malformed graph refused.
const test = require('node:test');
const assert = require('node:assert/strict');
const graphlib = require('../city/graph.js');
const road = require('../road.js');
const car = require('../car.js');
const simulation = require('../simulation.js');
const nodeio = require('../cli/nodeio.js');
const cityroutes = require('../city/cityroutes.js');
const utils = require('../utils.js');
const { cityPlus } = require('./helpers.js');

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
  const bad = cityPlus({ route: { from: 1, to: 2 } });
  assert.ok(road.buildRoad(bad, 'plus.json').routeLengthPx > 0, 'into the one-way arm');
  assert.throws(
    () => road.buildRoad(cityPlus({ route: { from: 2, to: 3 } }), 'plus.json'),
    /plus\.json: route: there is no drivable route from node 2 to node 3/,
  );
});

test('a city route starts on the right half of a two-way street, has no gate in a junction, and is walled off from ' +
  'the other arms', () => {
  const rd = road.buildRoad(cityPlus(), 'plus.json');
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
  const open = road.buildRoad(cityPlus({ route: { from: 3, to: 1, closeSideStreets: false } }), 'plus.json');
  assert.equal(open.segKind.filter((k) => k === 2).length, 0);
});

test('a city car that cuts past a gate is credited with both, and progress follows uneven gates', () => {
  const rd = road.buildRoad(cityPlus(), 'plus.json');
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
    const t = cityPlus();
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

test('a car that keeps moving through a junction zone, whose gates are dropped, is not timed out as stalled', () => {
  // the zone round the junction drops the gates within 72 px of it (cityroad.js zoneMarginPx), so two
  // checkpoints lie 3 spacings apart: 600 steps at 0.5 px/step, beyond the 300-step stall limit
  const rd = road.buildRoad(cityPlus(), 'plus.json');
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
