/* cli/carflags.js — the flags of the car and its sensor that `npm run train` (cli/trainoptions.js) and
 * `npm run city` (cli/cityoptions.js) share, one definition each, and the combinations both refuse. Beyond the
 * paper and off by default but --ray-focus 1, the even fan. Node-only.
 */
'use strict';
const cli = require('./flags.js');
const sensor = require('../sensor.js');

const ROUTE_GAIN = Object.freeze({
  name: 'route-gain',
  type: 'number',
  def: 1,
  min: 1,
  max: 8,
  help: 'beyond the paper, with --route-inputs: each reads G × the bearing over π, clamped to ±1 (routeGain)',
});
const CRUISE = Object.freeze({
  name: 'cruise',
  type: 'bool',
  help: "beyond the paper: the network's a is a target speed, a × top speed, which the car holds (sensor.js cruise)",
});
const EMERGENCY_BRAKE = Object.freeze({
  name: 'emergency-brake',
  type: 'bool',
  help: 'beyond the paper: the car brakes for what its middle rays see, whoever drives (sensor.js emergencyBrake)',
});
const BACK_OUT = Object.freeze({
  name: 'back-out',
  type: 'bool',
  help: 'beyond the paper, with --emergency-brake: a car its brakes hold at a stop backs out (sensor.js backOut)',
});
const RAY_FOCUS = Object.freeze({
  name: 'ray-focus',
  type: 'number',
  def: sensor.DEFAULTS.rayFocus,
  min: 1,
  max: 4,
  help:
    'beyond the paper: how the rays crowd to the heading ' +
    '(1 an even fan; 1.5: the middle two at ±4.9° of 180°; sensor.js rayFocus)',
});

/** Refuses (a cli.UsageError) a flag that needs another one not given: --route-lane and --route-gain need
 * --route-inputs, --back-out needs --emergency-brake. */
function checkNeeds(a) {
  const route = !!a['route-inputs'];
  if (a['route-lane'] && !route)
    throw new cli.UsageError('--route-lane needs --route-inputs (it says where the route inputs point)');
  if (a['route-gain'] !== 1 && !route)
    throw new cli.UsageError('--route-gain needs --route-inputs (it scales the route readings)');
  if (a['back-out'] && !a['emergency-brake'])
    throw new cli.UsageError('--back-out needs --emergency-brake (the car backs out when its brakes hold it)');
}

module.exports = { ROUTE_GAIN, CRUISE, EMERGENCY_BRAKE, BACK_OUT, RAY_FOCUS, checkNeeds };
