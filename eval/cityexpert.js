/* eval/cityexpert.js — the privileged expert of a city route, the ceiling of eval/references.js
 * there. It knows what no sensor gives: the route, the road-works blocks, where every traffic car
 * will be (dummy traffic keeps its path and speed, traffic.js, so its future is exact) and where
 * each adversary is going if it keeps its speed. Each step it tries its own lane, then offsets
 * across the road to pass, at throttles from full to full braking; it rolls each forward
 * horizonSteps with the car's own kinematics under its pure-pursuit steering, and drives the
 * first that meets nothing (or, when all do, the one that meets something last).
 * Elsewhere (circuits, the highway) the expert is optimizers/bc.js's lane follower: expertControls
 * picks the one for the road. The planner drives a road of lanes too (its own lane is then the
 * nearest lane centre): `npm run evaluate -- --expert planner`. Owns: that plan. DOM-free; reads
 * the episode, writes only the two controls it is given.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/cityexpert', [
  'utils',
  'roadpath',
  'grid',
  'optimizers/bc',
  'adversary',
], function (utils, roadpath, grid, bc, adversary) {
  'use strict';

  const DEFAULTS = Object.freeze({
    horizonSteps: 60, // steps predicted (1 s)
    throttles: [1, 0.5, 0, -0.5, -1], // tried in this order: the first safe one is driven
    marginAlongPx: 8, // px kept clear ahead and behind, on top of the two half-lengths
    marginSidePx: 3, // px kept clear to the side, on top of the two half-widths
    adversaryMarginPx: [30, 10], // px more kept from an adversary, along and across: it reacts to the car
    marginRampSteps: 15, // the margins grow from nothing to full over the first steps predicted
    lookaheadPx: [40, 15], // pure pursuit: the target point a + b × speed px along the chosen lane
    steerGain: 2.5, // θ = gain × heading error (rad), clamped to [−1, 1]
    laneStepPx: 10, // px between the offsets tried across the road
    edgePx: 10, // px kept between the car's side and the road's edge
    inside: 0.3, // through a sharp bend its own lane moves this share of the way to the inside edge
    curveSpeed: [3, 1.4], // px/step: top speed on a straight, and on a right-angle turn 60–120 px ahead
  });

  const BLOCK_REACH_PX = 400; // a plan looks at the blocks nearer than this to the car
  const blockCells = new WeakMap(); // road → its obstacles by cell of BLOCK_REACH_PX (grid.bucketPoints)

  /** The obstacles nearer than BLOCK_REACH_PX to (x, y), in the road's order. */
  function blocksNear(rd, x, y) {
    let b = blockCells.get(rd);
    if (!b) {
      b = grid.bucketPoints(rd.obstacles, BLOCK_REACH_PX);
      blockCells.set(rd, b);
    }
    const near = [];
    grid.pointsNear(b, x, y, (k) => {
      const ob = rd.obstacles[k];
      if (Math.hypot(ob.x - x, ob.y - y) < BLOCK_REACH_PX) near.push(k);
    });
    return near.sort((p, q) => p - q).map((k) => rd.obstacles[k]);
  }

  const plans = new WeakMap(); // road → per route arc: where it ends (route arc length) and one-way or not

  /** The one-way flag of the street under route arc length s (the route's edges in order). */
  function onewayAt(rd, s) {
    let p = plans.get(rd);
    if (!p) {
      const g = rd.city.g;
      const ends = [];
      const oneway = [];
      let at = 0;
      for (const arc of rd.city.route.arcs) {
        at += g.edges[arc.edge].length;
        ends.push(at);
        oneway.push(!!g.edges[arc.edge].oneway);
      }
      p = { ends, oneway };
      plans.set(rd, p);
    }
    let k = 0;
    while (k < p.ends.length - 1 && p.ends[k] < s) k++;
    return p.oneway[k];
  }

  /** The lateral offsets (px from the centre line, on the side startOffsetPx is) the expert may
   * drive at route arc length s, nearest its own lane first: its own lane (the right half of a
   * two-way street, the middle of a one-way one), then every offset a car's width fits in, at most
   * laneStepPx apart, to pass what is in its lane. */
  function lanesAt(rd, s, w, halfWidth, o) {
    const own = onewayAt(rd, s) ? 0 : w / 4;
    return offsetsFrom(own, w, halfWidth, o);
  }

  /** The farthest offset from the centre line of a road w px wide a car of that half-width fits at. */
  const reachOf = (w, halfWidth, o) => Math.max(0, w / 2 - halfWidth - o.edgePx);

  /** Offsets across a road w px wide, nearest `own` first (see lanesAt). */
  function offsetsFrom(own, w, halfWidth, o) {
    const reach = reachOf(w, halfWidth, o);
    const n = Math.max(1, Math.ceil((2 * reach) / o.laneStepPx));
    const out = [own];
    for (let k = 0; k <= n; k++) out.push(-reach + (2 * reach * k) / n);
    return out.sort((p, q) => Math.abs(p - own) - Math.abs(q - own));
  }

  /** On a road of lanes (a circuit, the highway): the lane centre nearest the car first, then
   * every offset across the road (tmp: the road's point at the car's progress). */
  function circuitLanes(rd, cars, i, tmp, halfWidth, o) {
    const w = tmp[4];
    const lateral = (cars.x[i] - tmp[0]) * -tmp[3] + (cars.y[i] - tmp[1]) * tmp[2];
    let own = rd.laneOffset(0, w);
    for (let l = 1; l < rd.lanes; l++) {
      const off = rd.laneOffset(l, w);
      if (Math.abs(off - lateral) < Math.abs(own - lateral)) own = off;
    }
    return offsetsFrom(own, w, halfWidth, o);
  }

  /** How sharp the route's bend ahead is, 60–120 px ahead: 0 straight … ±1 a right angle or more,
   * positive towards the side of positive offsets. */
  function bendAhead(rd, s, tmp) {
    roadpath.pointAt(rd.path, s, tmp, 0);
    const h0 = Math.atan2(tmp[3], tmp[2]);
    let worst = 0;
    for (const d of [60, 90, 120]) {
      roadpath.pointAt(rd.path, s + d, tmp, 0);
      let dh = Math.atan2(tmp[3], tmp[2]) - h0;
      dh = Math.atan2(Math.sin(dh), Math.cos(dh));
      if (Math.abs(dh) > Math.abs(worst)) worst = dh;
    }
    return Math.max(-1, Math.min(1, worst / (Math.PI / 2)));
  }

  /** The offset pure pursuit aims at for lane `off`: another lane as it is; its own lane moved
   * towards the inside of a sharp bend ahead, so that a car that turns no tighter than 60 px
   * (whatever its speed: car.js) has the whole road on the outside to swing into. */
  function aimFor(off, plan, o) {
    if (off !== plan.lanes[0]) return off;
    const b = Math.abs(plan.bend);
    return off * (1 - b) + Math.sign(plan.bend) * b * plan.reach * o.inside;
  }

  /** Where each other vehicle will be: its centre (xs, ys) and forward axis (hx, hy: its lane's
   * tangent) after each of steps 1 … H, for the traffic (exact) and the adversaries of car i (at
   * their present speed); ghost: it is not there for car i (traffic.js updateGhosts). */
  function predictVehicles(ep, i, H, tmp) {
    const out = [];
    const w = ep.world;
    const add = (v, k, path, loop, speed, ghost) => {
      const xs = new Float64Array(H);
      const ys = new Float64Array(H);
      const hx = new Float64Array(H);
      const hy = new Float64Array(H);
      for (let h = 0; h < H; h++) {
        let s = v.along[k] + speed * (h + 1);
        if (!path.closed && s > path.length) s = loop ? s - path.length : path.length;
        roadpath.pointAt(path, s, tmp, 0);
        const off = v.offset[k];
        xs[h] = tmp[0] - tmp[3] * off;
        ys[h] = tmp[1] + tmp[2] * off;
        hx[h] = tmp[2];
        hy[h] = tmp[3];
      }
      out.push({ xs, ys, hx, hy, ghost });
    };
    const t = ep.traffic;
    for (let k = 0; k < t.count; k++) add(t, k, t.paths[k], t.loop[k], t.speed[k], w.ghost[i * t.count + k] === 1);
    const a = ep.adversaries;
    for (let j = 0; j < a.per; j++) {
      const k = i * a.per + j;
      add(a, k, a.paths[j], a.loop[j], a.speed[k], w.advGhost[k] === 1);
    }
    return out;
  }

  /** Do two rectangles overlap: A at (x, y) with its forward axis (fx, fy) and half extents hlA
   * (along) and hwA (across), B likewise? Separating axes: the four edge normals. Not
   * utils.polysIntersect, which tests edges only: a grown rectangle may wholly hold another. */
  function overlaps(x, y, fx, fy, hlA, hwA, ox, oy, gx, gy, hlB, hwB) {
    const dx = ox - x;
    const dy = oy - y;
    for (let k = 0; k < 4; k++) {
      const ax = k === 0 ? fx : k === 1 ? -fy : k === 2 ? gx : -gy;
      const ay = k === 0 ? fy : k === 1 ? fx : k === 2 ? gy : gx;
      const rA = Math.abs(fx * ax + fy * ay) * hlA + Math.abs(-fy * ax + fx * ay) * hwA;
      const rB = Math.abs(gx * ax + gy * ay) * hlB + Math.abs(-gy * ax + gx * ay) * hwB;
      if (Math.abs(dx * ax + dy * ay) > rA + rB) return false;
    }
    return true;
  }

  /** Pure pursuit: the steering that turns car pose (x, y, angle) towards the point `lookahead`
   * px beyond route arc length s, `aim` px to the side of the centre line. */
  function pursue(rd, x, y, angle, speed, s, aim, tmp, o) {
    roadpath.pointAt(rd.path, s + o.lookaheadPx[0] + o.lookaheadPx[1] * Math.abs(speed), tmp, 0);
    const tx = tmp[0] - tmp[3] * aim;
    const ty = tmp[1] + tmp[2] * aim;
    let err = Math.atan2(-(tx - x), -(ty - y)) - angle;
    err = Math.atan2(Math.sin(err), Math.cos(err));
    return utils.clamp(o.steerGain * err, -1, 1);
  }

  /** Does steering for lane `off` at throttle a meet a vehicle or a block in the next H steps? The
   * car is rolled forward by car.js's kinematics under pursue(); its rectangle is grown by the
   * margins. Sets plan.met to { vehicle | block, step } or null. */
  function meets(ep, plan, off, a, tmp, o) {
    const rd = ep.road;
    const spec = ep.spec;
    let { x, y, angle, speed: v, s } = plan;
    const aim = aimFor(off, plan, o);
    const hl = spec.lengthPx / 2;
    const hw = spec.widthPx / 2;
    const [moreAlong, moreSide] = o.adversaryMarginPx;
    for (let h = 0; h < plan.H; h++) {
      const grow = Math.min(1, (h + 1) / o.marginRampSteps); // the nearer the step, the surer the prediction
      const hlA = hl + grow * o.marginAlongPx;
      const hwA = hw + grow * o.marginSidePx;
      const steer = pursue(rd, x, y, angle, v, s, aim, tmp, o);
      v = Math.min(spec.maxSpeedPx, Math.max(0, v + a * spec.accelPerStep));
      v = v > spec.frictionPerStep ? v - spec.frictionPerStep : 0;
      angle += steer * spec.steerRadPerStep * (v / spec.maxSpeedPx);
      const fx = -Math.sin(angle);
      const fy = -Math.cos(angle);
      x += fx * v;
      y += fy * v;
      roadpath.pointAt(rd.path, s, tmp, 0);
      s += v * Math.max(0, fx * tmp[2] + fy * tmp[3]); // progress: the motion along the route
      for (let k = 0; k < plan.vehicles.length; k++) {
        const p = plan.vehicles[k];
        if (p.ghost) continue;
        // an adversary gets the wider margin, traffic that yields (a route's -y) the traffic's
        const adv = k >= plan.trafficCount && adversary.isHostile(ep.adversaries, k - plan.trafficCount);
        const along = adv ? hlA + grow * moreAlong : hlA;
        const side = adv ? hwA + grow * moreSide : hwA;
        if (overlaps(x, y, fx, fy, along, side, p.xs[h], p.ys[h], p.hx[h], p.hy[h], hl, hw))
          return (plan.met = { vehicle: k, step: h });
      }
      for (const b of plan.blocks) {
        const gx = -Math.sin(b.angleRad);
        const gy = -Math.cos(b.angleRad);
        if (overlaps(x, y, fx, fy, hlA, hwA, b.x, b.y, gx, gy, b.h / 2, b.w / 2))
          return (plan.met = { block: b, step: h });
      }
    }
    plan.met = null;
    return false;
  }

  /** The expert's controls for car i of ep (a city route), written into out[oi], out[oi + 1].
   * options: DEFAULTS' fields; why: an object given the plan and what full throttle would meet. */
  function cityExpertControls(ep, i, out, oi, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const rd = ep.road;
    const cars = ep.cars;
    const tmp = new Float64Array(5);
    const s = rd.startAlong + ep.progress[i];
    roadpath.pointAt(rd.path, s, tmp, 0);
    const halfWidth = ep.spec.widthPx / 2;
    const lanes = rd.city ? lanesAt(rd, s, tmp[4], halfWidth, o) : circuitLanes(rd, cars, i, tmp, halfWidth, o);
    const reach = reachOf(tmp[4], halfWidth, o);
    const bend = bendAhead(rd, s, tmp);
    const limit = o.curveSpeed[0] + (o.curveSpeed[1] - o.curveSpeed[0]) * Math.abs(bend); // px/step
    const H = o.horizonSteps;
    const plan = { x: cars.x[i], y: cars.y[i], angle: cars.angle[i], speed: Math.max(0, cars.speed[i]), s };
    Object.assign(plan, { lanes, bend, reach, H, trafficCount: ep.traffic.count });
    plan.vehicles = predictVehicles(ep, i, H, tmp); // the traffic's, then the adversaries'
    plan.blocks = blocksNear(rd, cars.x[i], cars.y[i]);
    let lane = lanes[0];
    let throttle = o.throttles[o.throttles.length - 1];
    let first = null;
    let latest = -1; // when nothing is safe: the plan that meets something latest (a tie: brake in its lane)
    search: for (const a of o.throttles) {
      for (const off of lanes) {
        const met = meets(ep, plan, off, a, tmp, o);
        if (!first) first = plan.met;
        if (!met) {
          lane = off;
          throttle = a;
          break search;
        }
        if (plan.met.step > latest || (plan.met.step === latest && off === lanes[0] && a < throttle)) {
          latest = plan.met.step;
          lane = off;
          throttle = a;
        }
      }
    }
    if (o.why) {
      const tryPlan = (off, a) => meets(ep, plan, off, a, tmp, o) && plan.met; // for a person looking into it
      Object.assign(o.why, { met: first, plan, meets: tryPlan });
    }
    if (cars.speed[i] > limit) throttle = Math.min(throttle, -0.5); // slow for the bend ahead
    else if (bend !== 0 && cars.speed[i] > limit - 0.3) throttle = Math.min(throttle, 0);
    const aim = aimFor(lane, plan, o);
    out[oi] = throttle;
    out[oi + 1] = pursue(rd, cars.x[i], cars.y[i], cars.angle[i], cars.speed[i], s, aim, tmp, o);
  }

  /** The privileged expert's controls for car i of ep: on a city route this file's planner, on any
   * other road bc.js's lane follower (its options then), into out[oi], out[oi + 1]. */
  function expertControls(ep, i, out, oi, options) {
    if (ep.road.city) cityExpertControls(ep, i, out, oi, options);
    else bc.expertControls(ep, i, out, oi, options);
  }

  return { DEFAULTS, expertControls, cityExpertControls, lanesAt };
});
