'use strict';
// Beyond the paper: brakes that remember (sensor.js brakeMemory, brakes.js rememberBlocks). Emergency braking
// reads the two middle rays, 25.7° apart: a block whose corner juts into the car's way is seen by one of them only
// while far off, and slips between them as the car nears it, so the brakes let go and the car drives into its
// corner (docs/navigate.md, "Brakes that remember"). With brakeMemory the points a ray hit on a block in the car's
// way are kept where they are on the map, and the brakes stop the car short of them.
const test = require('node:test');
const assert = require('node:assert/strict');
const car = require('../car.js');
const sensor = require('../sensor.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const storage = require('../page/storage.js');
const settings = require('../page/settings.js');
const { straightRoad, constantBrain } = require('./helpers.js');

/** A 30 px wide block 600 px up the 1-lane road, its centre offsetPx right of the car's line; the car's body is
 * 30 px wide, so a block at 28 juts 2 px into its way, one at 30 touches its side, one at 36 is clear of it. */
const road = (offsetPx) => straightRoad({ obstacles: [{ along: 600, w: 30, h: 20, offsetPx }] });

/** One car on rd at full throttle, straight ahead, for 400 steps or until it ends. */
function drive(rd, opts) {
  const s = sensor.createSensor(opts);
  const ep = simulation.createEpisode(rd, { count: 1, sensor: s, dropoutP: 0, stallSteps: 1e6 });
  simulation.resetEpisode(ep, constantBrain(3, 0));
  const speeds = [];
  for (let t = 0; t < 400 && ep.running > 0; t++) {
    simulation.stepEpisode(ep);
    speeds.push(ep.cars.speed[0]);
  }
  const gap = 590 - (-ep.cars.y[0] + ep.spec.lengthPx / 2); // the car's front to the block's near face
  return { ep, speeds, gap, status: car.statusName(ep.status[0]) };
}

const BRAKES = { emergencyBrake: true };
const MEMORY = { emergencyBrake: true, brakeMemory: true };

test('a block whose corner slips between the middle rays: the brakes let go, the car hits it; remembered, not', () => {
  for (const offset of [26, 28, 30]) {
    assert.equal(drive(road(offset), {}).status, 'crashed', `no brakes, offset ${offset}`);
    const braked = drive(road(offset), BRAKES);
    assert.equal(braked.status, 'crashed', `the brakes alone, offset ${offset}`);
    const { status, gap, speeds } = drive(road(offset), MEMORY);
    assert.equal(status, 'running', `remembered, offset ${offset}`);
    assert.ok(gap > 4.9 && gap < 5.1, `stopped ${gap} px short of the block's face`);
    assert.ok(speeds[speeds.length - 1] < 0.01 && speeds.every((v) => v >= 0), 'braked to a stop, not into reverse');
  }
});

test('a block clear of the car\'s way is not remembered: the drive is that of the brakes alone, to the bit', () => {
  for (const offset of [36, 40, -40]) {
    const a = drive(road(offset), BRAKES);
    const b = drive(road(offset), MEMORY);
    assert.equal(b.status, 'running');
    assert.deepEqual(b.speeds, a.speeds, `offset ${offset}`);
    assert.deepEqual([b.ep.cars.x[0], b.ep.cars.y[0]], [a.ep.cars.x[0], a.ep.cars.y[0]]);
    assert.ok(Math.max(...b.speeds) > 2.9);
  }
});

test('a car that starts again forgets what it saw', () => {
  const { ep } = drive(road(28), MEMORY);
  assert.ok(ep.memoryAt.some((t) => t > 0), 'it kept points');
  simulation.resetEpisode(ep, constantBrain(3, 0));
  assert.ok(ep.memoryAt.every((t) => t === -Infinity));
});

test('brakeMemory: the sensor, the brain file and the page check it; it needs emergency braking', () => {
  assert.throws(() => sensor.createSensor({ brakeMemory: 1 }), /sensor\.brakeMemory must be true or false, got 1/);
  assert.throws(() => sensor.createSensor({ brakeMemory: true }), /sensor\.brakeMemory needs sensor\.emergencyBrake/);
  const s = sensor.createSensor(MEMORY);
  assert.equal(s.inputs, 8, 'no input more: the same [8-10-2]');
  assert.equal(sensor.sensorSettings(sensor.createSensor(BRAKES)).brakeMemory, undefined, "the brakes' files kept");
  const net = network.createNetwork('8-10-2');
  const file = network.toJSON(net, new Float64Array(net.size), { sensor: sensor.sensorSettings(s) });
  assert.equal(file.sensor.brakeMemory, true);
  const back = network.fromJSON(file, 'm.json');
  assert.equal(sensor.createSensor(sensor.settingsOf(back.meta.sensor, 8)).brakeMemory, true);
  const withSensor = (extra) => Object.assign({}, file, { sensor: Object.assign({}, file.sensor, extra) });
  assert.throws(() => network.fromJSON(withSensor({ brakeMemory: 'yes' }), 'b.json'), /b\.json: sensor\.brakeMemory/);
  assert.throws(
    () => network.fromJSON(withSensor({ emergencyBrake: false }), 'c.json'),
    /c\.json: sensor\.brakeMemory: what the car remembers is for its brakes/,
  );
  const brakes = Object.assign({}, settings.DEFAULT_SETTINGS, { emergencyBrake: true });
  assert.match(storage.incompatibility(back, [8, 10, 2], settings.sensorOf(brakes)), /which the page does not offer/);
});
