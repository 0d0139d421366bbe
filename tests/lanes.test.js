'use strict';
// Beyond the paper: the car's own lane on a city corridor's two-way streets — route inputs that point at it
// (sensor.js routeLane), and the lane rule of training (episode.js laneRule, simulation.js wrongHalf).
const test = require('node:test');
const assert = require('node:assert/strict');
const road = require('../road.js');
const car = require('../car.js');
const network = require('../network.js');
const simulation = require('../simulation.js');
const { PLUS_MAP, cityPlus } = require('./helpers.js');

/** Violation steps of a parked car placed x px right of the south arm's centre line (the route runs north up it),
 * its route progress at `progress` px, after one step, with the lane rule on or off. */
function violationsAt(rd, x, progress, laneRule) {
  const ep = simulation.createEpisode(rd, { count: 1, net: network.createNetwork('8-10-2'), laneRule });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size));
  const s = rd.startAlong + progress;
  car.placeCar(ep.cars, 0, x, rd.path.y[0] - s, 0, ep.spec); // the south arm runs up from y = path.y[0]
  ep.progress[0] = progress;
  simulation.stepEpisode(ep);
  assert.equal(ep.status[0], simulation.STATUS.RUNNING);
  return ep.violations[0];
}

test('the lane rule: on a two-way street a body over the centre line is a violation, in its lane it is not', () => {
  const rd = road.buildRoad(PLUS_MAP, 'plus.json'); // two-way arms 120 px wide: the car's lane at +30 px
  assert.equal(violationsAt(rd, 30, 0, true), 0, 'in its lane');
  assert.equal(violationsAt(rd, 16, 0, true), 0, 'its left side just right of the centre line (the car is 30 px wide)');
  assert.equal(violationsAt(rd, 14, 0, true), 1, 'its left side over the centre line');
  assert.equal(violationsAt(rd, -30, 0, true), 1, 'in the oncoming lane');
  assert.equal(violationsAt(rd, -30, 0, false), 0, 'off by default: the paper counts only the borders');
  // no rule in the junction at the centre of the plus, where a turn may cross the other lane
  const zone = rd.city.zones[0];
  const inZone = (zone[0] + zone[1]) / 2 - rd.startAlong;
  assert.equal(violationsAt(rd, -30, inZone, true), 0, 'in the junction zone');
  assert.equal(violationsAt(rd, -30, zone[0] - rd.startAlong - 50, true), 1, 'just before it');
  // a one-way street has no oncoming half; nor do circuits and open streets get the rule
  const oneway = road.buildRoad(cityPlus({ route: { from: 0, to: 2 } }), 'oneway.json');
  const ep = simulation.createEpisode(oneway, { count: 1, laneRule: true });
  assert.equal(oneway.routeLanePx.every((o) => o === 0), true);
  assert.equal(ep.laneRule, true, 'a corridor route');
  const open = road.buildRoad(Object.assign({}, PLUS_MAP, { route: { from: 3, to: 1, open: true } }), 'open.json');
  assert.equal(simulation.createEpisode(open, { count: 1, laneRule: true }).laneRule, false, 'open streets');
});
