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
const ROUTE_AHEAD = Object.freeze({
  name: 'route-ahead',
  type: 'string',
  def: sensor.ROUTE_AHEAD_PX.join(','),
  help: 'beyond the paper, with --route-inputs: how far ahead each route reading looks, px, NEAR,FAR (routeAheadPx)',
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
const BACK_OUT_TURN = Object.freeze({
  name: 'back-out-turn',
  type: 'bool',
  help: "beyond the paper, with --back-out: it backs out turning, its nose swung the way its driver steers " +
    '(sensor.js backOutTurn)',
});
const BRAKE_MEMORY = Object.freeze({
  name: 'brake-memory',
  type: 'bool',
  help: 'beyond the paper, with --emergency-brake: the brakes remember the blocks the rays saw (sensor.js brakeMemory)',
});
const BRAKE_ARC = Object.freeze({
  name: 'brake-arc',
  type: 'bool',
  help: 'beyond the paper, with --emergency-brake: the brakes look along the arc the car turns on (sensor.js brakeArc)',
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

/** The px list of a --route-ahead value ('30,120'), or a cli.UsageError. */
function routeAhead(text) {
  const parts = String(text).split(',');
  const px = parts.map((t) => (/^\s*\d+\s*$/.test(t) ? Number(t) : NaN));
  const n = sensor.ROUTE_AHEAD_PX.length;
  const say = `--route-ahead: expected ${n} whole numbers of px 1..1000 (NEAR,FAR), got ${text}`;
  if (px.length !== n || !px.every((d) => d >= 1 && d <= 1000)) throw new cli.UsageError(say);
  return px;
}

/** Refuses (a cli.UsageError) a flag that needs another one not given: --route-lane, --route-gain and
 * --route-ahead need --route-inputs, --back-out, --brake-memory and --brake-arc need --emergency-brake, --back-out-turn
 * needs --back-out. */
function checkNeeds(a) {
  const route = !!a['route-inputs'];
  if (a['route-lane'] && !route)
    throw new cli.UsageError('--route-lane needs --route-inputs (it says where the route inputs point)');
  if (a['route-gain'] !== 1 && !route)
    throw new cli.UsageError('--route-gain needs --route-inputs (it scales the route readings)');
  if (!sensor.sameAhead(routeAhead(a['route-ahead']), sensor.ROUTE_AHEAD_PX) && !route)
    throw new cli.UsageError('--route-ahead needs --route-inputs (it says where the route readings look)');
  if (a['back-out'] && !a['emergency-brake'])
    throw new cli.UsageError('--back-out needs --emergency-brake (the car backs out when its brakes hold it)');
  if (a['back-out-turn'] && !a['back-out'])
    throw new cli.UsageError('--back-out-turn needs --back-out (it turns as the car backs out)');
  if (a['brake-memory'] && !a['emergency-brake'])
    throw new cli.UsageError('--brake-memory needs --emergency-brake (what the car remembers is for its brakes)');
  if (a['brake-arc'] && !a['emergency-brake'])
    throw new cli.UsageError('--brake-arc needs --emergency-brake (the arc is where the brakes look)');
}

module.exports = {
  ROUTE_GAIN,
  ROUTE_AHEAD,
  CRUISE,
  EMERGENCY_BRAKE,
  BACK_OUT,
  BACK_OUT_TURN,
  BRAKE_MEMORY,
  BRAKE_ARC,
  RAY_FOCUS,
  routeAhead,
  checkNeeds,
};
