'use strict';
// Seeded mutations of valid brain, track and OSM files, and Node's verdict on each: the fuzz
// test (tests/fuzz.test.js) and the page's side of it (tests/browser-input.test.js).
const fs = require('fs');
const path = require('path');
const utils = require('../utils.js');
const network = require('../network.js');
const datafile = require('../formats/datafile.js');
const osmxml = require('../city/osmxml.js');
const osm = require('../city/osm.js');
const road = require('../road.js');
const nodeio = require('../cli/nodeio.js');

const KINDS = ['brain', 'track', 'osm'];
const EXT = { brain: 'json', track: 'json', osm: 'osm' };

/** A small town's OSM XML: an n × n grid of residential streets. */
function townXml(n) {
  const lines = ['<?xml version="1.0" encoding="UTF-8"?>', '<osm version="0.6" generator="fuzz">'];
  lines.push('<bounds minlat="60.1690" minlon="24.9390" maxlat="60.1750" maxlon="24.9500"/>');
  const id = (i, j) => 1 + i * n + j;
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) {
      const at = `lat="${(60.17 + i * 0.001).toFixed(6)}" lon="${(24.94 + j * 0.002).toFixed(6)}"`;
      lines.push(`<node id="${id(i, j)}" ${at}/>`);
    }
  }
  const tag = '<tag k="highway" v="residential"/><tag k="name" v="Katu &amp; tie"/>';
  for (let i = 0; i < n; i++) {
    const row = Array.from({ length: n }, (_, j) => `<nd ref="${id(i, j)}"/>`).join('');
    const col = Array.from({ length: n }, (_, j) => `<nd ref="${id(j, i)}"/>`).join('');
    lines.push(`<way id="${100 + 2 * i}">${row}${tag}</way>`, `<way id="${101 + 2 * i}">${col}${tag}</way>`);
  }
  lines.push('</osm>');
  return lines.join('\n') + '\n';
}

/** The valid files every case starts from: text of each kind (two tracks: a circuit and a city). */
function seeds() {
  const net = network.createNetwork('8-10-2');
  const genome = network.initGenome(net, utils.createRng(7));
  const brain = network.toJSON(net, genome, {
    sensor: { rayCount: 8, rayLengthPx: 150, raySpreadRad: Math.PI, mu: 75, sigma: 75 },
    seed: 7,
    tracks: ['oval', 'scurves'],
    generation: 9,
    generations: 10,
    metrics: { perTrack: [{ track: 'oval', status: 'finished', checkpoints: 23 }], meanFitness: 900 },
  });
  const xml = townXml(4);
  const city = osm.toTrack(osmxml.parseOsm(xml, 'town.osm'), { file: 'town.osm', name: 'town' }).track;
  const oval = JSON.parse(JSON.stringify(require('../tracks/oval.js')));
  return { brain: [JSON.stringify(brain)], track: [JSON.stringify(oval), JSON.stringify(city)], osm: [xml] };
}

/** Every [parent, key] of a JSON value (to delete, retype or grow one of them). */
function slots(v, out) {
  if (v && typeof v === 'object') {
    for (const k of Object.keys(v)) {
      out.push([v, k]);
      slots(v[k], out);
    }
  }
  return out;
}

const WEIRD = [null, true, 'x', '', [], {}, -1, 0, 1e308, -1e308, 5e-324, 1e21, 2 ** 53, 0.5, [[]], { a: 1 }];

/** One mutation of JSON text: returns [what was done, bytes]. */
function mutateJSON(text, r) {
  const pick = (n) => Math.floor(r() * n);
  const value = JSON.parse(text);
  const all = slots(value, []);
  const [obj, key] = all[pick(all.length)];
  const how = pick(10);
  if (how === 0) {
    const at = pick(text.length);
    return [`truncated at ${at}`, Buffer.from(text.slice(0, at))];
  }
  if (how === 1) {
    if (Array.isArray(obj)) obj.splice(Number(key), 1);
    else delete obj[key];
    return [`deleted ${key}`, Buffer.from(JSON.stringify(value))];
  }
  if (how <= 4) {
    obj[key] = WEIRD[pick(WEIRD.length)];
    return [`${key} = ${JSON.stringify(obj[key])}`, Buffer.from(JSON.stringify(value))];
  }
  if (how === 5 && typeof obj[key] === 'number') {
    const factor = [1e6, -1, 1e300, 1e-9, -1e6][pick(5)];
    obj[key] *= factor;
    return [`${key} × ${factor}`, Buffer.from(JSON.stringify(value))];
  }
  if (how === 6) {
    let nested = obj[key];
    const depth = [10, 70, 2000, 100000][pick(4)];
    const body = `${'['.repeat(depth)}${JSON.stringify(nested)}${']'.repeat(depth)}`;
    obj[key] = '@@';
    return [`${key} nested ${depth} deep`, Buffer.from(JSON.stringify(value).replace('"@@"', body))];
  }
  if (how === 7) {
    const dup = JSON.stringify(value).replace(/^\{/, `{${JSON.stringify(key)}:${JSON.stringify(WEIRD[pick(6)])},`);
    return [`duplicate ${key} first`, Buffer.from(dup)];
  }
  if (how === 8) return encoded(JSON.stringify(value), pick);
  const raw = JSON.stringify(value);
  const at = pick(raw.length);
  const junk = ['NaN', 'Infinity', '-', '\u0000', '"', '}', ',', '1e999'][pick(8)];
  return [`"${junk}" at ${at}`, Buffer.from(raw.slice(0, at) + junk + raw.slice(at))];
}

/** The text in an odd encoding: UTF-16 with its mark, a UTF-8 mark, Latin-1 bytes. */
function encoded(text, pick) {
  const how = pick(4);
  if (how === 0) return ['UTF-16 LE', Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(text, 'utf16le')])];
  if (how === 1) return ['UTF-8 mark', Buffer.concat([Buffer.from([0xef, 0xbb, 0xbf]), Buffer.from(text)])];
  const latin1 = () => Buffer.concat([Buffer.from(text.slice(0, 8)), Buffer.from([0xe4]), Buffer.from(text.slice(8))]);
  if (how === 2) return ['a Latin-1 byte', latin1()];
  return ['UTF-16 BE', Buffer.concat([Buffer.from([0xfe, 0xff]), Buffer.from(text, 'utf16le').swap16()])];
}

/** One mutation of OSM XML text. */
function mutateXml(text, r) {
  const pick = (n) => Math.floor(r() * n);
  const attrs = [...text.matchAll(/ (\w+)="([^"]*)"/g)];
  const a = attrs[pick(attrs.length)];
  const how = pick(8);
  const at = a.index;
  const swap = (with_) => text.slice(0, at) + with_ + text.slice(at + a[0].length);
  if (how === 0) return [`truncated at ${pick(text.length)}`, Buffer.from(text.slice(0, pick(text.length)))];
  if (how === 1) return [`removed ${a[1]}`, Buffer.from(swap(''))];
  if (how === 2) {
    const v = ['', ' ', 'NaN', '-1e308', '91', '1e999', '0', '&bogus;', '&#0;', 'x'][pick(10)];
    return [`${a[1]}="${v}"`, Buffer.from(swap(` ${a[1]}="${v}"`))];
  }
  if (how === 3) return [`${a[1]} twice`, Buffer.from(swap(`${a[0]}${a[0]}`))];
  if (how === 4) {
    const lines = text.split('\n');
    const k = 2 + pick(lines.length - 3);
    lines.splice(k, 0, lines[k]);
    return [`line ${k + 1} twice`, Buffer.from(lines.join('\n'))];
  }
  if (how === 5) {
    const bomb = '<!DOCTYPE osm [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;">]>';
    return ['a DOCTYPE with entities', Buffer.from(text.replace('<osm ', `${bomb}\n<osm `))];
  }
  if (how === 6) return encoded(text, pick);
  const deep = `${'<x>'.repeat(5000)}${'</x>'.repeat(5000)}`;
  return ['5000 nested elements', Buffer.from(text.replace('</osm>', `${deep}</osm>`))];
}

/** count cases of kind, from seed: [{ name, what, bytes }]. */
function cases(kind, count, seed) {
  const base = seeds()[kind];
  const r = utils.createRng(utils.deriveSeed(seed, KINDS.indexOf(kind)));
  const out = [];
  for (let k = 0; k < count; k++) {
    const text = base[k % base.length];
    const [what, bytes] = kind === 'osm' ? mutateXml(text, r) : mutateJSON(text, r);
    out.push({ name: `fuzz-${kind}-${k}.${EXT[kind]}`, what, bytes });
  }
  return out;
}

/** Node's verdict on a file of kind at `file` (shown as `name`): 'ok', or the error. */
function nodeVerdict(kind, file, name) {
  try {
    if (kind === 'brain') nodeio.readBrain(file);
    else if (kind === 'track') nodeio.loadTrack(file);
    else {
      const text = datafile.decodeText(fs.readFileSync(file), name, osmxml.OsmError);
      const t = osm.toTrack(osmxml.parseOsm(text, name), { file: name, name: 'fuzz' }).track;
      road.buildRoad(t, name);
    }
    return { ok: true };
  } catch (e) {
    return { ok: false, error: e };
  }
}

/** "file: field" of a message that names them, else null. */
function prefix(message) {
  const m = /^(.+?\.(?:json|osm)): (\(file\)|\(top level\)|line \d+|[^:]+?): ./.exec(message);
  return m ? `${path.basename(m[1])}: ${m[2]}` : null;
}

module.exports = { KINDS, cases, nodeVerdict, prefix, townXml };
