/* eval/crashmap.js — where the population crashed, generation by generation (Fig. 8): crash points
 * per generation, and a heat grid over any range of generations for drawing. DOM-free; must
 * not import anything but car. The page records each generation's crashes and draws the grid under
 * the cars, so one sees earlier crash zones cool down as the controllers learn to avoid them.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/crashmap', ['car'], function (car) {
  'use strict';

  const DEFAULTS = Object.freeze({
    cellPx: 40, // px: side of a heat cell
    maxGenerations: 500, // generations kept (the oldest are dropped)
  });

  function createCrashMap(options) {
    return Object.assign({ generations: [] }, DEFAULTS, options || {}); // generations: [{ generation, xs, ys }]
  }

  /** Where the cars whose episodes ended in a crash or off the road stopped: { xs, ys } of the
   * cars' final positions x[i], y[i] for every i with car.crashed(status[i]). */
  function crashPoints(status, x, y) {
    const xs = [];
    const ys = [];
    for (let i = 0; i < status.length; i++) {
      if (!car.crashed(status[i])) continue;
      xs.push(x[i]);
      ys.push(y[i]);
    }
    return { xs: Float32Array.from(xs), ys: Float32Array.from(ys) };
  }

  /** Records generation g's crash points from a finished episode ep. */
  function recordEpisode(map, g, ep) {
    const p = crashPoints(ep.status, ep.cars.x, ep.cars.y);
    recordPoints(map, g, p.xs, p.ys);
  }

  /** Records crash points given as arrays (e.g. from a worker's generation message). */
  function recordPoints(map, g, xs, ys) {
    map.generations = map.generations.filter((r) => r.generation !== g);
    map.generations.push({ generation: g, xs, ys });
    if (map.generations.length > map.maxGenerations) map.generations.shift();
  }

  /** The heat grid of generations [g0, g1]: { cells: Map key → count, max, cellPx, total }. */
  function heat(map, g0, g1) {
    const cells = new Map();
    const c = map.cellPx;
    let max = 0;
    let total = 0;
    for (const r of map.generations) {
      if (r.generation < g0 || r.generation > g1) continue;
      for (let k = 0; k < r.xs.length; k++) {
        const key = `${Math.floor(r.xs[k] / c)},${Math.floor(r.ys[k] / c)}`;
        const v = (cells.get(key) || 0) + 1;
        cells.set(key, v);
        if (v > max) max = v;
        total++;
      }
    }
    return { cells, max, total, cellPx: c };
  }

  /** Crash count of each recorded generation: [{ generation, crashes }]. */
  function perGeneration(map) {
    return map.generations.map((r) => ({ generation: r.generation, crashes: r.xs.length }));
  }

  return { DEFAULTS, createCrashMap, crashPoints, recordEpisode, recordPoints, heat, perGeneration };
});
