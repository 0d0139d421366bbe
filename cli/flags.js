/* cli/flags.js — command-line options for the Node tools: one table per tool gives each option's
 * name, type, default and help line; from it come parsing (with clear errors), --help text and
 * the options object. Node-only.
 */
'use strict';

class UsageError extends Error {}

/** spec: [{ name: 'population', type: 'int'|'number'|'string'|'bool', def, help, choices }]. The result
 * holds each option's value, and (not enumerable) `given`: the Set of options the user wrote. */
function parse(spec, argv) {
  const out = {};
  const given = new Set(); // the options on the command line, as opposed to defaults
  Object.defineProperty(out, 'given', { value: given });
  for (const o of spec) out[o.name] = o.def;
  const byName = new Map(spec.map((o) => [o.name, o]));
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    if (!arg.startsWith('--')) throw new UsageError(`unexpected argument "${arg}" (options start with --; see --help)`);
    let [name, value] = arg.slice(2).split(/=(.*)/s, 2);
    const o = byName.get(name);
    if (!o) throw new UsageError(`unknown option --${name} (see --help)`);
    given.add(name);
    if (o.type === 'bool') {
      if (value !== undefined) throw new UsageError(`--${name} takes no value`);
      out[name] = true;
      continue;
    }
    if (value === undefined) {
      if (i + 1 >= argv.length) throw new UsageError(`--${name} needs a value`);
      value = argv[++i];
    }
    out[name] = convert(o, value);
  }
  return out;
}

function convert(o, value) {
  if (o.type === 'int') {
    if (!/^-?\d+$/.test(value)) throw new UsageError(`--${o.name} expects a whole number, got "${value}"`);
    const v = Number(value);
    if (o.min !== undefined && v < o.min) throw new UsageError(`--${o.name} must be at least ${o.min}, got ${v}`);
    if (o.max !== undefined && v > o.max) throw new UsageError(`--${o.name} must be at most ${o.max}, got ${v}`);
    return v;
  }
  if (o.type === 'number') {
    const v = Number(value);
    if (value.trim() === '' || !Number.isFinite(v))
      throw new UsageError(`--${o.name} expects a number, got "${value}"`);
    if (o.min !== undefined && v < o.min) throw new UsageError(`--${o.name} must be at least ${o.min}, got ${v}`);
    if (o.max !== undefined && v > o.max) throw new UsageError(`--${o.name} must be at most ${o.max}, got ${v}`);
    return v;
  }
  if (o.choices && !o.choices.includes(value))
    throw new UsageError(`--${o.name} must be one of ${o.choices.join(', ')}, got "${value}"`);
  return value;
}

function help(title, usage, spec) {
  const rows = spec.map((o) => {
    const value = o.choices ? o.choices.join('|') : o.type === 'string' ? 'S' : 'N';
    const left = `  --${o.name}${o.type === 'bool' ? '' : ` ${value}`}`;
    const def = o.type === 'bool' || o.def === undefined ? '' : ` (default: ${o.def})`;
    const gap = left.length < 34 ? left.padEnd(34) : `${left}\n${' '.repeat(34)}`; // long choices: help below
    return `${gap} ${o.help}${def}`;
  });
  return `${title}\n\nUsage: ${usage}\n\nOptions:\n${rows.join('\n')}\n`;
}

/** Formats seconds as 1m05s / 12.3s. */
function duration(s) {
  if (!Number.isFinite(s)) return '?';
  if (s < 60) return `${s.toFixed(1)}s`;
  return `${Math.floor(s / 60)}m${String(Math.round(s % 60)).padStart(2, '0')}s`;
}

/** A value as a POSIX shell reads it back: as it is when it is plain, else in single quotes. */
function shellWord(v) {
  const s = String(v);
  return /^[A-Za-z0-9_@%+=:,./-]+$/.test(s) ? s : `'${s.replace(/'/g, "'\\''")}'`;
}

/** The command line that runs `script` again with the options a (parsed from spec): o.always
 * first, in that order, then every other option that is set and is not its default, in spec's
 * (and --help's) order. o.how (options that say how a run is carried out, not what it computes:
 * workers, output folder, shards) are never named; o.decide(option) may rule on an option itself
 * (true or false; undefined: the default rule). */
function commandLine(script, spec, a, o) {
  const always = o.always || [];
  const how = o.how || [];
  const decide = o.decide || (() => undefined);
  const off = (s) => a[s.name] !== undefined && a[s.name] !== false && a[s.name] !== s.def;
  const named = (s) => !how.includes(s.name) && (decide(s) !== undefined ? decide(s) : off(s));
  const flag = (s) => (s.type === 'bool' ? `--${s.name}` : `--${s.name} ${shellWord(a[s.name])}`);
  const first = always.map((name) => flag(spec.find((s) => s.name === name)));
  const rest = spec.filter((s) => !always.includes(s.name) && named(s)).map(flag);
  return [script, ...first, ...rest].join(' ');
}

/** The command line a run was started with, each argument as a shell reads it back (an empty
 * value stays '', a path with a space stays one word). */
function commandText(script, argv) {
  return [script, ...argv.map(shellWord)].join(' ');
}

/** Runs a command's main(argv) when its file (mod) is the one node was started with: main's exit code, or the code
 * its promise resolves to, becomes the process's; an error prints `name: message` and exits 2 for a UsageError, 1 for
 * any other. */
function runMain(mod, name, main) {
  if (require.main !== mod) return;
  const fail = (e) => {
    process.stderr.write(`${name}: ${e.message}\n`);
    process.exitCode = e instanceof UsageError ? 2 : 1;
  };
  let out;
  try {
    out = main(process.argv.slice(2));
  } catch (e) {
    fail(e);
    return;
  }
  Promise.resolve(out).then((code) => {
    process.exitCode = code;
  }, fail);
}

module.exports = { UsageError, parse, help, duration, commandLine, commandText, shellWord, runMain };
