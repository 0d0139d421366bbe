/* traffic.js — DUMMY traffic: cars that keep their lane at constant speed along the route, or
 * along a path of their own (city tracks: a route over the road graph, started again at its end).
 * Owns: traffic state in typed arrays, its step and its corners. Must not import anything but
 * roadpath; never touches the browser. Traffic is shared by all cars of a population
 * (the evolving cars do not collide with each other, as in the classic course). Also owns the rule
 * for a vehicle that starts its path again next to a car: for that car it is not there (updateGhosts).
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('traffic', ['roadpath'], function (roadpath) {
  'use strict';

  function createTraffic(rd, carSpec) {
    const specs = rd.traffic.filter((s) => !s.behaviour); // adversaries (adversary.js) are per car
    const n = specs.length;
    const t = {
      specs,
      count: n,
      widthPx: carSpec.widthPx,
      lengthPx: carSpec.lengthPx,
      radius: Math.hypot(carSpec.widthPx, carSpec.lengthPx) / 2,
      along: new Float64Array(n),
      speed: new Float64Array(n),
      offset: new Float64Array(n),
      hint: new Int32Array(n),
      paths: specs.map((s) => s.path || rd.path),
      loop: Uint8Array.from(specs, (s) => (s.loop ? 1 : 0)),
      x: new Float64Array(n),
      y: new Float64Array(n),
      angle: new Float64Array(n),
      corners: new Float64Array(n * 8),
      tx: new Float64Array(n),
      ty: new Float64Array(n),
      w: new Float64Array(n),
      tmp: new Float64Array(5),
      restarted: new Uint8Array(n), // 1: car k started its path again this step (updateGhosts reads it)
      anyRestart: 0,
    };
    resetTraffic(t, rd);
    return t;
  }

  function place(t, rd, k) {
    placeOnPath(t, k, t.paths[k]);
  }

  /** Puts vehicle k of state s (typed arrays along, hint, offset → x, y, angle, tx, ty, w,
   * corners; scratch tmp; lengthPx, widthPx) at its arc length on path, offset to the right by
   * its offset. Shared by the traffic and the adversaries (adversary.js). */
  function placeOnPath(t, k, path) {
    const tmp = t.tmp;
    tmp[0] = t.along[k];
    t.hint[k] = roadpath.pointAtInPlace(path, tmp, t.hint[k]);
    const off = t.offset[k];
    t.x[k] = tmp[0] - tmp[3] * off;
    t.y[k] = tmp[1] + tmp[2] * off;
    t.tx[k] = tmp[2];
    t.ty[k] = tmp[3];
    t.w[k] = tmp[4]; // the lane's direction and the road's width here
    t.angle[k] = Math.atan2(-tmp[2], -tmp[3]); // roadpath.headingOf, inline (no boxed return)
    // Corners as utils.rectCorners, from the lane tangent (forward) and its normal (right).
    const fx = tmp[2] * t.lengthPx * 0.5;
    const fy = tmp[3] * t.lengthPx * 0.5;
    const rx = -tmp[3] * t.widthPx * 0.5;
    const ry = tmp[2] * t.widthPx * 0.5;
    const x = t.x[k];
    const y = t.y[k];
    const c = t.corners;
    const o = k * 8;
    c[o] = x + fx - rx;
    c[o + 1] = y + fy - ry;
    c[o + 2] = x + fx + rx;
    c[o + 3] = y + fy + ry;
    c[o + 4] = x - fx + rx;
    c[o + 5] = y - fy + ry;
    c[o + 6] = x - fx - rx;
    c[o + 7] = y - fy - ry;
  }

  function resetTraffic(t, rd) {
    t.restarted.fill(0);
    t.anyRestart = 0;
    for (let k = 0; k < t.count; k++) {
      const spec = t.specs[k];
      t.along[k] = spec.along;
      t.speed[k] = spec.speed;
      t.offset[k] = spec.offsetPx;
      t.hint[k] = 0;
      place(t, rd, k);
    }
  }

  /** One fixed timestep: each traffic car advances speed px along its lane (an open road's
   * traffic stops at the road's end; a looping one starts its path again). */
  function stepTraffic(t, rd) {
    if (t.anyRestart) {
      t.restarted.fill(0);
      t.anyRestart = 0;
    }
    for (let k = 0; k < t.count; k++) {
      const p = t.paths[k];
      t.along[k] += t.speed[k];
      if (!p.closed && t.along[k] > p.length) {
        if (t.loop[k]) {
          t.along[k] = 0;
          t.hint[k] = 0;
          t.restarted[k] = 1;
          t.anyRestart = 1;
        } else t.along[k] = p.length;
      }
      place(t, rd, k);
    }
  }

  // A looping vehicle (city traffic, adversaries, traffic that yields) that starts its path again
  // jumps to the path's start, wherever the cars are. Landing on a car, or this near one, it would
  // be a crash no driver could avoid: the bodies touch below 58 px, a car at top speed needs 18 px
  // to stop, and a vehicle closes up to 2 px a step. So for each car it lands this near to, it is not
  // there (neither seen nor hit) until the two are farther apart than this.
  const RESTART_CLEAR_PX = 100;

  /** After the traffic (stepTraffic) and the adversaries (adversary.js stepAdversaries) moved: the
   * vehicles that started their paths again within RESTART_CLEAR_PX of a running car become ghosts
   * to that car (world.ghost[i × traffic + k], world.advGhost[i × per + j]: 1), and a ghost pair
   * farther apart than that is one no longer. world.ghosts counts the pairs, so a step with none and
   * no restart costs one test. tr and adv: the episode's traffic and adversaries. */
  function updateGhosts(world, tr, adv, cars, status) {
    if (tr.anyRestart === 0 && adv.anyRestart === 0 && world.ghosts === 0) return;
    const D2 = RESTART_CLEAR_PX * RESTART_CLEAR_PX;
    const tn = tr.count;
    const per = adv.per;
    for (let i = 0; i < status.length; i++) {
      if (status[i] !== 0) continue; // 0: car.STATUS.RUNNING
      const x = cars.x[i];
      const y = cars.y[i];
      for (let k = 0; k < tn; k++) {
        const dx = tr.x[k] - x;
        const dy = tr.y[k] - y;
        world.ghosts += ghostPair(world.ghost, i * tn + k, tr.restarted[k], dx * dx + dy * dy < D2);
      }
      for (let k = i * per; k < (i + 1) * per; k++) {
        const dx = adv.x[k] - x;
        const dy = adv.y[k] - y;
        world.ghosts += ghostPair(world.advGhost, k, adv.restarted[k], dx * dx + dy * dy < D2);
      }
    }
  }

  /** One car–vehicle pair of updateGhosts: returns the change in the count of ghost pairs. */
  function ghostPair(flags, k, restarted, near) {
    if (flags[k] === 0) {
      if (restarted === 0 || !near) return 0;
      flags[k] = 1;
      return 1;
    }
    if (near) return 0;
    flags[k] = 0;
    return -1;
  }

  /** No ghosts: a new episode (all cars), or car i started again (a bench scene's respawn). */
  function clearGhosts(world, i) {
    const tn = world.trafficCount;
    const per = world.advPer;
    const from = i === undefined ? 0 : i;
    const to = i === undefined ? world.peerCount : i + 1;
    for (let c = from; c < to; c++) {
      for (let k = c * tn; k < (c + 1) * tn; k++) world.ghosts -= world.ghost[k];
      for (let k = c * per; k < (c + 1) * per; k++) world.ghosts -= world.advGhost[k];
      world.ghost.fill(0, c * tn, (c + 1) * tn);
      world.advGhost.fill(0, c * per, (c + 1) * per);
    }
  }

  return { RESTART_CLEAR_PX, createTraffic, resetTraffic, stepTraffic, placeOnPath, updateGhosts, clearGhosts };
});
