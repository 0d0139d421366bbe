'use strict';
// Issue 14, items 3, 8, 9, 11, 12, 13, 15, 16: bad files get one message naming the file and the
// field, in Node and the page alike (the page's side is tests/browser-input.test.js).
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');
const network = require('../network.js');
const nodeio = require('../cli/nodeio.js');
const osmxml = require('../city/osmxml.js');
const osm = require('../city/osm.js');
const road = require('../road.js');

const ROOT = path.join(__dirname, '..');
const tmp = () => fs.mkdtempSync(path.join(os.tmpdir(), 'bad-'));
const node = (script, args) => spawnSync(process.execPath, [path.join(ROOT, script), ...args], { encoding: 'utf8' });
const brainObject = () => network.toJSON(network.createNetwork('8-10-2'), new Float64Array(112), { tracks: ['oval'] });

/** A small town: an n × n grid of streets around (lat0, lon0), node ids from id0. */
function townXml(lat0, lon0, id0, extra) {
  const n = 5;
  const lines = ['<?xml version="1.0"?>', '<osm version="0.6">'];
  const id = (i, j) => id0 + i * n + j;
  for (let i = 0; i < n; i++)
    for (let j = 0; j < n; j++) {
      const lat = (lat0 + i * 0.001).toFixed(6);
      const lon = (lon0 + j * 0.002).toFixed(6);
      lines.push(`<node id="${id(i, j)}" lat="${lat}" lon="${lon}"/>`);
    }
  const tag = '<tag k="highway" v="residential"/>';
  for (let i = 0; i < n; i++) {
    const row = Array.from({ length: n }, (_, j) => `<nd ref="${id(i, j)}"/>`).join('');
    const col = Array.from({ length: n }, (_, j) => `<nd ref="${id(j, i)}"/>`).join('');
    lines.push(`<way id="${id0 + 2 * i}">${row}${tag}</way>`, `<way id="${id0 + 2 * i + 1}">${col}${tag}</way>`);
  }
  lines.push(...(extra || []), '</osm>');
  return lines.join('\n');
}
const toTrack = (xml, file) => osm.toTrack(osmxml.parseOsm(xml, file), { file, name: 't' });

test('a brain whose metadata has the wrong type is refused by the reader, naming the field', () => {
  const cases = [
    ['tracks', 'oval', /b\.json: tracks: expected a list of track names, got "oval"/],
    ['tracks', [1, 2], /tracks: expected a list of track names/],
    ['generation', -1, /generation: expected a whole number ≥ 0, got -1/],
    ['generation', '10', /generation: expected a whole number/],
    ['seed', 1.5, /seed: expected a whole number, got 1\.5/],
    ['sensor', { rayLengthPx: 'long' }, /sensor\.rayLengthPx: expected a length in px/],
    ['sensor', { raySpreadRad: 99 }, /sensor\.raySpreadRad: expected an angle within 0\.\.2π radians, got 99/],
    ['sensor', [], /sensor: expected an object of sensor settings/],
  ];
  for (const [field, value, message] of cases) {
    const b = brainObject();
    b[field] = value;
    assert.throws(() => network.fromJSON(b, 'b.json'), message, `${field} = ${JSON.stringify(value)}`);
  }
  const inf = brainObject();
  inf.genome[3] = Infinity;
  assert.throws(() => network.fromJSON(inf, 'b.json'), /genome\[3\]: expected a finite number, got Infinity/);
});

test('Node reads a brain as the page does: a byte-order mark is fine, UTF-16 and deep nesting are refused', () => {
  const dir = tmp();
  const text = JSON.stringify(brainObject());
  const bom = path.join(dir, 'bom.json');
  fs.writeFileSync(bom, Buffer.concat([Buffer.from([0xef, 0xbb, 0xbf]), Buffer.from(text)]));
  assert.equal(nodeio.readBrain(bom).net.nIn, 8);
  const utf16 = path.join(dir, 'utf16.json');
  fs.writeFileSync(utf16, Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(text, 'utf16le')]));
  assert.throws(() => nodeio.readBrain(utf16), /utf16\.json: \(file\): UTF-16 text: save it as UTF-8/);
  const deep = path.join(dir, 'deep.json');
  fs.writeFileSync(deep, `{"a":${'['.repeat(100000)}${']'.repeat(100000)}}`);
  assert.throws(() => nodeio.readBrain(deep), /deep\.json: \(file\): JSON nested deeper than 64 levels/);
  assert.throws(() => nodeio.readBrain(dir), /: \(file\): is a folder, not a brain file/);
});

test('--init continues with the brain\'s sensor, and refuses a sensor flag that contradicts it', () => {
  const dir = tmp();
  const init = path.join(dir, 'init.json');
  const b = brainObject();
  b.sensor = { rayCount: 8, rayLengthPx: 300, raySpreadRad: Math.PI };
  fs.writeFileSync(init, JSON.stringify(b));
  const out = path.join(dir, 'out.json');
  const small = ['--tracks', 'oval', '--population', '6', '--generations', '1', '--workers', '1', '--out', out];
  const ok = node('cli/train.js', [...small, '--init', init]);
  assert.equal(ok.status, 0, ok.stderr);
  assert.equal(nodeio.readBrain(out).meta.sensor.rayLengthPx, 300);
  const clash = node('cli/train.js', [...small, '--init', init, '--ray-length', '150']);
  assert.equal(clash.status, 2);
  assert.match(clash.stderr, /--init: .*init\.json was trained with 300 px \(sensor\.rayLengthPx\), but --ray-length/);
});

test('CLI messages name the file and the field, and usage errors exit 2', () => {
  const dir = tmp();
  const shape = node('cli/train.js', ['--shape', '8-x-2']);
  assert.equal(shape.status, 2);
  assert.match(shape.stderr, /^train\.js: --shape 8-x-2: /);
  assert.throws(() => nodeio.loadTrack(dir), new RegExp(`${dir}: \\(file\\): is a folder, not a track file`));
  const osmFile = path.join(dir, 'town.osm');
  fs.writeFileSync(osmFile, townXml(60.17, 24.94, 1));
  assert.throws(() => nodeio.loadTrack(osmFile), /town\.osm: \(file\): an OpenStreetMap file, not a track: convert it/);
  const r = node('cli/osm2track.js', [dir, path.join(dir, 'x.js')]);
  assert.equal(r.status, 1);
  assert.match(r.stderr, /: \(file\): is a folder, not an \.osm file/);
});

test('OSM: a one-node way, a DOCTYPE with entities, duplicate ids and blank coordinates are named', () => {
  const one = '<?xml version="1.0"?><osm version="0.6"><node id="1" lat="60" lon="24"/>' +
    '<way id="7"><nd ref="1"/><tag k="highway" v="residential"/></way></osm>';
  assert.throws(() => toTrack(one, 'one.osm'), /one\.osm: \(file\): .*fewer than two distinct nodes/);
  const doctype = '<?xml version="1.0"?><!DOCTYPE osm [<!ENTITY a "aaaa">]><osm version="0.6"></osm>';
  assert.throws(() => osmxml.parseOsm(doctype, 'd.osm'), /d\.osm: line 1: a DOCTYPE with declarations/);
  const twice = townXml(60.17, 24.94, 1, ['<node id="3" lat="60.2" lon="25"/>']);
  assert.throws(() => osmxml.parseOsm(twice, 'twice.osm'), /twice\.osm: line \d+: node 3 appears twice/);
  const blank = townXml(60.17, 24.94, 1).replace('lat="60.170000" lon="24.940000"', 'lat=" " lon=" "');
  const blankMessage = /blank\.osm: line \d+: node 1: lat\/lon " ", " " are not WGS84/;
  assert.throws(() => osmxml.parseOsm(blank, 'blank.osm'), blankMessage);
});

test('OSM: one stray node far away is named; bounds that miss the roads are not the centre', () => {
  const stray = townXml(60.17, 24.94, 1, [
    '<node id="99" lat="0" lon="0"/>',
    '<way id="98"><nd ref="1"/><nd ref="99"/><tag k="highway" v="residential"/></way>',
  ]);
  assert.throws(() => toTrack(stray, 'stray.osm'), /stray\.osm: node 99: at 0, 0 lies \d+ km from the middle/);
  const far = townXml(60.17, 24.94, 1, ['<bounds minlat="10" minlon="10" maxlat="10.1" maxlon="10.1"/>']);
  const r = toTrack(far, 'far.osm');
  assert.match(r.report.warnings.join('\n'), /<bounds> .* does not contain the roads/);
  assert.ok(Math.abs(r.track.osm.centre[0] - 60.172) < 0.01, `centre ${r.track.osm.centre}`);
  assert.ok(road.buildRoad(r.track, 'far.js').segs.length > 0);
});

test('tracks: coordinates past ±1e7 px are refused by field; an open road starts clear of its end cap', () => {
  const t = { format: 'neuroevo-track', version: 1, name: 'o', roads: [{ points: [[0, 0], [0, -2000]], width: 100 }] };
  const huge = JSON.parse(JSON.stringify(t));
  huge.roads[0].points[1] = [0, -1e308];
  assert.throws(() => road.buildRoad(huge, 'huge.json'), /huge\.json: roads\[0\]\.points\[1\]: expected \[x, y\]/);
  const rd = road.buildRoad(t, 'open.json');
  assert.ok(rd.start.y < -25, `the car's rear is on the road (start y ${rd.start.y})`);
  const zero = Object.assign({}, t, { start: { along: 0 } });
  const cap = /zero\.json: start\.along: 0 px puts the car on the open road/;
  assert.throws(() => road.buildRoad(zero, 'zero.json'), cap);
});

test('a converted city map given by path works wherever a shipped map does', () => {
  const dir = tmp();
  const osmFile = path.join(dir, 'town.osm');
  fs.writeFileSync(osmFile, townXml(60.17, 24.94, 1));
  const map = path.join(dir, 'town.js');
  const c = node('cli/osm2track.js', [osmFile, map]);
  assert.equal(c.status, 0, c.stderr);
  const names = nodeio.expandTracks(`${map}:heldout:2,${map}:test:1:a2`);
  assert.deepEqual(names, [`${map}-r2000000`, `${map}-r2000001`, `${map}-r1000000-a2`]);
  for (const n of names) assert.ok(nodeio.loadTrack(n).segs.length > 0);
});

test("the editor's import names the chosen file, not the track's own name", () => {
  const edittrack = require('../page/edittrack.js');
  const t = { format: 'neuroevo-track', version: 1, name: 'inner', graph: { nodes: [[0, 0]], edges: [] } };
  assert.throws(() => edittrack.fromTrack(t, 'chosen.json'), /^TrackError: chosen\.json: graph\.nodes: /);
  const circuit = { format: 'neuroevo-track', version: 1, name: 'inner', roads: [{ points: [[0, 0], [0, -500]] }] };
  assert.throws(() => edittrack.fromTrack(circuit, 'chosen.json'), /chosen\.json: /);
});
