'use strict';
// The house style, read from the code with tools/jsscan.js: lines of at most 120 characters
// outside the data files, one statement and one declaration per line, and no function longer
// than a screen (80 lines) outside the tests but for the few listed here with their reason.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const path = require('path');
const { execFileSync } = require('child_process');
const jsscan = require('../tools/jsscan.js');

const ROOT = path.join(__dirname, '..');
const MAX_LINE = 120;
const MAX_FUNCTION_LINES = 80;
/** Functions allowed to be longer than a screen, and why. */
const LONG_FUNCTIONS = Object.freeze({
  'raycast.js castRays':
    'the hottest loop: its broad phases and 8 rays are written out in one function so V8 keeps every value in ' +
    'registers (a helper returning a double boxes it on the heap)',
  'city/osmxml.js parseOsm': 'an XML tokenizer: one loop over the markup of a file of up to 256 MB, each branch short',
  'tools/jsscan.js tokenize': 'a tokenizer: one loop over the characters, each branch a few lines',
});

const sources = execFileSync('git', ['ls-files', '--cached', '--others', '--exclude-standard'], {
  cwd: ROOT,
  encoding: 'utf8',
})
  .split('\n')
  .filter((f) => /\.(js|html|css)$/.test(f) && !/^(tracks|demos)\//.test(f) && fs.existsSync(path.join(ROOT, f)));
const read = (f) => fs.readFileSync(path.join(ROOT, f), 'utf8');
const scripts = sources.filter((f) => f.endsWith('.js'));

test('no line is longer than 120 characters outside the data files (tracks/, demos/)', () => {
  const long = [];
  for (const f of sources) {
    for (const l of jsscan.longLines(read(f), MAX_LINE)) long.push(`${f}:${l.line} (${l.length})`);
  }
  assert.deepEqual(long, []);
});

test('one statement and one declaration per line in every script', () => {
  const dense = [];
  for (const f of scripts) {
    const r = jsscan.scan(read(f));
    for (const line of r.denseLines) dense.push(`${f}:${line} holds more than one statement`);
    for (const line of r.multiDeclarations) dense.push(`${f}:${line} declares more than one name`);
  }
  assert.deepEqual(dense, []);
});

test('no function outside tests/ is longer than a screen (80 lines) without a reason written here', () => {
  const long = [];
  for (const f of scripts.filter((s) => !s.startsWith('tests/'))) {
    for (const fn of jsscan.functions(jsscan.tokenize(read(f)))) {
      const factory = fn.depth === 0 && fn.name === '(anonymous)'; // a module's body
      if (!factory && fn.lines > MAX_FUNCTION_LINES && !LONG_FUNCTIONS[`${f} ${fn.name}`]) {
        long.push(`${f}:${fn.start} ${fn.name} (${fn.lines} lines)`);
      }
    }
  }
  assert.deepEqual(long, []);
  for (const key of Object.keys(LONG_FUNCTIONS)) {
    const [file, name] = key.split(' ');
    const fns = jsscan.functions(jsscan.tokenize(read(file))).filter((fn) => fn.name === name);
    assert.ok(fns.some((fn) => fn.lines > MAX_FUNCTION_LINES), `${key} is listed but no longer long: drop it`);
  }
});

test('the scanner finds what the rules forbid, and not what only looks like it', () => {
  const text = [
    'const a = 1; const b = 2;', // 1: two statements
    'let c, d;', // 2: two names
    'for (let i = 0; i < 3; i++) c = i;', // 3: a for header is one statement
    "const s = 'x; y'; // a; b", // 4: semicolons in a string and a comment
    'const t = `${a}; ${b}`;', // 5: …and in a template literal
    'const re = /a;b\\/\\//g;', // 6: …and in a regular expression
    'if (a) { b(); }', // 7: one statement in a block
    'const { e, f } = g;', // 8: one declaration, destructured
    'function long() {',
    ...Array.from({ length: 85 }, (_, k) => `  c = ${k};`),
    '}',
    'const short = () => {',
    '  return 1;',
    '};',
  ].join('\n');
  const r = jsscan.scan(text);
  assert.deepEqual(r.denseLines, [1]);
  assert.deepEqual(r.multiDeclarations, [2]);
  const fns = Object.fromEntries(r.functions.map((fn) => [fn.name, fn.lines]));
  assert.deepEqual(fns, { long: 87, short: 3 });
  assert.deepEqual(jsscan.longLines('x'.repeat(121) + '\nshort', 120), [{ line: 1, length: 121 }]);
});
