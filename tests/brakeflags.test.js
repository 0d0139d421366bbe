'use strict';
// The command-line flags of the brakes' options beyond the paper that need another option, each alike: brakes
// that remember (sensor.brakeMemory, tests/brakememory.test.js) and brakes that look along the turn
// (sensor.brakeArc, tests/brakearc.test.js), which need emergency braking, and backing out turning
// (sensor.backOutTurn, tests/backoutturn.test.js), which needs backing out. `npm run navigate` gives them to the
// route-aware driver only and refuses a stored driver without them; `train.js` and `npm run city` write them into
// the brain file and give them to the reference controllers; without what each needs it is refused, nothing written.
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const sensor = require('../sensor.js');
const network = require('../network.js');
const cli = require('../cli/flags.js');
const { refusedCli, trainWith } = require('./helpers.js');

// also: the flags (and sensor fields) each needs beside emergency braking; needs: the one its refusal names
const OPTIONS = [
  { field: 'brakeMemory', flag: 'brake-memory', stored: /meta\.sensor\.brakeMemory: expected brakes that remember/ },
  { field: 'brakeArc', flag: 'brake-arc', stored: /meta\.sensor\.brakeArc: expected brakes that look along/ },
  {
    field: 'backOutTurn',
    flag: 'back-out-turn',
    stored: /meta\.sensor\.backOutTurn: expected a car that backs out turning/,
    also: { 'back-out': 'backOut' },
  },
].map((o) => Object.assign({ also: {} }, o, { needs: o.also ? Object.keys(o.also)[0] : 'emergency-brake' }));

for (const { field, flag, stored, also, needs } of OPTIONS) {
  const others = Object.keys(also).map((f) => `--${f}`);
  const navNeeds = needs === 'emergency-brake' ? 'brake' : needs;
  test(`npm run navigate -- --route-${flag}: the route-aware driver's car has it, --route-from agrees`, () => {
    const navigate = require('../cli/navigate.js');
    const base = ['--route-brake', ...others.map((f) => f.replace('--', '--route-'))];
    const on = cli.parse(navigate.SPEC, [...base, `--route-${flag}`]);
    const brakes = cli.parse(navigate.SPEC, base);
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
    const bare = needs === 'emergency-brake' ? [] : ['--route-brake'];
    const args = ['cli/navigate.js', ...bare, `--route-${flag}`, '--out', path.join(dir, 'never')];
    refusedCli(args, new RegExp(`--route-${flag} needs --route-${navNeeds}`), dir);
  });

  test(`train.js and npm run city take --${flag}; without --${needs} it is refused, nothing written`, () => {
    const { out, brain: b } = trainWith('--emergency-brake', ...others, `--${flag}`);
    assert.deepEqual([b.net.shape, b.meta.sensor.emergencyBrake, b.meta.sensor[field]], [[8, 10, 2], true, true]);
    fs.rmSync(out);
    const bare = needs === 'emergency-brake' ? [] : ['--emergency-brake'];
    const args = ['cli/train.js', ...bare, `--${flag}`, '--generations', '1', '--out', out];
    refusedCli(args, new RegExp(`--${flag} needs --${needs}`), out);
    const city = require('../cli/city.js');
    const options = require('../cli/cityoptions.js');
    const on = cli.parse(city.SPEC, ['--emergency-brake', ...others, `--${flag}`]);
    assert.equal(options.sensorOf(on)[field], true);
    const floor = Object.assign({ emergencyBrake: true }, ...Object.values(also).map((f) => ({ [f]: true })));
    assert.deepEqual(city.referenceOptions(on).sensor, Object.assign(floor, { [field]: true }), 'the floor too');
    const alone = cli.parse(city.SPEC, [...bare, `--${flag}`]);
    assert.throws(() => options.checkOptions(alone), new RegExp(`--${flag} needs --${needs}`));
  });
}
