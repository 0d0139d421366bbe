/* tools/jsscan.js — a small JavaScript scanner for the house rules: it splits source text into
 * tokens (strings, template literals, regular expressions and comments set apart) and finds, per
 * file, the lines over 120 characters, the lines that hold more than one statement, the
 * declarations with more than one declarator, and every function with its first and last line.
 * tests/style.test.js asserts the rules with it; `node tools/jsscan.js [files…]` prints the
 * counts (all tracked .js files outside tracks/ and demos/ by default). Node-only, no parser
 * from npm: the scan is exact for the code this project writes (semicolons, no ASI tricks).
 */
'use strict';

const KEYWORDS_BEFORE_REGEX = new Set([
  'return',
  'typeof',
  'case',
  'do',
  'else',
  'in',
  'of',
  'new',
  'delete',
  'void',
  'throw',
  'instanceof',
  'yield',
  'await',
]);
const NOT_METHODS = new Set(['if', 'for', 'while', 'switch', 'catch', 'function', 'with', 'return', 'typeof']);

/** Tokens of `text`: { t: 'id' | 'num' | 'str' | 'tpl' | 're' | 'p' (punctuator), v, line }; a
 * string's v is its raw text between the quotes.
 * Comments are dropped; a template literal is one token of the line it starts on, its ${…}
 * parts scanned as code. */
function tokenize(text) {
  const out = [];
  const braces = []; // per open `{`: true when it opened a template's ${
  let line = 1;
  let i = 0;
  const n = text.length;
  const prevAllowsRegex = () => {
    const p = out[out.length - 1];
    if (!p) return true;
    if (p.t === 'p') return !/^[)\]]$/.test(p.v);
    if (p.t === 'id') return KEYWORDS_BEFORE_REGEX.has(p.v);
    return false;
  };
  const push = (t, v, at) => out.push({ t, v, line: at });
  /** Reads a template body from i (after ` or }) to its end or to ${; returns true at ${. */
  const templateBody = () => {
    while (i < n) {
      const c = text[i];
      if (c === '\\') {
        i += 2;
        continue;
      }
      if (c === '\n') line++;
      if (c === '`') {
        i++;
        return false;
      }
      if (c === '$' && text[i + 1] === '{') {
        i += 2;
        return true;
      }
      i++;
    }
    return false;
  };
  while (i < n) {
    const c = text[i];
    if (c === '\n') {
      line++;
      i++;
    } else if (c === ' ' || c === '\t' || c === '\r') i++;
    else if (c === '/' && text[i + 1] === '/') {
      while (i < n && text[i] !== '\n') i++;
    } else if (c === '/' && text[i + 1] === '*') {
      const end = text.indexOf('*/', i + 2);
      const stop = end < 0 ? n : end + 2;
      for (let k = i; k < stop; k++) if (text[k] === '\n') line++;
      i = stop;
    } else if (c === '"' || c === "'") {
      const at = line;
      const from = ++i;
      while (i < n && text[i] !== c && text[i] !== '\n') i += text[i] === '\\' ? 2 : 1;
      push('str', text.slice(from, i), at); // the raw text between the quotes
      i++;
    } else if (c === '`') {
      const at = line;
      i++;
      push('tpl', '', at);
      if (templateBody()) braces.push(true);
    } else if (c === '/' && prevAllowsRegex()) {
      const at = line;
      let inClass = false;
      i++;
      while (i < n && text[i] !== '\n') {
        const d = text[i];
        if (d === '\\') i++;
        else if (d === '[') inClass = true;
        else if (d === ']') inClass = false;
        else if (d === '/' && !inClass) break;
        i++;
      }
      i++;
      while (i < n && /[a-z]/i.test(text[i])) i++;
      push('re', '', at);
    } else if (/[A-Za-z_$]/.test(c)) {
      const m = /^[A-Za-z_$][\w$]*/.exec(text.slice(i, i + 80));
      push('id', m[0], line);
      i += m[0].length;
    } else if (/[0-9]/.test(c) || (c === '.' && /[0-9]/.test(text[i + 1]))) {
      const m = /^(0[xob][0-9a-f_]+|[0-9_]*\.?[0-9_]*(e[+-]?[0-9]+)?)n?/i.exec(text.slice(i, i + 80));
      push('num', m[0], line);
      i += Math.max(1, m[0].length);
    } else if (c === '{') {
      braces.push(false);
      push('p', c, line);
      i++;
    } else if (c === '}') {
      i++;
      if (braces.pop()) {
        if (templateBody()) braces.push(true); // the end of a template's ${ … }: its text goes on
      } else push('p', c, line);
    } else if (c === '=' && text[i + 1] === '>') {
      push('p', '=>', line);
      i += 2;
    } else {
      push('p', c, line);
      i++;
    }
  }
  return out;
}

/** Functions of the token list: { name, start, end } (lines). `depth` counts the enclosing
 * functions, so a module's factory (depth 0) can be told from the functions inside it. */
function functions(tokens) {
  const found = [];
  const stack = []; // open `{`: the function record it opens, or null
  let pending = null; // a function whose body `{` comes next
  for (let k = 0; k < tokens.length; k++) {
    const tk = tokens[k];
    if (tk.t === 'id' && tk.v === 'function') {
      const name = tokens[k + 1] && tokens[k + 1].t === 'id' ? tokens[k + 1].v : '(anonymous)';
      pending = { name, start: tk.line, paren: 0, seenParams: false };
    } else if (tk.t === 'p' && tk.v === '=>' && tokens[k + 1] && tokens[k + 1].v === '{') {
      pending = { name: arrowName(tokens, k), start: lineOfArrowStart(tokens, k), paren: 0, seenParams: true };
    } else if (tk.t === 'id' && isMethodStart(tokens, k)) {
      pending = { name: tk.v, start: tk.line, paren: 0, seenParams: false };
    }
    if (tk.t !== 'p') continue;
    if (tk.v === '(' && pending && !pending.seenParams) pending.paren++;
    else if (tk.v === ')' && pending && !pending.seenParams) {
      pending.paren--;
      if (pending.paren === 0) pending.seenParams = true;
    } else if (tk.v === '{') {
      if (pending && pending.seenParams && pending.paren === 0) {
        const depth = stack.filter(Boolean).length;
        const rec = { name: pending.name, start: pending.start, end: -1, depth };
        found.push(rec);
        stack.push(rec);
        pending = null;
      } else stack.push(null);
    } else if (tk.v === '}') {
      const rec = stack.pop();
      if (rec) rec.end = tk.line;
    }
  }
  return found.filter((f) => f.end >= 0).map((f) => Object.assign(f, { lines: f.end - f.start + 1 }));
}

/** `name(…) {` in an object literal or class body (a method), not a call or a keyword. */
function isMethodStart(tokens, k) {
  const tk = tokens[k];
  const next = tokens[k + 1];
  if (!next || next.v !== '(' || NOT_METHODS.has(tk.v)) return false;
  const prev = tokens[k - 1];
  const prevOk = !prev || (prev.t === 'p' && /^[{,;}]$/.test(prev.v)) || /^(get|set|static|async)$/.test(prev.v);
  if (!prevOk) return false;
  let depth = 0;
  for (let j = k + 1; j < tokens.length; j++) {
    if (tokens[j].v === '(') depth++;
    else if (tokens[j].v === ')' && --depth === 0) return !!tokens[j + 1] && tokens[j + 1].v === '{';
  }
  return false;
}

function arrowName(tokens, k) {
  for (let j = k - 1; j >= 0 && j > k - 40; j--) {
    if (tokens[j].v === '=' || tokens[j].v === ':')
      return tokens[j - 1] && tokens[j - 1].t === 'id' ? tokens[j - 1].v : '(arrow)';
    if (tokens[j].v === ';' || tokens[j].v === '{' || tokens[j].v === '}') break;
  }
  return '(arrow)';
}

function lineOfArrowStart(tokens, k) {
  const prev = tokens[k - 1];
  if (prev && prev.v === ')') {
    let depth = 0;
    for (let j = k - 1; j >= 0; j--) {
      if (tokens[j].v === ')') depth++;
      else if (tokens[j].v === '(' && --depth === 0) return tokens[j].line;
    }
  }
  return prev ? prev.line : tokens[k].line;
}

/** Lines holding more than one statement: two `;` outside a for (…) header on one line, or a
 * `;` followed on the same line by more code that is not a closing bracket. */
function denseLines(tokens) {
  const perLine = new Map();
  const parens = []; // open `(`: true when it is a for header
  for (let k = 0; k < tokens.length; k++) {
    const tk = tokens[k];
    if (tk.t !== 'p') continue;
    if (tk.v === '(') parens.push(tokens[k - 1] && tokens[k - 1].v === 'for');
    else if (tk.v === ')') parens.pop();
    else if (tk.v === ';' && !parens.includes(true)) {
      const next = tokens[k + 1];
      if (next && next.line === tk.line && !/^[)\]}]$/.test(next.v)) perLine.set(tk.line, true);
    }
  }
  return [...perLine.keys()].sort((a, b) => a - b);
}

/** Lines where a let / const / var declares more than one name (outside a for header). */
function multiDeclarations(tokens) {
  const lines = [];
  for (let k = 0; k < tokens.length; k++) {
    const tk = tokens[k];
    if (tk.t !== 'id' || !/^(let|const|var)$/.test(tk.v)) continue;
    if (tokens[k - 1] && tokens[k - 1].v === '(' && tokens[k - 2] && tokens[k - 2].v === 'for') continue;
    let depth = 0;
    for (let j = k + 1; j < tokens.length; j++) {
      const v = tokens[j].t === 'p' ? tokens[j].v : '';
      if (v === '(' || v === '[' || v === '{') depth++;
      else if (v === ')' || v === ']' || v === '}') {
        if (--depth < 0) break;
      } else if (depth === 0 && v === ';') break;
      else if (depth === 0 && v === ',') {
        lines.push(tk.line);
        break;
      }
    }
  }
  return lines;
}

/** Lines longer than max characters: [{ line, length }]. */
function longLines(text, max) {
  const out = [];
  text.split('\n').forEach((l, k) => {
    if (l.length > max) out.push({ line: k + 1, length: l.length });
  });
  return out;
}

/** Everything the style rules look at, for one file's text. */
function scan(text) {
  const tokens = tokenize(text);
  return {
    longLines: longLines(text, 120),
    denseLines: denseLines(tokens),
    multiDeclarations: multiDeclarations(tokens),
    functions: functions(tokens),
  };
}

function main(argv) {
  const fs = require('fs');
  const path = require('path');
  const { execFileSync } = require('child_process');
  const root = path.join(__dirname, '..');
  const files = argv.length
    ? argv
    : execFileSync('git', ['ls-files', '*.js'], { cwd: root, encoding: 'utf8' })
        .split('\n')
        .filter((f) => f && !/^(tracks|demos)\//.test(f));
  let long = 0;
  let dense = 0;
  let multi = 0;
  const all = [];
  for (const f of files) {
    const r = scan(fs.readFileSync(path.resolve(root, f), 'utf8'));
    long += r.longLines.length;
    dense += r.denseLines.length;
    multi += r.multiDeclarations.length;
    for (const fn of r.functions) all.push(Object.assign({ file: f }, fn));
  }
  const inner = all.filter((fn) => fn.depth > 0 || !/^\(anonymous\)$/.test(fn.name));
  inner.sort((a, b) => b.lines - a.lines);
  console.log(`${files.length} files: ${long} lines over 120 characters, ${dense} lines with more than one statement,`);
  console.log(`${multi} declarations of more than one name; longest functions (module factories left out):`);
  for (const fn of inner.slice(0, 12))
    console.log(`  ${String(fn.lines).padStart(4)}  ${fn.file}:${fn.start} ${fn.name}`);
}

if (require.main === module) main(process.argv.slice(2));

module.exports = { tokenize, functions, denseLines, multiDeclarations, longLines, scan };
