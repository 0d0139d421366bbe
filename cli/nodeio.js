/* cli/nodeio.js — files, for the Node tools only (train.js, bench.js, tests): shipped and user
 * tracks, brain files, and writes that never leave a file half-written.
 * Owns: path handling and error messages that name the file. Node-only (uses fs); the page
 * never loads it.
 */
'use strict';
const fs = require('fs');
const path = require('path');
const road = require('../road.js');
const network = require('../network.js');
const { TrackError } = require('../trackformat.js');
const trackgen = require('../eval/trackgen.js');
const cityroutes = require('../city/cityroutes.js');

const TRACK_DIR = path.join(__dirname, '..', 'tracks');
// Section 3.E: increasing complexity
const DEFAULT_CURRICULUM = Object.freeze(['oval', 'scurves', 'hairpins', 'obstacles']);

/** Names of the shipped tracks (tracks/*.js). */
function listTracks() {
  return fs
    .readdirSync(TRACK_DIR)
    .filter((f) => f.endsWith('.js'))
    .map((f) => f.slice(0, -3))
    .sort();
}

/** Reads a track given by shipped name, by `gen-SEED` (a procedural circuit, trackgen.js), by
 * `MAP-rSEED` (route SEED of a city map, cityroutes.js), or by path (.js in the shipped wrapper,
 * or .json) and builds its road. Throws one Error naming the file (and the field, for a
 * malformed track). */
function loadTrack(nameOrPath) {
  const gen = /^gen-(\d+)$/.exec(nameOrPath);
  if (gen) return road.buildRoad(trackgen.generate(Number(gen[1])), nameOrPath);
  const variant = cityroutes.parseName(nameOrPath);
  if (variant && !fs.existsSync(nameOrPath)) {
    const base = readTrackData(variant.map);
    if (!base.data.graph)
      throw new Error(
        `${nameOrPath}: ${base.shown} is not a city map, so it has no route ${variant.seed} (routes: MAP-rSEED of a ` +
          `track with a road graph)`,
      );
    return road.buildRoad(cityroutes.variant(base.data, variant.seed, variant.level), nameOrPath);
  }
  const t = readTrackData(nameOrPath);
  return road.buildRoad(t.data, t.shown);
}

const mapCache = new Map(); // file → { mtimeMs, data }: one graph object per city map, so its borders are built once

/** The data of a shipped track or track file: { data, shown }. */
function readTrackData(nameOrPath) {
  const shipped = /^[a-z0-9_-]+$/i.test(nameOrPath) && !fs.existsSync(nameOrPath);
  const file = shipped ? path.join(TRACK_DIR, `${nameOrPath}.js`) : path.resolve(nameOrPath);
  const shown = shipped ? `tracks/${nameOrPath}.js` : nameOrPath;
  if (!fs.existsSync(file)) {
    throw new Error(
      shipped ? `${shown}: no such track (shipped tracks: ${listTracks().join(', ')})` : `${shown}: no such file`,
    );
  }
  const mtimeMs = fs.statSync(file).mtimeMs;
  const hit = mapCache.get(file);
  if (hit && hit.mtimeMs === mtimeMs) return { data: hit.data, shown };
  let data;
  if (file.endsWith('.json')) {
    const text = fs.readFileSync(file, 'utf8');
    try {
      data = JSON.parse(text);
    } catch (e) {
      throw new TrackError(shown, '(file)', `not valid JSON: ${e.message}`);
    }
  } else {
    try {
      delete require.cache[file];
      data = require(file);
    } catch (e) {
      throw new TrackError(shown, '(file)', `could not be read as a track script: ${e.message}`);
    }
  }
  if (data && data.graph) mapCache.set(file, { mtimeMs, data });
  return { data, shown };
}

/** Track names from a comma-separated list, where `train:N` / `test:N` stand for N procedural
 * circuits of that seed range (`gen-SEED` names one), `MAP:train:N`, `MAP:test:N` and
 * `MAP:heldout:N` for N routes of a city map (training routes, held-out routes in the training
 * area, routes in the held-out area; `MAP-rSEED` names one; `:aL` / `-aL` adds adversaries of
 * level L), and anything else is a shipped name or a file. */
function expandTracks(spec) {
  const out = [];
  for (const part of spec
    .split(',')
    .map((x) => x.trim())
    .filter(Boolean)) {
    const m = /^(train|test):(\d+)$/.exec(part);
    const c = /^([a-z0-9_-]+):(train|test|heldout):(\d+)(?::a([1-3]))?$/i.exec(part);
    if (m) out.push(...trackgen.seeds(m[1], Number(m[2])).map((sd) => `gen-${sd}`));
    else if (c)
      out.push(...cityroutes.seeds(c[2], Number(c[3])).map((sd) => `${c[1]}-r${sd}${c[4] ? `-a${c[4]}` : ''}`));
    else out.push(part);
  }
  return out;
}

/** Reads and validates a brain file; expectShape (optional) rejects another network shape. */
function readBrain(file, expectShape) {
  let text;
  try {
    text = fs.readFileSync(file, 'utf8');
  } catch (e) {
    throw new network.BrainError(file, '(file)', e.code === 'ENOENT' ? 'no such file' : e.message);
  }
  let obj;
  try {
    obj = JSON.parse(text);
  } catch (e) {
    throw new network.BrainError(file, '(file)', `not valid JSON: ${e.message}`);
  }
  return network.fromJSON(obj, file, expectShape);
}

/** Writes text to file atomically: a temporary file in the same folder, flushed, then renamed
 * over the target, so a reader sees the old file or the new one, never half of one. */
function writeFileAtomic(file, text) {
  const dir = path.dirname(path.resolve(file));
  fs.mkdirSync(dir, { recursive: true });
  const tmp = path.join(dir, `.${path.basename(file)}.${process.pid}.tmp`);
  const fd = fs.openSync(tmp, 'w');
  try {
    fs.writeSync(fd, text);
    fs.fsyncSync(fd);
  } finally {
    fs.closeSync(fd);
  }
  fs.renameSync(tmp, file);
}

module.exports = { TRACK_DIR, DEFAULT_CURRICULUM, listTracks, loadTrack, expandTracks, readBrain, writeFileAtomic };
