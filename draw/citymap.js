/* draw/citymap.js — a city map on the 2D canvas: the street surface as centre lines stroked at
 * each street's width with round joins (the same union of envelopes the borders bound),
 * buildings, borders, barriers, the route and the chequered destination line. Only reads the
 * road; browser-only (Path2D, a CanvasRenderingContext2D). draw/render.js calls it.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('draw/citymap', [], function () {
  'use strict';

  /** A city map's drawing: the street surface as centre lines stroked at each street's width
   * with round joins (the same union of envelopes the borders bound), buildings, borders,
   * barriers and the route. */
  function cityPaths(rd) {
    const byWidth = new Map();
    const borders = new Path2D();
    const barriers = new Path2D();
    const buildings = new Path2D();
    const route = new Path2D();
    for (const e of rd.city.g.edges) {
      let p = byWidth.get(e.width);
      if (!p) byWidth.set(e.width, (p = new Path2D()));
      e.pts.forEach((q, k) => (k ? p.lineTo(q[0], q[1]) : p.moveTo(q[0], q[1])));
    }
    let minX = Infinity;
    let minY = Infinity;
    let maxX = -Infinity;
    let maxY = -Infinity;
    const segs = rd.segs;
    for (let i = 0; i < rd.segKind.length; i++) {
      const k = rd.segKind[i];
      const o = i * 4;
      if (k === 1) continue;
      const target = k === 2 ? barriers : borders;
      target.moveTo(segs[o], segs[o + 1]);
      target.lineTo(segs[o + 2], segs[o + 3]);
      if (k === 0)
        for (const j of [o, o + 2]) {
          minX = Math.min(minX, segs[j]);
          maxX = Math.max(maxX, segs[j]);
          minY = Math.min(minY, segs[j + 1]);
          maxY = Math.max(maxY, segs[j + 1]);
        }
    }
    for (const b of rd.source.buildings || []) {
      b.forEach((q, k) => (k ? buildings.lineTo(q[0], q[1]) : buildings.moveTo(q[0], q[1])));
      buildings.closePath();
    }
    for (let i = 0; i < rd.path.n; i++)
      i ? route.lineTo(rd.path.x[i], rd.path.y[i]) : route.moveTo(rd.path.x[i], rd.path.y[i]);
    return {
      city: true,
      surface: Array.from(byWidth, ([width, path]) => ({ width, path })),
      borders,
      barriers,
      buildings,
      route,
      bounds: { minX, minY, maxX, maxY },
    };
  }

  /** Draws a city road's paths: buildings, the street surface, the route, borders, barriers and the
   * destination line. colors: draw/render.js's palette. */
  function drawCity(ctx, rd, paths, px, COLORS) {
    ctx.fillStyle = COLORS.building;
    ctx.fill(paths.buildings);
    ctx.strokeStyle = COLORS.road;
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    for (const s of paths.surface) {
      ctx.lineWidth = s.width;
      ctx.stroke(s.path);
    }
    ctx.lineCap = 'butt';
    ctx.lineJoin = 'miter';
    ctx.strokeStyle = COLORS.route;
    ctx.lineWidth = Math.max(6 * px, 0.35 * rd.path.w[0]);
    ctx.stroke(paths.route);
    ctx.lineWidth = 2 * px;
    ctx.strokeStyle = COLORS.border;
    ctx.stroke(paths.borders);
    if (0.35 * rd.path.w[0] < 6 * px) {
      // the whole map: streets are a few pixels wide, so the route goes over the borders, solid
      ctx.strokeStyle = COLORS.routeFar;
      ctx.lineWidth = 5 * px;
      ctx.stroke(paths.route);
    }
    ctx.setLineDash([10 * px, 6 * px]);
    ctx.strokeStyle = COLORS.barrier;
    ctx.lineWidth = 3 * px;
    ctx.stroke(paths.barriers);
    ctx.setLineDash([]);
    const last = (rd.gateCount - 1) * 4;
    const g = rd.gates; // the destination line, chequered
    ctx.lineWidth = 8 * px;
    ctx.strokeStyle = '#fff';
    ctx.beginPath();
    ctx.moveTo(g[last], g[last + 1]);
    ctx.lineTo(g[last + 2], g[last + 3]);
    ctx.stroke();
    ctx.setLineDash([8 * px, 8 * px]);
    ctx.strokeStyle = '#111';
    ctx.stroke();
    ctx.setLineDash([]);
  }

  return { cityPaths, drawCity };
});
