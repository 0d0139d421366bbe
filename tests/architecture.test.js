'use strict';
// The folder rules (tools/architecture.js), read from every source file's declared dependencies:
// the repository keeps them, and each rule reports a file made to break it.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const path = require('path');
const arch = require('../tools/architecture.js');

const ROOT = path.join(__dirname, '..');
const HTML = fs.readFileSync(path.join(ROOT, 'index.html'), 'utf8');
const FILES = arch.repositoryFiles();

/** The repository's files with one file's declarations changed by fn (a copy; nothing on disk). */
function withChange(file, fn) {
  return FILES.map((f) => {
    if (f.file !== file) return f;
    const copy = { file: f.file, requires: f.requires.slice(), ids: new Set(f.ids) };
    copy.define = f.define && JSON.parse(JSON.stringify(f.define));
    fn(copy);
    return copy;
  });
}

const problemsOf = (files, html) => arch.check(files, html === undefined ? HTML : html);
const addDep = (dep) => (f) => {
  f.define.deps.push(dep);
  f.define.params.push(arch.paramName(dep));
};

test('every folder rule holds in the repository, and index.html loads what main.js needs in order', () => {
  assert.deepEqual(problemsOf(FILES), []);
  for (const folder of ['', 'city', 'optimizers', 'eval', 'draw', 'page', 'cli', 'bench', 'tools', 'tests']) {
    assert.ok(FILES.some((f) => arch.folderOf(f.file) === folder), `${folder || 'the root'} holds files`);
  }
});

test('the engine, city/, eval/ and optimizers/ depending on page/, draw/ or cli/ is reported', () => {
  const cases = [
    ['sensor.js', 'page/session'],
    ['trainer.js', 'draw/render'],
    ['city/graph.js', 'draw/chart'],
    ['eval/metrics.js', 'page/storage'],
    ['optimizers/cma-es.js', 'draw/netview'],
  ];
  for (const [file, dep] of cases) {
    const problems = problemsOf(withChange(file, addDep(dep)));
    assert.ok(problems.some((p) => p.startsWith(`${file} depends on ${dep}.js`)), `${file} → ${dep}: ${problems}`);
  }
  const cli = problemsOf(withChange('road.js', (f) => f.requires.push('cli/nodeio.js')));
  assert.ok(cli.some((p) => p.startsWith('road.js depends on cli/nodeio.js')));
});

test('a dependency on tests/ or on main.js is reported, wherever it comes from', () => {
  const fromCli = problemsOf(withChange('cli/train.js', (f) => f.requires.push('tests/helpers.js')));
  assert.ok(fromCli.some((p) => p.startsWith('cli/train.js depends on tests/helpers.js')), String(fromCli));
  const fromTools = problemsOf(withChange('tools/screenshots.js', (f) => f.requires.push('tests/page.js')));
  assert.ok(fromTools.some((p) => p.startsWith('tools/screenshots.js depends on tests/page.js')));
  const onMain = problemsOf(withChange('page/loop.js', addDep('main')));
  assert.ok(onMain.some((p) => p === 'page/loop.js depends on main.js: nothing may'));
});

test('a dependency cycle is reported with its files', () => {
  const problems = problemsOf(withChange('grid.js', addDep('raycast')));
  const cycle = /^a dependency cycle: .*(grid\.js → raycast\.js|raycast\.js → grid\.js)/;
  assert.ok(problems.some((p) => cycle.test(p)), String(problems));
});

test('a define module named after another path, or whose parameters do not follow its list, is reported', () => {
  const named = problemsOf(withChange('car.js', (f) => (f.define.name = 'vehicle')));
  assert.ok(named.includes('car.js: defines itself as "vehicle"'));
  const swapped = problemsOf(withChange('car.js', (f) => f.define.params.reverse()));
  assert.ok(swapped.some((p) => p.startsWith('car.js: parameters (grid,utils) must be (utils,grid)')), String(swapped));
  assert.equal(arch.paramName('optimizers/simple-ga'), 'simpleGa');
  assert.equal(arch.paramName('optimizers/index'), 'optimizers');
  assert.equal(arch.paramName('city/graph'), 'graph');
});

test('browser globals in a DOM-free folder, and requires that bypass define, are reported', () => {
  const dom = problemsOf(withChange('city/osm.js', (f) => f.ids.add('document')));
  assert.ok(dom.includes('city/osm.js: city/ is DOM-free, but it uses document'));
  const direct = problemsOf(withChange('network.js', (f) => f.requires.push('utils.js')));
  assert.ok(direct.includes('network.js: requires a file directly; name it in the define list'));
  const asModule = (f) => (f.define = { name: 'cli/flags', deps: [], params: [] });
  const nodeDefine = problemsOf(withChange('cli/flags.js', asModule));
  assert.ok(nodeDefine.includes('cli/flags.js: cli/ is Node-only; plain require, not define'));
});

test('index.html loading a module too early, not at all, or one main.js does not need is reported', () => {
  const late = HTML.replace('<script src="utils.js"></script>\n', '').replace(
    '<script src="main.js"></script>',
    '<script src="utils.js"></script>\n<script src="main.js"></script>',
  );
  assert.ok(problemsOf(FILES, late).some((p) => /^index\.html loads \S+ before utils\.js$/.test(p)));
  const missing = HTML.replace('<script src="page/panel.js"></script>\n', '');
  assert.ok(problemsOf(FILES, missing).includes('index.html does not load page/panel.js, which main.js needs'));
  const main = '<script src="main.js"></script>';
  const extra = HTML.replace(main, `<script src="cli/flags.js"></script>\n${main}`);
  assert.ok(problemsOf(FILES, extra).some((p) => p.startsWith('index.html loads cli/flags.js')));
});
