'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const network = require('../network.js');
const utils = require('../utils.js');
const sensor = require('../sensor.js');

test('[8-10-2] has 112 genes laid out W1 | b1 | W2 | b2 (Section 3.C.1)', () => {
  const net = network.createNetwork('8-10-2');
  assert.equal(net.size, 112);
  assert.deepEqual(net.offsets, { w1: 0, b1: 80, w2: 90, b2: 110 });
  assert.deepEqual(net.boundaries, [0, 80, 90, 110, 112]);
  assert.equal(network.createNetwork('6-8-2').size, 6 * 8 + 8 + 8 * 2 + 2);
  assert.equal(network.createNetwork([9, 12, 2]).size, 9 * 12 + 12 + 12 * 2 + 2);
});

test('the forward pass matches a hand computation (ReLU hidden, tanh out; Eq. 3–4)', () => {
  const net = network.createNetwork([2, 2, 2]);
  // W1 = [[1, −1], [0.5, 0.5]], b1 = [0, −1], W2 = [[1, 2], [−1, 0]], b2 = [0.1, 0]
  const g = Float64Array.from([1, -1, 0.5, 0.5, 0, -1, 1, 2, -1, 0, 0.1, 0]);
  const out = new Float64Array(2);
  const hidden = new Float64Array(2);
  network.forward(net, g, 0, Float64Array.from([3, 1]), 0, out, 0, hidden, 0, null, 0);
  // h = ReLU([3 − 1 + 0, 1.5 + 0.5 − 1]) = [2, 1]; C = tanh([2 + 2 + 0.1, −2 + 0]) = tanh([4.1, −2])
  assert.deepEqual(Array.from(hidden), [2, 1]);
  assert.equal(out[0], Math.tanh(4.1));
  assert.equal(out[1], Math.tanh(-2));
  network.forward(net, g, 0, Float64Array.from([-3, 1]), 0, out, 0, hidden, 0, null, 0);
  assert.deepEqual(Array.from(hidden), [0, 0]); // both units negative: ReLU zeroes them
  assert.equal(out[0], Math.tanh(0.1));
});

test('forward reads a genome and inputs at offsets and writes the outputs at an offset', () => {
  const net = network.createNetwork('8-10-2');
  const pop = new Float64Array(3 * 112);
  network.initGenome(net, utils.createRng(2), pop, 112);
  const single = pop.slice(112, 224);
  const inputs = Float64Array.from({ length: 16 }, (_, k) => Math.sin(k));
  const a = new Float64Array(4);
  const b = new Float64Array(2);
  const h = new Float64Array(10);
  network.forward(net, pop, 112, inputs, 8, a, 2, h, 0, null, 0);
  network.forward(net, single, 0, inputs.slice(8), 0, b, 0, h, 0, null, 0);
  assert.deepEqual(Array.from(a.subarray(2)), Array.from(b));
});

test('initialisation follows Eq. 10: uniform within ±1/√fan-in per layer', () => {
  const net = network.createNetwork('8-10-2');
  const r = utils.createRng(1);
  let maxW1 = 0;
  let maxW2 = 0;
  for (let k = 0; k < 200; k++) {
    const g = network.initGenome(net, r);
    for (let i = 0; i < 90; i++) maxW1 = Math.max(maxW1, Math.abs(g[i]));
    for (let i = 90; i < 112; i++) maxW2 = Math.max(maxW2, Math.abs(g[i]));
  }
  assert.ok(maxW1 <= 1 / Math.sqrt(8) && maxW1 > 0.95 / Math.sqrt(8));
  assert.ok(maxW2 <= 1 / Math.sqrt(10) && maxW2 > 0.95 / Math.sqrt(10));
});

test('inverted dropout zeroes about p of the hidden units and scales the rest by 1/(1 − p)', () => {
  const net = network.createNetwork([1, 10, 2]);
  const g = new Float64Array(net.size);
  for (let j = 0; j < 10; j++) {
    g[j] = 1;
    g[10 + j] = 0;
  } // h_j = ReLU(1 · 1) = 1
  const state = new Uint32Array([123]);
  const hidden = new Float64Array(10);
  const out = new Float64Array(2);
  let zeros = 0;
  let total = 0;
  for (let k = 0; k < 5000; k++) {
    network.forward(net, g, 0, Float64Array.of(1), 0, out, 0, hidden, 0.2, state, 0);
    for (const h of hidden) {
      total++;
      if (h === 0) zeros++;
      else assert.equal(h, 1.25);
    }
  }
  assert.ok(Math.abs(zeros / total - 0.2) < 0.01, `dropped ${zeros / total}`);
});

test('a brain survives toJSON → JSON text → fromJSON exactly', () => {
  const net = network.createNetwork('8-10-2');
  const g = network.initGenome(net, utils.createRng(5));
  const text = JSON.stringify(network.toJSON(net, g, { sensor: { rayCount: 8 }, seed: 5 }));
  const back = network.fromJSON(JSON.parse(text), 'b.json', '8-10-2');
  assert.deepEqual(Array.from(back.genome), Array.from(g));
  assert.deepEqual(back.net.shape, [8, 10, 2]);
  assert.equal(back.meta.seed, 5);
});

test('bad brains are rejected with the file and the field named', () => {
  const net = network.createNetwork('8-10-2');
  const good = () => network.toJSON(net, new Float64Array(112), { sensor: { rayCount: 8 } });
  const cases = [
    [
      (b) => {
        b.format = 'x';
      },
      'format',
    ],
    [
      (b) => {
        b.version = 9;
      },
      'version',
    ],
    [
      (b) => {
        delete b.shape;
      },
      'shape',
    ],
    [
      (b) => {
        b.shape = [8, 10, 3];
      },
      'shape',
    ],
    [
      (b) => {
        delete b.genome;
      },
      'genome',
    ],
    [
      (b) => {
        b.genome.pop();
      },
      'genome',
    ],
    [
      (b) => {
        b.genome[7] = null;
      },
      'genome[7]',
    ], // what JSON makes of NaN
    [
      (b) => {
        b.genome[3] = 'x';
      },
      'genome[3]',
    ],
    [
      (b) => {
        b.sensor.rayCount = 5;
      },
      'sensor.rayCount',
    ],
    // a misspelt sensor field would be ignored and the brain driven with the default it meant to change
    [
      (b) => {
        b.sensor.raySpread = Math.PI / 2;
      },
      'sensor.raySpread',
    ],
    [
      null, // JSON text: its "__proto__" is a field of the object, not its prototype
      'sensor.__proto__',
      '{"format":"neuroevo-brain","version":1,"shape":[8,10,2],"sensor":{"rayCount":8,"__proto__":{"route":true}}}',
    ],
    // Eq. 5's mu and sigma are not read from the file (half the ray length): a file that gives others is refused
    [
      (b) => {
        b.sensor.sigma = 0;
      },
      'sensor.sigma',
    ],
    [
      (b) => {
        b.sensor.rayLengthPx = 200;
        b.sensor.mu = 75;
      },
      'sensor.mu',
    ],
  ];
  for (const [mutate, field, text] of cases) {
    const b = text === undefined ? good() : Object.assign(JSON.parse(text), { genome: good().genome });
    if (text === undefined) mutate(b);
    assert.throws(
      () => network.fromJSON(b, 'brain.json'),
      (e) => e instanceof network.BrainError && e.field === field && e.message.startsWith(`brain.json: ${field}: `),
      field,
    );
  }
  assert.throws(
    () => network.fromJSON(good(), 'brain.json', '6-8-2'),
    /brain\.json: shape: this brain is \[8-10-2\] but \[6-8-2\] is needed/,
  );
  assert.throws(() => network.fromJSON(null, 'brain.json'), /brain\.json: \(top level\)/);
  const msg = /brain\.json: sensor\.raySpread: no such field \(a brain's sensor has rayCount, rayLengthPx, /;
  const typo = Object.assign(good(), { sensor: { raySpread: 1 } });
  assert.throws(() => network.fromJSON(typo, 'brain.json'), msg);
  const half = /brain\.json: sensor\.sigma: expected 100 \(half of rayLengthPx: Eq\. 5's normalisation\), got 0/;
  const zero = Object.assign(good(), { sensor: { rayLengthPx: 200, sigma: 0 } });
  assert.throws(() => network.fromJSON(zero, 'brain.json'), half);
});

test('every field sensorSettings writes is one a brain file may have, and mu and sigma as it writes them', () => {
  const on = { split: true, occlude: true, rayFocus: 2, rayLengthPx: 200, raySpreadRad: 1 };
  const route = { route: true, routeLane: true, routeGain: 4, speed: true, cruise: true };
  const brakes = { emergencyBrake: true, backOut: true };
  for (const o of [{}, on, Object.assign({}, route, brakes)]) {
    const sens = sensor.createSensor(o);
    const written = sensor.sensorSettings(sens);
    for (const k of Object.keys(written)) assert.ok(network.SENSOR_FIELDS.includes(k), k);
    const net = network.createNetwork([sens.inputs, 10, 2]);
    const text = JSON.stringify(network.toJSON(net, new Float64Array(net.size), { sensor: written }));
    const back = network.fromJSON(JSON.parse(text));
    assert.deepEqual(sensor.settingsOf(back.meta.sensor, net.shape[0]).rayLengthPx, sens.rayLengthPx);
  }
  assert.equal(network.DEFAULT_RAY_LENGTH_PX, sensor.DEFAULTS.rayLengthPx);
  assert.deepEqual(network.DEFAULT_ROUTE_AHEAD_PX, sensor.ROUTE_AHEAD_PX);
});

test('the written-out [8-10-2] forward pass equals the general loop bit for bit, with and without dropout', () => {
  const net = network.createNetwork('8-10-2');
  const r = utils.createRng(17);
  /** The general loop of Eq. 3–4, as forward runs it for any other shape. */
  function reference(g, x, dropoutP, state) {
    const h = new Float64Array(10);
    const out = new Float64Array(2);
    const keep = dropoutP > 0 ? 1 / (1 - dropoutP) : 1;
    for (let j = 0; j < 10; j++) {
      let s = g[80 + j];
      for (let k = 0; k < 8; k++) s += g[j * 8 + k] * x[k];
      let v = s > 0 ? s : 0;
      if (dropoutP > 0) v = utils.nextUniform(state, 0) < dropoutP ? 0 : v * keep;
      h[j] = v;
    }
    for (let m = 0; m < 2; m++) {
      let s = g[110 + m];
      for (let j = 0; j < 10; j++) s += g[90 + m * 10 + j] * h[j];
      out[m] = Math.tanh(s);
    }
    return { h, out };
  }
  for (let trial = 0; trial < 300; trial++) {
    const g = network.initGenome(net, r);
    const x = Float64Array.from({ length: 8 }, () => r() * 2 - 1);
    const p = trial % 2 ? 0.2 : 0;
    const seed = Math.floor(r() * 1e9);
    const want = reference(g, x, p, new Uint32Array([seed]));
    const out = new Float64Array(2);
    const h = new Float64Array(10);
    network.forward(net, g, 0, x, 0, out, 0, h, p, new Uint32Array([seed]), 0);
    assert.deepEqual(Array.from(out), Array.from(want.out));
    assert.deepEqual(Array.from(h), Array.from(want.h));
  }
});
