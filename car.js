/* car.js — the kinematic car: a population of them in struct-of-arrays typed arrays.
 * Owns: car settings, pose and speed, the move step driven by continuous controls, the body
 * polygon, and collision with borders, obstacles and traffic (with a broad phase), plus the
 * distance to the nearest border that defines a boundary violation. Must not import anything
 * but utils and grid; never touches the browser.
 *
 * Boundary violation vs crash (the V of Eq. 7): a car whose body comes closer to a road border
 * than violationMarginPx (d_min) breaks the paper's constraint d(p, B) ≥ d_min (Section 3.A) —
 * it is counted once per step as a violation and keeps driving.
 * A crash is real contact: the body polygon crosses a border (off-road), an obstacle or a
 * traffic car (collision); the car stops there and its episode ends.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('car', [
  'utils',
  'grid',
], function (utils, grid) {
  'use strict';

  const DEFAULTS = Object.freeze({
    widthPx: 30, // px, the classic course's car
    lengthPx: 50, // px
    accelPerStep: 0.2, // px/step² at a = 1
    frictionPerStep: 0.05, // px/step² of speed lost every step
    maxSpeedPx: 3, // px/step forward (one step = 1/60 s, so 180 px/s)
    reverseFactor: 0.5, // reverse top speed as a fraction of maxSpeedPx
    steerRadPerStep: 0.05, // rad/step at full lock and top speed; scales with speed
    violationMarginPx: 10, // px: d_min, kept between the car's side and a border
    brakeGapPx: 5, // px: where emergency braking (beyond the paper, opt-in) stops the car short of what is ahead
    backOutAfterSteps: 20, // steps held at a stop by the brakes, its driver asking to go on, before it backs out
    backOutSteps: 40, // steps it then backs out for (beyond the paper, opt-in: backOut)
    backClearPx: 30, // px behind its rear bumper a car backing out keeps clear of vehicles (brakes.js vehicleBehind)
    backClearSidePx: 2, // px either side of its body that clearance reaches
    // beyond the paper, opt-in (sensor brakeMemory): the blocks a car's rays saw in its way, kept for the brakes
    memoryPoints: 16, // the last this many points a ray hit on a block in the car's way, per car
    memorySteps: 600, // steps a point is kept (a block does not move: the bound is for the ring)
    memoryMarginPx: 1, // px beside the body within which a point is in the way (4 stopped the cars behind blocks)
    arcMarginPx: 1, // px beside the path a turning body sweeps within which a hit is in its way (sensor brakeArc)
  });

  const HIT = Object.freeze({ NONE: 0, BORDER: 1, OBSTACLE: 2, TRAFFIC: 3, ADVERSARY: 4, RACER: 5 });
  /** How a car's episode stands: still driving, or how it ended (simulation.js sets it). */
  const STATUS = Object.freeze({ RUNNING: 0, FINISHED: 1, CRASHED: 2, OFFROAD: 3, TIMEOUT: 4 });

  function carSpec(options) {
    const s = Object.assign({}, DEFAULTS, options || {});
    s.radius = Math.hypot(s.widthPx, s.lengthPx) / 2; // half diagonal: the body's bounding circle
    return Object.freeze(s);
  }

  function createCars(n) {
    return {
      n,
      x: new Float64Array(n),
      y: new Float64Array(n),
      px: new Float64Array(n),
      py: new Float64Array(n),
      angle: new Float64Array(n),
      speed: new Float64Array(n),
      sin: new Float64Array(n),
      cos: new Float64Array(n), // of the heading, kept with it
      corners: new Float64Array(n * 8),
      borderDist: new Float64Array(n), // px from the body to the nearest border, capped at the violation margin
      heldSteps: new Int32Array(n), // backOut: steps in a row its brakes have held it at a stop
      backingSteps: new Int32Array(n), // backOut: steps of backing out still to go
      turned: new Uint8Array(n), // moveCars' scratch: 1 when the heading turned this step
    };
  }

  function placeCar(cars, i, x, y, angleRad, spec) {
    cars.x[i] = cars.px[i] = x;
    cars.y[i] = cars.py[i] = y;
    cars.angle[i] = angleRad;
    cars.speed[i] = 0;
    cars.heldSteps[i] = 0;
    cars.backingSteps[i] = 0;
    cars.sin[i] = Math.sin(angleRad);
    cars.cos[i] = Math.cos(angleRad);
    utils.rectCorners(x, y, angleRad, spec.widthPx, spec.lengthPx, cars.corners, i * 8);
  }

  /** One fixed timestep of the kinematic model, from controls a = controls[ci], θ = controls[ci + 1]
   * (both in [−1, 1]):
   * speed += a·accel, friction, speed clamped to [−reverse·max, max]; heading turns by
   * θ·steerRate·(speed / max) (so a standing car cannot turn and reversing steers mirrored);
   * then the car moves speed px along its heading. */
  function moveCar(cars, i, controls, ci, spec) {
    if (accelerateAndTurn(cars, i, controls, ci, spec) === 1) headingTrig(cars, i);
    advance(cars, i, spec);
  }

  /** moveCar for every running car (status 0) of the n, in three loops: speed and heading, then the sin and cos of
   * the headings that turned, then the moves. The same numbers as moveCar car by car, to the bit; the step runs
   * this, in half the time (8.5 against 18.6 ns a car, docs/speed.md): Math.sin and Math.cos are calls into V8's C
   * library, which keep nothing in registers across them, and in a loop of their own there is nothing to keep. */
  function moveCars(cars, status, n, controls, spec) {
    const turned = cars.turned;
    for (let i = 0; i < n; i++) {
      if (status[i] === STATUS.RUNNING) turned[i] = accelerateAndTurn(cars, i, controls, i * 2, spec);
    }
    for (let i = 0; i < n; i++) if (status[i] === STATUS.RUNNING && turned[i] === 1) headingTrig(cars, i);
    for (let i = 0; i < n; i++) if (status[i] === STATUS.RUNNING) advance(cars, i, spec);
  }

  /** moveCar's speed and heading; returns 1 when the heading turned (its sin and cos are then out of date). */
  function accelerateAndTurn(cars, i, controls, ci, spec) {
    const a = controls[ci];
    const theta = controls[ci + 1]; // read here: doubles passed as arguments are boxed
    let v = cars.speed[i] + a * spec.accelPerStep;
    const max = spec.maxSpeedPx;
    const min = -max * spec.reverseFactor;
    if (v > max) v = max;
    else if (v < min) v = min;
    if (v > spec.frictionPerStep) v -= spec.frictionPerStep;
    else if (v < -spec.frictionPerStep) v += spec.frictionPerStep;
    else v = 0;
    cars.speed[i] = v;
    if (theta === 0 || v === 0) return 0;
    cars.angle[i] += theta * spec.steerRadPerStep * (v / max);
    return 1;
  }

  function headingTrig(cars, i) {
    cars.sin[i] = Math.sin(cars.angle[i]);
    cars.cos[i] = Math.cos(cars.angle[i]);
  }

  /** moveCar's move: speed px along the heading, and the body's corners (front-left, front-right, back-right,
   * back-left) from the kept sin / cos. */
  function advance(cars, i, spec) {
    const v = cars.speed[i];
    cars.px[i] = cars.x[i];
    cars.py[i] = cars.y[i];
    cars.x[i] -= cars.sin[i] * v;
    cars.y[i] -= cars.cos[i] * v;
    const s = cars.sin[i];
    const c = cars.cos[i];
    const hl = spec.lengthPx * 0.5;
    const hw = spec.widthPx * 0.5;
    const fx = -s * hl;
    const fy = -c * hl;
    const rx = c * hw;
    const ry = -s * hw;
    const x = cars.x[i];
    const y = cars.y[i];
    const o = i * 8;
    const k = cars.corners;
    k[o] = x + fx - rx;
    k[o + 1] = y + fy - ry;
    k[o + 2] = x + fx + rx;
    k[o + 3] = y + fy + ry;
    k[o + 4] = x - fx + rx;
    k[o + 5] = y - fy + ry;
    k[o + 6] = x - fx - rx;
    k[o + 7] = y - fy - ry;
  }

  /** Beyond the paper (sensor.js cruise): controls[ci], read as a target speed a × maxSpeedPx, is
   * replaced by the acceleration in [−1, 1] that moveCar needs to reach it this step, or the nearest
   * its limits allow: a = (target − speed ± friction) / accelPerStep, the friction's sign the
   * target's. A target of top speed or more keeps the paper's top speed. */
  function holdSpeed(cars, i, controls, ci, spec) {
    const target = controls[ci] * spec.maxSpeedPx;
    const f = target > 0 ? spec.frictionPerStep : target < 0 ? -spec.frictionPerStep : 0;
    const a = (target - cars.speed[i] + f) / spec.accelPerStep;
    controls[ci] = a > 1 ? 1 : a < -1 ? -1 : a;
  }

  /** Beyond the paper (sensor.js emergencyBrake): the car may go no faster than the free way ahead allows,
   * top speed × (clear − brakeGapPx) / (reach − brakeGapPx), where clear is the gap from its front to the
   * nearest thing a middle ray hit and reach that gap when the ray hits nothing; so it stops brakeGapPx short.
   * Above it, controls[ci] (an acceleration, after holdSpeed) is lowered to the one that brings the
   * speed down to it, at most full braking (−1); below it, or reversing, nothing changes. Returns 1 when
   * the car is held at a stop: the limit is below a step's friction while its driver asks to go on (backOut). */
  function emergencyBrake(cars, i, controls, ci, spec, clear, reach) {
    const room = (clear - spec.brakeGapPx) / (reach - spec.brakeGapPx);
    const limit = room > 0 ? room * spec.maxSpeedPx : 0;
    const held = limit < spec.frictionPerStep && controls[ci] > 0 ? 1 : 0;
    const v = cars.speed[i];
    if (!(v > limit)) return held;
    const a = (limit - v + (limit > 0 ? spec.frictionPerStep : 0)) / spec.accelPerStep;
    if (a < controls[ci]) controls[ci] = a < -1 ? -1 : a;
    return held;
  }

  /** Beyond the paper (sensor.js backOut, with emergencyBrake): a car its brakes have held at a stop for
   * backOutAfterSteps steps in a row (held: emergencyBrake's answer this step, 0 when what holds it is a
   * vehicle, which moves on: simulation.js) backs out straight for backOutSteps steps at full reverse; then
   * its driver has it again, with room to turn. Without it such a car stands until the stall clock ends its
   * episode: turning needs speed. Straight by default, because it looks behind for vehicles only, not for the
   * kerb: a wheel turned while backing swings the car's tail into the kerb of a street 100 px wide
   * (tests/backoutturn.test.js). blocked: 1 when a vehicle stands within backClearPx behind it (brakes.js
   * vehicleBehind, asked only while it backs or is about to): it does not back out, or stops backing, and brakes
   * what speed backwards it has; it tries again once held another backOutAfterSteps. turn (beyond the paper,
   * sensor.js backOutTurn): 1 turns the wheel while backing against its driver's steering, so the nose swings the
   * way the driver steers (going backwards the heading turns the other way: moveCar), as in a three-point turn;
   * 0 backs out straight. */
  function backOut(cars, i, controls, ci, spec, held, blocked, turn) {
    if (blocked === 1) {
      cars.backingSteps[i] = 0;
      cars.heldSteps[i] = 0;
      const v = cars.speed[i];
      const a = v < 0 ? -v / spec.accelPerStep : 0; // no faster backwards: to a stop, and no further
      if (controls[ci] < a) controls[ci] = a > 1 ? 1 : a;
      return;
    }
    if (cars.backingSteps[i] > 0) {
      cars.backingSteps[i]--;
      controls[ci] = -1;
      controls[ci + 1] = turn === 1 ? -controls[ci + 1] : 0;
      return;
    }
    if (held === 0) cars.heldSteps[i] = 0;
    else if (++cars.heldSteps[i] >= spec.backOutAfterSteps) {
      cars.heldSteps[i] = 0;
      cars.backingSteps[i] = spec.backOutSteps;
    }
  }

  /** 1 when car i would back out this step if nothing stood behind it: it is backing, or held the last step
   * before it backs out (held as backOut takes it). */
  function backingSoon(cars, i, spec, held) {
    return cars.backingSteps[i] > 0 || (held !== 0 && cars.heldSteps[i] + 1 >= spec.backOutAfterSteps) ? 1 : 0;
  }

  /** Collision of car i with the world. Broad phase: only segments in the grid cells under the
   * body's bounding circle (plus the violation margin), and only traffic whose circle overlaps
   * it; exact test: polygon edges. Also stores the body's clearance to the nearest border — the
   * least distance from a corner to a border segment, capped at the margin — in
   * cars.borderDist[i]; below violationMarginPx the step is a boundary violation. Returns a HIT. */
  function collideCar(cars, i, world, spec) {
    const x = cars.x[i];
    const y = cars.y[i];
    const margin = spec.violationMarginPx;
    const R = spec.radius + margin;
    const rd = world.road;
    const segs = rd.segs;
    const kind = rd.segKind;
    // The car's list of the segments near it (grid.nearSegments), or the grid's cells under its
    // circle when more are near than the list holds.
    const nc = world.bodyNear;
    let m = nc.radiusPx >= R ? grid.nearSegments(nc, rd.grid, cars.x, cars.y, i) : -1;
    let cand = nc.items;
    let base = i * nc.cap;
    if (m < 0) {
      const box = world.box;
      box[0] = x - R;
      box[1] = y - R;
      box[2] = x + R;
      box[3] = y + R;
      cand = world.candidates;
      base = 0;
      m = grid.collectSegments(rd.grid, box, cand);
    }
    const body = cars.corners;
    const o = i * 8;
    const r2 = spec.radius * spec.radius;
    const R2 = R * R;
    let clear2 = margin * margin;
    let hit = HIT.NONE;
    let hitSeg = -1;
    for (let c = 0; c < m; c++) {
      const seg = cand[base + c];
      const p = seg * 4;
      // utils.pointSegmentDist2 written out (a double returned from a call may be boxed).
      const ax = segs[p];
      const ay = segs[p + 1];
      const vx = segs[p + 2] - ax;
      const vy = segs[p + 3] - ay;
      const len2 = vx * vx + vy * vy;
      // the nearest point's place on the segment, clamped to [0, 1]: no division when the clamp decides it (the
      // same value: n / len2 < 0 for n < 0, ≥ 1 for n ≥ len2), the others as before
      const n = (x - ax) * vx + (y - ay) * vy;
      const t = !(len2 > 0) || n <= 0 ? 0 : n >= len2 ? 1 : n / len2;
      const ox = ax + t * vx - x;
      const oy = ay + t * vy - y;
      const d2 = ox * ox + oy * oy;
      if (d2 > R2) continue;
      if (kind[seg] !== 1) {
        // borders and barriers (kind 0, 2); obstacles are not "the road's edge"
        // each corner's squared distance to the segment, written out: a call that returns a double
        // boxes it on the heap when V8 does not inline it (it did not: 250–500 bytes a step on highway)
        for (let k = 0; k < 8; k += 2) {
          const cx = body[o + k];
          const cy = body[o + k + 1];
          const nc = (cx - ax) * vx + (cy - ay) * vy;
          const u = !(len2 > 0) || nc <= 0 ? 0 : nc >= len2 ? 1 : nc / len2;
          const ex = ax + u * vx - cx;
          const ey = ay + u * vy - cy;
          const e2 = ex * ex + ey * ey;
          if (e2 < clear2) clear2 = e2;
        }
      }
      if (d2 <= r2 && (hit === HIT.NONE || seg < hitSeg)) {
        // the body crosses: the lowest segment index crossed names the hit, in whatever order
        for (let e = 0; e < 8; e += 2) {
          const f = (e + 2) & 7;
          if (utils.edgesCross(body, o + e, o + f, segs, p, p + 2)) {
            hit = kind[seg] === 1 ? HIT.OBSTACLE : HIT.BORDER;
            hitSeg = seg;
            break;
          }
        }
      }
    }
    cars.borderDist[i] = Math.sqrt(clear2);
    return hit !== HIT.NONE ? hit : hitVehicle(cars, i, world, spec);
  }

  /** Car i against the traffic, its own adversaries (but its ghosts: traffic.js updateGhosts) and (a real
   * race) the other racers: a HIT. */
  function hitVehicle(cars, i, world, spec) {
    const x = cars.x[i];
    const y = cars.y[i];
    const body = cars.corners;
    const o = i * 8;
    const tn = world.trafficCount;
    const tx = world.trafficX;
    const ty = world.trafficY;
    const tc = world.trafficCorners;
    const reach = spec.radius + world.trafficRadius;
    const reach2 = reach * reach;
    const ghost = world.ghost; // a vehicle that started its path again next to the car is not there for it
    for (let k = 0; k < tn; k++) {
      const dx = tx[k] - x;
      const dy = ty[k] - y;
      if (!(dx * dx + dy * dy <= reach2) || ghost[i * tn + k] === 1) continue;
      if (utils.polysIntersect(body, o, 8, tc, k * 8, 8)) return HIT.TRAFFIC;
    }
    const per = world.advPer;
    const ax = world.advX;
    const ay = world.advY;
    const a0 = i * per; // this car's own adversaries
    for (let j = 0; j < per; j++) {
      const dx = ax[a0 + j] - x;
      const dy = ay[a0 + j] - y;
      if (!(dx * dx + dy * dy <= reach2) || world.advGhost[a0 + j] === 1) continue;
      if (utils.polysIntersect(body, o, 8, world.advCorners, (a0 + j) * 8, 8)) return HIT.ADVERSARY;
    }
    return world.peerSolid ? hitRacer(cars, i, world, spec) : HIT.NONE;
  }

  /** A real race (city/race.js): car i against every other car still driving (status 0). */
  function hitRacer(cars, i, world, spec) {
    const reach = 2 * spec.radius;
    const reach2 = reach * reach;
    const st = world.peerStatus;
    for (let j = 0; j < world.peerCount; j++) {
      if (j === i || st[j] !== STATUS.RUNNING) continue;
      const dx = cars.x[j] - cars.x[i];
      const dy = cars.y[j] - cars.y[i];
      if (dx * dx + dy * dy <= reach2 && utils.polysIntersect(cars.corners, i * 8, 8, cars.corners, j * 8, 8))
        return HIT.RACER;
    }
    return HIT.NONE;
  }

  /** The status's name as the metrics and brain files write it: 'running', 'finished', 'crashed',
   * 'offroad' or 'timeout'. */
  function statusName(status) {
    return Object.keys(STATUS)
      .find((k) => STATUS[k] === status)
      .toLowerCase();
  }

  /** Did an episode that ended with this status end in contact (an obstacle, traffic, a border)? */
  function crashed(status) {
    return status === STATUS.CRASHED || status === STATUS.OFFROAD;
  }

  return {
    DEFAULTS,
    HIT,
    STATUS,
    statusName,
    crashed,
    carSpec,
    createCars,
    placeCar,
    moveCar,
    moveCars,
    holdSpeed,
    emergencyBrake,
    backOut,
    backingSoon,
    collideCar,
  };
});
