'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const graph = require('../city/graph.js');
const utils = require('../utils.js');

/** A random connected-ish graph of n nodes: a chain plus random chords, some one-way. */
function randomGraph(seed, n, extra) {
  const rng = utils.createRng(seed);
  const nodes = Array.from({ length: n }, () => [Math.round(rng() * 1000), Math.round(rng() * 1000)]);
  const edges = [];
  const add = (a, b) => {
    if (a !== b && (nodes[a][0] !== nodes[b][0] || nodes[a][1] !== nodes[b][1]))
      edges.push({ a, b, width: 40, oneway: rng() < 0.3 });
  };
  for (let i = 1; i < n; i++) add(utils.randInt(rng, i), i);
  for (let k = 0; k < extra; k++) add(utils.randInt(rng, n), utils.randInt(rng, n));
  return graph.createGraph({ nodes, edges });
}

/** Bellman–Ford: the brute-force check. */
function bellmanFord(g, from) {
  const dist = new Float64Array(g.nodeCount).fill(Infinity);
  dist[from] = 0;
  for (let round = 0; round < g.nodeCount; round++) {
    let changed = false;
    for (let u = 0; u < g.nodeCount; u++) {
      if (!Number.isFinite(dist[u])) continue;
      for (const arc of g.out[u]) {
        const d = dist[u] + g.edges[arc.edge].length;
        if (d < dist[arc.to] - 1e-9) {
          dist[arc.to] = d;
          changed = true;
        }
      }
    }
    if (!changed) break;
  }
  return dist;
}

test('Dijkstra gives the brute-force (Bellman–Ford) distance on random graphs with one-way edges, and a route that ' +
  'drives it', () => {
  for (let seed = 1; seed <= 40; seed++) {
    const g = randomGraph(seed, 25 + (seed % 15), 30 + seed);
    const from = seed % g.nodeCount;
    const sp = graph.shortestPaths(g, from);
    const bf = bellmanFord(g, from);
    for (let v = 0; v < g.nodeCount; v++) {
      if (!Number.isFinite(bf[v])) {
        assert.equal(sp.dist[v], Infinity, `seed ${seed}: node ${v} should be unreachable`);
        continue;
      }
      assert.ok(Math.abs(sp.dist[v] - bf[v]) < 1e-6, `seed ${seed}: node ${v}: ${sp.dist[v]} vs ${bf[v]}`);
      if (v === from) continue;
      const r = graph.routeTo(sp, from, v);
      assert.equal(r.nodes[0], from);
      assert.equal(r.nodes[r.nodes.length - 1], v);
      let len = 0;
      r.arcs.forEach((arc, k) => {
        const e = g.edges[arc.edge];
        assert.ok(arc.forward || !e.oneway, 'a one-way edge is never driven backwards');
        assert.deepEqual(
          [arc.forward ? e.a : e.b, arc.forward ? e.b : e.a],
          [r.nodes[k], r.nodes[k + 1]],
          'consecutive arcs join',
        );
        len += e.length;
      });
      assert.ok(Math.abs(len - bf[v]) < 1e-6);
    }
  }
});

test('hand-checked Helsinki routes: the Esplanadi one-way pair, and two-way streets driven straight along', () => {
  const data = require('../tracks/helsinki.js');
  const g = graph.createGraph(data.graph);
  const streets = (from, to) => {
    const r = graph.shortestRoute(g, from, to);
    return {
      names: [...new Set(r.arcs.map((a) => g.edges[a.edge].name))],
      metres: Math.round(r.lengthPx / data.osm.pxPerMetre),
    };
  };
  // Eteläesplanadi is one-way eastbound: east along it is 510 m; back west goes round by
  // Pohjoisesplanadi (westbound) and Mannerheimintie.
  assert.deepEqual(streets(107, 117), { names: ['Eteläesplanadi'], metres: 510 });
  const back = streets(117, 107);
  assert.ok(
    !back.names.includes('Eteläesplanadi') && back.names.includes('Pohjoisesplanadi') && back.metres === 773,
    JSON.stringify(back),
  );
  assert.deepEqual(streets(261, 693), { names: ['Annankatu'], metres: 460 });
  assert.deepEqual(streets(693, 261), { names: ['Annankatu'], metres: 460 });
  assert.deepEqual(streets(430, 578), { names: ['Kasarmikatu'], metres: 335 });
});

test('the polyline of a route joins its edges once at each junction and follows their shapes', () => {
  const g = graph.createGraph({
    nodes: [
      [0, 0],
      [100, 0],
      [100, 100],
    ],
    edges: [
      { a: 0, b: 1, points: [[50, -20]], width: 40 },
      { a: 2, b: 1, points: [[150, 50]], width: 60 },
    ],
  });
  const r = graph.shortestRoute(g, 0, 2);
  const line = graph.routePolyline(g, r);
  assert.deepEqual(line.xs, [0, 50, 100, 150, 100]);
  assert.deepEqual(line.ys, [0, -20, 0, 50, 100]);
  assert.deepEqual(line.ws, [40, 40, 40, 60, 60]);
});
