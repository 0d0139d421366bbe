'use strict';
// npm run navigate (cli/navigate.js, issue 17): the corridor and route-aware drivers trained and measured on
// open held-out streets beside the references, the brains written, their fans and inputs stored, the repeat
// command; the open streets themselves are tests/openstreets.test.js's.
const test = require('node:test');
const assert = require('node:assert/strict');
const nodeio = require('../cli/nodeio.js');

/** A temporary folder for a navigate.js run, with the shipped city brain of seed 1 in its city/ as
 * the corridor driver; also the modules such a test uses. */
function navigateFolder(prefix) {
  const fs = require('fs');
  const os = require('os');
  const path = require('path');
  const out = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
  const from = path.join(out, 'city');
  fs.mkdirSync(from);
  const shipped = path.join(__dirname, '..', 'reports', 'city', 'city-brain-1.json');
  fs.copyFileSync(shipped, path.join(from, 'city-brain-1.json'));
  const { quietMain } = require('./helpers.js');
  return { fs, path, out, from, shipped, navigateCli: require('../cli/navigate.js'), quietMain };
}

test('navigate.js: both drivers on open held-out streets, the references beside them, the brains written', async () => {
  const { fs, path, out, from, navigateCli, quietMain } = navigateFolder('navigate-');
  const args = ['--seeds', '1', '--test', '2', '--generations', '1', '--fresh', '1', '--workers', '1',
    '--races', '1', '--pool', 'validation', '--corridor-from', from, '--out', out];
  assert.equal(await quietMain(navigateCli.main, args), 0);
  const json = JSON.parse(fs.readFileSync(path.join(out, 'report.json'), 'utf8'));
  assert.deepEqual(json.testRoutes.open.test, ['helsinki-r3000000-open', 'helsinki-r3000001-open']);
  assert.deepEqual(json.testRoutes.corridors.heldout, ['helsinki-r4000000', 'helsinki-r4000001']);
  const other = ['kamppi-r3000000-open', 'kamppi-r3000001-open'];
  assert.deepEqual(json.testRoutes.open.other, other, 'a map never trained on');
  assert.equal(json.drivers.route.other.reached.perSeed.length, 1);
  const route = json.drivers.route.test;
  assert.equal(route.reached.perSeed.length, 1);
  const wide = route.reached.acrossRoutes; // across the seeds and the routes: with 2 routes, as wide as they differ
  assert.ok(wide.lo <= route.reached.mean && route.reached.mean <= wide.hi, JSON.stringify(route.reached));
  assert.ok(Number.isFinite(route.wrongTurnsPerKm.mean), 'wrong turns per km measured on open streets');
  assert.equal(json.drivers.corridorOnCorridors.test.wrongTurnsPerKm.mean, null, 'no wrong turn on a corridor');
  assert.equal(json.references.expert.test.wrongTurnsPerKm, 0, 'the expert drives the plan');
  assert.equal(json.references.parked.heldout.reached, 0);
  const raced = json.races.heldout;
  assert.deepEqual([raced.races, raced.perKind, Object.keys(raced.byRacer)], [1, 1, ['corridor 1', 'route-aware 1']]);
  const ends = raced.outcomes.decided + raced.outcomes['dead heat'] + raced.outcomes['nobody finished'];
  assert.equal(ends, 1);
  const md = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
  assert.match(md, /held-out north: 1 races; corridor drivers finished \d of 1, route-aware drivers finished \d of 1;/);
  const alone = json.racesRouteAware.heldout; // the route-aware racers alone, as the page's real race ticks them
  assert.deepEqual([alone.races, alone.perKind, Object.keys(alone.byRacer)], [1, 1, ['route-aware 1']]);
  assert.equal(alone.finished.corridor, 0);
  const aloneLine = /The route-aware racers alone[^]*held-out north: 1 races; route-aware drivers finished \d of 1; /;
  assert.match(md, /of the drivers of seeds 1 on fresh routes/);
  assert.match(md, aloneLine);
  assert.match(md, /--corridor-from/);
  assert.match(md, /route-aware driver \[10-10-2\].*\| training area \| [\d.]+ \[[^\]]+\] \[[^\]]+\] \|/);
  const b = nodeio.readBrain(path.join(out, 'route-brain-1.json'));
  assert.deepEqual([b.net.shape, b.meta.sensor.route], [[10, 10, 2], true]);
  assert.ok(md.includes(b.meta.command), 'the brain file carries the command that trains it again');
  assert.match(b.meta.command, / --pool validation .*--corridor-from /);
  // measured again from the brains it wrote: the same figures, bit for bit
  const remeasured = path.join(out, 'again-from');
  assert.equal(await quietMain(navigateCli.main, args.concat(['--route-from', out, '--out', remeasured])), 0);
  const json2 = JSON.parse(fs.readFileSync(path.join(remeasured, 'report.json'), 'utf8'));
  assert.deepEqual([json2.drivers, json2.races], [json.drivers, json.races]);
  assert.match(fs.readFileSync(path.join(remeasured, 'report.md'), 'utf8'), /--route-from/);
  fs.writeFileSync(path.join(from, 'city-brain-1.json'), '{}');
  const again = args.concat(['--out', path.join(out, 'again')]);
  await assert.rejects(quietMain(navigateCli.main, again), /city-brain-1\.json/);
  assert.ok(!fs.existsSync(path.join(out, 'again', 'report.json')), 'a bad corridor brain stops it before training');
});

test('navigate.js --route-spread: the route fan is stored and raced; a brain of another is refused', async () => {
  const { fs, path, out, from, navigateCli, quietMain } = navigateFolder('navigate-spread-');
  const args = ['--seeds', '1', '--test', '1', '--generations', '1', '--fresh', '1', '--workers', '1',
    '--pool', 'validation', '--corridor-from', from, '--other-map', '', '--route-spread', '90'];
  assert.equal(await quietMain(navigateCli.main, args.concat(['--races', '1', '--out', out])), 0);
  const raced = JSON.parse(fs.readFileSync(path.join(out, 'report.json'), 'utf8')).races.test;
  assert.deepEqual(Object.keys(raced.byRacer), ['corridor 1', 'route-aware 1'], 'both kinds race, each with its fan');
  const b = nodeio.readBrain(path.join(out, 'route-brain-1.json'));
  assert.ok(Math.abs(b.meta.sensor.raySpreadRad - Math.PI / 2) < 1e-12, `stored fan ${b.meta.sensor.raySpreadRad}`);
  assert.match(b.meta.command, / --route-spread 90/);
  // --train-traffic: the same run on training routes with 9 traffic cars each trains another brain
  const busy = args.concat(['--races', '0', '--train-traffic', '9', '--generations', '3']).concat(
    ['--out', path.join(out, 'busy')]);
  const plain = args.concat(['--races', '0', '--generations', '3', '--out', path.join(out, 'plain')]);
  assert.equal(await quietMain(navigateCli.main, plain), 0);
  const t3 = nodeio.readBrain(path.join(out, 'plain', 'route-brain-1.json'));
  assert.equal(await quietMain(navigateCli.main, busy), 0);
  const t9 = nodeio.readBrain(path.join(out, 'busy', 'route-brain-1.json'));
  assert.match(t9.meta.curriculum, /routes on open streets with 9 traffic cars each/);
  assert.match(t9.meta.command, / --train-traffic 9/);
  assert.notDeepEqual(Array.from(t9.genome), Array.from(t3.genome), 'the busier routes were driven');
  // the corridor driver keeps the paper's fan: its 180° brain was taken, and a 90° route brain is
  // refused where the driver reads 180°
  const at180 = args.slice(0, -2).concat(['--races', '0', '--route-from', out, '--out', path.join(out, 'again')]);
  await assert.rejects(quietMain(navigateCli.main, at180), /route-brain-1\.json.*over 180°/);
  assert.ok(!fs.existsSync(path.join(out, 'again', 'report.json')));
});

test('navigate.js --route-init: open streets start from a route-input corridor brain of the same fan', async () => {
  const { fs, path, out, shipped, navigateCli, quietMain } = navigateFolder('navigate-init-');
  const reports = path.join(__dirname, '..', 'reports');
  for (const dir of ['init', 'paper']) fs.mkdirSync(path.join(out, dir));
  fs.copyFileSync(shipped, path.join(out, 'paper', 'city-brain-1.json'));
  const init = path.join(reports, 'city-spread90-route', 'city-brain-1.json');
  fs.copyFileSync(init, path.join(out, 'init', 'city-brain-1.json'));
  const args = ['--seeds', '1', '--test', '1', '--generations', '1', '--fresh', '1', '--workers', '1', '--races', '0',
    '--pool', 'validation', '--corridor-from', path.join(out, 'city'), '--other-map', '', '--route-spread', '90'];
  const paper = args.concat(['--route-init', path.join(out, 'paper'), '--out', path.join(out, 'refused')]);
  await assert.rejects(quietMain(navigateCli.main, paper), /paper.city-brain-1\.json/, "the paper's [8-10-2] brain");
  assert.ok(!fs.existsSync(path.join(out, 'refused', 'report.json')), 'refused before training');
  const at180 = args.slice(0, -2).concat(['--route-init', path.join(out, 'init'), '--out', path.join(out, 'refused')]);
  await assert.rejects(quietMain(navigateCli.main, at180), /init.city-brain-1\.json.*over 180°/, 'another fan');
  const ok = args.concat(['--route-init', path.join(out, 'init'), '--out', out]);
  assert.equal(await quietMain(navigateCli.main, ok), 0);
  const b = nodeio.readBrain(path.join(out, 'route-brain-1.json'));
  assert.match(b.meta.curriculum, /^the corridor brain of .*init, then helsinki routes on open streets/);
  assert.match(b.meta.command, / --route-init /);
  const start = nodeio.readBrain(init).genome;
  assert.notDeepEqual(Array.from(b.genome), Array.from(start), 'a generation of open streets changed it');
  // --route-init-brain adv: the start is the folder's adversarial brain (here another seed's city brain, so named)
  const advArgs = args.concat(['--route-init', path.join(out, 'init'), '--route-init-brain', 'adv']);
  const noAdv = advArgs.concat(['--out', path.join(out, 'refused')]);
  await assert.rejects(quietMain(navigateCli.main, noAdv), /init.adv-brain-1\.json/, 'no adversarial brain there');
  const other = path.join(reports, 'city-spread90-route', 'city-brain-2.json');
  fs.copyFileSync(other, path.join(out, 'init', 'adv-brain-1.json'));
  assert.equal(await quietMain(navigateCli.main, advArgs.concat(['--out', path.join(out, 'adv')])), 0);
  const adv = nodeio.readBrain(path.join(out, 'adv', 'route-brain-1.json'));
  assert.match(adv.meta.curriculum, /^the adversarial brain of .*init, then helsinki routes on open streets/);
  assert.match(adv.meta.command, / --route-init-brain adv/);
  assert.notDeepEqual(Array.from(adv.genome), Array.from(b.genome), 'another start: another brain');
  // --route-init-brain route: another stage of open streets, from this command's own route-aware brain
  const stage = args.concat(['--route-init-brain', 'route']);
  const noRoute = stage.concat(['--route-init', path.join(out, 'init'), '--out', path.join(out, 'refused')]);
  await assert.rejects(quietMain(navigateCli.main, noRoute), /init.route-brain-1\.json/, 'no route-aware brain there');
  const again = stage.concat(['--route-init', out, '--out', path.join(out, 's2')]);
  assert.equal(await quietMain(navigateCli.main, again), 0);
  const s2 = nodeio.readBrain(path.join(out, 's2', 'route-brain-1.json'));
  assert.match(s2.meta.curriculum, /^the route-aware brain of .*navigate-init-\w+, then helsinki routes on open/);
  assert.match(s2.meta.command, / --route-init-brain route/);
  const bad = args.concat(['--route-init', path.join(out, 'init'), '--route-init-brain', 'city2', '--out', out]);
  await assert.rejects(quietMain(navigateCli.main, bad), /--route-init-brain: city, adv or route, got "city2"/);
  const alone = args.concat(['--route-init-brain', 'adv', '--out', out]);
  await assert.rejects(quietMain(navigateCli.main, alone), /--route-init-brain needs --route-init/);
  // --route-gain: a start of gain 1 trains on with readings of gain 4, stored; re-measured, the gain must match
  const steep = path.join(out, 'steep');
  const gain = args.concat(['--route-gain', '4', '--route-init', path.join(out, 'init'), '--out', steep]);
  assert.equal(await quietMain(navigateCli.main, gain), 0);
  const g = nodeio.readBrain(path.join(steep, 'route-brain-1.json'));
  assert.equal(g.meta.sensor.routeGain, 4);
  assert.match(g.meta.command, / --route-gain 4/);
  assert.notDeepEqual(Array.from(g.genome), Array.from(b.genome), 'the same start, other readings: another brain');
  const flat = args.concat(['--route-from', steep, '--out', path.join(out, 'flat')]);
  const why = /route-brain-1\.json: meta\.sensor\.routeGain: expected .*gain 1/;
  await assert.rejects(quietMain(navigateCli.main, flat), why);
  assert.ok(!fs.existsSync(path.join(out, 'flat', 'report.json')), 'refused before measuring');
  // --route-ahead: the same start trains on with readings of nearer points, stored; re-measured, they must match
  const near = path.join(out, 'near');
  const ahead = args.concat(['--route-ahead', '30,120', '--route-init', path.join(out, 'init'), '--out', near]);
  assert.equal(await quietMain(navigateCli.main, ahead), 0);
  const n = nodeio.readBrain(path.join(near, 'route-brain-1.json'));
  assert.deepEqual(n.meta.sensor.routeAheadPx, [30, 120]);
  assert.match(n.meta.command, / --route-ahead 30,120/);
  const far = args.concat(['--route-from', near, '--out', path.join(out, 'far')]);
  const farWhy = /route-brain-1\.json: meta\.sensor\.routeAheadPx: expected route readings 60,180 px ahead/;
  await assert.rejects(quietMain(navigateCli.main, far), farWhy);
  assert.ok(!fs.existsSync(path.join(out, 'far', 'report.json')), 'refused before measuring');
});

test("navigate.js's repeat command names every option off its default, the maps too", () => {
  const fs = require('fs');
  const path = require('path');
  const flags = require('../cli/flags.js');
  const navigateCli = require('../cli/navigate.js');
  const command = (argv) => navigateCli.commandOf(flags.parse(navigateCli.SPEC, argv));
  const report = fs.readFileSync(path.join(__dirname, '..', 'reports', 'navigate', 'report.md'), 'utf8');
  const shipped = /`(node cli\/navigate\.js [^`]*)`/.exec(report)[1];
  assert.equal(command(['--corridor-from', 'reports/city', '--route-from', 'reports/navigate']), shipped);
  const other = command(['--map', 'kamppi', '--other-map', '/tmp/monaco.js', '--races', '0', '--workers', '1']);
  assert.equal(other, 'node cli/navigate.js --seeds 10 --fresh 8 --test 30 --generations 75 --races 0 --map kamppi ' +
    '--other-map /tmp/monaco.js', 'the two maps were left out before');
  const select = command(['--select', '100', '--races', '0']);
  assert.match(select, / --races 0 --select 100$/, 'the final choice is repeated');
  assert.doesNotMatch(command(['--select', '20']), /--select/, 'the default is left out');
});

test('navigate.js --route-speed, --route-focus: the speed input and a crowded fan, stored in the brain', async () => {
  const { fs, path, out, from, navigateCli, quietMain } = navigateFolder('navigate-speed-');
  const args = ['--seeds', '1', '--test', '1', '--generations', '1', '--fresh', '1', '--workers', '1', '--races', '0',
    '--pool', 'validation', '--corridor-from', from, '--other-map', ''];
  const speed = args.concat(['--route-speed', '--route-focus', '1.5']);
  const raced = speed.slice(0, 10).concat(speed.slice(12), ['--out', path.join(out, 'raced')]);
  await assert.rejects(quietMain(navigateCli.main, raced), /--route-speed: a real race feeds no speed reading/);
  assert.equal(await quietMain(navigateCli.main, speed.concat(['--out', out])), 0);
  const b = nodeio.readBrain(path.join(out, 'route-brain-1.json'));
  assert.deepEqual([b.net.shape, b.meta.sensor.speed, b.meta.sensor.rayFocus], [[11, 10, 2], true, 1.5]);
  assert.equal(b.genome.length, b.net.size, 'the whole [11-10-2] genome is written');
  assert.match(b.meta.command, / --route-focus 1\.5 --route-speed/);
  const md = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
  assert.match(md, /route-aware driver \[11-10-2\], its own speed read too,/);
  // measured again from its brain: the same figures; without --route-speed, or over an even fan, it is refused
  const again = speed.concat(['--route-from', out, '--out', path.join(out, 'again')]);
  assert.equal(await quietMain(navigateCli.main, again), 0);
  const json = (dir) => JSON.parse(fs.readFileSync(path.join(dir, 'report.json'), 'utf8')).drivers;
  assert.deepEqual(json(path.join(out, 'again')), json(out));
  const noSpeed = args.concat(['--route-focus', '1.5', '--route-from', out, '--out', path.join(out, 'refused')]);
  const shape = /route-brain-1\.json: shape: this brain is \[11-10-2\]/;
  await assert.rejects(quietMain(navigateCli.main, noSpeed), shape);
  const even = args.concat(['--route-speed', '--route-from', out, '--out', path.join(out, 'refused')]);
  await assert.rejects(quietMain(navigateCli.main, even), /route-brain-1\.json.*meta\.sensor/);
  assert.ok(!fs.existsSync(path.join(out, 'refused', 'report.json')));
});

test('navigate.js --traffic-yields: the routes it trains on and measures on have traffic that yields', async () => {
  const { fs, path, out, from, navigateCli, quietMain } = navigateFolder('navigate-yields-');
  const args = ['--seeds', '1', '--test', '1', '--generations', '1', '--fresh', '1', '--workers', '1', '--races', '0',
    '--pool', 'validation', '--corridor-from', from, '--traffic-yields', '--out', out];
  assert.equal(await quietMain(navigateCli.main, args), 0);
  const json = JSON.parse(fs.readFileSync(path.join(out, 'report.json'), 'utf8'));
  assert.deepEqual(json.testRoutes.open.test, ['helsinki-r3000000-y-open']);
  assert.deepEqual(json.testRoutes.corridors.heldout, ['helsinki-r4000000-y']);
  assert.deepEqual(json.testRoutes.open.other, ['kamppi-r3000000-y-open']);
  const b = nodeio.readBrain(path.join(out, 'route-brain-1.json'));
  assert.match(b.meta.curriculum, /routes on open streets, their traffic yielding with collision feedback/);
  assert.match(b.meta.command, / --traffic-yields/);
});

test('navigate.js --target-mean: a phase stops at the first generation whose mean fitness passes it', async () => {
  const { fs, path, out, from, navigateCli, quietMain } = navigateFolder('navigate-target-');
  const args = ['--seeds', '1', '--test', '1', '--fresh', '1', '--workers', '1', '--races', '0',
    '--pool', 'validation', '--corridor-from', from, '--other-map', ''];
  const run = async (dir, more) => {
    assert.equal(await quietMain(navigateCli.main, args.concat(more, ['--out', path.join(out, dir)])), 0);
    return nodeio.readBrain(path.join(out, dir, 'route-brain-1.json'));
  };
  const one = await run('one', ['--generations', '1']);
  const three = await run('three', ['--generations', '3']);
  const passed = await run('passed', ['--generations', '3', '--target-mean', '-1e9']); // every mean passes it
  assert.deepEqual(Array.from(passed.genome), Array.from(one.genome), 'stopped after its first generation');
  assert.notDeepEqual(Array.from(three.genome), Array.from(one.genome), 'three generations train another brain');
  assert.match(passed.meta.command, / --target-mean -1000000000/);
  assert.ok(fs.existsSync(path.join(out, 'passed', 'report.json')));
});

test('navigate.js --racers: the named seeds race, in that order; a seed not run, or named twice, refused', async () => {
  const { fs, path, out, navigateCli, quietMain } = navigateFolder('navigate-racers-');
  fs.copyFileSync(path.join(out, 'city', 'city-brain-1.json'), path.join(out, 'city', 'city-brain-2.json'));
  const args = ['--seeds', '2', '--test', '1', '--generations', '1', '--fresh', '1', '--workers', '1', '--races', '1',
    '--pool', 'validation', '--corridor-from', path.join(out, 'city'), '--other-map', ''];
  for (const [racers, why] of [['3', /"3" is not a seed of 1\.\.2/], ['2,2', /names a seed twice/], ['x', /"x"/]]) {
    const refused = args.concat(['--racers', racers, '--out', path.join(out, 'refused')]);
    await assert.rejects(quietMain(navigateCli.main, refused), why, `--racers ${racers}`);
  }
  assert.ok(!fs.existsSync(path.join(out, 'refused')), 'refused before anything is written');
  assert.equal(await quietMain(navigateCli.main, args.concat(['--racers', '2,1', '--out', out])), 0);
  const json = JSON.parse(fs.readFileSync(path.join(out, 'report.json'), 'utf8'));
  assert.deepEqual(Object.keys(json.racesRouteAware.test.byRacer), ['route-aware 2', 'route-aware 1']);
  const both = ['corridor 2', 'route-aware 2', 'corridor 1', 'route-aware 1'];
  assert.deepEqual(Object.keys(json.races.heldout.byRacer), both);
  const md = fs.readFileSync(path.join(out, 'report.md'), 'utf8');
  assert.match(md, /of the drivers of seeds 2, 1 on fresh routes/);
  assert.match(md, / --racers 2,1/, 'the repeat command names them');
  // the floor and the ceiling: each reference alone on each race's road
  const map = nodeio.loadMap('helsinki').data;
  for (const place of ['test', 'heldout']) {
    const refs = json.raceReferences[place];
    assert.deepEqual([refs.routes, refs.parked, refs.random], [1, 0, 0], 'a parked car, a random brain: nothing');
    const [r] = json.racesRouteAware[place].routes;
    const track = require('../city/race.js').raceTrack(map, r.from, r.to, { seed: r.seed, open: true });
    const raceRoad = require('../road.js').buildRoad(track, 'the race');
    const expert = require('../eval/references.js').measureReference('expert', [raceRoad], { seed: 1 });
    assert.equal(refs.expert, expert.perTrack[0].status === 'finished' ? 1 : 0, `${place}: the expert alone there`);
  }
  assert.match(md, /held-out north: parked car \(zero controls\) 0, random brain \(Eq\. 10 weights\) 0, .* of 1/);
});
