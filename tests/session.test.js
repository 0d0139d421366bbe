'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const session = require('../page/session.js');
const sessionbrains = require('../page/sessionbrains.js');
const settings = require('../page/settings.js');
const storage = require('../page/storage.js');
const trainer = require('../trainer.js');
const finalchoice = require('../optimizers/finalchoice.js');
const measure = require('../eval/measure.js');
const network = require('../network.js');
const nodeio = require('../cli/nodeio.js');

/** A fake clock that moves 1 ms each time it is read: a fast-forward frame of 5 ms is 40 steps. */
const clock = () => {
  let t = 0;
  return () => (t += 1);
};
const TRACKS = {};
for (const n of nodeio.listTracks()) TRACKS[n] = require(`../tracks/${n}.js`);

test("the page defaults are the paper's", () => {
  const d = settings.DEFAULT_SETTINGS;
  assert.deepEqual(
    [
      d.populationSize,
      d.mutationRate,
      d.tournamentSize,
      d.eliteFraction,
      d.crossoverProbability,
      d.crossover,
      d.selection,
      d.rayCount,
      d.hiddenSize,
    ],
    [150, 0.04, 5, 0.02, 0.7, 'two-point', 'tournament', 8, 10],
  );
});

test('speeds: 1, 4 and 16 steps per frame; fast-forward fills the time budget', () => {
  const s = session.createSession(TRACKS, { track: 'highway' });
  const steps = [0, 1, 2].map((k) => {
    s.speedIndex = k;
    return session.frame(s, 10, () => 0);
  });
  assert.deepEqual(steps, [1, 4, 16]);
  s.speedIndex = 3;
  let clock = 0;
  const n = session.frame(s, 10, () => (clock += 1)); // each look at the clock: 1 ms later
  assert.ok(n >= 8 && n <= 16 * 8, `${n} steps`);
  s.paused = true;
  assert.equal(
    session.frame(s, 10, () => 0),
    0,
  );
});

test('training in the page runs generation after generation, exactly as trainer.step does', () => {
  const s = session.createSession(TRACKS, { track: 'oval', settings: { populationSize: 20, seed: 7 } });
  s.speedIndex = 3;
  while (s.trainer.generation < 3) session.frame(s, 5, clock());
  const tr = trainer.createTrainer([nodeio.loadTrack('oval')], settings.trainerOptions(s.settings));
  for (let g = 0; g < 3; g++) trainer.step(tr);
  assert.deepEqual(
    s.trainer.history.slice(0, 3).map((h) => h.best),
    tr.history.map((h) => h.best),
  );
});

test('a run that meets a stopping rule pauses with a notice and can evolve on', () => {
  const s = session.createSession(TRACKS, { track: 'oval', settings: { populationSize: 10 } });
  s.trainer.ga = Object.assign({}, s.trainer.ga, { maxGenerations: 2 });
  s.speedIndex = 3;
  while (!s.paused) session.frame(s, 5, clock());
  assert.equal(s.trainer.generation, 2);
  assert.match(s.notice, /^Evolution stopped \(the generation limit\) after 2 generations/);
  s.paused = false;
  while (s.trainer.generation < 4) session.frame(s, 5, clock());
  assert.equal(s.paused, false);
});

test('a saved population resumes into exactly the run it left', () => {
  const settings = { populationSize: 16, seed: 3 };
  const a = session.createSession(TRACKS, { track: 'scurves', settings });
  a.speedIndex = 3;
  while (a.trainer.generation < 2) session.frame(a, 5, clock());
  const record = JSON.parse(JSON.stringify(storage.populationRecord(a.trainer, a.settings, a.trackName)));
  while (a.trainer.generation < 4) session.frame(a, 5, clock());
  const b = session.createSession(TRACKS, { track: 'oval' });
  sessionbrains.resumePopulation(b, record);
  assert.equal(b.trackName, 'scurves');
  b.speedIndex = 3;
  while (b.trainer.generation < 4) session.frame(b, 5, clock());
  assert.deepEqual(
    b.trainer.history.slice(0, 4).map((h) => h.best),
    a.trainer.history.slice(0, 4).map((h) => h.best),
  );
});

test('watch mode drives a brain exactly as measure.scoreBrain does', () => {
  const tr = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 1, populationSize: 60 });
  for (let g = 0; g < 6; g++) trainer.step(tr);
  const best = finalchoice.finalBest(tr);
  const brain = network.fromJSON(
    network.toJSON(tr.net, best.genome, { sensor: { rayCount: 8, rayLengthPx: 150, raySpreadRad: Math.PI } }),
    'b',
  );
  const s = session.createSession(TRACKS, { track: 'oval' });
  session.setMode(s, 'watch', brain);
  while (s.episode.running > 0) session.frame(s, 5, clock());
  const ev = measure.scoreBrain(tr.net, best.genome, [nodeio.loadTrack('oval')]).perTrack[0];
  assert.equal(s.episode.steps[0], ev.steps);
  assert.equal(s.episode.checkpoints[0], ev.checkpoints);
});

test('manual mode drives from the key state, one step per frame', () => {
  const s = session.createSession(TRACKS, { track: 'oval' });
  session.setMode(s, 'manual');
  s.speedIndex = 3; // ignored: a person drives in real time
  const x0 = s.episode.cars.x[0];
  s.keys.forward = true;
  assert.equal(session.frame(s, 5, clock()), 1);
  for (let k = 0; k < 30; k++) session.frame(s, 5, clock());
  assert.ok(s.episode.cars.x[0] > x0 + 20);
});

test('bad settings are refused and change nothing', () => {
  const s = session.createSession(TRACKS, { track: 'oval' });
  const before = s.trainer;
  assert.throws(() => session.applySettings(s, { mutationRate: 3 }), /mutationRate/);
  assert.throws(() => session.applySettings(s, { rayCount: 0 }), /whole numbers|rayCount/);
  assert.equal(s.trainer, before);
  assert.equal(s.settings.mutationRate, 0.04);
  session.applySettings(s, { rayCount: 6, hiddenSize: 8 });
  assert.deepEqual(s.trainer.net.shape, [6, 8, 2]);
});

test(
  'city maps in the page: new routes from a pool, an imported map beside the shipped ones, and a crash ' +
    'map per generation',
  () => {
  const tracks = Object.assign({}, TRACKS);
  const s = session.createSession(tracks, { track: 'kamppi' });
  assert.equal(session.mapName(s), 'kamppi');
  session.setRoute(s, 2000003);
  assert.equal(s.trackName, 'kamppi-r2000003');
  assert.equal(s.road.source.graph, TRACKS.kamppi.graph, 'the route shares the map');
  assert.equal(session.mapName(s), 'kamppi');
  assert.equal(session.workerStart(s).track.name, 'kamppi-r2000003', 'the worker gets the route, not the map');
  s.speedIndex = 3;
  while (s.trainer.generation < 3) session.frame(s, 50, clock());
  assert.deepEqual(
    s.crashes.generations.map((g) => g.generation),
    [0, 1, 2],
  );
  const crashed = s.trainer.history.map((h) => h.crashed);
  assert.deepEqual(
    s.crashes.generations.map((g) => g.xs.length),
    crashed,
    'one point per car that crashed or left the road',
  );
  const heat = require('../eval/crashmap.js').heat(s.crashes, 0, 2);
  assert.equal(
    heat.total,
    crashed.reduce((a, b) => a + b, 0),
  );
  const name = session.addMap(s, Object.assign({}, TRACKS.kamppi, { title: 'imported' }));
  assert.equal(name, 'kamppi-2', 'an imported map never replaces a loaded one');
  assert.equal(tracks.kamppi, TRACKS.kamppi);
  assert.equal(s.trackName, 'kamppi-2');
  assert.equal(s.trainer.generation, 0);
  assert.throws(() => {
    session.setTrack(s, 'oval');
    session.setRoute(s, 1);
  }, /This track is a circuit/);
});

test('a route with traffic that yields in the page: the same route, each traffic car yields', () => {
  const s = session.createSession(Object.assign({}, TRACKS), { track: 'kamppi' });
  session.setRoute(s, 2000003);
  const plain = s.road.source.traffic;
  session.setRoute(s, 2000003, 2, true, true);
  assert.equal(s.trackName, 'kamppi-r2000003-a2-y-open');
  session.setRoute(s, 2000003, 0, false, true);
  assert.equal(s.trackName, 'kamppi-r2000003-y');
  const cars = s.road.source.traffic;
  assert.ok(plain.length > 0);
  assert.deepEqual(
    cars.map((v) => v.behaviour),
    plain.map(() => 'yield'),
  );
  assert.deepEqual(
    cars.map((v) => [v.from, v.to, v.along, v.speed]),
    plain.map((v) => [v.from, v.to, v.along, v.speed]),
  );
});

test('a map that fails to build is not added to the track list, and the session keeps its track', () => {
  const s = session.createSession(TRACKS, { track: 'oval' });
  const before = Object.keys(s.tracks).length;
  const roads = [{ points: [[0, 0], [0, 1e9]], width: 100 }];
  const bad = { format: 'neuroevo-track', version: 1, name: 'bad', roads };
  assert.throws(() => session.addMap(s, bad), /tracks\/bad\.js: roads\[0\]\.points\[1\]/);
  assert.equal(Object.keys(s.tracks).length, before);
  assert.equal(s.trackName, 'oval');
});

test('a crash while driving yourself stays in view for a second, says so, then the run starts again', () => {
  const s = session.createSession(TRACKS, { track: 'oval' });
  session.setMode(s, 'manual');
  s.keys.forward = true;
  s.keys.left = true; // straight into the border
  let k = 0;
  while (s.episode.running > 0 && k++ < 3000) session.frame(s, 5, clock());
  assert.equal(s.episode.running, 0, 'the car crashed');
  const x = s.episode.cars.x[0];
  for (let j = 0; j < 30; j++) session.frame(s, 5, clock());
  assert.equal(s.episode.running, 0, 'half a second later the crash is still shown');
  assert.equal(s.episode.cars.x[0], x);
  assert.match(s.notice, /^(Crashed|Off the road) after \d+\.\d s, \d+ checkpoints; starting again\.$/);
  for (let j = 0; j < 40; j++) session.frame(s, 5, clock());
  assert.equal(s.episode.running, 1, 'then a new run');
});
