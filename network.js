/* network.js — the feedforward controller of Eq. 2–4 ([8-10-2] by default).
 * Owns: network shapes, the flat genome layout, Eq. 10 initialisation, the allocation-free
 * forward pass (with optional inverted dropout), and the brain JSON format with validation.
 * Must not import anything but utils; never touches the browser.
 *
 * Genome layout (one flat Float64Array, n = nHidden·nIn + nHidden + nOut·nHidden + nOut):
 *   [ W1 (nHidden × nIn, row-major: W1[j][i] at j·nIn + i) | b1 (nHidden) | W2 (nOut × nHidden) | b2 (nOut) ]
 * For [8-10-2]: W1 = 0..79, b1 = 80..89, W2 = 90..109, b2 = 110..111 — 112 numbers (Section 3.C.1).
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('network', ['utils'], function (utils) {
  'use strict';

  const BRAIN_FORMAT = 'neuroevo-brain';
  const BRAIN_VERSION = 1;
  const SHAPES = Object.freeze({ '8-10-2': [8, 10, 2], '6-8-2': [6, 8, 2], '9-12-2': [9, 12, 2] }); // Table 2

  class BrainError extends utils.DataError {
    constructor(fileName, field, problem) {
      super(fileName, field, problem);
      this.name = 'BrainError';
    }
  }

  /** A network description (no weights): sizes, block offsets and the block boundaries. */
  function createNetwork(shape) {
    const s = typeof shape === 'string' ? SHAPES[shape] || shape.split('-').map(Number) : shape;
    if (!Array.isArray(s) || s.length !== 3 || !s.every((v) => Number.isInteger(v) && v >= 1 && v <= 64)) {
      throw new Error(
        `network shape must be [inputs, hidden, outputs] of whole numbers 1..64, got ${JSON.stringify(shape)}`,
      );
    }
    if (s[2] !== 2) throw new Error(`network shape must have 2 outputs (acceleration, steering), got ${s[2]}`);
    const [nIn, nHidden, nOut] = s;
    const w1 = 0;
    const b1 = nHidden * nIn;
    const w2 = b1 + nHidden;
    const b2 = w2 + nOut * nHidden;
    const size = b2 + nOut;
    return {
      shape: [nIn, nHidden, nOut],
      nIn,
      nHidden,
      nOut,
      size,
      offsets: { w1, b1, w2, b2 },
      boundaries: [w1, b1, w2, b2, size], // where one weight matrix or bias vector ends and the next begins
    };
  }

  /** Eq. 10: each weight and bias uniform in ±1/√(fan-in of its layer) (inside [−1, 1], Eq. 6). */
  function initGenome(net, rng, out, o) {
    const g = out || new Float64Array(net.size);
    const base = o || 0;
    const r1 = 1 / Math.sqrt(net.nIn);
    const r2 = 1 / Math.sqrt(net.nHidden);
    for (let k = net.offsets.w1; k < net.offsets.w2; k++) g[base + k] = (rng() * 2 - 1) * r1; // W1 and b1
    for (let k = net.offsets.w2; k < net.size; k++) g[base + k] = (rng() * 2 - 1) * r2; // W2 and b2
    return g;
  }

  /** Eq. 3–4: h = ReLU(W1·S + b1), C = tanh(W2·h + b2). Reads genome[g..], inputs[i..], writes
   * out[o], out[o+1]; hidden is caller-owned scratch (≥ nHidden). With dropoutP > 0 each hidden
   * unit is dropped with probability p and the survivors scaled by 1/(1 − p) (inverted dropout),
   * drawing from the per-car stream rngState[rngIndex]. Allocation-free. */
  function forward(net, genome, g, inputs, i, out, o, hidden, dropoutP, rngState, rngIndex) {
    forwardSums(net, genome, g, inputs, i, out, o, hidden, dropoutP, rngState, rngIndex);
    for (let m = 0; m < net.nOut; m++) out[o + m] = Math.tanh(out[o + m]); // Eq. 4
  }

  /** forward but for Eq. 4's tanh: out[o ..] gets W2·h + b2, for the caller to squash. The step (simulation.js
   * think) runs this for every car, then tanh over all their outputs in a loop of its own: Math.tanh is a call
   * into V8's C library that makes the pass keep nothing in registers across it, and left in the pass it took half
   * of its time (2026-12-24). The same numbers either way, to the bit. */
  function forwardSums(net, genome, g, inputs, i, out, o, hidden, dropoutP, rngState, rngIndex) {
    DROP[0] = dropoutP;
    passSums(net, genome, g, inputs, i, out, o, hidden, DROP, rngState, rngIndex);
  }

  const DROP = new Float64Array(1); // forwardSums' dropout probability, as passSums takes it

  /** forwardSums with the dropout probability read from drop[0] (a Float64Array), as the step calls it: a double
   * passed to a call V8 does not inline is boxed on the heap, and a dropout of 0.2 passed as a number cost the
   * training step 16 bytes a car-step (2026-12-25, tests/allocprobe.js). */
  function passSums(net, genome, g, inputs, i, out, o, hidden, drop, rngState, rngIndex) {
    const nIn = net.nIn;
    const nH = net.nHidden;
    const nOut = net.nOut;
    if (nIn === 8 && nH === 10) return sums8x10(genome, g, inputs, i, out, o, hidden, drop, rngState, rngIndex);
    const dropoutP = drop[0];
    const b1 = g + net.offsets.b1;
    const w2 = g + net.offsets.w2;
    const b2 = g + net.offsets.b2;
    const keep = dropoutP > 0 ? 1 / (1 - dropoutP) : 1;
    for (let j = 0; j < nH; j++) {
      let sum = genome[b1 + j];
      const row = g + j * nIn;
      for (let k = 0; k < nIn; k++) sum += genome[row + k] * inputs[i + k];
      let h = sum > 0 ? sum : 0; // ReLU, Eq. 3
      if (dropoutP > 0) h = utils.nextUniform(rngState, rngIndex) < dropoutP ? 0 : h * keep;
      hidden[j] = h;
    }
    for (let m = 0; m < nOut; m++) {
      let sum = genome[b2 + m];
      const row = w2 + m * nH;
      for (let j = 0; j < nH; j++) sum += genome[row + j] * hidden[j];
      out[o + m] = sum;
    }
  }

  /** forwardSums for the paper's [8-10-2], written out: the inputs in locals, the input loop unrolled
   * and the output sums accumulated as each hidden unit is computed — the same additions in the
   * same order as the general loop, so the same result bit for bit, in about half the time
   * (V8 does not unroll loops whose bounds come from the shape). */
  function sums8x10(genome, g, inputs, i, out, o, hidden, drop, rngState, rngIndex) {
    const dropoutP = drop[0];
    const x0 = inputs[i];
    const x1 = inputs[i + 1];
    const x2 = inputs[i + 2];
    const x3 = inputs[i + 3];
    const x4 = inputs[i + 4];
    const x5 = inputs[i + 5];
    const x6 = inputs[i + 6];
    const x7 = inputs[i + 7];
    const keep = dropoutP > 0 ? 1 / (1 - dropoutP) : 1;
    let s0 = genome[g + 110];
    let s1 = genome[g + 111];
    for (let j = 0; j < 10; j++) {
      const w = g + j * 8;
      const sum =
        genome[g + 80 + j] +
        genome[w] * x0 +
        genome[w + 1] * x1 +
        genome[w + 2] * x2 +
        genome[w + 3] * x3 +
        genome[w + 4] * x4 +
        genome[w + 5] * x5 +
        genome[w + 6] * x6 +
        genome[w + 7] * x7;
      let h = sum > 0 ? sum : 0; // ReLU, Eq. 3
      if (dropoutP > 0) h = utils.nextUniform(rngState, rngIndex) < dropoutP ? 0 : h * keep;
      hidden[j] = h;
      s0 += genome[g + 90 + j] * h;
      s1 += genome[g + 100 + j] * h;
    }
    out[o] = s0;
    out[o + 1] = s1;
  }

  /** A brain file object: the genome, its shape, and whatever metadata the caller adds
   * (sensor settings, seed, tracks, metrics, generation). One format for page and Node. */
  function toJSON(net, genome, meta) {
    return Object.assign({ format: BRAIN_FORMAT, version: BRAIN_VERSION, shape: net.shape.slice() }, meta || {}, {
      genome: Array.from(genome.subarray ? genome.subarray(0, net.size) : genome.slice(0, net.size)),
    });
  }

  /** Reads and validates a brain object (already parsed JSON). Throws one BrainError naming
   * the file and the field. expectShape (optional) rejects a brain of another shape. */
  function fromJSON(obj, fileName, expectShape) {
    const file = fileName || 'brain';
    const fail = (field, problem) => {
      throw new BrainError(file, field, problem);
    };
    if (!obj || typeof obj !== 'object' || Array.isArray(obj)) fail('(top level)', 'expected a brain object');
    if (obj.format !== BRAIN_FORMAT) fail('format', `expected "${BRAIN_FORMAT}", got ${JSON.stringify(obj.format)}`);
    if (obj.version !== BRAIN_VERSION) fail('version', `expected ${BRAIN_VERSION}, got ${JSON.stringify(obj.version)}`);
    if (!Array.isArray(obj.shape)) fail('shape', 'missing: expected [inputs, hidden, outputs]');
    let net;
    try {
      net = createNetwork(obj.shape);
    } catch (e) {
      fail('shape', e.message);
    }
    if (expectShape) {
      const want = createNetwork(expectShape).shape;
      if (want.join('-') !== net.shape.join('-'))
        fail('shape', `this brain is [${net.shape.join('-')}] but [${want.join('-')}] is needed`);
    }
    if (!Array.isArray(obj.genome)) fail('genome', 'missing: expected an array of numbers');
    if (obj.genome.length !== net.size)
      fail('genome', `expected ${net.size} numbers for [${net.shape.join('-')}], got ${obj.genome.length}`);
    for (let k = 0; k < net.size; k++) {
      const v = obj.genome[k];
      if (typeof v !== 'number' || !Number.isFinite(v))
        fail(`genome[${k}]`, `expected a finite number, got ${shown(v)}`);
    }
    checkSensor(obj.sensor, net, fail);
    checkMeta(obj, fail);
    return { net, genome: Float64Array.from(obj.genome), meta: obj };
  }

  /** A value as a message shows it: numbers as numbers (Infinity, not JSON's null). */
  function shown(v) {
    return typeof v === 'number' ? String(v) : JSON.stringify(v);
  }

  // The fields a brain's sensor may have (sensor.js sensorSettings writes them): any other is refused, since a
  // misspelt one would be ignored and the brain driven with the default it meant to change.
  const SENSOR_FIELDS = Object.freeze([
    'rayCount',
    'rayLengthPx',
    'raySpreadRad',
    'rayFocus',
    'mu',
    'sigma',
    'split',
    'occlude',
    'route',
    'routeLane',
    'routeGain',
    'routeAheadPx',
    'speed',
    'cruise',
    'emergencyBrake',
    'backOut',
    'backOutTurn',
    'brakeMemory',
    'brakeArc',
  ]);
  const DEFAULT_RAY_LENGTH_PX = 150; // sensor.js DEFAULTS.rayLengthPx (network.js imports no sensor; a test pins it)
  const DEFAULT_ROUTE_AHEAD_PX = Object.freeze([60, 180]); // sensor.js ROUTE_AHEAD_PX (the same test pins it)

  /** The brain's sensor settings, each optional, each checked as sensor.createSensor would. */
  function checkSensor(s, net, fail) {
    if (s === undefined) return;
    if (typeof s !== 'object' || s === null || Array.isArray(s))
      fail('sensor', 'expected an object of sensor settings');
    const has = SENSOR_FIELDS.join(', ');
    for (const k of Object.keys(s)) {
      if (!SENSOR_FIELDS.includes(k)) fail(`sensor.${k}`, `no such field (a brain's sensor has ${has})`);
    }
    if (s.split !== undefined && typeof s.split !== 'boolean')
      fail('sensor.split', `expected true or false, got ${shown(s.split)}`);
    if (s.route !== undefined && typeof s.route !== 'boolean')
      fail('sensor.route', `expected true or false, got ${shown(s.route)}`);
    if (s.routeLane !== undefined && typeof s.routeLane !== 'boolean')
      fail('sensor.routeLane', `expected true or false, got ${shown(s.routeLane)}`);
    if (s.routeLane && !s.route) fail('sensor.routeLane', 'is about the route inputs: it needs "route": true');
    const gain = s.routeGain;
    if (gain !== undefined && !(typeof gain === 'number' && gain >= 1 && gain <= 8))
      fail('sensor.routeGain', `expected a number within 1..8 (1: the bearing over π), got ${shown(gain)}`);
    if (gain !== undefined && gain !== 1 && !s.route)
      fail('sensor.routeGain', 'is about the route inputs: it needs "route": true');
    checkRouteAhead(s, fail);
    if (s.speed !== undefined && typeof s.speed !== 'boolean')
      fail('sensor.speed', `expected true or false, got ${shown(s.speed)}`);
    if (s.cruise !== undefined && typeof s.cruise !== 'boolean')
      fail('sensor.cruise', `expected true or false, got ${shown(s.cruise)}`);
    if (s.emergencyBrake !== undefined && typeof s.emergencyBrake !== 'boolean')
      fail('sensor.emergencyBrake', `expected true or false, got ${shown(s.emergencyBrake)}`);
    if (s.backOut !== undefined && typeof s.backOut !== 'boolean')
      fail('sensor.backOut', `expected true or false, got ${shown(s.backOut)}`);
    if (s.backOut && !s.emergencyBrake)
      fail('sensor.backOut', 'backs out when the brakes hold the car: it needs "emergencyBrake": true');
    if (s.backOutTurn !== undefined && typeof s.backOutTurn !== 'boolean')
      fail('sensor.backOutTurn', `expected true or false, got ${shown(s.backOutTurn)}`);
    if (s.backOutTurn && !s.backOut) fail('sensor.backOutTurn', 'turns as the car backs out: it needs "backOut": true');
    if (s.brakeMemory !== undefined && typeof s.brakeMemory !== 'boolean')
      fail('sensor.brakeMemory', `expected true or false, got ${shown(s.brakeMemory)}`);
    if (s.brakeMemory && !s.emergencyBrake)
      fail('sensor.brakeMemory', 'what the car remembers is for its brakes: it needs "emergencyBrake": true');
    if (s.brakeArc !== undefined && typeof s.brakeArc !== 'boolean')
      fail('sensor.brakeArc', `expected true or false, got ${shown(s.brakeArc)}`);
    if (s.brakeArc && !s.emergencyBrake)
      fail('sensor.brakeArc', 'the arc is where the brakes look: it needs "emergencyBrake": true');
    if (s.occlude !== undefined && typeof s.occlude !== 'boolean')
      fail('sensor.occlude', `expected true or false, got ${shown(s.occlude)}`);
    if (s.occlude && !s.split) fail('sensor.occlude', 'is about split rays\' object readings: it needs "split": true');
    const perRay = s.split ? 2 : 1;
    const routeInputs = s.route ? 2 : 0; // sensor.ROUTE_AHEAD_PX: network.js imports no sensor
    const speedInputs = s.speed ? 1 : 0;
    if (s.rayCount !== undefined && s.rayCount * perRay + routeInputs + speedInputs !== net.nIn) {
      const rays = `${shown(s.rayCount)} ${s.split ? 'split rays (two readings each)' : 'rays'}`;
      const plus = (s.route ? ' and 2 route readings' : '') + (s.speed ? ' and the speed' : '');
      fail('sensor.rayCount', `${rays}${plus} cannot feed a network with ${net.nIn} inputs`);
    }
    if (s.rayLengthPx !== undefined && !(typeof s.rayLengthPx === 'number' && s.rayLengthPx > 0 && s.rayLengthPx < 1e6))
      fail('sensor.rayLengthPx', `expected a length in px above 0 and below 1e6, got ${shown(s.rayLengthPx)}`);
    const spread = s.raySpreadRad;
    if (spread !== undefined && !(typeof spread === 'number' && spread >= 0 && spread <= 2 * Math.PI))
      fail('sensor.raySpreadRad', `expected an angle within 0..2π radians, got ${shown(spread)}`);
    const focus = s.rayFocus;
    if (focus !== undefined && !(typeof focus === 'number' && focus >= 1 && focus <= 4))
      fail('sensor.rayFocus', `expected a number within 1..4 (1: an even fan), got ${shown(focus)}`);
    checkNormalisation(s, fail);
  }

  /** sensor.routeAheadPx: as many whole px (1..1000) as there are route readings, and other than the default only
   * with them. */
  function checkRouteAhead(s, fail) {
    const a = s.routeAheadPx;
    if (a === undefined) return;
    const ok = (d) => Number.isInteger(d) && d >= 1 && d <= 1000;
    if (!(Array.isArray(a) && a.length === 2 && a.every(ok)))
      fail('sensor.routeAheadPx', `expected 2 whole numbers of px within 1..1000, got ${shown(a)}`);
    const isDefault = a[0] === DEFAULT_ROUTE_AHEAD_PX[0] && a[1] === DEFAULT_ROUTE_AHEAD_PX[1];
    if (!s.route && !isDefault) fail('sensor.routeAheadPx', 'is about the route inputs: it needs "route": true');
  }

  /** Eq. 5's mu and sigma are not read from the file: a sensor normalises by half its ray length. A file that gives
   * others would be driven with readings it does not describe, so it is refused. */
  function checkNormalisation(s, fail) {
    const half = (s.rayLengthPx === undefined ? DEFAULT_RAY_LENGTH_PX : s.rayLengthPx) / 2;
    for (const k of ['mu', 'sigma'])
      if (s[k] !== undefined && s[k] !== half)
        fail(`sensor.${k}`, `expected ${half} (half of rayLengthPx: Eq. 5's normalisation), got ${shown(s[k])}`);
  }

  /** The metadata fields the page and the tools read (summaries, file names, --init). */
  function checkMeta(obj, fail) {
    const tracks = obj.tracks;
    if (tracks !== undefined && !(Array.isArray(tracks) && tracks.every((t) => typeof t === 'string')))
      fail('tracks', `expected a list of track names, got ${shown(tracks)}`);
    for (const k of ['generation', 'generations']) {
      const v = obj[k];
      if (v !== undefined && !(Number.isInteger(v) && v >= 0))
        fail(k, `expected a whole number ≥ 0, got ${shown(v)}`);
    }
    if (obj.seed !== undefined && !Number.isInteger(obj.seed))
      fail('seed', `expected a whole number, got ${shown(obj.seed)}`);
  }

  return {
    BRAIN_FORMAT,
    BRAIN_VERSION,
    SHAPES,
    SENSOR_FIELDS,
    DEFAULT_RAY_LENGTH_PX,
    DEFAULT_ROUTE_AHEAD_PX,
    BrainError,
    createNetwork,
    initGenome,
    forward,
    forwardSums,
    passSums,
    toJSON,
    fromJSON,
  };
});
