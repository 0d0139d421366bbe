'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const simulation = require('../simulation.js');
const adversary = require('../adversary.js');
const metrics = require('../eval/metrics.js');
const nodeio = require('../cli/nodeio.js');
const { straightRoad } = require('./helpers.js');

/** A 2-lane straight road (lanes at x = −30 and +30) with one adversary ahead in lane `advLane`;
 * the car (driven by KEYS) starts in lane `carLane` and drives straight at full throttle. */
function run(behaviour, level, advLane, carLane, steps, throttle) {
  const rd = straightRoad({
    roads: [
      {
        points: [
          [0, 0],
          [0, -4000],
        ],
        width: 120,
        lanes: 2,
      },
    ],
    start: { along: 100, lane: carLane },
    traffic: [{ along: 400, lane: advLane, speed: 1, behaviour, level }],
  });
  const ep = simulation.createEpisode(rd, { count: 1, maxSteps: 5000 });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  ep.overrideIndex = 0;
  ep.override[0] = throttle === undefined ? 1 : throttle;
  ep.override[1] = 0;
  const trace = [];
  for (let s = 0; s < steps && ep.running; s++) {
    simulation.stepEpisode(ep);
    trace.push({
      offset: ep.adversaries.offset[0],
      speed: ep.adversaries.speed[0],
      carY: ep.cars.y[0],
      advY: ep.adversaries.y[0],
    });
  }
  return { ep, trace, a: ep.adversaries };
}

test(
  'sudden braking: an adversary brakes to a stop when the car comes up behind it in its lane, not when ' +
    'it stays back',
  () => {
  const near = run('brake', 2, 0, 0, 200);
  assert.equal(near.a.triggered[0], 1);
  assert.ok(
    near.trace.some((t) => t.speed === 0),
    'it stopped',
  );
  const idle = run('brake', 2, 0, 0, 200, 0); // the car does not move: 300 px behind all along
  assert.equal(idle.a.triggered[0], 0);
  assert.ok(idle.trace.every((t) => t.speed === 1));
  const otherLane = run('brake', 2, 1, 0, 150);
  assert.equal(otherLane.a.triggered[0], 0, 'a car in the other lane is no reason to brake');
});

test('cut-in: an adversary swings into the path of a car coming up in the other lane, faster at a higher level', () => {
  const l1 = run('cut-in', 1, 1, 0, 170);
  const l3 = run('cut-in', 3, 1, 0, 170);
  assert.equal(l1.a.triggered[0], 1);
  const moved = (r) => Math.max(...r.trace.map((t) => Math.abs(t.offset - 30)));
  assert.ok(moved(l3) > moved(l1), `level 3 moved ${moved(l3).toFixed(1)} px, level 1 ${moved(l1).toFixed(1)} px`);
  assert.ok(
    l3.trace.some((t) => t.offset < 10),
    "at level 3 it reaches the car's lane",
  );
  const same = run('cut-in', 3, 0, 0, 120);
  assert.equal(same.a.triggered[0], 0, 'a car already in its lane is not cut in on');
});

test('blocking: an adversary moves across to stay in front of a car behind it', () => {
  const r = run('block', 2, 1, 0, 150);
  assert.equal(r.a.triggered[0], 1);
  assert.ok(r.trace[r.trace.length - 1].offset < 30 - 10, `offset ${r.trace[r.trace.length - 1].offset}`);
});

test("swerving: an adversary sways across its lane within its level's amplitude, whatever the car does", () => {
  for (const level of [1, 3]) {
    const r = run('swerve', level, 1, 0, 300, 0);
    const offs = r.trace.map((t) => t.offset - 30);
    const amp = adversary.DEFAULTS.swerveAmplitudePx[level - 1];
    assert.ok(
      Math.max(...offs) > 0.8 * amp && Math.min(...offs) < -0.8 * amp,
      `level ${level}: ${Math.min(...offs).toFixed(1)} … ${Math.max(...offs).toFixed(1)}`,
    );
    assert.ok(offs.every((o) => Math.abs(o) <= amp + 1e-9));
  }
});

test('each car meets its own adversaries: one car provoking them changes nothing for another', () => {
  const rd = nodeio.loadTrack('helsinki-r1-a3');
  assert.equal(rd.traffic.filter((t) => t.behaviour).length, 2);
  const genome = (accel) => {
    const g = new Float64Array(112);
    g[110] = accel;
    return g;
  };
  const together = simulation.createEpisode(rd, { count: 2 });
  const both = new Float64Array(224);
  both.set(genome(3), 0);
  both.set(genome(0.5), 112);
  simulation.resetEpisode(together, both, [0, 1]);
  simulation.runEpisode(together);
  const alone = simulation.createEpisode(rd, { count: 1 });
  simulation.resetEpisode(alone, genome(0.5), [1]);
  simulation.runEpisode(alone);
  assert.deepEqual(
    [together.steps[1], together.status[1], together.progress[1]],
    [alone.steps[0], alone.status[0], alone.progress[0]],
  );
});

test('the metrics keep collision avoidance against adversaries apart from obstacles and passive traffic', () => {
  const rd = straightRoad({
    roads: [
      {
        points: [
          [0, 0],
          [0, -4000],
        ],
        width: 120,
        lanes: 2,
      },
    ],
    start: { along: 100, lane: 0 },
    obstacles: [{ along: 1400, offsetPx: 30, w: 30, h: 30 }],
    traffic: [
      { along: 600, lane: 0, speed: 1, behaviour: 'brake', level: 3 },
      { along: 2600, lane: 1, speed: 0.5 },
    ],
  });
  const ep = simulation.createEpisode(rd, { count: 1, maxSteps: 3000 });
  simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
  ep.overrideIndex = 0;
  ep.override[0] = 1;
  ep.override[1] = 0; // straight on in lane 0: into the braking adversary
  const m = metrics.runAndMeasure(ep)[0];
  assert.equal(m.status, 'crashed');
  assert.deepEqual([m.advEncounters, m.advAvoided], [1, 0], 'the crash was into the adversary');
  assert.equal(m.encounters, 0, 'the obstacle and the passive car further on were never reached');
  const s = metrics.summarize([m]);
  assert.equal(s.adversaryAvoidance, 0);
  assert.equal(s.collisionAvoidance, null);
});
