'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { execFileSync, spawnSync } = require('child_process');
const osmxml = require('../city/osmxml.js');
const osm = require('../city/osm.js');
const road = require('../road.js');
const nodeio = require('../cli/nodeio.js');

const SHARED = path.join(__dirname, '..', 'data', 'osm'); // copies of ../shared/osm (data/osm/README.md)
const RAW = path.join(SHARED, 'helsinki-kamppi-raw.osm');
const CENTRE = path.join(SHARED, 'helsinki-center.osm');
const ROOT = path.join(__dirname, '..');
const read = (f) => osmxml.parseOsm(fs.readFileSync(f, 'utf8'), f);
const tmp = () => fs.mkdtempSync(path.join(os.tmpdir(), 'osm-'));

test('the equirectangular projection matches great-circle distances within 0.1 % across central Helsinki', () => {
  const ppm = 16;
  const lat0 = 60.17;
  const lon0 = 24.94;
  const project = osm.projector(lat0, lon0, ppm);
  // 0.01° of latitude is 1111.95 m on the mean sphere; 0.01° of longitude is that × cos(latitude)
  const [, y] = project(lat0 + 0.01, lon0);
  assert.ok(Math.abs(-y / ppm - 1111.95) < 0.01, `0.01° north → ${(-y / ppm).toFixed(2)} m`);
  const [x] = project(lat0, lon0 + 0.01);
  assert.ok(Math.abs(x / ppm - 1111.95 * Math.cos((lat0 * Math.PI) / 180)) < 0.01);
  let worst = 0;
  const pts = [
    [60.1641, 24.9352],
    [60.1791, 24.9534],
    [60.1665, 24.933],
    [60.17, 24.942],
    [60.1791, 24.9352],
    [60.1641, 24.9534],
  ];
  for (const a of pts)
    for (const b of pts) {
      if (a === b) continue;
      const pa = project(a[0], a[1]);
      const pb = project(b[0], b[1]);
      const planar = Math.hypot(pa[0] - pb[0], pa[1] - pb[1]) / ppm;
      const sphere = osm.haversineM(a[0], a[1], b[0], b[1]);
      worst = Math.max(worst, Math.abs(planar - sphere) / sphere);
    }
  assert.ok(worst < 0.001, `worst relative error ${(100 * worst).toFixed(3)} %`);
});

test('widths come from width, then lanes, then the class; one-way from oneway, -1 and roundabouts', () => {
  const o = osm.DEFAULTS;
  assert.equal(osm.wayShape({ highway: 'residential' }, o).widthM, 2 * 3.5 + 1);
  assert.equal(osm.wayShape({ highway: 'residential', oneway: 'yes' }, o).widthM, 4.5);
  assert.equal(osm.wayShape({ highway: 'primary', lanes: '3' }, o).widthM, 3 * 3.5 + 1);
  assert.equal(osm.wayShape({ highway: 'primary', lanes: '3', width: '9.5 m' }, o).widthM, 9.5);
  assert.equal(osm.wayShape({ highway: 'service', width: '3' }, o).widthM, 4.5, 'no street narrower than minWidthM');
  assert.deepEqual(
    [
      osm.wayShape({ highway: 'tertiary', oneway: '-1' }, o).oneway,
      osm.wayShape({ highway: 'tertiary', oneway: '-1' }, o).reverse,
    ],
    [true, true],
  );
  assert.equal(osm.wayShape({ highway: 'tertiary', junction: 'roundabout' }, o).oneway, true);
  assert.equal(osm.wayShape({ highway: 'tertiary', oneway: 'no' }, o).oneway, false);
});

test('the raw Kamppi export: the importer finds the roads itself and drives on no footway, steps or building', () => {
  const data = read(RAW);
  const { track, report } = osm.toTrack(data, { file: RAW, name: 'kamppi' });
  const drivable = new Set(Object.keys(osm.CLASS_LANES).filter((h) => h !== 'service'));
  assert.ok(report.edges > 50, `${report.edges} streets`);
  for (const e of track.graph.edges) assert.ok(drivable.has(e.highway), `an edge of highway=${e.highway}`);
  const roadNodes = new Set();
  const otherNodes = new Set();
  for (const w of data.ways) for (const id of w.refs) (drivable.has(w.tags.highway) ? roadNodes : otherNodes).add(id);
  const onlyOther = [...otherNodes].filter((id) => !roadNodes.has(id) && data.nodes.has(id));
  assert.ok(onlyOther.length > 1000, 'footways, steps and buildings have nodes of their own');
  const project = osm.projector(track.osm.centre[0], track.osm.centre[1], track.osm.pxPerMetre);
  const graphPoints = new Set();
  for (const p of track.graph.nodes) graphPoints.add(p.join(','));
  for (const e of track.graph.edges) for (const p of e.points || []) graphPoints.add(p.join(','));
  for (const id of onlyOther) {
    const q = project(...data.nodes.get(id))
      .map((v) => Math.round(v * 10) / 10)
      .join(',');
    assert.ok(!graphPoints.has(q), `node ${id} of a footway or building became road`);
  }
  const closedBuildings = data.ways.filter(
    (w) => w.tags.building && w.refs[0] === w.refs[w.refs.length - 1] && w.refs.every((id) => data.nodes.has(id)),
  );
  assert.equal(track.buildings.length, closedBuildings.length, 'buildings are kept for drawing');
  assert.ok(
    report.warnings.some((w) => /not in the file/.test(w)),
    "the export's ways that leave the box are reported",
  );
  assert.match(track.attribution, /© OpenStreetMap contributors/);
  const rd = road.buildRoad(track, RAW);
  assert.ok(rd.totalCheckpoints > 10 && rd.routeLengthPx > 250 * 16);
});

test('the drivable Helsinki centre: every way imports, one-way ways stay one-way, width tags are used', () => {
  const data = read(CENTRE);
  const { track, report } = osm.toTrack(data, { file: CENTRE, name: 'helsinki' });
  assert.equal(report.drivableWays, 757);
  assert.deepEqual(report.warnings, []);
  const oneway = track.graph.edges.filter((e) => e.oneway).length;
  assert.ok(oneway > 300 && oneway < track.graph.edges.length, `${oneway} of ${track.graph.edges.length} one-way`);
  const widthTagged = data.ways.filter((w) => w.tags.width).map((w) => w.tags.name);
  assert.ok(widthTagged.length > 0);
  assert.ok(
    track.graph.edges.some((e) => widthTagged.includes(e.name) && e.width === 4.5 * 16),
    'a 3 m width tag becomes the 4.5 m minimum',
  );
  const lanes3 = track.graph.edges.filter((e) => e.lanes === 3 && e.width === (3 * 3.5 + 1) * 16);
  assert.ok(lanes3.length > 0, 'lanes=3 gives 11.5 m');
});

test('the shipped Helsinki tracks are exactly what osm2track makes of the shared files', () => {
  const shipped = require('../tracks/helsinki.js');
  const fresh = osm.toTrack(read(CENTRE), { file: CENTRE, name: 'helsinki', title: 'Helsinki centre' }).track;
  assert.deepEqual(JSON.parse(JSON.stringify(fresh)), JSON.parse(JSON.stringify(shipped)));
  const kamppi = require('../tracks/kamppi.js');
  assert.deepEqual(
    JSON.parse(JSON.stringify(osm.toTrack(read(RAW), { file: RAW, name: 'kamppi', title: 'Helsinki, Kamppi' }).track)),
    JSON.parse(JSON.stringify(kamppi)),
  );
  assert.match(fs.readFileSync(path.join(ROOT, 'tracks', 'helsinki.js'), 'utf8'), /© OpenStreetMap contributors/);
});

const osmDoc = (body) => `<?xml version="1.0" encoding="UTF-8"?>\n<osm version="0.6">\n${body}\n</osm>\n`;
const grid = (n, spacing, extraTags) => {
  // an n × n street grid around (60.17, 24.94)
  const nodes = [];
  const ways = [];
  const id = (i, j) => 1000 + i * n + j;
  for (let i = 0; i < n; i++)
    for (let j = 0; j < n; j++)
      nodes.push(
        `<node id="${id(i, j)}" lat="${(60.17 + i * spacing).toFixed(7)}" ` +
          `lon="${(24.94 + 2 * j * spacing).toFixed(7)}"/>`,
      );
  let w = 1;
  for (let i = 0; i < n; i++) {
    const refs = (ref) => Array.from({ length: n }, (_, j) => `<nd ref="${ref(j)}"/>`).join('');
    const road = '<tag k="highway" v="residential"/>';
    ways.push(`<way id="${w++}">${refs((j) => id(i, j))}${road}${extraTags || ''}</way>`);
    ways.push(`<way id="${w++}">${refs((j) => id(j, i))}${road}</way>`);
  }
  return nodes.concat(ways).join('\n');
};

test('bad map files are refused with one message naming the file and the place', () => {
  const bad = (text, re, opts) =>
    assert.throws(
      () => osm.toTrack(osmxml.parseOsm(text, 'bad.osm'), Object.assign({ file: 'bad.osm' }, opts || {})),
      (e) => {
        assert.ok(e instanceof osmxml.OsmError, e.message);
        assert.match(e.message, re);
        assert.ok(e.message.startsWith('bad.osm: '), e.message);
        return true;
      },
    );
  bad(
    '<osm version="0.6"><node id="1" lat="60" lon="24"></way></osm>',
    /bad\.osm: line 1: <node> is closed by <\/way>/,
  );
  bad(
    '<osm version="0.6">\n<node id="1" lat="60" lon="24"/>\n<way id="2"><nd ref="1"/>',
    /bad\.osm: line 3: the file ends before <\/way> \(truncated\?\)/,
  );
  bad(
    osmDoc('<node id="1" lat="60" lon="24"/>\n<way id="2"><nd ref="1"/>'),
    /bad\.osm: line 5: <way> is closed by <\/osm>/,
  );
  bad('{"not": "xml"}', /this is not XML/);
  bad(osmDoc('<node id="1" lat="6O.1" lon="24"/>'), /node 1: lat\/lon "6O\.1", "24" are not WGS84 degrees/);
  bad(osmDoc('<way id="5"><nd ref="1"/><tag k="name" v="a & b"/></way>'), /line 3: a bare "&"/);
  bad('<html><body>Not found</body></html>', /the root element is <html>, not <osm>/);
  bad(
    osmDoc(
      '<node id="1" lat="60" lon="24"/><node id="2" lat="60.001" lon="24"/><way id="3"><nd ref="1"/><nd ' +
        'ref="2"/><tag k="highway" v="footway"/></way>',
    ),
    /no drivable roads: none of its 1 ways is a highway/,
  );
  bad(
    osmDoc('<way id="3"><nd ref="1"/><nd ref="2"/><tag k="highway" v="primary"/></way>'),
    /no drivable roads left: the 1 drivable ways reference nodes that are not in the file/,
  );
  bad(
    osmDoc(grid(6, 0.001).replace('<nd ref="1001"/>', '<nd ref="99999"/>')),
    /bad\.osm: way 1: references node 99999, which is not in the file/,
    { missingNodes: 'error' },
  );
  bad(osmDoc(grid(6, 0.001)), /no drivable roads left: the 12 drivable ways lie outside the box/, {
    bbox: [10, 10, 11, 11],
  });
  // skipped, with a warning, by default
  const r = osm.toTrack(
    osmxml.parseOsm(osmDoc(grid(6, 0.001).replace('<nd ref="1001"/>', '<nd ref="99999"/>')), 'ok.osm'),
    { file: 'ok.osm' },
  );
  assert.match(
    r.report.warnings[0],
    /1 node references of drivable ways are not in the file \(way 1 references node 99999/,
  );
});

test('osm2track converts a file into a track that loads and drives, and fails with exit 1 and the file named', () => {
  const dir = tmp();
  const out = path.join(dir, 'grid.js');
  const src = path.join(dir, 'grid.osm');
  fs.writeFileSync(src, osmDoc(grid(7, 0.0012)));
  const stdout = execFileSync(
    process.execPath,
    [path.join(ROOT, 'cli', 'osm2track.js'), src, out, '--name', 'grid', '--title', 'A grid'],
    { encoding: 'utf8' },
  );
  assert.match(stdout, /14 drivable of 14 ways/);
  assert.match(stdout, /© OpenStreetMap contributors/);
  const rd = nodeio.loadTrack(out);
  assert.equal(rd.name, 'grid');
  assert.ok(rd.city && rd.totalCheckpoints > 5);
  const before = fs.readFileSync(out, 'utf8');
  fs.writeFileSync(src, '<osm version="0.6"><node id="1"');
  const r = spawnSync(process.execPath, [path.join(ROOT, 'cli', 'osm2track.js'), src, out], { encoding: 'utf8' });
  assert.equal(r.status, 1);
  assert.match(r.stderr, /grid\.osm: line 1: the file ends inside <node>/);
  assert.equal(fs.readFileSync(out, 'utf8'), before, 'the earlier output is untouched');
  const u = spawnSync(process.execPath, [path.join(ROOT, 'cli', 'osm2track.js'), src], { encoding: 'utf8' });
  assert.equal(u.status, 2);
  assert.match(u.stderr, /expected two files/);
  const b = spawnSync(process.execPath, [path.join(ROOT, 'cli', 'osm2track.js'), src, out, '--bbox', '1,2,3'], {
    encoding: 'utf8',
  });
  assert.equal(b.status, 2);
  assert.match(b.stderr, /--bbox expects minLon,minLat,maxLon,maxLat/);
});

test('a file of tens of megabytes is read, cropped with --bbox and converted', () => {
  const dir = tmp();
  const src = path.join(dir, 'big.osm');
  const out = path.join(dir, 'big.json');
  // 30 × 30 streets plus 250,000 tagged points of interest: about 21 MB
  const pois = [];
  for (let k = 0; k < 250000; k++)
    pois.push(
      `<node id="${9000000 + k}" lat="${(60.17 + (k % 400) * 0.00007).toFixed(7)}" ` +
        `lon="${(24.94 + Math.floor(k / 400) * 0.00011).toFixed(7)}"><tag k="amenity" v="bench"/></node>`,
    );
  fs.writeFileSync(src, osmDoc(grid(30, 0.0009) + '\n' + pois.join('\n')));
  const size = fs.statSync(src).size;
  assert.ok(size > 20 * 1048576, `${(size / 1048576).toFixed(1)} MB`);
  const stdout = execFileSync(
    process.execPath,
    [path.join(ROOT, 'cli', 'osm2track.js'), src, out, '--bbox', '24.94,60.17,24.965,60.182'],
    { encoding: 'utf8' },
  );
  assert.match(stdout, /big\.json: \d+ streets/);
  const track = JSON.parse(fs.readFileSync(out, 'utf8'));
  for (const p of track.graph.nodes) assert.ok(Math.abs(p[0]) < 1000 * 16 && Math.abs(p[1]) < 1000 * 16);
  assert.ok(track.graph.edges.length < 30 * 29 * 2, 'the box cut the grid');
});
