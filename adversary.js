/* adversary.js — adversarial AI vehicles (Phase 3): traffic that reacts to the car it drives
 * against — cutting in, braking suddenly, blocking the lane, swerving — at a difficulty level.
 * Owns: per-car adversary state (every car of a population meets its own copy of each adversary,
 * so what one car provokes never touches another, and results do not depend on how the cars are
 * split over workers), the behaviours, and the corners the sensor and collision read (placed on
 * their lanes as traffic.js places its cars). Must not import anything but traffic and car; never
 * touches the browser. Deterministic: a behaviour is a
 * function of the adversary's and its car's state (the route's seed chose the behaviours).
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('adversary', [
  'traffic',
  'car',
], function (traffic, car) {
  'use strict';

  // yield is not an adversary: traffic that brakes for its car (city/cityroutes.js, a route's -y), per car as these are
  const BEHAVIOURS = Object.freeze({ 'cut-in': 1, brake: 2, block: 3, swerve: 4, yield: 5 });

  /** Per level (1, 2, 3): how near, how fast, how far. Units px and px/step. */
  const DEFAULTS = Object.freeze({
    // cut-in: the car this near behind (or beside) and in another lane → swing into its path
    cutInReachPx: [100, 150, 200],
    cutInRatePx: [0.4, 0.8, 1.2], // lateral px per step of a cut-in or a block
    brakeReachPx: [90, 120, 160], // brake: the car this near behind in the same lane → brake hard
    brakeDecel: [0.08, 0.15, 0.25], // px/step² while braking
    brakeHoldSteps: 60, // steps held at a stop before driving on
    brakeCooldownSteps: 240, // steps before the next brake check
    blockReachPx: [150, 220, 300], // block: keep in front of the car while it is this near behind
    swerveAmplitudePx: [6, 12, 18], // swerve: lateral sway around the lane
    swerveRadPerStep: [0.03, 0.05, 0.07],
    recoverRate: 0.3, // px/step back to the lane (or px/step² back to speed) when not provoked
    // yield (beyond the paper, opt-in): the car in its path ahead, nearer than this many px of clear road plus
    // yieldHeadwaySteps at its own speed → brake at yieldDecel; otherwise back to its speed at recoverAccel
    yieldGapPx: 20,
    yieldHeadwaySteps: 25,
    yieldDecel: 0.25, // px/step²: the car's own full braking (car.js: accel 0.2 plus friction 0.05)
    recoverAccel: 0.05,
  });

  function createAdversaries(rd, carSpec, count) {
    const specs = rd.traffic.filter((s) => s.behaviour);
    const per = specs.length;
    const n = count * per;
    const a = {
      per,
      count: n,
      cars: count,
      specs,
      widthPx: carSpec.widthPx,
      lengthPx: carSpec.lengthPx,
      radius: Math.hypot(carSpec.widthPx, carSpec.lengthPx) / 2,
      behaviour: Uint8Array.from(specs, (s) => BEHAVIOURS[s.behaviour]),
      level: Uint8Array.from(specs, (s) => s.level || 1),
      paths: specs.map((s) => s.path || rd.path),
      loop: Uint8Array.from(specs, (s) => (s.loop ? 1 : 0)),
      along: new Float64Array(n),
      speed: new Float64Array(n),
      offset: new Float64Array(n),
      hint: new Int32Array(n),
      timer: new Int32Array(n),
      x: new Float64Array(n),
      y: new Float64Array(n),
      angle: new Float64Array(n),
      tx: new Float64Array(n),
      ty: new Float64Array(n),
      w: new Float64Array(n),
      corners: new Float64Array(n * 8),
      triggered: new Uint8Array(n), // triggered: the behaviour fired at least once this episode
      restarted: new Uint8Array(n), // 1: it started its path again this step (traffic.js updateGhosts)
      anyRestart: 0,
      tmp: new Float64Array(5),
      time: 0,
    };
    resetAdversaries(a);
    return a;
  }

  function place(a, k, j) {
    traffic.placeOnPath(a, k, a.paths[j]);
  }

  function resetAdversaries(a) {
    a.time = 0;
    a.restarted.fill(0);
    a.anyRestart = 0;
    for (let i = 0; i < a.cars; i++) {
      for (let j = 0; j < a.per; j++) {
        const k = i * a.per + j;
        const s = a.specs[j];
        a.along[k] = s.along;
        a.speed[k] = s.speed;
        a.offset[k] = s.offsetPx;
        a.hint[k] = 0;
        a.timer[k] = 0;
        a.triggered[k] = 0;
        place(a, k, j);
      }
    }
  }

  const toward = (v, target, rate) => (v < target - rate ? v + rate : v > target + rate ? v - rate : target);

  /** One behaviour step of adversary k (spec j) against car i (the cars' arrays and an index, not doubles: a
   * double passed to a call that is not inlined is boxed on the heap, and this one is not: 64 bytes a car-step). */
  function behave(a, k, j, cars, i) {
    const cx = cars.x[i];
    const cy = cars.y[i];
    const s = a.specs[j];
    const L = a.level[j] - 1;
    const D = DEFAULTS;
    const dx = cx - a.x[k];
    const dy = cy - a.y[k];
    const tx = a.tx[k];
    const ty = a.ty[k];
    const behind = -(dx * tx + dy * ty); // > 0: the car is behind the adversary
    const lateral = -dx * ty + dy * tx + a.offset[k]; // the car's offset from the adversary's lane centre (+ right)
    const gap = lateral - a.offset[k];
    switch (a.behaviour[j]) {
      case 1: // cut-in: the car comes up in another lane → move across into its path
        if (behind > -a.lengthPx && behind < D.cutInReachPx[L] && Math.abs(gap) > a.widthPx * 0.5) {
          a.offset[k] = toward(a.offset[k], lateral, D.cutInRatePx[L]);
          a.triggered[k] = 1;
        } else a.offset[k] = toward(a.offset[k], s.offsetPx, D.recoverRate);
        break;
      case 2: // sudden braking: the car close behind in the same lane → brake to a stop, hold, go on
        if (a.timer[k] > 0) {
          a.timer[k]--;
          a.speed[k] =
            a.timer[k] > D.brakeCooldownSteps
              ? Math.max(0, a.speed[k] - D.brakeDecel[L])
              : toward(a.speed[k], s.speed, 0.05);
        } else if (behind > 0 && behind < D.brakeReachPx[L] && Math.abs(gap) < a.widthPx) {
          a.timer[k] = D.brakeCooldownSteps + D.brakeHoldSteps + Math.ceil(s.speed / D.brakeDecel[L]);
          a.triggered[k] = 1;
        }
        break;
      case 3: // blocking: while the car is behind, stay in front of it
        if (behind > 0 && behind < D.blockReachPx[L]) {
          a.offset[k] = toward(a.offset[k], lateral, D.cutInRatePx[L] * 0.6);
          if (Math.abs(gap) > 4) a.triggered[k] = 1;
        } else a.offset[k] = toward(a.offset[k], s.offsetPx, D.recoverRate);
        break;
      case 4: // swerving: sways across its lane all the time
        a.offset[k] = s.offsetPx + D.swerveAmplitudePx[L] * Math.sin(D.swerveRadPerStep[L] * a.time + 1.7 * j);
        a.triggered[k] = 1;
        break;
      case 5: {
        // yielding traffic: brakes for the car when it is in its path ahead, as a driver who sees it would
        const clear = -behind - a.lengthPx; // px between the two, roughly, along the lane (behind < 0: ahead)
        const inPath = Math.abs(gap) < a.widthPx * 0.5 + a.radius; // any part of the car in its lane
        if (behind < 0 && inPath && clear < D.yieldGapPx + D.yieldHeadwaySteps * a.speed[k]) {
          a.speed[k] = Math.max(0, a.speed[k] - D.yieldDecel);
          a.triggered[k] = 1;
        } else a.speed[k] = toward(a.speed[k], s.speed, D.recoverAccel);
        break;
      }
      default:
    }
    const lim = a.w[k] * 0.5; // stay on the road's width around the lane's path
    if (a.offset[k] > lim) a.offset[k] = lim;
    else if (a.offset[k] < -lim) a.offset[k] = -lim;
  }

  /** One fixed timestep: each running car's adversaries react to it, advance and are placed. */
  function stepAdversaries(a, cars, status) {
    a.time++;
    if (a.anyRestart) {
      a.restarted.fill(0);
      a.anyRestart = 0;
    }
    for (let i = 0; i < a.cars; i++) {
      if (status[i] !== car.STATUS.RUNNING) continue; // the car's episode is over: its adversaries wait
      for (let j = 0; j < a.per; j++) {
        const k = i * a.per + j;
        const p = a.paths[j];
        behave(a, k, j, cars, i);
        a.along[k] += a.speed[k];
        if (!p.closed && a.along[k] > p.length) {
          if (a.loop[j]) {
            a.along[k] = 0;
            a.hint[k] = 0;
            a.restarted[k] = 1;
            a.anyRestart = 1;
          } else a.along[k] = p.length;
        }
        place(a, k, j);
      }
    }
  }

  /** Is spec j of adversaries a an adversary proper? Traffic that yields rides with them, per car, and is not:
   * the metrics count it as traffic (eval/encounters.js) and the planner keeps a traffic margin from it. */
  const isHostile = (a, j) => a.behaviour[j] !== BEHAVIOURS.yield;

  return { BEHAVIOURS, DEFAULTS, createAdversaries, resetAdversaries, stepAdversaries, isHostile };
});
