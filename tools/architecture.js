/* tools/architecture.js — the house's rules, read from the code: every source file's declared
 * dependencies (a define header's list, or a Node file's require calls), the folder each file is
 * in, and what each folder may depend on; plus the rules that keep the page loadable from
 * file:// (index.html loads what main.js needs, each module after its dependencies). check()
 * returns the broken rules; tests/architecture.test.js asserts there are none, and that each
 * rule catches a file made to break it. `node tools/architecture.js` prints the folders, their
 * rules and any breach. Node-only.
 */
'use strict';
const fs = require('fs');
const path = require('path');
const { execFileSync } = require('child_process');
const { tokenize } = require('./jsscan.js');

const ROOT = path.join(__dirname, '..');

/** Each folder's rule, and the other folders its files may depend on ('' is the root). */
const ENGINE = ['', 'formats', 'city', 'optimizers', 'eval']; // what runs the same in Node and the page
const FOLDERS = Object.freeze({
  '': {
    rule: "the paper's simulation step: sense, think, act, move, collide, score",
    may: ['', 'formats', 'city', 'optimizers'],
  },
  formats: { rule: 'what a data file may hold: its bytes, its JSON, the track format; DOM-free', may: ['', 'formats'] },
  city: { rule: 'road graph, junction borders, routes, OSM reading, races; DOM-free', may: ['', 'formats', 'city'] },
  optimizers: {
    rule: "the ask/tell optimizers, behaviour cloning and PPO, and the choice of a run's saved brain; DOM-free",
    may: ['', 'optimizers'],
  },
  eval: {
    rule: 'metrics, reference controllers, statistics, the track generator, reports; DOM-free',
    may: ['', 'formats', 'city', 'optimizers', 'eval'],
  },
  draw: { rule: 'drawing: reads state, never changes it', may: ['', 'city', 'eval', 'draw'] },
  page: { rule: "the page's state, UI parts and Web Workers; only main.js loads it", may: [...ENGINE, 'draw'] },
  cli: { rule: 'the commands, arguments, Node file I/O, the worker pool; Node only', may: [...ENGINE, 'cli'] },
  bench: { rule: 'npm run bench and bench:page; Node only', may: [...ENGINE, 'cli', 'bench', 'tools'] },
  tools: { rule: 'screenshots, the DevTools client, these checks; Node only', may: [...ENGINE, 'cli', 'tools'] },
  tests: { rule: 'the tests and their helpers', may: [...ENGINE, 'draw', 'page', 'cli', 'bench', 'tools'] },
});
const MAIN = 'main.js'; // the page's entry: it alone loads page/ (and through it draw/)
const DEFINER = 'define.js';
const BROWSER_FOLDERS = new Set(['', 'formats', 'city', 'optimizers', 'eval', 'draw', 'page']); // define modules
const DOM_FREE = new Set(['', 'city', 'optimizers', 'eval']); // never the browser's globals
const DOM_GLOBALS = new Set(['document', 'window', 'localStorage', 'DOMParser', 'Image', 'requestAnimationFrame']);
const DATA = /^(tracks|demos)\//; // data files: a wrapper around one object, no dependencies

/** The folder a repository path is in ('' for the root). */
function folderOf(file) {
  const i = file.indexOf('/');
  return i < 0 ? '' : file.slice(0, i);
}

/** The parameter name a dependency gets: its file's base name in camelCase (a folder's index.js:
 * the folder's name). */
function paramName(dep) {
  const parts = dep.split('/');
  const base = parts[parts.length - 1] === 'index' ? parts[parts.length - 2] : parts[parts.length - 1];
  return base.replace(/-([a-z0-9])/g, (m, c) => c.toUpperCase());
}

/** What one file declares: { define: { name, deps, params } | null, requires: [repo paths], ids }. */
function readFile(file, text) {
  const tokens = tokenize(text);
  const requires = [];
  let header = null;
  for (let k = 0; k < tokens.length; k++) {
    const t = tokens[k];
    if (t.t === 'id' && t.v === 'require' && tokens[k + 1] && tokens[k + 1].v === '(') {
      const arg = tokens[k + 2];
      const relative = arg && arg.t === 'str' && arg.v.startsWith('.');
      if (relative) requires.push(path.posix.join(path.posix.dirname(file), arg.v));
    }
    const definer = t.t === 'id' && t.v === 'define' && tokens[k + 1] && tokens[k + 1].v === ')';
    if (!header && definer) header = defineAt(tokens, k + 2);
  }
  const ids = new Set();
  tokens.forEach((t, k) => {
    if (t.t === 'id' && !(tokens[k - 1] && tokens[k - 1].v === '.')) ids.add(t.v);
  });
  return { file, define: header, requires, ids };
}

/** The define call whose '(' is tokens[k]: ('name', ['dep', …], function (param, …) {. */
function defineAt(tokens, k) {
  if (!tokens[k] || tokens[k].v !== '(' || tokens[k + 1].t !== 'str') return null;
  const name = tokens[k + 1].v;
  const deps = [];
  let j = k + 3;
  if (tokens[j].v !== '[') return null;
  for (j++; tokens[j].v !== ']'; j++) if (tokens[j].t === 'str') deps.push(tokens[j].v);
  const params = [];
  for (j += 4; tokens[j] && tokens[j].v !== ')'; j++) if (tokens[j].t === 'id') params.push(tokens[j].v);
  return { name, deps, params };
}

/** The files to check, read from disk: every tracked .js file but data. */
function repositoryFiles() {
  const listed = execFileSync('git', ['ls-files', '--cached', '--others', '--exclude-standard', '*.js'], {
    cwd: ROOT,
    encoding: 'utf8',
  });
  return listed
    .split('\n')
    .filter((f) => f && !DATA.test(f) && fs.existsSync(path.join(ROOT, f)))
    .map((f) => readFile(f, fs.readFileSync(path.join(ROOT, f), 'utf8')));
}

/** The dependency edges: file → [repo paths of the files it needs] (the definer left out). */
function edges(files) {
  const out = new Map();
  for (const f of files) {
    const deps = f.define ? f.define.deps.map((d) => `${d}.js`) : [];
    out.set(f.file, deps.concat(f.requires.filter((r) => r !== DEFINER)));
  }
  return out;
}

/** The broken rules, as sentences naming the file. files: readFile results; html: index.html's text. */
function check(files, html) {
  const problems = [];
  const known = new Set(files.map((f) => f.file));
  const graph = edges(files);
  for (const f of files) {
    const folder = folderOf(f.file);
    const rule = FOLDERS[folder];
    if (!rule) {
      problems.push(`${f.file}: the folder ${folder}/ has no rule (tools/architecture.js FOLDERS)`);
      continue;
    }
    for (const dep of graph.get(f.file)) {
      if (DATA.test(dep)) continue; // a test or tool reading a shipped track
      if (!known.has(dep)) problems.push(`${f.file} depends on ${dep}, which does not exist`);
      else if (dep === MAIN) problems.push(`${f.file} depends on main.js: nothing may`);
      else if (f.file !== MAIN && folderOf(dep) !== folder && !rule.may.includes(folderOf(dep))) {
        const may = rule.may.map(show).join(', ');
        problems.push(`${f.file} depends on ${dep}: ${folder || 'the root'} may depend on ${may}`);
      }
    }
    problems.push(...moduleProblems(f, folder));
  }
  problems.push(...cycles(graph));
  if (html !== undefined) problems.push(...pageProblems(files, html));
  return problems;
}

const show = (folder) => (folder ? `${folder}/` : 'the root');

/** A file's own rules: browser folders hold define modules named after their path, whose
 * parameters are named after their dependencies; DOM-free folders use no browser globals. */
function moduleProblems(f, folder) {
  const problems = [];
  const browser = BROWSER_FOLDERS.has(folder) && f.file !== DEFINER;
  if (browser && !f.define) problems.push(`${f.file}: a module of ${show(folder)} must be a define module (define.js)`);
  if (!browser && f.define) problems.push(`${f.file}: ${show(folder)} is Node-only; plain require, not define`);
  if (browser && f.requires.some((r) => !r.endsWith(DEFINER))) problems.push(`${f.file}: requires a file directly; ` +
    `name it in the define list`);
  if (f.define) {
    const d = f.define;
    if (`${d.name}.js` !== f.file) problems.push(`${f.file}: defines itself as "${d.name}"`);
    const want = d.deps.map(paramName);
    if (want.join() !== d.params.join()) problems.push(`${f.file}: parameters (${d.params}) must be (${want}), one ` +
      `per dependency`);
  }
  if (DOM_FREE.has(folder) && f.file !== MAIN) {
    for (const g of DOM_GLOBALS) if (f.ids.has(g)) problems.push(`${f.file}: ${show(folder)} is DOM-free, but it ` +
      `uses ${g}`);
  }
  return problems;
}

/** Every dependency cycle, once each. */
function cycles(graph) {
  const problems = [];
  const state = new Map(); // file → 1 visiting, 2 done
  const stack = [];
  const visit = (file) => {
    state.set(file, 1);
    stack.push(file);
    for (const dep of graph.get(file) || []) {
      if (state.get(dep) === 1) {
        problems.push(`a dependency cycle: ${stack.slice(stack.indexOf(dep)).concat(dep).join(' → ')}`);
      } else if (!state.has(dep) && graph.has(dep)) visit(dep);
    }
    stack.pop();
    state.set(file, 2);
  };
  for (const file of graph.keys()) if (!state.has(file)) visit(file);
  return problems;
}

/** index.html loads define.js first, then every module main.js needs after the modules it needs,
 * main.js last, and no module main.js does not need (data files apart). */
function pageProblems(files, html) {
  const problems = [];
  const scripts = [...html.matchAll(/<script src="([^"]+)"><\/script>/g)].map((m) => m[1]);
  const byFile = new Map(files.map((f) => [f.file, f]));
  if (scripts[0] !== DEFINER) problems.push('index.html: define.js must be the first script');
  if (scripts[scripts.length - 1] !== MAIN) problems.push('index.html: main.js must be the last script');
  const need = new Set();
  const visit = (file) => {
    if (need.has(file) || !byFile.has(file)) return;
    need.add(file);
    const d = byFile.get(file).define;
    if (d) d.deps.forEach((dep) => visit(`${dep}.js`));
  };
  visit(MAIN);
  const seen = new Set([DEFINER]);
  for (const src of scripts.slice(1)) {
    if (DATA.test(src)) continue;
    const f = byFile.get(src);
    if (!f) problems.push(`index.html loads ${src}, which is not a module here`);
    else if (!need.has(src)) problems.push(`index.html loads ${src}, which main.js does not need`);
    else {
      const early = f.define.deps.filter((dep) => !seen.has(`${dep}.js`));
      for (const dep of early) problems.push(`index.html loads ${src} before ${dep}.js`);
    }
    seen.add(src);
  }
  for (const file of need) if (!scripts.includes(file)) problems.push(`index.html does not load ${file}, which ` +
    `main.js needs`);
  return problems;
}

function main() {
  const files = repositoryFiles();
  for (const [folder, r] of Object.entries(FOLDERS)) {
    const n = files.filter((f) => folderOf(f.file) === folder).length;
    console.log(`${(show(folder) + ' ').padEnd(13)}${String(n).padStart(3)} files  ${r.rule}`);
  }
  const problems = check(files, fs.readFileSync(path.join(ROOT, 'index.html'), 'utf8'));
  console.log(problems.length ? `\n${problems.join('\n')}` : '\nevery rule holds');
  process.exitCode = problems.length ? 1 : 0;
}

if (require.main === module) main();

module.exports = { FOLDERS, folderOf, paramName, readFile, repositoryFiles, edges, check };
