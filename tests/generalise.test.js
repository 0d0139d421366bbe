'use strict';
// Issue 16: fresh draws per generation (eval/curriculum.js, trainer.setRoads, the worker pool), the circuit families
// they come from, and npm run diagnose / npm run generalise end to end. What a run keeps and chooses is
// tests/finalchoice.test.js, the diagnosis tests/diagnose.test.js, the rays' fan tests/fan.test.js.
const test = require('node:test');
const assert = require('node:assert/strict');
const network = require('../network.js');
const road = require('../road.js');
const car = require('../car.js');
const trainer = require('../trainer.js');
const trackgen = require('../eval/trackgen.js');
const curriculum = require('../eval/curriculum.js');
const parallel = require('../cli/parallel.js');
const nodeio = require('../cli/nodeio.js');
const { straightRoad, constantDriver: constantBrain } = require('./helpers.js');

test('fresh draws: the same run seed and generation give the same circuits, from the training range only', () => {
  const a = curriculum.freshSeeds(7, 3, 6);
  assert.deepEqual(curriculum.freshSeeds(7, 3, 6), a);
  assert.notDeepEqual(curriculum.freshSeeds(7, 4, 6), a, 'another generation draws other circuits');
  assert.notDeepEqual(curriculum.freshSeeds(8, 3, 6), a, 'another run seed draws other circuits');
  for (let g = 0; g < 50; g++)
    for (const s of curriculum.freshSeeds(1, g, 8)) assert.equal(trackgen.splitOf(s), 'train', `seed ${s}`);
});

test('a schedule keeps the fixed roads first, draws per generation, and chooses on one fixed selection set', () => {
  const fixed = [straightRoad()];
  const none = curriculum.createSchedule(fixed, { seed: 1 });
  assert.equal(none.roadsFor(0), fixed, 'fresh 0: the fixed list itself (the paper protocol)');
  assert.equal(none.selectionRoads(), fixed);
  const s = curriculum.createSchedule(fixed, { seed: 1, fresh: 3, select: 4 });
  const g0 = s.roadsFor(0);
  assert.equal(g0.length, 4);
  assert.equal(g0[0], fixed[0]);
  const names = (rs) => rs.slice(1).map((rd) => rd.name);
  assert.deepEqual(names(g0), curriculum.freshSeeds(1, 0, 3).map((sd) => `gen-${sd}`));
  assert.notDeepEqual(names(s.roadsFor(1)), names(g0));
  assert.equal(s.selectionRoads().length, 5);
  assert.equal(s.selectionRoads(), s.selectionRoads(), 'built once');
  assert.throws(() => curriculum.createSchedule(fixed, { fresh: -1 }), /fresh must be/);
});

test('a competence curriculum of circuit families: busier draws once a generation finishes enough', () => {
  const s = curriculum.createSchedule([], { fresh: 3, seed: 2, families: ['circuits', 'busy'], rise: 0.8 });
  assert.equal(s.family(), 'circuits');
  assert.equal(s.climbing(), true);
  assert.ok(s.roadsFor(0).every((r) => /^gen-\d+$/.test(r.file)));
  assert.ok(s.selectionRoads().every((r) => /^busy-\d+$/.test(r.file)), 'the final choice is made at the last step');
  s.observe(0.79);
  assert.equal(s.family(), 'circuits', 'below the rise share: the family stays');
  s.observe(0.8);
  assert.deepEqual([s.family(), s.climbing()], ['busy', false]);
  const seeds = (roads) => roads.map((r) => r.file.split('-')[1]);
  const plain = curriculum.createSchedule([], { fresh: 3, seed: 2 });
  assert.deepEqual(seeds(s.roadsFor(5)), seeds(plain.roadsFor(5)), 'the same seeds: only the family differs');
  const bad = [
    [{ fresh: 2, families: ['circuits', 'nope'] }, /families must be a list of circuit families/],
    [{ fresh: 2, families: ['circuits', 'dense'] }, /families must be a list/], // the held-out family
    [{ fresh: 0, families: ['circuits', 'busy'] }, /need fresh draws/],
    [{ fresh: 2, families: ['busy'], family: 'three' }, /give one of them/],
    [{ fresh: 2, families: ['circuits', 'busy'], map: nodeio.loadMap('helsinki') }, /not a city map/],
  ];
  for (const [o, message] of bad) assert.throws(() => curriculum.createSchedule([], o), message);
});

test('while a curriculum of circuit families climbs, the mean-fitness target cannot end the run', () => {
  const roads = [straightRoad()];
  const tr = trainer.createTrainer(roads, { seed: 1, populationSize: 6, targetMeanFitness: -1000, maxGenerations: 5 });
  const s = curriculum.createSchedule(roads, { fresh: 1, seed: 1, families: ['circuits', 'busy'], rise: 1 });
  curriculum.beforeGeneration(s, tr);
  trainer.setRoads(tr, s.roadsFor(0));
  trainer.step(tr);
  assert.equal(tr.stopped, '', 'a target every population meets is held off at the first step');
  for (const st of tr.results[1].status.keys()) tr.results[1].status[st] = car.STATUS.FINISHED;
  curriculum.beforeGeneration(s, tr); // every car finished its drawn circuit: up to busy, the last step
  assert.equal(s.family(), 'busy');
  trainer.setRoads(tr, s.roadsFor(1));
  trainer.step(tr);
  assert.equal(tr.stopped, 'target', 'at the last step the target applies again');
  const share = curriculum.finishedShare([{ status: [1, 1] }, { status: Uint8Array.of(car.STATUS.FINISHED, 0) }], 1);
  assert.equal(share, 0.5, 'the drawn roads only (from road 1 on)');
});

test('city draws with more traffic are named so that a worker rebuilds the same route by name', () => {
  const map = Object.assign(nodeio.loadMap('helsinki', 2), { traffic: 7 });
  const s = curriculum.createSchedule([], { fresh: 2, map, seed: 3 });
  const plain = curriculum.createSchedule([], { fresh: 2, map: nodeio.loadMap('helsinki', 2), seed: 3 });
  const drawn = s.roadsFor(4);
  assert.deepEqual(
    drawn.map((r) => r.name),
    plain.roadsFor(4).map((r) => `${r.name}-t7`),
    'the same seeds, with -t7',
  );
  for (const r of drawn) {
    assert.equal(nodeio.isDrawnName(r.file), true);
    assert.deepEqual(nodeio.loadTrack(r.file).source.traffic, r.source.traffic, `${r.file} rebuilt alike`);
    assert.equal(r.source.traffic.filter((t) => !t.behaviour).length, 7);
  }
});

test('a competence curriculum: adversary levels rise only when a generation finishes enough, chosen at the end', () => {
  const map = nodeio.loadMap('helsinki', 2);
  const s = curriculum.createSchedule([], { fresh: 2, map, seed: 1, levels: [1, 2], rise: 0.5 });
  assert.equal(s.level(), 1);
  assert.ok(s.roadsFor(0).every((r) => r.name.endsWith('-a1')));
  s.observe(0.49);
  assert.equal(s.level(), 1, 'below the rise share: the level stays');
  assert.ok(s.selectionRoads().every((r) => r.name.endsWith('-a2')), 'the final choice is made at the last level');
  s.observe(0.5);
  assert.equal(s.level(), 2);
  assert.ok(s.roadsFor(1).every((r) => r.name.endsWith('-a2')));
  s.observe(1);
  assert.equal(s.level(), 2, 'the last level is the last');
  // the same seeds as a schedule drawn at level 2 from the start: only the level differs
  const fixed2 = curriculum.createSchedule([], { fresh: 2, map, seed: 1 });
  assert.deepEqual(s.roadsFor(3).map((r) => r.name), fixed2.roadsFor(3).map((r) => r.name));
  assert.equal(curriculum.createSchedule([], { fresh: 2, seed: 1 }).level(), null, 'circuits have no level');
  const bad = [
    [{ fresh: 0, map, levels: [1, 2] }, /need fresh draws/],
    [{ fresh: 2, levels: [1, 2] }, /need a city map/],
    [{ fresh: 2, map, levels: [1, 'x'] }, /levels must be a list of adversary levels/],
    [{ fresh: 2, map, levels: [1, 2], rise: 2 }, /rise must be a share within 0\.\.1/],
  ];
  for (const [o, message] of bad) assert.throws(() => curriculum.createSchedule([], o), message);
});

test('3-lane circuits: three lanes, blocks in the middle lane with road on both sides, the same per seed', () => {
  const three = trackgen.FAMILIES.three;
  let middle = 0;
  for (let sd = 0; sd < 30; sd++) {
    const t = trackgen.generate(sd, three);
    assert.equal(t.roads[0].lanes, 3);
    assert.equal(t.name, `three-${sd}`);
    middle += t.obstacles.filter((o) => Math.abs(o.offsetPx) < 5).length;
  }
  assert.ok(middle >= 10, `${middle} blocks in the middle lane over 30 circuits`);
  assert.deepEqual(trackgen.generate(4, three), trackgen.generate(4, three));
  assert.equal(trackgen.generate(4).roads[0].lanes, 2, 'the default family keeps two lanes');
  const names = nodeio.expandTracks('three:3');
  assert.deepEqual(names, trackgen.seeds('test', 3).map((sd) => `three-${sd}`), 'held out: test seeds');
  assert.equal(nodeio.loadTrack('three-4').lanes, 3);
});

test('traffic circuits: 2–5 slow cars ahead in the lanes, the traffic the highway and city routes have', () => {
  for (let sd = 0; sd < 20; sd++) {
    const rd = nodeio.loadTrack(`traffic-${2000000 + sd}`);
    const spec = rd.source.traffic;
    assert.ok(spec.length >= 2 && spec.length <= 5, `${spec.length} cars`);
    for (const t of spec) {
      assert.ok(t.speed >= 1 && t.speed <= 2 && t.along >= 150 && t.along < rd.path.length, JSON.stringify(t));
      assert.ok(t.lane === 0 || t.lane === 1);
    }
    assert.equal(rd.traffic.length, spec.length, 'placed on the road');
  }
  assert.equal(trackgen.generate(7).traffic, undefined, 'the default family has none');
  // follow: one narrow lane, no blocks, 1–3 cars slower than the learner's 3 px/step, no room to pass
  for (let sd = 0; sd < 10; sd++) {
    const f = trackgen.generate(sd, trackgen.FAMILIES.follow);
    assert.deepEqual([f.roads[0].lanes, f.obstacles.length], [1, 0]);
    assert.ok(f.roads[0].widths.every((w) => w >= 60 && w <= 80));
    assert.ok(f.traffic.length >= 1 && f.traffic.every((t) => t.speed >= 1.5 && t.speed <= 2.5 && t.lane === 0));
  }
  const mix = curriculum.createSchedule([], { seed: 1, fresh: 2, family: 'following' }).roadsFor(0);
  assert.deepEqual(mix.map((rd) => rd.name.split('-')[0]), ['gen', 'follow']);
});

test('a mixed schedule alternates 2-lane and 3-lane draws; an unknown family is refused', () => {
  const s = curriculum.createSchedule([], { seed: 3, fresh: 4, select: 2, family: 'mixed' });
  const seeds = curriculum.freshSeeds(3, 5, 4);
  assert.deepEqual(s.roadsFor(5).map((rd) => rd.name), seeds.map((sd, k) => `${k % 2 ? 'three' : 'gen'}-${sd}`));
  assert.deepEqual(s.roadsFor(5).map((rd) => rd.lanes), [2, 3, 2, 3]);
  assert.deepEqual(s.selectionRoads().map((rd) => rd.lanes), [2, 3]);
  assert.throws(() => curriculum.createSchedule([], { fresh: 1, family: 'nope' }), /no circuit family "nope"/);
});

test('setRoads: a trainer moved to new roads scores its cars exactly as a trainer made on them', () => {
  const a = road.buildRoad(trackgen.generate(11), 'gen-11');
  const b = road.buildRoad(trackgen.generate(12), 'gen-12');
  const opts = { seed: 5, populationSize: 12 };
  const moved = trainer.createTrainer([a], opts);
  trainer.setRoads(moved, [a, b]);
  assert.equal(moved.episodes.length, 2);
  trainer.evaluate(moved);
  const made = trainer.createTrainer([a, b], opts);
  trainer.evaluate(made);
  for (let t = 0; t < 2; t++)
    assert.deepEqual(Array.from(moved.results[t].fitness), Array.from(made.results[t].fitness), `track ${t}`);
});

test('fresh draws give the same genome bit for bit with one thread and with two workers', async () => {
  const fixed = [road.buildRoad(trackgen.generate(3), 'gen-3')];
  const opts = { seed: 2, populationSize: 16, maxGenerations: 3 };
  const schedule = curriculum.createSchedule(fixed, { seed: 2, fresh: 2, select: 2, family: 'mixed' }); // gen-, three-
  const one = trainer.createTrainer(fixed, opts);
  while (!one.stopped) {
    await parallel.useRoads(one, null, schedule.roadsFor(one.generation));
    trainer.step(one);
  }
  const two = trainer.createTrainer(fixed, opts);
  const pool = parallel.createPool(fixed, opts, 2);
  try {
    while (!two.stopped) {
      await parallel.useRoads(two, pool, schedule.roadsFor(two.generation));
      await pool.step(two);
    }
  } finally {
    await pool.close();
  }
  assert.deepEqual(Array.from(two.population), Array.from(one.population));
  assert.deepEqual(two.history.map((h) => h.best), one.history.map((h) => h.best));
});

test('npm run diagnose and npm run generalise end to end: counts add up, the report has every configuration', () => {
  const { spawnSync } = require('child_process');
  const fs = require('fs');
  const os = require('os');
  const path = require('path');
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'generalise-'));
  const b = constantBrain(3, 0);
  const file = path.join(dir, 'straight.json');
  fs.writeFileSync(file, JSON.stringify(network.toJSON(b.net, b.genome, {})));
  const root = path.join(__dirname, '..');
  const run = (args) => spawnSync(process.execPath, args, { cwd: root, encoding: 'utf8' });
  const d = run(['cli/diagnose.js', '--brain', file, '--tracks', 'validation:4', '--json']);
  assert.equal(d.status, 0, d.stderr);
  const out = JSON.parse(d.stdout);
  const counts = out.brains[0].counts;
  assert.equal(Object.values(counts).reduce((s, v) => s + v, 0), 4);
  assert.equal(counts.finished, undefined, 'a car that never steers finishes no circuit');
  const bad = run(['cli/diagnose.js', '--brain', ' , ']);
  assert.equal(bad.status, 2);
  assert.match(bad.stderr, /--brain names no file/);
  const out2 = path.join(dir, 'my report');
  const args = ['--seeds', '1', '--configs', 'fixed,split-fresh', '--generations', '1', '--test', '2', '--workers', '1',
    '--pool', 'validation', '--city', '', '--out', out2];
  const g = run(['cli/generalise.js', ...args]);
  assert.equal(g.status, 0, g.stderr);
  const rep = JSON.parse(fs.readFileSync(path.join(out2, 'report.json'), 'utf8'));
  const said = `npm run generalise -- ${args.slice(0, -4).join(' ')} --city '' --out '${out2}'`;
  assert.equal(rep.command, said, 'the command as a shell reads it back: the empty --city and the spaced path kept');
  assert.deepEqual(Object.keys(rep.aggregates), ['fixed', 'split-fresh']);
  const fin = rep.aggregates.fixed;
  assert.equal(fin.finishAcrossRoutes.mean, fin.finishRate.mean, 'finished across seeds and circuits: the same mean');
  const text = fs.readFileSync(path.join(out2, 'report.md'), 'utf8');
  assert.match(text, /finished also across the seeds and the circuits/);
  assert.match(text, /\| paper's \[8-10-2\], a fixed list of 12 tracks \(before\) \| [\d.]+ \[[^\]]+\] \[[^\]]+\] \|/);
  assert.deepEqual(rep.testTracks, ['gen-2000000', 'gen-2000001']);
  assert.deepEqual(rep.familyTracks.dense, ['dense-2000000', 'dense-2000001']);
  assert.deepEqual(rep.familyTracks.three, ['three-2000000', 'three-2000001'], '3-lane circuits on the same seeds');
  assert.deepEqual(Object.keys(rep.aggregates.fixed.familyFinish), ['dense', 'three', 'traffic']);
  const shipped = rep.aggregates.fixed.shippedFinished;
  assert.equal(shipped.length, rep.shippedTracks.length);
  assert.deepEqual(shipped, rep.shippedTracks.map((t, i) => (rep.runs.fixed[0].shipped[i] === 'finished' ? 1 : 0)));
  const md = fs.readFileSync(path.join(out2, 'report.md'), 'utf8');
  for (const label of ['a fixed list', 'split rays', 'reference: parked car', '3-lane finished %', '| obstacles |'])
    assert.ok(md.includes(label), label);
  const brain = JSON.parse(fs.readFileSync(path.join(out2, 'brains', 'split-fresh-seed1.json'), 'utf8'));
  assert.deepEqual([brain.shape, brain.sensor.split], [[16, 10, 2], true]);
  const unknown = run(['cli/generalise.js', '--configs', 'nope', '--out', out2]);
  assert.equal(unknown.status, 2);
  assert.match(unknown.stderr, /no configuration "nope"/);
});

test("npm run generalise's city section shows the reference controllers of the city report beside its brains", () => {
  const fs = require('fs');
  const os = require('os');
  const path = require('path');
  const { cityRows, cityText } = require('../cli/generalisereport.js');
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'genreport-'));
  const file = path.join(dir, 'report.json');
  const perSeed = [{ finishRate: 60, successRate: 80 }, { finishRate: 70, successRate: 85 }];
  const ref = (finishRate, successRate) => {
    const at = { finishRate, successRate };
    return { test: at, heldout: at };
  };
  const report = {
    map: 'helsinki',
    seeds: 2,
    results: { city: { test: { perSeed }, heldout: { perSeed } } },
    references: { parked: ref(0, 0), expert: ref(73.3, 88.9) },
  };
  fs.writeFileSync(file, JSON.stringify(report));
  const text = cityText(cityRows(file)).join('\n');
  assert.match(text, /\| \*privileged expert\* \| training area \| 73\.3 \| 88\.9 \|/);
  assert.match(text, /\| \*privileged expert\* \| held-out north \| 73\.3 \| 88\.9 \|/);
  assert.match(text, /\| \*parked car \(zero controls\)\* \| training area \| 0\.0 \| 0\.0 \|/);
  assert.match(text, /collision feedback \(the shipped racers\) \| training area \| 65\.0 \[/);
  fs.rmSync(dir, { recursive: true });
});

test('a schedule names its draws as the roads it builds are named, none built (the workers build them by name)', () => {
  const fixed = [road.buildRoad(trackgen.generate(3), 'gen-3')];
  const kamppi = nodeio.loadMap('kamppi');
  const maps = [kamppi, Object.assign({}, kamppi, { level: 2, open: true, traffic: 6, yielding: true })];
  const options = [{ fresh: 3 }, { fresh: 4, family: 'mixed' }, ...maps.map((map) => ({ fresh: 2, map }))];
  for (const o of options) {
    const schedule = curriculum.createSchedule(fixed, Object.assign({ seed: 6 }, o));
    const names = schedule.drawNames(4);
    assert.equal(names.length, o.fresh);
    assert.deepEqual(names, schedule.roadsFor(4).slice(1).map((rd) => rd.file), JSON.stringify(Object.keys(o)));
    for (const name of names) assert.ok(nodeio.isDrawnName(name), `${name}: a worker builds it by name`);
  }
  assert.deepEqual(curriculum.createSchedule(fixed, { seed: 6 }).drawNames(4), [], 'no fresh draws: no names');
  const tr = trainer.createTrainer(fixed, { seed: 6, populationSize: 4 });
  trainer.setRoads(tr, [fixed[0], { file: 'gen-77', standIn: true }]);
  assert.throws(() => trainer.evaluate(tr), /^Error: gen-77 is a stand-in for a road the workers judge/);
});
