'use strict';
// city.js (npm run city): the report, end to end on a tiny run, and the seed-by-seed comparison
// of collision feedback against Eq. 7 that docs/city.md's conclusion rests on.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');
const city = require('../cli/city.js');
const nodeio = require('../cli/nodeio.js');
const { quietMain } = require('./helpers.js');

test('pairedBySeed: mean difference, bootstrap interval within the differences, seeds won', () => {
  const p = city.pairedBySeed([70, 60, 80], [65, 62, 70]); // differences 5, −2, 10
  assert.ok(Math.abs(p.diff - 13 / 3) < 1e-9);
  assert.equal(p.better, 2);
  assert.equal(p.n, 3);
  assert.ok(p.lo >= -2 && p.lo < p.diff && p.hi > p.diff && p.hi <= 10, `[${p.lo}, ${p.hi}]`);
  const same = city.pairedBySeed([50, 40], [50, 40]);
  assert.deepEqual([same.diff, same.lo, same.hi, same.better], [0, 0, 0, 0]);
});

test('city.js writes a report with every brain, every place and the paired feedback comparison', async () => {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'city-'));
  const code = await quietMain(city.main, [
    '--seeds',
    '2',
    '--routes',
    '1',
    '--test',
    '2',
    '--generations',
    '2',
    '--workers',
    '1',
    '--races',
    '2',
    '--fresh',
    '2',
    '--out',
    out,
  ]);
  assert.equal(code, 0);
  const json = JSON.parse(fs.readFileSync(path.join(out, 'report.json'), 'utf8'));
  assert.deepEqual(Object.keys(json.results), ['circuits', 'city', 'cityNoFeedback', 'cityAdversarial']);
  for (const where of ['test', 'heldout', 'adversarial']) {
    const p = json.feedbackPaired[where];
    const a = json.results.city[where].perSeed.map((s) => s.successRate);
    const b = json.results.cityNoFeedback[where].perSeed.map((s) => s.successRate);
    assert.equal(p.n, 2);
    assert.deepEqual(p.a, a);
    assert.deepEqual(p.b, b);
    assert.ok(Math.abs(p.diff - (a[0] - b[0] + (a[1] - b[1])) / 2) < 1e-9);
  }
  const md = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
  assert.match(md, /paired by seed/);
  assert.match(md, /- held-out north of the map: [+−]\d+\.\d points \[/);
  assert.match(md, /© OpenStreetMap contributors/);
  assert.deepEqual(Object.keys(json.references), ['parked', 'random', 'blind', 'expert']);
  assert.equal(json.references.parked.heldout.successRate, 0, 'the floor, at every place');
  assert.match(md, /\| \*privileged expert\* \| held-out north of the map \| [\d.]+ \|/);
  for (const seed of [1, 2]) assert.ok(fs.existsSync(path.join(out, `city-brain-${seed}.json`)));
  // the adversarial phase's brains are kept too: the one of seed 2 drives the adversary routes as reported
  const adv = nodeio.readBrain(path.join(out, 'adv-brain-2.json'));
  assert.match(adv.meta.curriculum, /then city routes with adversaries \(levels 1 → 2 by competence\)$/);
  const advRoads = json.testRoutes.adversarial.map(nodeio.loadTrack);
  const { measureBrain } = require('../eval/measure.js');
  assert.deepEqual(measureBrain(adv, advRoads).summary, json.results.cityAdversarial.adversarial.perSeed[1]);
  // issue 16: the failure causes of the city brains add up to every episode, and race mode is counted
  for (const where of ['test', 'heldout', 'adversarial'])
    assert.equal(Object.values(json.causes[where]).reduce((t, v) => t + v, 0), 2 * 2, where);
  for (const pool of ['test', 'heldout']) assert.deepEqual([json.races[pool].races, json.races[pool].runs], [2, 4]);
  assert.match(md, /Race mode \(city\/race\.js/);
  // routes finished, also across the seeds and the routes: the same routes for every seed
  const f = json.results.city.heldout.finishRate;
  assert.ok(f.acrossRoutes.lo <= f.value + 1e-9 && f.value <= f.acrossRoutes.hi + 1e-9, JSON.stringify(f));
  const two = /\| circuits → city, collision feedback \| held-out[^|]*\| [^|]+ \| [\d.]+ \[[^\]]+\] \[[^\]]+\] \|/;
  assert.match(md, two, 'Wilson, then across seeds and routes');
  // beside the race runs, their floor and ceiling: each reference alone on the same roads
  const refs = json.races.heldout.references;
  assert.deepEqual([refs.routes, refs.parked, refs.random], [2, 0, 0], 'a parked car, a random brain: nothing');
  assert.ok(Number.isInteger(refs.expert) && refs.expert <= 2);
  assert.match(md, /\(each reference alone on the same roads, destinations reached: parked car \(zero controls\) 0, /);
  assert.match(md, /plus 2 circuits drawn afresh every generation/);
  assert.match(md, /2 routes of helsinki's training range drawn afresh every generation/);
});

test('city.js --adversary-levels: the mean-fitness target ends no adversarial phase below its last level', async () => {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'city-hold-'));
  const args = ['--seeds', '1', '--test', '1', '--generations', '3', '--workers', '1', '--races', '1', '--fresh', '1'];
  // --target-mean -1e9: every generation meets it; --rise 1: the level-1 draws are never all finished
  const hold = ['--target-mean', '-1000000000', '--adversary-levels', '1,2', '--rise', '1', '--out', out];
  assert.equal(await quietMain(city.main, args.concat(hold)), 0);
  const json = JSON.parse(fs.readFileSync(path.join(out, 'report.json'), 'utf8'));
  assert.deepEqual(json.rampLevels, { 1: [1, 1, 1] }, 'still at level 1: on to the cap, not stopped by the target');
  const md = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
  assert.match(md, /seed 1: level 1 from generation 1 of 3/);
});

test('city.js --adversary-levels: the adversarial phase draws at level 1, then 2 once it finishes enough', async () => {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'city-ramp-'));
  const args = ['--seeds', '1', '--test', '1', '--generations', '2', '--workers', '1', '--races', '1', '--fresh', '1'];
  // --rise 0: any generation is competent enough, so generation 2 draws at the next level
  const code = await quietMain(city.main, args.concat(['--adversary-levels', '1,2', '--rise', '0', '--out', out]));
  assert.equal(code, 0);
  const json = JSON.parse(fs.readFileSync(path.join(out, 'report.json'), 'utf8'));
  assert.deepEqual(json.rampLevels, { 1: [1, 2] });
  const named = 'circuits → city → city with adversaries (levels 1 → 2 by competence), feedback';
  assert.equal(json.brains.cityAdversarial, named, 'the report names the brain, as npm run generalise repeats it');
  const md = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
  assert.match(md, /--adversary-levels 1,2 --rise 0/);
  assert.match(md, /city with adversaries \(levels 1 → 2 by competence\)/);
  assert.match(md, /seed 1: level 1 from generation 1, level 2 from generation 2 of 2/);
  const cli = (extra) =>
    spawnSync(process.execPath, ['cli/city.js', ...extra, '--out', path.join(out, 'bad')], {
      cwd: path.join(__dirname, '..'),
      encoding: 'utf8',
    });
  for (const [levels, why] of [
    ['2,1', /--adversary-levels 2,1: expected levels 0–3, ascending, ending at --adversaries 2/],
    ['1,3', /ending at --adversaries 2/],
  ]) {
    const r = cli(['--adversary-levels', levels]);
    assert.equal(r.status, 2, r.stderr);
    assert.match(r.stderr, why);
  }
  assert.match(cli(['--adversary-levels', '1,2', '--fresh', '0']).stderr, /needs fresh draws/);
  assert.match(cli(['--train-traffic', '6', '--fresh', '0']).stderr, /--train-traffic needs fresh draws/);
  assert.equal(cli(['--train-traffic', '2']).status, 2, 'fewer than the routes own traffic is refused');
  const occlude = cli(['--occlude']);
  assert.equal(occlude.status, 2, occlude.stderr);
  assert.match(occlude.stderr, /--occlude needs --split-rays/);
  // one level: that level throughout, from the circuit brain (the form before the curriculum)
  const one = path.join(out, 'one');
  const code1 = await quietMain(city.main, args.concat(['--adversary-levels', '2', '--adversaries-from', 'circuits',
    '--out', one]));
  assert.equal(code1, 0);
  assert.deepEqual(JSON.parse(fs.readFileSync(path.join(one, 'report.json'), 'utf8')).rampLevels, { 1: [2, 2] });
  const md1 = fs.readFileSync(path.join(one, 'report.md'), 'utf8');
  assert.match(md1, /\| circuits → city with adversaries \(level 2\), feedback \|/);
  assert.match(md1, /--adversary-levels 2 --rise 0\.5 --adversaries-from circuits\b/);
  assert.equal(fs.existsSync(path.join(out, 'bad')), false, 'nothing written');
});

test('city.js --train-traffic 8 --ray-length 200: drawn with that traffic, rays that long, both said', async () => {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'city-traffic-'));
  const args = ['--seeds', '1', '--test', '1', '--generations', '1', '--workers', '2', '--races', '1', '--fresh', '1'];
  const code = await quietMain(city.main, args.concat(['--train-traffic', '8', '--ray-length', '200', '--out', out]));
  assert.equal(code, 0);
  const brain = JSON.parse(fs.readFileSync(path.join(out, 'city-brain-1.json'), 'utf8'));
  const { rayLengthPx, mu, sigma } = brain.sensor;
  assert.deepEqual([rayLengthPx, mu, sigma], [200, 100, 100], 'Eq. 5 on the reach');
  const md = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
  assert.match(md, /--train-traffic 8 .*--ray-length 200/);
  assert.ok(md.includes(brain.command), 'the brain file carries the command that trains it again');
  assert.match(brain.command, /^node cli\/city\.js --seeds 1 .*--train-traffic 8 .*--ray-length 200 .*--races 1$/);
  assert.match(md, /Race mode: not run/, "race mode drives the page's 150 px rays");
  assert.match(md, /1 routes of helsinki's training range with 8 traffic cars each drawn afresh/);
  const heldOut = /on 1 routes never trained on in the training area \(helsinki-r1000000 …\)/;
  assert.match(md, heldOut, 'held-out routes unchanged');
});

test('city.js --ray-spread 90: the brains are saved with that fan, and race mode races them with it', async () => {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'city-spread-'));
  const args = ['--seeds', '1', '--test', '1', '--generations', '1', '--workers', '1', '--races', '1', '--fresh', '1'];
  const code = await quietMain(city.main, args.concat(['--ray-spread', '90', '--out', out]));
  assert.equal(code, 0);
  const brain = JSON.parse(fs.readFileSync(path.join(out, 'city-brain-1.json'), 'utf8'));
  assert.equal(brain.sensor.raySpreadRad, Math.PI / 2);
  const json = JSON.parse(fs.readFileSync(path.join(out, 'report.json'), 'utf8'));
  assert.deepEqual([json.races.test.races, json.races.test.runs], [1, 1], 'raced, with the fan they were trained with');
  assert.match(fs.readFileSync(path.join(out, 'report.md'), 'utf8'), /--ray-spread 90/);
});

test('city.js --fitness points --hidden 12: the city phases score with Eq. 12–13, with 12 hidden units', async () => {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'city-points-'));
  const args = ['--seeds', '1', '--test', '1', '--generations', '2', '--workers', '1', '--races', '1', '--fresh', '1'];
  const genome = (dir) => JSON.parse(fs.readFileSync(path.join(dir, 'city-brain-1.json'), 'utf8')).genome;
  const points = path.join(out, 'points');
  assert.equal(await quietMain(city.main, args.concat(['--fitness', 'points', '--hidden', '12', '--out', points])), 0);
  const weighted = path.join(out, 'weighted');
  assert.equal(await quietMain(city.main, args.concat(['--hidden', '12', '--out', weighted])), 0);
  assert.equal(genome(points).length, 8 * 12 + 12 + 12 * 2 + 2, 'an [8-12-2] brain');
  assert.notDeepEqual(genome(points), genome(weighted), 'the other fitness bred and chose another city brain');
  const md = fs.readFileSync(path.join(points, 'report.md'), 'utf8');
  assert.match(md, /--hidden 12 --fitness points/);
  assert.match(md, /The city phases score with the paper's points form \(Eq\. 12–13\), not Eq\. 7, to the cap\./);
  assert.doesNotMatch(fs.readFileSync(path.join(weighted, 'report.md'), 'utf8'), /points form/);
});

test("city.js --dropout: every phase trains with that dropout, the paper's 0.2 unless told; a bad p is refused", () => {
  const flags = require('../cli/flags.js');
  const phase = (argv) => city.phaseOptions(1, flags.parse(city.SPEC, argv));
  assert.equal(phase([]).dropoutP, 0.2);
  assert.equal(phase(['--dropout', '0.35']).dropoutP, 0.35);
  assert.throws(() => flags.parse(city.SPEC, ['--dropout', '-0.1']), /dropout/);
  const command = (argv) => require('../cli/cityreport.js').commandOf(flags.parse(city.SPEC, argv));
  assert.match(command(['--dropout', '0.35']), / --dropout 0\.35\b/, 'the report says how to repeat the run');
  assert.doesNotMatch(command([]), /--dropout/);
});

test("city.js's repeat command: the size and feedback flags, then each option off its default, in --help order", () => {
  const flags = require('../cli/flags.js');
  const cityoptions = require('../cli/cityoptions.js');
  const command = (argv) => {
    const a = flags.parse(city.SPEC, argv);
    cityoptions.checkOptions(a); // fills in the adversary levels, as a run does
    return require('../cli/cityreport.js').commandOf(a);
  };
  const report = fs.readFileSync(path.join(__dirname, '..', 'reports', 'city', 'report.md'), 'utf8');
  const shipped = /`(node cli\/city\.js [^`]*)`/.exec(report);
  assert.equal(command(['--seeds', '10']), shipped[1], "the shipped report's run, as it was named");
  const other = command(['--map', 'kamppi', '--adversaries', '3', '--races', '2', '--workers', '1', '--out', '/tmp/o']);
  assert.match(other, / --map kamppi --adversaries 3 --adversary-levels 1,2,3 --rise 0\.5 --races 2$/);
  assert.doesNotMatch(other, /--workers|--out/, 'how a run is carried out is not what it computes');
  const file = command(['--map', "/tmp/Bob's map.js", '--fresh', '0', '--stall-is-crash', 'no']);
  assert.match(file, / --map '\/tmp\/Bob'\\''s map\.js' --stall-is-crash no$/, 'a path a shell reads back');
});

test('a command word goes through a POSIX shell unchanged, whatever it holds', () => {
  const { execFileSync } = require('child_process');
  const { shellWord } = require('../cli/flags.js');
  const words = ['', 'plain-1.5', 'a b', "Bob's", '$HOME', '*', 'x;rm -rf y', 'new\nline', "'", '"q"', '\\'];
  const line = ['printf', "'%s\\0'", ...words.map(shellWord)].join(' ');
  const back = execFileSync('/bin/sh', ['-c', line], { encoding: 'utf8' }).split('\0').slice(0, -1);
  assert.deepEqual(back, words);
});

test('city.js --select N: each city phase chooses its saved brain on N training-range routes', async () => {
  const flags = require('../cli/flags.js');
  const curriculum = require('../eval/curriculum.js');
  const draws = (argv) => city.cityDraws(flags.parse(city.SPEC, argv), 0);
  assert.equal(draws([]).select, 20);
  assert.equal(draws(['--select', '100']).select, 100);
  assert.equal(draws(['--fresh', '0', '--select', '100']), null, 'no fresh draws: the fixed list, no selection routes');
  const createSchedule = curriculum.createSchedule;
  let seen = null;
  curriculum.createSchedule = (fixed, o) => {
    seen = o;
    throw new Error('stop before training');
  };
  try {
    await assert.rejects(city.evolve([], { seed: 1 }, 1, null, draws(['--select', '7'])), /stop before training/);
  } finally {
    curriculum.createSchedule = createSchedule;
  }
  assert.equal(seen.select, 7, 'evolve hands the selection size to the schedule');
  assert.equal(curriculum.createSchedule([], { fresh: 1, select: 7, seed: 1 }).selectionRoads().length, 7);
});

test('city.js --traffic-yields: every route of the run, trained on and held out, has traffic that yields', async () => {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'city-yields-'));
  const args = ['--seeds', '1', '--test', '1', '--generations', '1', '--workers', '1', '--races', '1', '--fresh', '1'];
  assert.equal(await quietMain(city.main, args.concat(['--traffic-yields', '--out', out])), 0);
  const md = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
  assert.match(md, /training range, their traffic yielding .*drawn afresh/);
  for (const name of ['helsinki-r1000000-y', 'helsinki-r2000000-y', 'helsinki-r1000000-a2-y']) {
    assert.ok(md.includes(`(${name} …`), `${name} in the report`);
  }
  const brain = (dir) => JSON.parse(fs.readFileSync(path.join(dir, 'city-brain-1.json'), 'utf8'));
  assert.match(brain(out).command, / --traffic-yields/);
  // two workers rebuild the drawn -y routes by name, and train the same brain
  const two = path.join(out, 'two');
  const args2 = args.map((v, k) => (args[k - 1] === '--workers' ? '2' : v));
  assert.equal(await quietMain(city.main, args2.concat(['--traffic-yields', '--out', two])), 0);
  assert.deepEqual(brain(two).genome, brain(out).genome);
});
