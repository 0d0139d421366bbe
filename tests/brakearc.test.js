'use strict';
// Beyond the paper: brakes that look along the turn (sensor.js brakeArc, brakes.js arcClear). Emergency braking
// reads the two middle rays, which look straight ahead; a turning car's path bends away from them, so a block on
// its arc is seen by a side ray only, and the brakes let the car drive into it (docs/navigate.md, "Brakes that look
// along the turn"). With brakeArc the brakes also stop the car short of a block or a vehicle any ray hit in the
// ring its body sweeps along that arc.
const test = require('node:test');
const assert = require('node:assert/strict');
const car = require('../car.js');
const sensor = require('../sensor.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const brakes = require('../brakes.js');
const race = require('../city/race.js');
const storage = require('../page/storage.js');
const settings = require('../page/settings.js');
const { straightRoad, constantBrain } = require('./helpers.js');

const SPEC = car.carSpec();

/** arcClear's answer for one ray of a car steering theta that hit a block at (ahead, lat) of its centre (lat > 0:
 * to its right): the gap along the arc, or null when the hit is not in its way. */
function arcGap(theta, ahead, lat) {
  const d = Math.hypot(ahead, lat);
  const ep = {
    spec: SPEC,
    outputs: Float64Array.of(1, theta),
    sensor: { rayCount: 1 },
    dists: Float64Array.of(d),
    rayKinds: Uint8Array.of(2),
    arcAhead: new Float64Array(2),
  };
  const s = { rayCount: 1, cosRel: Float64Array.of(ahead / d), sinRel: Float64Array.of(-lat / d) }; // raycast.js
  return brakes.arcClear(ep, 0, s) === 1 ? ep.arcAhead[0] : null;
}

/** How far a car steering theta drives before its body first touches the point (ahead, lat), stepped 0.005 px
 * at a time as car.js moves it (the heading turns θ × steerRadPerStep × v / maxSpeedPx, then the car moves v);
 * null when it does not within 600 px. */
function drivenToTouch(theta, ahead, lat) {
  const v = 0.005;
  let x = 0;
  let y = 0;
  let angle = 0;
  for (let s = 0; s < 600; s += v) {
    const dx = lat - x; // the point in the world: the car starts at 0, 0 heading up the screen (−y)
    const dy = -ahead - y;
    const sin = Math.sin(angle);
    const cos = Math.cos(angle);
    const a = -(dx * sin + dy * cos);
    const l = dx * cos - dy * sin;
    if (Math.abs(a) <= SPEC.lengthPx / 2 && Math.abs(l) <= SPEC.widthPx / 2) return s;
    angle += (theta * SPEC.steerRadPerStep * v) / SPEC.maxSpeedPx;
    x -= Math.sin(angle) * v;
    y -= Math.cos(angle) * v;
  }
  return null;
}

test('arcClear: the gap along the arc is how far the car drives before its body meets the hit', () => {
  let cases = 0;
  let bySide = 0;
  for (const theta of [1, 0.6, -0.45, 0.2, 1e-6, 0]) {
    const R = theta === 0 ? Infinity : SPEC.maxSpeedPx / (Math.abs(theta) * SPEC.steerRadPerStep);
    for (const ahead of [30, 45, 60, 90, 120]) {
      for (const lat0 of [-60, -40, -25, -10, 0, 10, 20]) {
        const lat = theta < 0 ? -lat0 : lat0; // the same points mirrored for a right turn
        const truth = drivenToTouch(theta, ahead, lat);
        if (truth === null || truth < 0.05) continue; // not in the way, or touching already
        const rho = Math.hypot(ahead, R - Math.abs(lat) * (lat0 < 0 ? 1 : -1)); // from the arc's centre
        if (Math.abs(rho - (R - SPEC.widthPx / 2)) < 1) continue; // on the inner edge, where a drive's step decides
        cases++;
        if (rho < Math.hypot(R - SPEC.widthPx / 2, SPEC.lengthPx / 2)) bySide++; // the inner side meets it
        const gap = arcGap(theta, ahead, lat);
        const where = `θ ${theta}, hit at ${ahead}, ${lat}`;
        assert.ok(gap !== null, `${where}: in the way (the body touches it after ${truth})`);
        assert.ok(Math.abs(gap - truth) < 0.05, `${where}: ${gap} px against ${truth}`);
      }
    }
  }
  assert.ok(cases >= 70, `${cases} hits in the way, at every steering`);
  assert.ok(bySide >= 2, `${bySide} of them met by the inner side, not the front`);
});

test('arcClear: a hit beside the ring the body sweeps is not in the way; borders are not looked at', () => {
  for (const theta of [1, -0.6, 0]) {
    const R = theta === 0 ? Infinity : SPEC.maxSpeedPx / (Math.abs(theta) * SPEC.steerRadPerStep);
    const toward = theta > 0 ? -1 : 1; // the arc's centre: left of the car for θ > 0
    for (const phi of [0.6, 1.2]) {
      // on the radial line at angle phi round the arc's centre, just outside the ring (beyond its margin)
      const out = theta === 0 ? null : R + Math.hypot(R + 15, 25) - R + 1.6;
      const inner = theta === 0 ? null : R - 15 - 1.6;
      for (const rho of theta === 0 ? [] : [out, inner]) {
        const ahead = rho * Math.sin(phi);
        const lat = toward * (R - rho * Math.cos(phi));
        assert.equal(drivenToTouch(theta, ahead, lat), null, `θ ${theta}: the body misses ${ahead}, ${lat}`);
        assert.equal(arcGap(theta, ahead, lat), null, `θ ${theta}, radius ${rho}`);
      }
    }
    if (theta === 0) for (const lat of [16.6, -16.6]) assert.equal(arcGap(0, 80, lat), null, 'beside the strip');
  }
  const ep = {
    spec: SPEC,
    outputs: Float64Array.of(1, 0),
    sensor: { rayCount: 1 },
    dists: Float64Array.of(60),
    rayKinds: Uint8Array.of(1),
    arcAhead: new Float64Array(2),
  };
  const s = { rayCount: 1, cosRel: Float64Array.of(1), sinRel: Float64Array.of(0) };
  assert.equal(brakes.arcClear(ep, 0, s), 0, 'a border straight ahead is the middle rays\' and the driver\'s');
  ep.rayKinds[0] = 3;
  assert.equal(brakes.arcClear(ep, 0, s), 1, 'a vehicle is looked at');
  assert.ok(Math.abs(ep.arcAhead[0] - 35) < 1e-9, `60 px ahead of the centre is 35 px ahead of the front`);
});

/** One car on a road 800 px wide at full throttle, steering tanh(steerBias), with one 30 × 20 px block at x, y,
 * for 300 steps or until it ends. */
function circle(steerBias, x, y, opts) {
  const points = [
    [0, 0],
    [0, -2000],
  ];
  const rd = straightRoad({ roads: [{ points, width: 800, lanes: 1 }], obstacles: [{ x, y, w: 30, h: 20 }] });
  const s = sensor.createSensor(opts);
  const ep = simulation.createEpisode(rd, { count: 1, sensor: s, dropoutP: 0, stallSteps: 1e6 });
  simulation.resetEpisode(ep, constantBrain(3, steerBias));
  const speeds = [];
  for (let t = 0; t < 300 && ep.running > 0; t++) {
    simulation.stepEpisode(ep);
    speeds.push(ep.cars.speed[0]);
  }
  return { ep, speeds, status: car.statusName(ep.status[0]) };
}

/** Where a block stands on the arc of a car steering tanh(steerBias) from the road's start (0, −200), at angle
 * phi round the arc's centre and off px outside the arc its centre drives (− inside). */
function onTheArc(steerBias, phiDeg, off) {
  const R = SPEC.maxSpeedPx / (Math.tanh(steerBias) * SPEC.steerRadPerStep);
  const phi = (phiDeg * Math.PI) / 180;
  return [-R + (R + off) * Math.cos(phi), -200 - (R + off) * Math.sin(phi)];
}

const BRAKES = { emergencyBrake: true };
const ARC = { emergencyBrake: true, brakeArc: true };

test('a block on the arc of a turning car: the brakes alone let it hit the block; looking along the turn, not', () => {
  const [x, y] = onTheArc(1.5, 45, -20); // on a circle of radius 66 px, its centre 20 px inside the car's path
  assert.equal(circle(1.5, x, y, {}).status, 'crashed', 'no brakes');
  const braked = circle(1.5, x, y, BRAKES);
  assert.equal(braked.status, 'crashed', 'the middle rays alone');
  assert.ok(braked.speeds[braked.speeds.length - 1] > 1, 'at speed');
  const { ep, status, speeds } = circle(1.5, x, y, ARC);
  assert.equal(status, 'running');
  assert.ok(speeds[speeds.length - 1] < 0.01 && speeds.every((v) => v >= 0), 'braked to a stop, not into reverse');
  const block = ep.world.road.obstacles[0].poly;
  const k = ep.cars.corners;
  let near = Infinity;
  for (let c = 0; c < 8; c += 2) {
    for (let b = 0; b < 8; b += 2) near = Math.min(near, Math.hypot(k[c] - block[b], k[c + 1] - block[b + 1]));
  }
  assert.ok(near < 40, `it stopped near the block (a corner ${near.toFixed(1)} px from one of the block's)`);
});

test("a block clear of a turning car's ring is not braked for: the drive is the brakes' alone, to the bit", () => {
  for (const [bias, phi, off] of [
    [1.5, 60, 45],
    [1.5, 90, -50],
    [0.6, 60, 40],
    [-0.6, 45, 45],
  ]) {
    const [x, y] = bias < 0 ? onTheArc(-bias, phi, off).map((v, k) => (k === 0 ? -v : v)) : onTheArc(bias, phi, off);
    const a = circle(bias, x, y, BRAKES);
    const b = circle(bias, x, y, ARC);
    assert.equal(b.status, a.status, `${bias}, ${phi}°, ${off} px`);
    assert.deepEqual(b.speeds, a.speeds, `${bias}, ${phi}°, ${off} px`);
    assert.deepEqual([b.ep.cars.x[0], b.ep.cars.y[0]], [a.ep.cars.x[0], a.ep.cars.y[0]]);
    assert.ok(Math.max(...b.speeds) > 2.9, 'at top speed');
  }
});

test('brakeArc: the sensor, the brain file, the page and a race carry it; it needs emergency braking', () => {
  assert.throws(() => sensor.createSensor({ brakeArc: 1 }), /sensor\.brakeArc must be true or false, got 1/);
  assert.throws(() => sensor.createSensor({ brakeArc: true }), /sensor\.brakeArc needs sensor\.emergencyBrake/);
  const s = sensor.createSensor(ARC);
  assert.equal(s.inputs, 8, 'no input more: the same [8-10-2]');
  assert.equal(sensor.sensorSettings(sensor.createSensor(BRAKES)).brakeArc, undefined, "the brakes' files kept");
  const net = network.createNetwork('8-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  assert.equal(file.sensor.brakeArc, true);
  const back = network.fromJSON(file, 'm.json');
  assert.equal(sensor.createSensor(sensor.settingsOf(back.meta.sensor, 8)).brakeArc, true);
  const withSensor = (extra) => Object.assign({}, file, { sensor: Object.assign({}, file.sensor, extra) });
  assert.throws(() => network.fromJSON(withSensor({ brakeArc: 'yes' }), 'b.json'), /b\.json: sensor\.brakeArc/);
  assert.throws(
    () => network.fromJSON(withSensor({ emergencyBrake: false }), 'c.json'),
    /c\.json: sensor\.brakeArc: the arc is where the brakes look/,
  );
  const page = Object.assign({}, settings.DEFAULT_SETTINGS, { emergencyBrake: true });
  assert.match(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(page)), /\(Brakes look: along the turn\)/);
  const arc = settings.check(Object.assign({}, page, { brakeArc: true }));
  assert.equal(settings.sensorOf(arc).brakeArc, true, "the page's setting");
  assert.equal(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(arc)), '', 'the page takes such a brain');
  assert.throws(() => settings.check(Object.assign({}, settings.DEFAULT_SETTINGS, { brakeArc: true })), /needs/);
  const fan = { raySpreadRad: s.raySpreadRad, rayFocus: 1, emergencyBrake: true, brakeArc: true };
  assert.deepEqual(race.fanOf(file.sensor), fan, "a racer's own sensor brakes so too");
});

test('the arc brakes train the same genomes with one thread and two workers, and change the scores', async () => {
  const nodeio = require('../cli/nodeio.js');
  const { optionTrainsAlike } = require('./helpers.js');
  const roads = [nodeio.loadTrack('obstacles'), nodeio.loadTrack('helsinki-r5-open')];
  await optionTrainsAlike(roads, { route: true, emergencyBrake: true, backOut: true }, { brakeArc: true });
});
