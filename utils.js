/* utils.js — the seeded PRNG and the plane geometry every other module needs.
 * Owns: createRng (mulberry32), gaussian / cauchy draws, seed mixing, segment and polygon tests,
 * and DataError (a file's bad field).
 * Must not import anything, and must not touch the browser: it runs unchanged in Node and in a page.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('utils', [], function () {
  'use strict';

  /** Bad input in a file: one message naming the file, the field and what is wrong. Track and
   * brain errors are this, under their own names. */
  class DataError extends Error {
    constructor(fileName, field, problem) {
      super(`${fileName}: ${field}: ${problem}`);
      this.name = 'DataError';
      this.fileName = fileName;
      this.field = field;
    }
  }

  /** Mixes a 32-bit value (murmur3 finalizer); used to derive independent stream seeds. */
  function mix32(h) {
    h = Math.imul(h ^ (h >>> 16), 0x85ebca6b);
    h = Math.imul(h ^ (h >>> 13), 0xc2b2ae35);
    return (h ^ (h >>> 16)) >>> 0;
  }

  /** A seed for an independent stream, from a run seed and any number of integers
   * (generation, genome index, track index...). Order matters; results never depend on threads. */
  function deriveSeed(seed) {
    let h = mix32((seed >>> 0) ^ 0x9e3779b9);
    for (let i = 1; i < arguments.length; i++) h = mix32((h + Math.imul(arguments[i] | 0, 0x27d4eb2f)) >>> 0);
    return h;
  }

  /** One step of mulberry32 on a state held in a Uint32Array slot: the allocation-free form
   * used in hot loops (each car keeps its own stream). Returns a float in [0, 1). */
  function nextUniform(state, i) {
    const s = (state[i] = (state[i] + 0x6d2b79f5) >>> 0);
    let t = Math.imul(s ^ (s >>> 15), 1 | s);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  }

  /** createRng(seed) → () => number in [0, 1) (mulberry32, period 2^32).
   * https://gist.github.com/tommyettinger/46a874533244883189143505d203312c */
  function createRng(seed) {
    if (typeof seed !== 'number' || !Number.isFinite(seed)) throw new Error('createRng: seed must be a finite number');
    const state = new Uint32Array([seed >>> 0]);
    const rng = function () {
      return nextUniform(state, 0);
    };
    rng.state = state; // exposed so a run can be checkpointed and resumed
    return rng;
  }

  /** Standard normal draw (Box–Muller, one value per call) from a uniform source. */
  function gaussian(rng) {
    let u = rng();
    while (u <= 1e-300) u = rng();
    return Math.sqrt(-2 * Math.log(u)) * Math.cos(2 * Math.PI * rng());
  }

  /** Standard Cauchy draw (heavy-tailed): tan(π(u − 1/2)). */
  function cauchy(rng) {
    return Math.tan(Math.PI * (rng() - 0.5));
  }

  /** Integer in [0, n). */
  function randInt(rng, n) {
    return Math.floor(rng() * n);
  }

  function clamp(v, lo, hi) {
    return v < lo ? lo : v > hi ? hi : v;
  }

  /** Where segment A→B meets segment C→D: the fraction t ∈ [0, 1] along A→B, or −1 if they
   * do not meet (parallel segments never meet). Allocation-free; the caller multiplies t by
   * the length of A→B to get the hit distance along a ray. */
  function segmentHit(ax, ay, bx, by, cx, cy, dx, dy) {
    const rx = bx - ax;
    const ry = by - ay;
    const sx = dx - cx;
    const sy = dy - cy;
    const den = rx * sy - ry * sx;
    if (den === 0) return -1;
    const qx = cx - ax;
    const qy = cy - ay;
    const t = (qx * sy - qy * sx) / den;
    if (t < 0 || t > 1) return -1;
    const u = (qx * ry - qy * rx) / den;
    if (u < 0 || u > 1) return -1;
    return t;
  }

  /** Does the segment from point p[i] to point p[j] cross the segment from q[k] to q[l]?
   * (p[i], p[i + 1] are x, y.) The boolean, index-only form of segmentHit for hot paths: doubles
   * passed to or returned from a call that V8 does not inline are boxed on the heap; indices
   * and booleans are not. */
  function edgesCross(p, i, j, q, k, l) {
    const ax = p[i];
    const ay = p[i + 1];
    const rx = p[j] - ax;
    const ry = p[j + 1] - ay;
    const cx = q[k];
    const cy = q[k + 1];
    const sx = q[l] - cx;
    const sy = q[l + 1] - cy;
    const den = rx * sy - ry * sx;
    if (den === 0) return false;
    const qx = cx - ax;
    const qy = cy - ay;
    const tn = qx * sy - qy * sx;
    const un = qx * ry - qy * rx;
    // t = tn / den and u = un / den in [0, 1], without the divisions: the signs are exact, and for doubles
    // 0 < d < n the quotient n / d rounds to more than 1, n ≤ d to at most 1 (raycast.js UNDER_ONE)
    if (den > 0) return tn >= 0 && un >= 0 && tn <= den && un <= den;
    return tn <= 0 && un <= 0 && tn >= den && un >= den;
  }

  /** Do the closed polygons a and b (flat [x0, y0, x1, y1, ...] from offsets ao and bo, with
   * aLen and bLen numbers) have crossing edges? Like the classic course's polysIntersect:
   * edge–edge only (a polygon wholly inside another is not reported; bodies are far too large
   * for that to happen within one step). Allocation-free. */
  function polysIntersect(a, ao, aLen, b, bo, bLen) {
    for (let i = 0; i < aLen; i += 2) {
      const j = (i + 2) % aLen;
      for (let k = 0; k < bLen; k += 2) {
        const l = (k + 2) % bLen;
        if (edgesCross(a, ao + i, ao + j, b, bo + k, bo + l)) return true;
      }
    }
    return false;
  }

  /** Squared distance from point P to segment A→B (squared: no sqrt in hot loops). */
  function pointSegmentDist2(px, py, ax, ay, bx, by) {
    const vx = bx - ax;
    const vy = by - ay;
    const len2 = vx * vx + vy * vy;
    let t = len2 > 0 ? ((px - ax) * vx + (py - ay) * vy) / len2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    const ex = ax + t * vx - px;
    const ey = ay + t * vy - py;
    return ex * ex + ey * ey;
  }

  /** Distance from point P to segment A→B. */
  function pointSegmentDistance(px, py, ax, ay, bx, by) {
    return Math.sqrt(pointSegmentDist2(px, py, ax, ay, bx, by));
  }

  /** Corners of a rectangle of width w and length h centred at (x, y), heading angleRad
   * (0 = up the screen, the classic course's convention), written into out[o .. o+7]:
   * front-left, front-right, back-right, back-left. */
  function rectCorners(x, y, angleRad, w, h, out, o) {
    const s = Math.sin(angleRad);
    const c = Math.cos(angleRad);
    const fx = -s * h * 0.5;
    const fy = -c * h * 0.5; // half forward vector
    const rx = c * w * 0.5;
    const ry = -s * w * 0.5; // half right vector
    out[o] = x + fx - rx;
    out[o + 1] = y + fy - ry;
    out[o + 2] = x + fx + rx;
    out[o + 3] = y + fy + ry;
    out[o + 4] = x - fx + rx;
    out[o + 5] = y - fy + ry;
    out[o + 6] = x - fx - rx;
    out[o + 7] = y - fy - ry;
  }

  return {
    DataError,
    mix32,
    deriveSeed,
    nextUniform,
    createRng,
    gaussian,
    cauchy,
    randInt,
    clamp,
    segmentHit,
    edgesCross,
    polysIntersect,
    pointSegmentDist2,
    pointSegmentDistance,
    rectCorners,
  };
});
