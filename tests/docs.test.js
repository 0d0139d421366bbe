'use strict';
// The README is what a newcomer reads in five minutes, and the docs point at files that exist:
// every relative link, and every repository path written in backticks, names a file or folder
// of this repository (outputs the commands write, and placeholders, apart).
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const path = require('path');
const arch = require('../tools/architecture.js');

const ROOT = path.join(__dirname, '..');
const DOCS = fs
  .readdirSync(path.join(ROOT, 'docs'))
  .filter((f) => f.endsWith('.md'))
  .map((f) => `docs/${f}`);
const PAGES = ['README.md', ...DOCS];
const read = (f) => fs.readFileSync(path.join(ROOT, f), 'utf8');
const PATH_LIKE = /^[\w.-]+(\/[\w.*-]+)*(\.(js|json|md|html|css|osm|png|svg)|\/)$/;
const OUTPUTS = /^brains\//; // written by npm run train and train:city
// files a reader makes, and names used as examples in the text
const EXAMPLES = new Set(['my-track.json', 'my-town.js', 'town.osm', 'my.json', 'b.json', 'x.js', 'file.js']);
EXAMPLES.add('index.js');

/** Repository paths a page mentions in backticks, with the line they are on and the folders
 * (`city/`) the line names, where a bare file name may be. */
function backtickPaths(text) {
  const found = [];
  text.split('\n').forEach((line, k) => {
    const folders = [...line.matchAll(/`([\w-]+)\/`/g)].map((f) => f[1]);
    for (const m of line.matchAll(/`([^`]+)`/g)) {
      for (const word of m[1].split(/[\s,;()[\]{}"'=|]+/)) {
        if (!PATH_LIKE.test(word) || /[A-Z]{2,}/.test(word) || OUTPUTS.test(word) || EXAMPLES.has(word)) continue;
        if (!word.includes('/') && !word.includes('.')) continue;
        found.push({ word, line: k + 1, folders });
      }
    }
  });
  return found;
}

/** Does repository path p exist (a glob like tests/browser*.test.js: does any file match)? */
function exists(p) {
  if (!p.includes('*')) return fs.existsSync(path.join(ROOT, p.replace(/\/$/, '')));
  const dir = path.posix.dirname(p);
  const pattern = new RegExp(`^${path.posix.basename(p).replace(/[.]/g, '\\.').replace(/\*/g, '.*')}$`);
  return fs.existsSync(path.join(ROOT, dir)) && fs.readdirSync(path.join(ROOT, dir)).some((f) => pattern.test(f));
}

test('the README fits in five minutes: at most 200 lines, the two commands first', () => {
  const text = read('README.md');
  assert.ok(text.split('\n').length <= 200, `README.md has ${text.split('\n').length} lines`);
  const firstBlock = text.slice(text.indexOf('```sh'), text.indexOf('```', text.indexOf('```sh') + 5));
  assert.match(firstBlock, /npm run train/);
  assert.match(firstBlock, /npm test/);
  assert.ok(text.indexOf('npm run train') < text.indexOf('## Open the page'), 'the commands come before the rest');
});

test('every relative link in the README and docs/ leads to a file of the repository', () => {
  const broken = [];
  for (const page of PAGES) {
    for (const m of read(page).matchAll(/\]\(([^)#\s]+)(#[^)]*)?\)/g)) {
      if (/^[a-z]+:/.test(m[1])) continue; // https:, mailto:
      const target = path.posix.normalize(path.posix.join(path.posix.dirname(page), m[1]));
      if (!exists(target)) broken.push(`${page}: ${m[1]}`);
    }
  }
  assert.deepEqual(broken, []);
});

test('every repository path written in the README and docs/ exists', () => {
  const missing = [];
  for (const page of PAGES) {
    for (const { word, line, folders } of backtickPaths(read(page))) {
      // a bare name may be a track, a map, or a file of a folder the line names
      const places = ['', 'tracks/', 'data/osm/', ...folders.map((f) => `${f}/`)];
      if (!places.some((p) => exists(p + word))) missing.push(`${page}:${line} ${word}`);
    }
  }
  assert.deepEqual(missing, []);
});

test('the README names every folder with a rule, and the architecture page does too', () => {
  for (const page of ['README.md', 'docs/architecture.md']) {
    const text = read(page);
    for (const folder of Object.keys(arch.FOLDERS).filter(Boolean)) {
      assert.ok(text.includes(`\`${folder}/\``), `${page} does not name ${folder}/`);
    }
  }
});

test('the path check catches a path that does not exist', () => {
  const paths = backtickPaths('see `../shared/osm/helsinki.osm`, `cli/train.js` and `brains/x.json`');
  assert.deepEqual(
    paths.map((p) => p.word),
    ['../shared/osm/helsinki.osm', 'cli/train.js'],
  );
  assert.equal(exists('../shared/osm/helsinki.osm'), false);
  assert.equal(exists('cli/train.js'), true);
});
