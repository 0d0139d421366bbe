'use strict';
// Issue 14, items 1, 2, 4, 5, 6: what the Node tools write, and when they refuse to.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn, spawnSync } = require('child_process');
const nodeio = require('../cli/nodeio.js');
const trackfile = require('../cli/trackfile.js');

const TRAIN = path.join(__dirname, '..', 'cli', 'train.js');
const tmp = () => fs.mkdtempSync(path.join(os.tmpdir(), 'out-'));
const train = (args) => spawnSync(process.execPath, [TRAIN, ...args], { encoding: 'utf8' });
const SMALL = ['--tracks', 'oval', '--population', '10', '--generations', '2', '--workers', '1'];

test('writeFileAtomic writes through a FIFO instead of replacing it', { timeout: 20000 }, async (t) => {
  const dir = tmp();
  const fifo = path.join(dir, 'b.fifo');
  const made = spawnSync('mkfifo', [fifo]);
  if (made.status !== 0) return; // no mkfifo on this machine
  const reader = spawn('cat', [fifo]);
  t.after(() => reader.kill());
  let got = '';
  reader.stdout.on('data', (d) => {
    got += d;
  });
  const done = new Promise((resolve) => reader.on('exit', resolve));
  nodeio.writeFileAtomic(fifo, 'through the pipe\n');
  await done;
  assert.equal(got, 'through the pipe\n');
  assert.ok(fs.lstatSync(fifo).isFIFO(), 'the FIFO is still a FIFO');
  assert.deepEqual(fs.readdirSync(dir), ['b.fifo']);
});

test('writeFileAtomic writes a symlink\'s target and keeps the link', () => {
  const dir = tmp();
  const target = path.join(dir, 'real.json');
  const link = path.join(dir, 'link.json');
  fs.writeFileSync(target, 'old');
  fs.symlinkSync('real.json', link);
  nodeio.writeFileAtomic(link, 'new');
  assert.ok(fs.lstatSync(link).isSymbolicLink(), 'the link is still a link');
  assert.equal(fs.readFileSync(target, 'utf8'), 'new');
  const dangling = path.join(dir, 'dangling.json');
  fs.symlinkSync('later.json', dangling);
  nodeio.writeFileAtomic(dangling, 'made');
  assert.ok(fs.lstatSync(dangling).isSymbolicLink());
  assert.equal(fs.readFileSync(path.join(dir, 'later.json'), 'utf8'), 'made');
  assert.deepEqual(fs.readdirSync(dir).sort(), ['dangling.json', 'later.json', 'link.json', 'real.json']);
});

test('writeFileAtomic writes through a device node (where this user may make one)', () => {
  const dir = tmp();
  const dev = path.join(dir, 'null');
  if (spawnSync('mknod', [dev, 'c', '1', '3']).status !== 0) return; // not root: no device to test with
  nodeio.writeFileAtomic(dev, 'gone');
  assert.ok(fs.lstatSync(dev).isCharacterDevice(), 'the device node is still a device');
});

test('writeFileAtomic refuses a folder and leaves no temporary file when the rename fails', (t) => {
  const dir = tmp();
  const folder = new RegExp(`^Error: ${dir}: cannot be written: it is a folder`);
  assert.throws(() => nodeio.writeFileAtomic(dir, 'x'), folder);
  const f = path.join(dir, 'a.json');
  fs.writeFileSync(f, 'old');
  t.mock.method(fs, 'renameSync', () => {
    throw Object.assign(new Error('EXDEV: cross-device link'), { code: 'EXDEV' });
  });
  assert.throws(() => nodeio.writeFileAtomic(f, 'new'), /a\.json: cannot be written: EXDEV/);
  assert.deepEqual(fs.readdirSync(dir), ['a.json']);
  assert.equal(fs.readFileSync(f, 'utf8'), 'old');
});

test('train.js refuses an unwritable --out before training, naming the path given', () => {
  const t0 = Date.now();
  const r = train([...SMALL, '--generations', '75', '--out', '/proc/x.json']);
  assert.equal(r.status, 1, r.stderr);
  assert.match(r.stderr, /^train\.js: \/proc\/x\.json: cannot be written/);
  assert.doesNotMatch(r.stderr, /\.tmp/);
  assert.equal(r.stdout, '', 'nothing was trained');
  assert.ok(Date.now() - t0 < 20000);
});

test('--tracks that names no track exits 2 and leaves the brain alone', () => {
  const dir = tmp();
  const out = path.join(dir, 'b.json');
  fs.writeFileSync(out, 'precious');
  for (const spec of ['', ',,,', ' , ']) {
    const r = train(['--tracks', spec, '--population', '10', '--generations', '2', '--out', out]);
    assert.equal(r.status, 2, `--tracks ${JSON.stringify(spec)}: ${r.stderr}`);
    assert.match(r.stderr, /--tracks .*names no track/);
  }
  assert.equal(fs.readFileSync(out, 'utf8'), 'precious');
});

test('pool sizes are bounded and say the limit; a bad adversary level is named', () => {
  assert.throws(() => nodeio.expandTracks('helsinki:test:99999999'), /one pool holds at most 10000/);
  assert.throws(() => nodeio.expandTracks('test:20000'), /names 20000 tracks/);
  assert.throws(() => nodeio.expandTracks('helsinki:test:5:a9'), /adversary level must be 1, 2 or 3, got 9/);
  assert.equal(nodeio.expandTracks('test:3').length, 3);
  const r = spawnSync(process.execPath, [path.join(__dirname, '..', 'cli', 'city.js'), '--adversaries', '9'], {
    encoding: 'utf8',
  });
  assert.equal(r.status, 2);
  assert.match(r.stderr, /--adversaries must be at most 3, got 9/);
});

test('a second Ctrl-C during the final evaluation still writes a brain and says which', async () => {
  const dir = tmp();
  const out = path.join(dir, 'b.json');
  const args = ['--generations', '75', '--workers', '2', '--out', out, '--json', '--stagnation', '75'];
  const child = spawn(process.execPath, [TRAIN, ...args, '--target-mean', '2000']);
  let stdout = '';
  let stderr = '';
  let second = null;
  const again = () => {
    if (!second) second = setTimeout(() => child.kill('SIGINT'), 20);
  };
  await new Promise((resolve) => {
    child.stdout.on('data', (d) => {
      stdout += d;
      if (stdout.split('\n').length > 2 && !child.killed) {
        child.kill('SIGINT');
        setTimeout(again, 250); // as a person presses it again
      }
    });
    child.stderr.on('data', (d) => {
      stderr += d;
      if (/Ctrl-C again/.test(stderr)) again();
    });
    child.on('exit', resolve);
  });
  assert.equal(child.exitCode, 130, stderr);
  const brain = nodeio.readBrain(out);
  assert.match(brain.meta.stopReason, /^interrupted/);
  if (/interrupted again/.test(stderr)) {
    assert.equal(brain.meta.stopReason, 'interrupted during the final evaluation');
    assert.match(stderr, new RegExp(`not re-evaluated, was written to ${out.replace(/[.]/g, '\\.')}`));
  }
});

test('text written into a generated .js track is only data, whatever the title', () => {
  const dir = tmp();
  const pwned = path.join(dir, 'PWNED');
  const evil = `*/ require("fs").writeFileSync(${JSON.stringify(pwned)}, "x"); /*`;
  const track = { format: 'neuroevo-track', version: 1, name: 'evil', title: `${evil}\nline two`, roads: [] };
  const file = path.join(dir, 'evil.js');
  fs.writeFileSync(file, trackfile.trackScript(track, `${track.title} — from somewhere`));
  const loaded = require(file);
  assert.equal(fs.existsSync(pwned), false, 'the title ran as code');
  assert.equal(loaded.title, track.title);
});

test('the report commands and osm2track refuse an unwritable output before their run', () => {
  for (const script of ['reproduce', 'compare', 'ablate', 'city']) {
    const t0 = Date.now();
    const cmd = [path.join(__dirname, '..', 'cli', `${script}.js`), '--out', '/proc/nowhere'];
    const r = spawnSync(process.execPath, cmd, { encoding: 'utf8' });
    assert.equal(r.status, 1, `${script}: ${r.stderr}`);
    assert.match(r.stderr, /\/proc\/nowhere\/report\.json: cannot be written/, script);
    assert.ok(Date.now() - t0 < 20000, `${script} stopped at once`);
  }
  const osm = path.join(__dirname, '..', 'data', 'osm', 'helsinki-center.osm');
  const r = spawnSync(process.execPath, [path.join(__dirname, '..', 'cli', 'osm2track.js'), osm, '/proc/x.js'], {
    encoding: 'utf8',
  });
  assert.equal(r.status, 1, r.stderr);
  assert.match(r.stderr, /\/proc\/x\.js: cannot be written/);
});
