#!/usr/bin/env node
/* cli/osm2track.js — converts an OpenStreetMap XML 0.6 file into a city track:
 *   node cli/osm2track.js IN.osm OUT.js|OUT.json [--bbox minLon,minLat,maxLon,maxLat] [--name N] …
 * Owns: the command line and the report. Node-only; reading is osmxml.js, converting osm.js.
 * Exit codes: 0 written, 1 the file could not be converted (one message naming it), 2 usage.
 */
'use strict';
const fs = require('fs');
const path = require('path');
const cli = require('./flags.js');
const osmxml = require('../city/osmxml.js');
const datafile = require('../formats/datafile.js');
const osm = require('../city/osm.js');
const nodeio = require('./nodeio.js');
const road = require('../road.js');
const { trackScript, formatTrack } = require('./trackfile.js');

const MAX_BYTES = 512 * 1024 * 1024; // a string longer than this cannot be held by V8

const SPEC = [
  { name: 'bbox', type: 'string', help: 'keep only minLon,minLat,maxLon,maxLat (WGS84 degrees; the OSM order)' },
  { name: 'name', type: 'string', help: "track name (letters, digits, - or _); default: the output file's name" },
  { name: 'title', type: 'string', help: 'title shown in the page' },
  { name: 'scale', type: 'number', def: osm.DEFAULTS.pxPerMetre, min: 1, max: 100, help: 'px per metre' },
  { name: 'service', type: 'bool', help: 'drive on highway=service too' },
  {
    name: 'strict',
    type: 'bool',
    help: 'fail on a way that references a node not in the file (default: leave that part out, with a warning)',
  },
  { name: 'no-buildings', type: 'bool', help: 'leave building outlines out' },
  {
    name: 'parked-per-km',
    type: 'number',
    def: osm.DEFAULTS.parkedPerKm,
    min: 0,
    help: 'parked cars per km of each side of a wide street',
  },
  { name: 'seed', type: 'int', def: osm.DEFAULTS.seed, help: 'seed of the parked cars and of the default route' },
  { name: 'help', type: 'bool', help: 'show this help' },
];

function parseBbox(s) {
  const v = s.split(',').map(Number);
  if (v.length !== 4 || v.some((x) => !Number.isFinite(x)))
    throw new cli.UsageError(`--bbox expects minLon,minLat,maxLon,maxLat, got "${s}"`);
  if (!(v[0] < v[2] && v[1] < v[3]))
    throw new cli.UsageError(`--bbox: min must be below max (minLon,minLat,maxLon,maxLat), got "${s}"`);
  if (Math.abs(v[1]) > 90 || Math.abs(v[3]) > 90 || Math.abs(v[0]) > 180 || Math.abs(v[2]) > 180)
    throw new cli.UsageError(`--bbox: not WGS84 degrees: "${s}"`);
  return v;
}

function main(argv, out) {
  const files = [];
  const rest = [];
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (!a.startsWith('--')) {
      files.push(a);
      continue;
    }
    rest.push(a);
    const o = SPEC.find((x) => x.name === a.slice(2));
    if (o && o.type !== 'bool' && !a.includes('=') && i + 1 < argv.length) rest.push(argv[++i]);
  }
  const opts = cli.parse(SPEC, rest);
  if (opts.help) {
    out.write(
      cli.help(
        'osm2track.js — an OpenStreetMap file → a city track',
        'node cli/osm2track.js IN.osm OUT.js|OUT.json [options]',
        SPEC,
      ),
    );
    return 0;
  }
  if (files.length !== 2) throw new cli.UsageError('expected two files: IN.osm OUT.js|OUT.json (see --help)');
  const [inFile, outFile] = files;
  if (!/\.(js|json)$/.test(outFile))
    throw new cli.UsageError(`OUT must end in .js (a track script) or .json, got "${outFile}"`);
  const name = opts.name || path.basename(outFile).replace(/\.(js|json)$/, '');
  if (!/^[a-z0-9][a-z0-9_-]*$/i.test(name))
    throw new cli.UsageError(`--name: letters, digits, - or _ only, got "${name}"`);
  const bbox = opts.bbox ? parseBbox(opts.bbox) : undefined;
  let stat;
  try {
    stat = fs.statSync(inFile);
  } catch (e) {
    throw new osmxml.OsmError(inFile, '(file)', e.code === 'ENOENT' ? 'no such file' : e.message);
  }
  if (stat.isDirectory()) throw new osmxml.OsmError(inFile, '(file)', 'is a folder, not an .osm file');
  nodeio.checkWritable(outFile);
  if (stat.size > MAX_BYTES)
    throw new osmxml.OsmError(
      inFile,
      '(file)',
      `${(stat.size / 1048576).toFixed(0)} MB is more than ${MAX_BYTES / 1048576} MB: cut a smaller extract (osmium ` +
        `extract --bbox …)`,
    );
  const t0 = Date.now();
  const xml = datafile.decodeText(fs.readFileSync(inFile), inFile, osmxml.OsmError);
  const data = osmxml.parseOsm(xml, inFile);
  const { track, report } = osm.toTrack(data, {
    file: inFile,
    name,
    title: opts.title,
    bbox,
    pxPerMetre: opts.scale,
    service: !!opts.service,
    missingNodes: opts.strict ? 'error' : 'skip',
    buildings: !opts['no-buildings'],
    parkedPerKm: opts['parked-per-km'],
    seed: opts.seed,
  });
  const rd = road.buildRoad(track, outFile); // the borders build: proves the track drives
  const text = outFile.endsWith('.json')
    ? formatTrack(track) + '\n'
    : trackScript(track, `${track.title}: ${track.description}. ${track.attribution}`);
  nodeio.writeFileAtomic(outFile, text);
  for (const w of report.warnings) out.write(`warning: ${inFile}: ${w}\n`);
  out.write(
    `${outFile}: ${report.edges} streets (${report.drivableWays} drivable of ${report.ways} ways), ${report.nodes} ` +
      `junctions and ends, ${rd.segs.length / 4} border segments, ${report.buildings} buildings, ${report.parked} ` +
      `parked cars; route with ${report.blocks} road-works blocks, ` +
      `${(rd.routeLengthPx / track.osm.pxPerMetre).toFixed(0)} m; ${((Date.now() - t0) / 1000).toFixed(1)} s\n`,
  );
  out.write(`${track.attribution}\n`);
  return 0;
}

cli.runMain(module, 'osm2track.js', (argv) => main(argv, process.stdout));

module.exports = { SPEC, main, parseBbox };
