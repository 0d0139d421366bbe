/* cli/shards.js — a multi-seed command's runs split over processes or machines. `--shard i/n`
 * runs the command's runs k with k mod n = i − 1 (a run: one seed, or one configuration × seed)
 * and writes their results to OUT/shard-i-of-n.json; `--merge` reads the shard files back and
 * makes the report from them, the same report one process running every run makes, bit for bit
 * (only the date, the wall time and the command line describe the merge). A shard file carries
 * the command's options, and a merge refuses shards run with other options, a shard missing or
 * given twice, or a file that is not a shard of this command. Node-only.
 */
'use strict';
const fs = require('fs');
const path = require('path');
const nodeio = require('./nodeio.js');
const { UsageError } = require('./flags.js');

const FORMAT = 'neuroevo-shard';
const VERSION = 1;

/** The two options every multi-seed command takes (cli/flags.js tables). */
const SPEC = Object.freeze([
  { name: 'shard', type: 'string', def: '', help: 'run only shard i/n of the runs and write their results to OUT' },
  { name: 'merge', type: 'string', def: '', help: 'make the report from shard files (a folder, or files a,b,…)' },
]);

// Options that change how a command runs, never what it finds: they may differ between shards.
const NOT_RESULTS = new Set(['shard', 'merge', 'out', 'workers', 'json', 'help']);

/** { index, count } from "i/n" (1 ≤ i ≤ n), or null for "". */
function parseShard(text) {
  if (text === '') return null;
  const m = /^(\d+)\/(\d+)$/.exec(text);
  const index = m ? Number(m[1]) : NaN;
  const count = m ? Number(m[2]) : NaN;
  if (!(index >= 1 && index <= count)) throw new UsageError(`--shard expects i/n with 1 ≤ i ≤ n, got "${text}"`);
  return { index, count };
}

/** The options that decide a command's results, as a shard file stores them. */
function resultOptions(a) {
  const out = {};
  for (const k of Object.keys(a).sort()) if (!NOT_RESULTS.has(k)) out[k] = a[k];
  return out;
}

/** JSON that gives back every number bit for bit: −0, NaN and ±Infinity (which JSON would turn
 * into 0 and null) are written as {"$number": "-0"}, typed arrays as {"$typed": name, "values"}. */
function encode(key, v) {
  if (typeof v === 'number' && (!Number.isFinite(v) || Object.is(v, -0)))
    return { $number: Object.is(v, -0) ? '-0' : String(v) };
  if (ArrayBuffer.isView(v)) return { $typed: v.constructor.name, values: Array.from(v) };
  return v;
}

const TYPED = { Float64Array, Float32Array, Int32Array, Uint32Array, Uint8Array, Int8Array, Uint16Array, Int16Array };

function decode(key, v) {
  if (v && typeof v === 'object' && typeof v.$number === 'string') return Number(v.$number);
  if (v && typeof v === 'object' && typeof v.$typed === 'string' && TYPED[v.$typed])
    return TYPED[v.$typed].from(v.values);
  return v;
}

/** Runs the command's runs — units, a list of labels in a fixed order ("seed 3", "fresh seed 2")
 * — with run(unit, k) (async), and returns every result in that order. With --shard it runs only
 * the shard's runs, writes them to OUT/shard-i-of-n.json and returns null (the caller stops
 * there); with --merge it runs nothing and returns the results the shard files hold, with the
 * shards' wall times (s) as the array's shardWallS. */
async function runUnits(a, command, units, run) {
  if (a.merge && a.shard) throw new UsageError('--shard and --merge cannot go together');
  if (a.merge) return readMerged(a, command, units);
  const shard = parseShard(a.shard || '');
  const file = shard ? path.join(a.out, `shard-${shard.index}-of-${shard.count}.json`) : null;
  if (file) nodeio.checkWritable(file); // before the runs, not after them
  const results = [];
  const t0 = Date.now();
  for (let k = 0; k < units.length; k++) {
    if (shard && k % shard.count !== shard.index - 1) continue;
    results[k] = await run(units[k], k);
  }
  if (!shard) return results;
  const done = [];
  for (let k = 0; k < units.length; k++) if (k in results) done.push({ k, unit: units[k], result: results[k] });
  const body = { format: FORMAT, version: VERSION, command, shard, options: resultOptions(a), units, runs: done };
  body.wallS = (Date.now() - t0) / 1000;
  fs.mkdirSync(a.out, { recursive: true });
  nodeio.writeFileAtomic(file, JSON.stringify(body, encode) + '\n');
  process.stdout.write(`${command}: shard ${shard.index}/${shard.count}, ${done.length} of ${units.length} runs, ` +
    `written to ${file}\n`);
  return null;
}

/** The shard files --merge names: every shard-*-of-*.json in a folder, or a comma-separated list. */
function shardFiles(spec) {
  const named = spec.split(',').filter((s) => s !== '');
  if (named.length === 1 && fs.existsSync(named[0]) && fs.statSync(named[0]).isDirectory()) {
    const dir = named[0];
    const found = fs.readdirSync(dir).filter((f) => /^shard-\d+-of-\d+\.json$/.test(f)).sort();
    if (found.length === 0) throw new UsageError(`--merge: no shard-i-of-n.json files in ${dir}`);
    return found.map((f) => path.join(dir, f));
  }
  return named;
}

/** Reads the shard files of a --merge and returns the runs' results in the units' order. */
function readMerged(a, command, units) {
  const want = JSON.stringify(resultOptions(a));
  const results = [];
  const seen = new Map(); // shard index → file
  const walls = []; // each shard's wall time, s
  let count = 0;
  for (const file of shardFiles(a.merge)) {
    const fail = (field, problem) => {
      throw new UsageError(`${file}: ${field}: ${problem}`);
    };
    let body;
    try {
      body = JSON.parse(fs.readFileSync(file, 'utf8'), decode);
    } catch (e) {
      fail('(file)', e.code ? e.message : `not JSON (${e.message})`);
    }
    if (!body || body.format !== FORMAT || body.version !== VERSION) fail('format', `not a ${FORMAT} file`);
    if (body.command !== command) fail('command', `a shard of ${body.command}, not of ${command}`);
    if (JSON.stringify(body.options) !== want)
      fail('options', `run with other options than this merge: ${differences(body.options, JSON.parse(want))}`);
    if (JSON.stringify(body.units) !== JSON.stringify(units)) fail('units', 'another list of runs than this merge');
    if (count && body.shard.count !== count) fail('shard', `one of ${body.shard.count}, the others of ${count}`);
    count = body.shard.count;
    if (seen.has(body.shard.index)) fail('shard', `shard ${body.shard.index} is also ${seen.get(body.shard.index)}`);
    seen.set(body.shard.index, file);
    for (const r of body.runs) results[r.k] = r.result;
    walls.push(body.wallS);
  }
  const missing = [];
  for (let i = 1; i <= count; i++) if (!seen.has(i)) missing.push(`${i}/${count}`);
  if (missing.length) throw new UsageError(`--merge: shard ${missing.join(', ')} missing`);
  for (let k = 0; k < units.length; k++)
    if (!(k in results)) throw new UsageError(`--merge: no result for ${units[k]}`);
  results.shardWallS = walls; // for a report that says how long its runs took
  return results;
}

/** "seeds 3 here, 5 in the merge", option by option. */
function differences(had, want) {
  const keys = [...new Set([...Object.keys(had), ...Object.keys(want)])];
  const show = (v) => JSON.stringify(v);
  return keys
    .filter((k) => show(had[k]) !== show(want[k]))
    .map((k) => `--${k} ${show(had[k])} in the shard, ${show(want[k])} here`)
    .join('; ');
}

module.exports = { SPEC, parseShard, runUnits, encode, decode };
