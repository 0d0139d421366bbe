/* bench/sparse.js — `npm run bench -- --only sparse`: maps that are mostly empty space, whose
 * memory must follow the roads' length and not their bounding box (grid.js's sparse grid):
 *   diagonal   a 125-byte track, one open road from (0, 0) to (800000, 800000) px
 *   two-towns  an OSM file of two 25-node street grids 72 km apart (read by osmxml.js, converted by
 *              city/osm.js)
 * Each is built and driven (150 random brains, 300 steps) in a child process of its own, which
 * reports its build and drive times and its peak RSS. Node-only.
 */
'use strict';
const { spawnSync } = require('child_process');

const KINDS = ['diagonal', 'two-towns'];

/** OSM XML of two n × n street grids, the second `apartDeg` degrees north-east of the first. */
function twoTowns(n, apartDeg) {
  const lines = ['<?xml version="1.0"?>', '<osm version="0.6">'];
  const ways = [];
  for (const [t, lat0, lon0] of [
    [0, 60.17, 24.94],
    [1, 60.17 + apartDeg / 2, 24.94 + apartDeg],
  ]) {
    const id = (i, j) => 1 + t * 1000 + i * n + j;
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        const at = `lat="${(lat0 + i * 0.001).toFixed(6)}" lon="${(lon0 + j * 0.002).toFixed(6)}"`;
        lines.push(`<node id="${id(i, j)}" ${at}/>`);
      }
    }
    const tag = '<tag k="highway" v="residential"/>';
    for (let i = 0; i < n; i++) {
      const row = Array.from({ length: n }, (_, j) => `<nd ref="${id(i, j)}"/>`).join('');
      const col = Array.from({ length: n }, (_, j) => `<nd ref="${id(j, i)}"/>`).join('');
      ways.push(`<way id="${id(i, 0)}">${row}${tag}</way>`, `<way id="${id(0, i) + 500}">${col}${tag}</way>`);
    }
  }
  return lines.concat(ways, ['</osm>']).join('\n');
}

/** In the child: build the map, drive it, print { buildS, driveS, peakRssMB, cells }. */
function child(kind) {
  const road = require('../road.js');
  const simulation = require('../simulation.js');
  const network = require('../network.js');
  const sensor = require('../sensor.js');
  const utils = require('../utils.js');
  const osmxml = require('../city/osmxml.js');
  const osm = require('../city/osm.js');
  const t0 = process.hrtime.bigint();
  let track;
  if (kind === 'diagonal') {
    const roads = [{ points: [[0, 0], [800000, 800000]], closed: false, width: 120 }];
    track = { format: 'neuroevo-track', version: 1, name: 'diagonal', roads };
  } else track = osm.toTrack(osmxml.parseOsm(twoTowns(5, 0.65), 'two-towns.osm'), { name: 'two-towns' }).track;
  const rd = road.buildRoad(track, kind);
  const buildS = Number(process.hrtime.bigint() - t0) / 1e9;
  const net = network.createNetwork('8-10-2');
  const cars = 150;
  const genomes = new Float64Array(cars * net.size);
  const rng = utils.createRng(1);
  for (let i = 0; i < cars; i++) network.initGenome(net, rng, genomes, i * net.size);
  const ep = simulation.createEpisode(rd, { count: cars, net, sensor: sensor.createSensor(), dropoutP: 0 });
  simulation.resetEpisode(ep, genomes, null);
  const steps = 300;
  const t1 = process.hrtime.bigint();
  for (let k = 0; k < steps; k++) simulation.stepEpisode(ep);
  const s = Number(process.hrtime.bigint() - t1) / 1e9;
  const g = rd.grid;
  const cells = g.keyRow ? g.keyRow.length : g.cols * g.rows;
  const out = {
    kind,
    boxCells: g.cols * g.rows,
    storedCells: cells,
    sparse: !!g.keyRow,
    buildS: +buildS.toFixed(3),
    driveS: +s.toFixed(3), // 300 steps of 150 random brains (most crash early: a cost, not a speed)
    peakRssMB: Math.round(process.resourceUsage().maxRSS / 1024),
  };
  process.stdout.write(JSON.stringify(out) + '\n');
}

/** Both maps, each in a fresh process: [{ kind, boxCells, storedCells, sparse, buildS, driveS, peakRssMB }]. */
function sparseMaps() {
  return KINDS.map((kind) => {
    const r = spawnSync(process.execPath, [__filename, '--child', kind], { encoding: 'utf8' });
    if (r.status !== 0) throw new Error(`bench/sparse.js ${kind}: ${r.stderr.trim()}`);
    return JSON.parse(r.stdout);
  });
}

if (require.main === module && process.argv[2] === '--child') child(process.argv[3]);

module.exports = { KINDS, sparseMaps, twoTowns };
