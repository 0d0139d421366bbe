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
const datafile = require('../formats/datafile.js');
const { TrackError } = require('../formats/trackformat.js');
const { UsageError } = require('./flags.js');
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

// a procedural circuit by name: gen-SEED (trackgen's default layouts) or FAMILY-SEED (trackgen.FAMILIES)
const CIRCUIT_NAME = new RegExp(`^(gen|${Object.keys(trackgen.FAMILIES).join('|')})-(\\d+)$`);

/** Is this a name loadTrack builds without a file (a drawn circuit, or a route of a shipped map)? */
function isDrawnName(name) {
  return CIRCUIT_NAME.test(name) || /^[a-z0-9_-]+-r\d+(-a[1-3])?(-t\d+)?(-y)?(-open)?$/i.test(name);
}

/** Reads a track given by shipped name, by `gen-SEED` (a procedural circuit, trackgen.js), by
 * `MAP-rSEED` (route SEED of a city map, cityroutes.js), or by path (.js in the shipped wrapper,
 * or .json) and builds its road. Throws one Error naming the file (and the field, for a
 * malformed track). */
function loadTrack(nameOrPath) {
  const gen = CIRCUIT_NAME.exec(nameOrPath);
  if (gen) return road.buildRoad(trackgen.generate(Number(gen[2]), trackgen.FAMILIES[gen[1]]), nameOrPath);
  const variant = cityroutes.parseName(nameOrPath);
  if (variant && !fs.existsSync(nameOrPath)) {
    const base = readTrackData(variant.map);
    if (!base.data.graph)
      throw new Error(
        `${nameOrPath}: ${base.shown} is not a city map, so it has no route ${variant.seed} (routes: MAP-rSEED of a ` +
          `track with a road graph)`,
      );
    let data;
    try {
      const v = variant;
      data = cityroutes.variant(base.data, v.seed, v.level, v.open, v.traffic, v.yielding);
    } catch (e) {
      throw new Error(`${nameOrPath}: ${e.message}`);
    }
    return road.buildRoad(data, nameOrPath);
  }
  const t = readTrackData(nameOrPath);
  return road.buildRoad(t.data, t.shown);
}

/** Road rd without its traffic cars (its adversaries kept): what a driver does when traffic is taken
 * away (`--traffic none` in diagnose.js and evaluate.js). The road itself is shared, not copied. */
function withoutTraffic(rd) {
  return Object.assign({}, rd, { traffic: rd.traffic.filter((v) => v.behaviour) });
}

/** A city map for fresh route draws (eval/curriculum.js): { data, name } with name as given, so
 * that loadTrack(`${name}-rSEED`) builds the same route. */
function loadMap(nameOrPath, level, open) {
  const t = readTrackData(nameOrPath);
  if (!t.data || !t.data.graph) throw new Error(`${t.shown} is not a city map (a track with a road graph)`);
  return { data: t.data, name: nameOrPath, level: level || 0, open: !!open };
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
  const stat = fs.statSync(file);
  if (stat.isDirectory()) throw new TrackError(shown, '(file)', 'is a folder, not a track file');
  if (/\.osm$/i.test(file)) {
    const convert = `convert it first: node cli/osm2track.js ${shown} tracks/NAME.js`;
    throw new TrackError(shown, '(file)', `an OpenStreetMap file, not a track: ${convert}`);
  }
  if (!/\.(js|json)$/i.test(file))
    throw new TrackError(shown, '(file)', 'expected a track file ending in .js (the shipped wrapper) or .json');
  const mtimeMs = stat.mtimeMs;
  const hit = mapCache.get(file);
  if (hit && hit.mtimeMs === mtimeMs) return { data: hit.data, shown };
  let data;
  if (file.endsWith('.json')) {
    data = datafile.parseJSON(datafile.decodeText(fs.readFileSync(file), shown, TrackError), shown, TrackError);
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

// the most tracks one `train:N` / `MAP:test:N` part may name: a pool is loaded into memory whole
const MAX_POOL = 10000;

// `train:N`, `test:N`, `validation:N` (gen- circuits of that seed range) or `FAMILY:N` (test seeds)
const POOL_PART = new RegExp(`^(train|test|validation|${Object.keys(trackgen.FAMILIES).join('|')}):(\\d+)$`);

/** Track names from a comma-separated list, where `train:N` / `test:N` stand for N procedural
 * circuits of that seed range (`gen-SEED` names one), `FAMILY:N` (`dense:N`, `three:N`, …) for N held-out
 * circuits of a family of trackgen.FAMILIES on test seeds (`dense-SEED` names one),
 * `MAP:train:N`, `MAP:test:N` and
 * `MAP:heldout:N` (and `MAP:validation:N`, `MAP:validation-north:N` for design choices) for N routes
 * of a city map, shipped or given by path (training routes, held-out
 * routes in the training area, routes in the held-out area; `MAP-rSEED` names one; `:aL` / `-aL`
 * adds adversaries of level L, then `:open` / `-open` open streets), and anything else is a
 * shipped name or a file. A list that names no track, a pool larger than MAX_POOL or an unknown
 * adversary level is a UsageError naming flag. */
function expandTracks(spec, flag) {
  const option = flag || '--tracks';
  const out = [];
  for (const part of String(spec).split(',').map((x) => x.trim()).filter(Boolean)) {
    const m = POOL_PART.exec(part);
    const c = /^(.+):(train|test|heldout|validation|validation-north):(\d+)(?::a(\d+))?(:y)?(:open)?$/i.exec(part);
    const count = m ? Number(m[2]) : c ? Number(c[3]) : 0;
    if (count > MAX_POOL) {
      const why = `names ${count} tracks; one pool holds at most ${MAX_POOL}`;
      throw new UsageError(`${option} ${part}: ${why} (a pool is loaded into memory whole)`);
    }
    if (c && c[4] !== undefined && !/^[1-3]$/.test(c[4]))
      throw new UsageError(`${option} ${part}: the adversary level must be 1, 2 or 3, got ${c[4]}`);
    if (m && trackgen.FAMILIES[m[1]]) out.push(...trackgen.seeds('test', count).map((sd) => `${m[1]}-${sd}`));
    else if (m) out.push(...trackgen.seeds(m[1], count).map((sd) => `gen-${sd}`));
    else if (c) out.push(...cityroutes.seeds(c[2], count).map((sd) => routeName(c, sd)));
    else out.push(part);
  }
  if (!out.length) throw new UsageError(`${option} ${JSON.stringify(String(spec))}: names no track`);
  return out;
}

/** The end of a pool part (expandTracks) for routes whose traffic yields and/or on open streets: [:y][:open]. */
const poolSuffix = (yielding, open) => `${yielding ? ':y' : ''}${open ? ':open' : ''}`;

/** MAP-rSEED[-aL][-y][-open] for route seed sd of a pool part c (expandTracks). */
const routeName = (c, sd) => `${c[1]}-r${sd}${c[4] ? `-a${c[4]}` : ''}${c[5] ? '-y' : ''}${c[6] ? '-open' : ''}`;

/** Reads and validates a brain file; expectShape (optional) rejects another network shape. */
function readBrain(file, expectShape) {
  let bytes;
  try {
    bytes = fs.readFileSync(file);
  } catch (e) {
    const folder = e.code === 'EISDIR' ? 'is a folder, not a brain file' : e.message;
    const why = e.code === 'ENOENT' ? 'no such file' : folder;
    throw new network.BrainError(file, '(file)', why);
  }
  const text = datafile.decodeText(bytes, file, network.BrainError);
  return network.fromJSON(datafile.parseJSON(text, file, network.BrainError), file, expectShape);
}

/** Writes text to file so that nothing is lost and no path's target is replaced: a regular file
 * (or none yet) is replaced atomically — a temporary file in the same folder, flushed, then renamed
 * over it, so a reader sees the old file or the new one, never half of one; a symlink is followed
 * and its target written the same way; a FIFO or a device is written through. A directory, a
 * socket or a folder that cannot be written is refused with an Error naming `file`, and no
 * temporary file is left behind. */
function writeFileAtomic(file, text) {
  const target = outputTarget(file);
  if (target.special) {
    writeThrough(file, target.path, text);
    return;
  }
  const tmp = tempName(target.path);
  try {
    const fd = fs.openSync(tmp, 'wx');
    try {
      fs.writeFileSync(fd, text);
      fs.fsyncSync(fd);
    } finally {
      fs.closeSync(fd);
    }
    fs.renameSync(tmp, target.path);
  } catch (e) {
    fs.rmSync(tmp, { force: true });
    throw new Error(`${file}: cannot be written: ${e.code || e.message}`);
  }
}

/** Checks before a long run that writeFileAtomic(file) can succeed (creating missing folders and
 * a trial temporary file, removed again); throws the same Error it would. */
function checkWritable(file) {
  const target = outputTarget(file);
  if (target.special) return;
  const tmp = tempName(target.path);
  try {
    fs.closeSync(fs.openSync(tmp, 'wx'));
  } catch (e) {
    throw new Error(`${file}: cannot be written: ${e.code || e.message}`);
  } finally {
    fs.rmSync(tmp, { force: true });
  }
}

/** Where a write to `file` lands: { path, special } — symlinks followed; special for a FIFO or a
 * device, which are written through. */
function outputTarget(file) {
  let real = path.resolve(file);
  let st = null;
  try {
    real = fs.realpathSync(real);
    st = fs.statSync(real);
  } catch (e) {
    if (e.code !== 'ENOENT') throw new Error(`${file}: cannot be written: ${e.code || e.message}`);
    // a dangling symlink: write where it points
    const link = fs.lstatSync(real, { throwIfNoEntry: false });
    if (link && link.isSymbolicLink()) real = path.resolve(path.dirname(real), fs.readlinkSync(real));
  }
  if (st && st.isDirectory()) throw new Error(`${file}: cannot be written: it is a folder`);
  if (st && st.isSocket()) throw new Error(`${file}: cannot be written: it is a socket`);
  const special = !!st && (st.isFIFO() || st.isCharacterDevice() || st.isBlockDevice());
  if (!special) {
    try {
      makeFolders(path.dirname(real));
    } catch (e) {
      throw new Error(`${file}: cannot be written: its folder cannot be made (${e.code || e.message})`);
    }
  }
  return { path: real, special };
}

/** mkdir -p, one level at a time (Node's recursive mkdir never returns on a file system that
 * answers ENOENT to every mkdir, such as /proc). */
function makeFolders(dir) {
  const missing = [];
  let d = dir;
  while (!fs.existsSync(d)) {
    missing.push(d);
    const up = path.dirname(d);
    if (up === d) break;
    d = up;
  }
  for (const m of missing.reverse()) fs.mkdirSync(m);
}

function tempName(real) {
  return path.join(path.dirname(real), `.${path.basename(real)}.${process.pid}.tmp`);
}

function writeThrough(file, real, text) {
  try {
    const fd = fs.openSync(real, 'w');
    try {
      fs.writeFileSync(fd, text);
    } finally {
      fs.closeSync(fd);
    }
  } catch (e) {
    throw new Error(`${file}: cannot be written: ${e.code || e.message}`);
  }
}

module.exports = {
  TRACK_DIR,
  DEFAULT_CURRICULUM,
  MAX_POOL,
  listTracks,
  isDrawnName,
  loadTrack,
  withoutTraffic,
  poolSuffix,
  loadMap,
  expandTracks,
  readBrain,
  writeFileAtomic,
  checkWritable,
};
