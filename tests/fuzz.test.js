'use strict';
// Issue 14, item 27: a few hundred seeded mutations of valid brain, track and OSM files per kind
// (FUZZ_CASES=N for more): each loads, or ends in one message naming the file and the field —
// never a raw exception, a hang or a memory blow-up — and a refused file changes no saved file.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');
const utils = require('../utils.js');
const fuzz = require('./fuzz.js');

const COUNT = Number(process.env.FUZZ_CASES) || 200;
const SLOW_MS = 5000; // a case that takes longer than this counts as a hang
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'fuzz-'));
const verdicts = {};

for (const kind of fuzz.KINDS) {
  test(`${COUNT} mutated ${kind} files: each loads, or names the file and the field`, { timeout: 600000 }, () => {
    const seen = { ok: 0, refused: 0 };
    verdicts[kind] = [];
    for (const c of fuzz.cases(kind, COUNT, 14)) {
      const file = path.join(dir, c.name);
      fs.writeFileSync(file, c.bytes);
      const t0 = Date.now();
      const v = fuzz.nodeVerdict(kind, file, c.name);
      const ms = Date.now() - t0;
      assert.ok(ms < SLOW_MS, `${c.name} (${c.what}) took ${ms} ms`);
      verdicts[kind].push({ c, file, v });
      if (v.ok) {
        seen.ok++;
        continue;
      }
      seen.refused++;
      const e = v.error;
      assert.ok(e instanceof utils.DataError, `${c.name} (${c.what}): a raw ${e.name}: ${e.stack}`);
      const named = fuzz.prefix(e.message);
      assert.ok(named && named.startsWith(c.name), `${c.name} (${c.what}): "${e.message}" names no file and field`);
    }
    assert.ok(seen.ok > 0 && seen.refused > 0, `both verdicts occur: ${JSON.stringify(seen)}`);
    const rssMB = process.memoryUsage().rss / 1048576;
    assert.ok(rssMB < 1500, `memory after ${kind} cases: ${rssMB.toFixed(0)} MB`);
  });
}

test('a refused track or brain file changes no saved brain (train.js)', { timeout: 120000 }, () => {
  const out = path.join(dir, 'saved.json');
  fs.writeFileSync(out, 'the saved brain');
  const train = path.join(__dirname, '..', 'cli', 'train.js');
  const small = ['--population', '4', '--generations', '1', '--workers', '1', '--out', out];
  const refusedTracks = (verdicts.track || []).filter((x) => !x.v.ok).slice(0, 4);
  const refusedBrains = (verdicts.brain || []).filter((x) => !x.v.ok).slice(0, 4);
  assert.ok(refusedTracks.length && refusedBrains.length);
  for (const x of refusedTracks) {
    const r = spawnSync(process.execPath, [train, ...small, '--tracks', x.file], { encoding: 'utf8' });
    assert.equal(r.status, 1, `${x.c.what}: ${r.stderr}`);
    assert.match(r.stderr, new RegExp(`^train\\.js: ${x.file.replace(/[.]/g, '\\.')}: `));
  }
  for (const x of refusedBrains) {
    const r = spawnSync(process.execPath, [train, ...small, '--tracks', 'oval', '--init', x.file], {
      encoding: 'utf8',
    });
    assert.notEqual(r.status, 0, x.c.what);
    assert.match(r.stderr, /^train\.js: --init: /);
  }
  assert.equal(fs.readFileSync(out, 'utf8'), 'the saved brain');
});

module.exports = { verdicts };
