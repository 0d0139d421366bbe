/* traffic.js — DUMMY traffic: cars that keep their lane at constant speed along the route, or
 * along a path of their own (city tracks: a route over the road graph, started again at its end).
 * Owns: traffic state in typed arrays, its step and its corners. Must not import anything but
 * roadpath; never touches the browser. Traffic is shared by all cars of a population
 * (the evolving cars do not collide with each other, as in the classic course).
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
    for (let k = 0; k < t.count; k++) {
      const p = t.paths[k];
      t.along[k] += t.speed[k];
      if (!p.closed && t.along[k] > p.length) {
        if (t.loop[k]) {
          t.along[k] = 0;
          t.hint[k] = 0;
        } else t.along[k] = p.length;
      }
      place(t, rd, k);
    }
  }

  return { createTraffic, resetTraffic, stepTraffic, placeOnPath };
});
