'use strict';
// The command-line flags of the brakes' options beyond the paper that need emergency braking, each alike: brakes
// that remember (sensor.brakeMemory, tests/brakememory.test.js) and brakes that look along the turn
// (sensor.brakeArc, tests/brakearc.test.js). `npm run navigate` gives them to the route-aware driver only and
// refuses a stored driver without them; `train.js` and `npm run city` write them into the brain file and give them
// to the reference controllers; without the brakes each is refused, nothing written.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const sensor = require('../sensor.js');
const network = require('../network.js');
const cli = require('../cli/flags.js');
const { refusedCli, trainWith } = require('./helpers.js');

const OPTIONS = [
  { field: 'brakeMemory', flag: 'brake-memory', stored: /meta\.sensor\.brakeMemory: expected brakes that remember/ },
  { field: 'brakeArc', flag: 'brake-arc', stored: /meta\.sensor\.brakeArc: expected brakes that look along/ },
];

for (const { field, flag, stored } of OPTIONS) {
  test(`npm run navigate -- --route-${flag}: the route-aware driver's car has it, --route-from agrees`, () => {
    const navigate = require('../cli/navigate.js');
    const on = cli.parse(navigate.SPEC, ['--route-brake', `--route-${flag}`]);
    const brakes = cli.parse(navigate.SPEC, ['--route-brake']);
    assert.equal(navigate.modesOf(on).route.sensor[field], true);
    assert.equal(navigate.modesOf(on).corridor.sensor[field], undefined, "the corridor driver: the paper's car");
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), `${flag}-`));
    const net = network.createNetwork([10, 10, 2]);
    const meta = sensor.sensorSettings(sensor.createSensor(navigate.modesOf(brakes).route.sensor));
    const brain = network.toJSON(net, new Float64Array(net.size), { sensor: meta });
    fs.writeFileSync(path.join(dir, 'route-brain-1.json'), JSON.stringify(brain));
    assert.throws(() => navigate.storedBrain('route', dir, 1, on), stored);
    assert.equal(navigate.storedBrain('route', dir, 1, on, 'route').length, net.size, 'a start may differ');
    fs.rmSync(dir, { recursive: true });
    const args = ['cli/navigate.js', `--route-${flag}`, '--out', path.join(dir, 'never')];
    refusedCli(args, new RegExp(`--route-${flag} needs --route-brake`), dir);
  });

  test(`train.js and npm run city take --${flag}; without --emergency-brake it is refused, nothing written`, () => {
    const { out, brain: b } = trainWith('--emergency-brake', `--${flag}`);
    assert.deepEqual([b.net.shape, b.meta.sensor.emergencyBrake, b.meta.sensor[field]], [[8, 10, 2], true, true]);
    fs.rmSync(out);
    const args = ['cli/train.js', `--${flag}`, '--generations', '1', '--out', out];
    refusedCli(args, new RegExp(`--${flag} needs --emergency-brake`), out);
    const city = require('../cli/city.js');
    const options = require('../cli/cityoptions.js');
    const on = cli.parse(city.SPEC, ['--emergency-brake', `--${flag}`]);
    assert.equal(options.sensorOf(on)[field], true);
    assert.deepEqual(city.referenceOptions(on).sensor, { emergencyBrake: true, [field]: true }, 'the floor too');
    assert.throws(() => options.checkOptions(cli.parse(city.SPEC, [`--${flag}`])), new RegExp(`--${flag} needs`));
  });
}
