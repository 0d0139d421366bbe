'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const storage = require('../page/storage.js');
const network = require('../network.js');
const trainer = require('../trainer.js');
const nodeio = require('../cli/nodeio.js');
const utils = require('../utils.js');
const settings = require('../page/settings.js');
const editor = require('../page/editor.js');

function memoryStore() {
  const m = new Map();
  return {
    getItem: (k) => (m.has(k) ? m.get(k) : null),
    setItem: (k, v) => m.set(k, String(v)),
    removeItem: (k) => m.delete(k),
    map: m,
  };
}

const net = network.createNetwork('8-10-2');
const brain = () =>
  network.toJSON(net, network.initGenome(net, utils.createRng(1)), {
    sensor: { rayCount: 8, rayLengthPx: 150, raySpreadRad: Math.PI },
  });

test('a stored brain reads back identical', () => {
  const st = memoryStore();
  assert.deepEqual(storage.readBrain(st), { status: 'none' });
  const b = brain();
  storage.saveBrain(st, b);
  const r = storage.readBrain(st);
  assert.equal(r.status, 'ok');
  assert.deepEqual(Array.from(r.brain.genome), b.genome);
});

test('a corrupt entry is reported, kept, and not overwritten by a save', () => {
  const st = memoryStore();
  st.setItem(storage.KEYS.brain, '{not json');
  const r = storage.readBrain(st);
  assert.equal(r.status, 'corrupt');
  assert.match(r.error, /^localStorage neuroevo-drive\.brain\.v1: \(entry\): not valid JSON/);
  assert.throws(() => storage.saveBrain(st, brain()), /discard it before saving/);
  assert.equal(st.getItem(storage.KEYS.brain), '{not json');
  storage.discardBrain(st);
  storage.saveBrain(st, brain());
  assert.equal(storage.readBrain(st).status, 'ok');
});

test('an entry that parses but is not a valid brain names the field', () => {
  const st = memoryStore();
  const b = brain();
  b.genome[9] = null;
  st.setItem(storage.KEYS.brain, JSON.stringify(b));
  assert.equal(
    storage.readBrain(st).error,
    'localStorage neuroevo-drive.brain.v1: genome[9]: expected a finite number, got null',
  );
  assert.throws(() => storage.saveBrain(memoryStore(), b), /genome\[9\]/); // never stores what could not be read back
});

test('incompatibility names the shape or sensor mismatch, and is empty when they match', () => {
  const b = network.fromJSON(brain(), 'b');
  const sensorNow = { rayCount: 8, rayLengthPx: 150, raySpreadRad: Math.PI };
  assert.equal(storage.incompatibility(b, [8, 10, 2], sensorNow), '');
  assert.equal(
    storage.incompatibility(b, [6, 10, 2], sensorNow),
    'the brain is [8-10-2] but the current settings make [6-10-2]',
  );
  assert.match(
    storage.incompatibility(b, [8, 10, 2], Object.assign({}, sensorNow, { rayLengthPx: 200 })),
    /150 px rays, the current sensor has 200 px/,
  );
  assert.match(
    storage.incompatibility(b, [8, 10, 2], Object.assign({}, sensorNow, { raySpreadRad: Math.PI / 2 })),
    /180° ray spread, the current sensor spreads 90°/,
  );
});

test('a population record round-trips and a damaged one is refused by field', () => {
  const tr = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 4, populationSize: 10 });
  trainer.step(tr);
  const st = memoryStore();
  storage.savePopulation(st, storage.populationRecord(tr, { seed: 4 }, 'oval'));
  const r = storage.readPopulation(st);
  assert.equal(r.status, 'ok');
  assert.deepEqual(r.record.population, Array.from(tr.population));
  assert.equal(r.record.generation, 1);
  const rec = JSON.parse(st.getItem(storage.KEYS.population));
  rec.population.pop();
  st.setItem(storage.KEYS.population, JSON.stringify(rec));
  assert.match(storage.readPopulation(st).error, /population: expected whole genomes of 112 numbers/);
});

test('a stored population whose history, best or settings are damaged is refused by field, not resumed', () => {
  const tr = trainer.createTrainer([nodeio.loadTrack('oval')], { seed: 4, populationSize: 10 });
  trainer.step(tr);
  const st = memoryStore();
  const pageSettings = Object.assign({}, settings.DEFAULT_SETTINGS, { populationSize: 10 });
  const good = storage.populationRecord(tr, pageSettings, 'oval');
  const damaged = [
    ['history', 'x', /population\.v1: history: expected a list/],
    ['history', [null], /history\[0\]: expected \{ generation, best, mean/],
    ['settings', { populationSize: 'many' }, /settings: .*settings\.populationSize: expected a number/],
    ['settings', { mutationRate: 7 }, /settings: /],
    ['best', { fitness: 1, generation: 0, genome: [1] }, /best\.genome: expected 112 finite numbers/],
    ['stagnant', -2, /stagnant: expected a whole number/],
  ];
  for (const [field, value, message] of damaged) {
    storage.savePopulation(st, Object.assign({}, JSON.parse(JSON.stringify(good)), { [field]: value }));
    const r = storage.readPopulation(st);
    assert.equal(r.status, 'corrupt', `${field} = ${JSON.stringify(value)}`);
    assert.match(r.error, message);
  }
});

test('a stored editor drawing is checked field by field before the editor adopts it', () => {
  const ed = editor.createEditor();
  const a = editor.addNode(ed, 0, 0);
  const b = editor.addNode(ed, 400, 0);
  editor.connect(ed, a, b);
  editor.addObstacle(ed, 200, 0);
  assert.doesNotThrow(() => editor.checkDoc(JSON.parse(JSON.stringify(ed.doc)), 'd'), 'a real drawing passes');
  const bad = [
    [{ nodes: [null] }, /d: name: expected text/],
    [Object.assign(editor.emptyDoc(), { nodes: [null] }), /d: nodes\[0\]: expected \{ x, y \}/],
    [Object.assign(JSON.parse(JSON.stringify(ed.doc)), { start: 9 }), /d: start: expected a node index/],
  ];
  const e2 = JSON.parse(JSON.stringify(ed.doc));
  e2.edges[0].b = 7;
  bad.push([e2, /d: edges\[0\]: expected \{ a, b \} naming two nodes/]);
  for (const [doc, message] of bad) assert.throws(() => editor.checkDoc(doc, 'd'), message);
});

test('the page\'s split-rays setting makes a [16-10-2] network and a split sensor; a split brain fits only it', () => {
  const split = Object.assign({}, settings.DEFAULT_SETTINGS, { sensorKind: 'split' });
  assert.deepEqual(settings.shapeOf(split), [16, 10, 2]);
  assert.equal(settings.sensorOf(split).split, true);
  assert.equal(settings.sensorOf(settings.DEFAULT_SETTINGS).split, false);
  const opts = settings.trainerOptions(split);
  const tr = trainer.createTrainer([nodeio.loadTrack('oval')], Object.assign(opts, { populationSize: 4 }));
  assert.equal(tr.sensor.inputs, 16);
  const file = network.toJSON(tr.net, tr.population.subarray(0, tr.net.size), {
    sensor: require('../sensor.js').sensorSettings(tr.sensor),
  });
  const b = network.fromJSON(file, 'split.json');
  assert.equal(storage.incompatibility(b, [16, 10, 2], settings.sensorOf(split)), '');
  assert.match(storage.incompatibility(b, [16, 10, 2], settings.sensorOf(settings.DEFAULT_SETTINGS)), /split rays/);
  assert.throws(() => settings.check(Object.assign({}, split, { sensorKind: 'both' })), /settings\.sensorKind/);
  // settings stored before the setting existed still load (the default fills it in)
  const old = Object.assign({}, settings.DEFAULT_SETTINGS);
  delete old.sensorKind;
  assert.equal(settings.check(Object.assign({}, settings.DEFAULT_SETTINGS, old)).sensorKind, 'paper');
});

test('the page\'s route setting makes a [10-10-2] network with route inputs; a route brain fits only it', () => {
  const route = Object.assign({}, settings.DEFAULT_SETTINGS, { sensorKind: 'route' });
  const both = Object.assign({}, settings.DEFAULT_SETTINGS, { sensorKind: 'split-route' });
  assert.deepEqual([settings.shapeOf(route), settings.shapeOf(both)], [[10, 10, 2], [18, 10, 2]]);
  assert.deepEqual([settings.sensorOf(route).route, settings.sensorOf(route).split], [true, false]);
  assert.deepEqual([settings.sensorOf(both).route, settings.sensorOf(both).split], [true, true]);
  const tr = trainer.createTrainer([nodeio.loadTrack('oval')], Object.assign(settings.trainerOptions(route),
    { populationSize: 4 }));
  assert.deepEqual([tr.sensor.inputs, tr.sensor.names.slice(-2)], [10, ['route 60', 'route 180']]);
  const file = network.toJSON(tr.net, tr.population.subarray(0, tr.net.size), {
    sensor: require('../sensor.js').sensorSettings(tr.sensor),
  });
  const b = network.fromJSON(file, 'route.json');
  assert.equal(storage.incompatibility(b, [10, 10, 2], settings.sensorOf(route)), '');
  // the same shape from 10 plain rays: the brain cannot drive it, and the page says why
  const tenRays = Object.assign({}, settings.DEFAULT_SETTINGS, { rayCount: 10 });
  assert.match(storage.incompatibility(b, [10, 10, 2], settings.sensorOf(tenRays)), /also reads the route ahead/);
  assert.throws(() => settings.check(Object.assign({}, route, { sensorKind: 'routes' })), /expected one of "paper"/);
  // the route on the car's lane (sensor.js routeLane): the same shape, and a brain of one fits only the other's page
  const lane = Object.assign({}, settings.DEFAULT_SETTINGS, { sensorKind: 'route-lane' });
  assert.deepEqual([settings.shapeOf(lane), settings.sensorOf(lane).route, settings.sensorOf(lane).routeLane], [
    [10, 10, 2],
    true,
    true,
  ]);
  assert.equal(settings.sensorOf(route).routeLane, false);
  assert.match(storage.incompatibility(b, [10, 10, 2], settings.sensorOf(lane)), /point at the centre line/);
  const laneFile = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { routeLane: true }) });
  const lb = network.fromJSON(laneFile, 'lane.json');
  assert.equal(storage.incompatibility(lb, [10, 10, 2], settings.sensorOf(lane)), '');
  assert.match(storage.incompatibility(lb, [10, 10, 2], settings.sensorOf(route)), /point at its lane/);
  // bends read 4 × as strong (sensor.js routeGain): the same shape, and a brain of one gain fits only its page
  const steep = Object.assign({}, settings.DEFAULT_SETTINGS, { sensorKind: 'route-steep' });
  assert.deepEqual([settings.shapeOf(steep), settings.sensorOf(steep).routeGain], [[10, 10, 2], 4]);
  assert.equal(settings.sensorOf(route).routeGain, 1);
  const gainWhy = (brain, kind) => storage.incompatibility(brain, [10, 10, 2], settings.sensorOf(kind));
  assert.match(gainWhy(b, steep), /have gain 1, the current sensor's 4/);
  const steepFile = Object.assign({}, file, { sensor: Object.assign({}, file.sensor, { routeGain: 4 }) });
  const sb = network.fromJSON(steepFile, 'steep.json');
  assert.equal(storage.incompatibility(sb, [10, 10, 2], settings.sensorOf(steep)), '');
  assert.match(gainWhy(sb, route), /have gain 4, the current sensor's 1/);
  // nearer route points (sensor.js routeAheadPx), as strong: a brain of other points fits only its page
  const near = Object.assign({}, settings.DEFAULT_SETTINGS, { sensorKind: 'route-near' });
  const nearSensor = settings.sensorOf(near);
  assert.deepEqual([settings.shapeOf(near), nearSensor.routeGain, nearSensor.routeAheadPx], [[10, 10, 2], 4, [20, 90]]);
  assert.match(gainWhy(sb, near), /look 60 and 180 px ahead, the current sensor's 20 and 90 px/);
  const nearSet = Object.assign({}, file.sensor, { routeGain: 4, routeAheadPx: [20, 90] });
  const nearFile = Object.assign({}, file, { sensor: nearSet });
  const nb = network.fromJSON(nearFile, 'near.json');
  assert.equal(storage.incompatibility(nb, [10, 10, 2], nearSensor), '');
  assert.match(gainWhy(nb, steep), /look 20 and 90 px ahead, the current sensor's 60 and 180 px/);
});

test("the page's speed-input setting makes a [9-10-2] network reading its speed; a speed brain fits only it", () => {
  const speed = Object.assign({}, settings.DEFAULT_SETTINGS, { speedInput: true });
  const routeSpeed = Object.assign({}, speed, { sensorKind: 'route' });
  assert.deepEqual([settings.shapeOf(speed), settings.shapeOf(routeSpeed)], [[9, 10, 2], [11, 10, 2]]);
  assert.deepEqual([settings.sensorOf(speed).speed, settings.sensorOf(settings.DEFAULT_SETTINGS).speed], [true, false]);
  const tr = trainer.createTrainer([nodeio.loadTrack('oval')], Object.assign(settings.trainerOptions(speed),
    { populationSize: 4 }));
  assert.deepEqual([tr.sensor.inputs, tr.sensor.names[8]], [9, 'speed']);
  const file = network.toJSON(tr.net, tr.population.subarray(0, tr.net.size), {
    sensor: require('../sensor.js').sensorSettings(tr.sensor),
  });
  const b = network.fromJSON(file, 'speed.json');
  assert.equal(storage.incompatibility(b, [9, 10, 2], settings.sensorOf(speed)), '');
  // the same shape from 9 plain rays: the brain cannot drive it, and the page says why
  const nineRays = Object.assign({}, settings.DEFAULT_SETTINGS, { rayCount: 9 });
  assert.match(storage.incompatibility(b, [9, 10, 2], settings.sensorOf(nineRays)), /also reads its own speed/);
  assert.throws(() => settings.check(Object.assign({}, speed, { speedInput: 'yes' }), 'x'),
    /^Error: x: settings\.speedInput: expected a boolean, got "yes"/);
  const old = Object.assign({}, settings.DEFAULT_SETTINGS);
  delete old.speedInput; // settings stored before the setting existed still load
  assert.equal(settings.check(Object.assign({}, settings.DEFAULT_SETTINGS, old)).speedInput, false);
});

test('a brain of occluded split rays (city.js --occlude) is refused by the page, which has no such sensor', () => {
  const split = Object.assign({}, settings.DEFAULT_SETTINGS, { sensorKind: 'split' });
  const sens = require('../sensor.js');
  const net = network.createNetwork([16, 10, 2]);
  const meta = { sensor: sens.sensorSettings(sens.createSensor({ split: true, occlude: true })) };
  const b = network.fromJSON(network.toJSON(net, new Float64Array(net.size), meta), 'occluded.json');
  assert.equal(settings.shapeOf(split).join('-'), '16-10-2');
  assert.match(storage.incompatibility(b, [16, 10, 2], settings.sensorOf(split)), /stop at walls \(occlude\)/);
  const plainFile = network.toJSON(net, new Float64Array(net.size), { sensor: { rayCount: 8, split: true } });
  const plain = network.fromJSON(plainFile, 'p');
  const fits = storage.incompatibility(plain, [16, 10, 2], settings.sensorOf(split));
  assert.equal(fits, '', 'split rays as the page has them');
});

test("page settings naming an optimizer the page cannot run (bc, ppo: Node's) are refused, naming the field", () => {
  const refused = /^Error: localStorage x: settings\.optimizer: expected one of ga,/;
  for (const optimizer of ['bc', 'ppo']) {
    const s = Object.assign({}, settings.DEFAULT_SETTINGS, { optimizer });
    assert.throws(() => settings.check(s, 'localStorage x'), refused);
  }
  const cma = Object.assign({}, settings.DEFAULT_SETTINGS, { optimizer: 'cma-es' });
  assert.equal(settings.check(cma).optimizer, 'cma-es');
});

test('a brain of a focused fan (--ray-focus) is refused by the page, whose fan is even; an even one fits', () => {
  const sens = require('../sensor.js');
  const net = network.createNetwork([8, 10, 2]);
  const page = settings.sensorOf(settings.DEFAULT_SETTINGS);
  const brainOf = (focus) => {
    const meta = { sensor: sens.sensorSettings(sens.createSensor({ rayFocus: focus })) };
    return network.fromJSON(network.toJSON(net, new Float64Array(net.size), meta), 'focused.json');
  };
  const why = /crowd to the heading with focus 1\.5, .* with 1$/;
  assert.match(storage.incompatibility(brainOf(1.5), [8, 10, 2], page), why);
  assert.equal(storage.incompatibility(brainOf(1), [8, 10, 2], page), '');
});
