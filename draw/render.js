/* draw/render.js — draws the scene on a 2D canvas: road, lane markings, checkpoints, obstacles,
 * traffic, every car (faded) and the followed car with its rays and hit points.
 * Owns: the camera transform and the cached road geometry for drawing. Only reads simulation
 * state; browser-only (it needs a CanvasRenderingContext2D), loaded by the page alone.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('draw/render', [
  'car',
  'draw/citymap',
], function (car, citymap) {
  'use strict';

  const RUNNING = car.STATUS.RUNNING;

  const COLORS = Object.freeze({
    grass: '#2f3b2f',
    road: '#555a60',
    border: '#e8e8e8',
    lane: 'rgba(255,255,255,0.55)',
    gate: 'rgba(255,255,255,0.10)',
    nextGate: 'rgba(255,214,10,0.9)',
    obstacle: '#8b5a2b',
    traffic: '#d9534f',
    car: '#4aa3ff',
    focus: '#1e90ff',
    dead: '#8a8f96',
    ray: 'rgba(255,214,10,0.85)',
    hit: '#ff3b30',
    building: '#3b4048',
    route: 'rgba(74,163,255,0.16)',
    routeFar: 'rgba(74,163,255,0.9)', // the route seen from far away (the whole map)
    barrier: '#ff6b5e',
    adversary: '#ff9f1c',
    plan: 'rgba(56,232,224,0.75)', // open streets: the followed car's plan
    replan: '#ff4fd8', // where it last turned wrong
  });

  const cache = new WeakMap(); // road → { fill: Path2D, borders: Path2D, lanes: Path2D, bounds }

  /** The crash heat map (crashmap.heat) over the road: one translucent square per cell. */
  function drawHeat(ctx, heat) {
    if (!heat || !heat.max) return;
    const c = heat.cellPx;
    for (const [key, v] of heat.cells) {
      const comma = key.indexOf(',');
      const cx = Number(key.slice(0, comma));
      const cy = Number(key.slice(comma + 1));
      const f = v / heat.max;
      ctx.fillStyle = `rgba(255,${Math.round(200 * (1 - f))},0,${(0.25 + 0.6 * f).toFixed(3)})`;
      ctx.fillRect(cx * c, cy * c, c, c);
    }
  }

  function roadPaths(rd) {
    let c = cache.get(rd);
    if (c) return c;
    if (rd.city) {
      c = citymap.cityPaths(rd);
      cache.set(rd, c);
      return c;
    }
    const fill = new Path2D();
    const borders = new Path2D();
    const lanes = new Path2D();
    let minX = Infinity;
    let minY = Infinity;
    let maxX = -Infinity;
    let maxY = -Infinity;
    for (const r of rd.roads) {
      const b = r.borders;
      const n = b.lx.length;
      const closed = r.path.closed;
      const poly = (xs, ys, target, reverse) => {
        for (let k = 0; k < n; k++) {
          const i = reverse ? n - 1 - k : k;
          if (k === 0) target.moveTo(xs[i], ys[i]);
          else target.lineTo(xs[i], ys[i]);
          if (xs[i] < minX) minX = xs[i];
          if (xs[i] > maxX) maxX = xs[i];
          if (ys[i] < minY) minY = ys[i];
          if (ys[i] > maxY) maxY = ys[i];
        }
      };
      if (closed) {
        poly(b.lx, b.ly, fill, false);
        fill.closePath();
        poly(b.rx, b.ry, fill, true);
        fill.closePath();
      } else {
        poly(b.lx, b.ly, fill, false);
        for (let k = n - 1; k >= 0; k--) fill.lineTo(b.rx[k], b.ry[k]);
        fill.closePath();
      }
      poly(b.lx, b.ly, borders, false);
      if (closed) borders.closePath();
      poly(b.rx, b.ry, borders, false);
      if (closed) borders.closePath();
      for (let lane = 1; lane < r.lanes; lane++) {
        const f = lane / r.lanes;
        for (let i = 0; i <= (closed ? n : n - 1); i++) {
          const k = i % n;
          const x = b.lx[k] + (b.rx[k] - b.lx[k]) * f;
          const y = b.ly[k] + (b.ry[k] - b.ly[k]) * f;
          if (i === 0) lanes.moveTo(x, y);
          else lanes.lineTo(x, y);
        }
      }
    }
    c = { fill, borders, lanes, bounds: { minX, minY, maxX, maxY } };
    cache.set(rd, c);
    return c;
  }

  /** The whole-track view: centre and zoom that fit the road's bounds into w × h px. */
  function fitView(rd, w, h, marginPx) {
    const b = roadPaths(rd).bounds;
    const m = marginPx || 30;
    const zoom = Math.min((w - 2 * m) / Math.max(1, b.maxX - b.minX), (h - 2 * m) / Math.max(1, b.maxY - b.minY));
    return { x: (b.minX + b.maxX) / 2, y: (b.minY + b.maxY) / 2, zoom };
  }

  /** Screen (CSS px) → world coordinates under a view. */
  function toWorld(view, w, h, sx, sy) {
    return { x: view.x + (sx - w / 2) / view.zoom, y: view.y + (sy - h / 2) / view.zoom };
  }

  function carsPath(ctx, ep, pick) {
    const c = ep.cars.corners;
    ctx.beginPath();
    for (let i = 0; i < ep.count; i++) if (pick(i)) quad(ctx, c, i * 8);
  }

  /** The road alone (surface, borders, lanes or barriers), for the track editor. view as drawScene. */
  function drawRoad(ctx, w, h, view, rd) {
    const px = 1 / view.zoom;
    ctx.save();
    ctx.translate(w / 2, h / 2);
    ctx.scale(view.zoom, view.zoom);
    ctx.translate(-view.x, -view.y);
    drawSurface(ctx, rd, px, false);
    const g = rd.gates;
    ctx.strokeStyle = 'rgba(255,214,10,0.35)';
    ctx.lineWidth = px;
    ctx.beginPath();
    for (let k = 0; k < rd.gateCount; k++) {
      ctx.moveTo(g[k * 4], g[k * 4 + 1]);
      ctx.lineTo(g[k * 4 + 2], g[k * 4 + 3]);
    }
    ctx.stroke();
    ctx.restore();
  }

  /** Draws one frame. scene = { road, episode, focus, heat? (crashmap.heat), marks?, racers? (race
   * mode), preview? (a planned route: xs, ys), plan? (open streets: xs, ys, replan) }, view = { x, y,
   * zoom }, w × h in CSS px. */
  function drawScene(ctx, w, h, view, scene) {
    const rd = scene.road;
    const ep = scene.episode;
    const focus = scene.focus;
    ctx.save();
    ctx.fillStyle = COLORS.grass;
    ctx.fillRect(0, 0, w, h);
    ctx.translate(w / 2, h / 2);
    ctx.scale(view.zoom, view.zoom);
    ctx.translate(-view.x, -view.y);
    const px = 1 / view.zoom; // one screen pixel in world units
    drawSurface(ctx, rd, px, true);
    drawHeat(ctx, scene.heat);
    drawGates(ctx, rd, ep, focus, px);
    drawObstacles(ctx, rd);
    drawTraffic(ctx, ep, focus);
    drawAdversaries(ctx, ep, focus);
    if (scene.racers) drawRacers(ctx, ep, scene.racers, focus, px);
    else {
      // every car, faded: running ones blue, ended ones grey
      ctx.globalAlpha = 0.18;
      ctx.fillStyle = COLORS.dead;
      carsPath(ctx, ep, (i) => i !== focus && ep.status[i] !== RUNNING);
      ctx.fill();
      ctx.globalAlpha = 0.3;
      ctx.fillStyle = COLORS.car;
      carsPath(ctx, ep, (i) => i !== focus && ep.status[i] === RUNNING);
      ctx.fill();
      ctx.globalAlpha = 1;
      if (focus >= 0) drawFocus(ctx, ep, focus, px);
    }
    drawPreview(ctx, scene.preview, px);
    drawPlan(ctx, scene.plan, px);
    drawMarks(ctx, scene.marks, px);
    ctx.restore();
  }

  /** The road: a city's surface, or a circuit's surface, borders and (with lanes) dashed lanes. */
  function drawSurface(ctx, rd, px, lanes) {
    const paths = roadPaths(rd);
    if (paths.city) {
      citymap.drawCity(ctx, rd, paths, px, COLORS);
      return;
    }
    ctx.fillStyle = COLORS.road;
    ctx.fill(paths.fill, 'evenodd');
    ctx.lineWidth = 2 * px;
    ctx.strokeStyle = COLORS.border;
    ctx.stroke(paths.borders);
    if (!lanes) return;
    ctx.setLineDash([14, 12]);
    ctx.strokeStyle = COLORS.lane;
    ctx.stroke(paths.lanes);
    ctx.setLineDash([]);
  }

  /** Checkpoint gates, the followed car's next one highlighted (on a corridor or a circuit). */
  function drawGates(ctx, rd, ep, focus, px) {
    const g = rd.gates;
    ctx.strokeStyle = COLORS.gate;
    ctx.lineWidth = 1 * px;
    ctx.beginPath();
    for (let k = 0; k < rd.gateCount; k++) {
      ctx.moveTo(g[k * 4], g[k * 4 + 1]);
      ctx.lineTo(g[k * 4 + 2], g[k * 4 + 3]);
    }
    ctx.stroke();
    if (focus < 0 || ep.status[focus] !== RUNNING || rd.nav) return; // open streets: checkpoints are shares of the way
    const nx = ((ep.checkpoints[focus] + 1) % rd.gateCount) * 4;
    ctx.strokeStyle = COLORS.nextGate;
    ctx.lineWidth = 3 * px;
    ctx.beginPath();
    ctx.moveTo(g[nx], g[nx + 1]);
    ctx.lineTo(g[nx + 2], g[nx + 3]);
    ctx.stroke();
  }

  function drawObstacles(ctx, rd) {
    ctx.fillStyle = COLORS.obstacle;
    for (const o of rd.obstacles) {
      ctx.beginPath();
      quad(ctx, o.poly, 0);
      ctx.fill();
    }
  }

  /** The traffic; a vehicle that is a ghost to the followed car (it started its path again next to
   * it: traffic.js updateGhosts) faded, as that car neither sees nor meets it. */
  function drawTraffic(ctx, ep, focus) {
    const t = ep.traffic;
    ctx.fillStyle = COLORS.traffic;
    vehicleQuads(ctx, t.corners, 0, t.count, focus >= 0 ? ep.world.ghost : null, focus * t.count);
  }

  /** Fills vehicles first … first + n − 1 of corners, those whose flag (flags[base + j], when flags is
   * given) is 1 faded: ghosts of the followed car. */
  function vehicleQuads(ctx, corners, first, n, flags, base) {
    for (let faded = 0; faded <= 1; faded++) {
      ctx.globalAlpha = faded ? 0.3 : 1;
      ctx.beginPath();
      for (let j = 0; j < n; j++) if ((flags ? flags[base + j] : 0) === faded) quad(ctx, corners, (first + j) * 8);
      ctx.fill();
    }
    ctx.globalAlpha = 1;
  }

  /** Adds the quadrilateral of 4 corners (x, y each) at c[o ..] to the current path. */
  function quad(ctx, c, o) {
    ctx.moveTo(c[o], c[o + 1]);
    ctx.lineTo(c[o + 2], c[o + 3]);
    ctx.lineTo(c[o + 4], c[o + 5]);
    ctx.lineTo(c[o + 6], c[o + 7]);
    ctx.closePath();
  }

  /** The followed car's own adversarial vehicles (adversary.js; each car meets its own). */
  function drawAdversaries(ctx, ep, focus) {
    const a = ep.adversaries;
    if (!a || !a.per || focus < 0) return;
    ctx.fillStyle = COLORS.adversary;
    vehicleQuads(ctx, a.corners, focus * a.per, a.per, ep.world.advGhost, focus * a.per); // its ghosts faded
  }

  /** Race mode: every racer in its colour, the followed one with its rays. */
  function drawRacers(ctx, ep, racers, focus, px) {
    for (const r of racers) {
      if (r.index === focus) continue;
      ctx.globalAlpha = ep.status[r.index] === 0 || ep.status[r.index] === 1 ? 1 : 0.4;
      ctx.fillStyle = r.color;
      carsPath(ctx, ep, (k) => k === r.index);
      ctx.fill();
    }
    ctx.globalAlpha = 1;
    if (focus >= 0) drawFocus(ctx, ep, focus, px, racers[focus] && racers[focus].color);
  }

  /** Open streets: the followed car's plan to the destination from where it is (a cyan line), and
   * the place it last turned wrong and re-planned (a magenta ring). */
  function drawPlan(ctx, plan, px) {
    if (!plan) return;
    ctx.beginPath();
    for (let i = 0; i < plan.xs.length; i++) ctx.lineTo(plan.xs[i], plan.ys[i]);
    ctx.lineWidth = Math.max(4 * px, 3);
    ctx.strokeStyle = COLORS.plan;
    ctx.stroke();
    if (!plan.replan) return;
    ctx.lineWidth = 3 * px;
    ctx.strokeStyle = COLORS.replan;
    ctx.beginPath();
    ctx.arc(plan.replan.x, plan.replan.y, 10 * px + 20, 0, 2 * Math.PI);
    ctx.stroke();
  }

  /** Destination (chequered ring) and stops (rings) of a race. */
  /** A planned route ({ xs, ys }): a dashed line, wide enough to see from the whole map. */
  function drawPreview(ctx, line, px) {
    if (!line || !line.xs.length) return;
    ctx.beginPath();
    for (let i = 0; i < line.xs.length; i++) ctx.lineTo(line.xs[i], line.ys[i]);
    ctx.lineWidth = 5 * px;
    ctx.strokeStyle = '#ffd60a';
    ctx.setLineDash([14 * px, 10 * px]);
    ctx.stroke();
    ctx.setLineDash([]);
  }

  function drawMarks(ctx, marks, px) {
    for (const m of marks || []) {
      ctx.lineWidth = 6 * px;
      ctx.strokeStyle = m.kind === 'destination' ? '#fff' : '#ffd60a';
      ctx.beginPath();
      ctx.arc(m.x, m.y, 24 * px + 20, 0, 2 * Math.PI);
      ctx.stroke();
      if (m.kind === 'destination') {
        ctx.setLineDash([8 * px, 8 * px]);
        ctx.strokeStyle = '#111';
        ctx.stroke();
        ctx.setLineDash([]);
      }
    }
  }

  function drawFocus(ctx, ep, i, px, color) {
    const s = ep.carSensors === null ? ep.sensor : ep.carSensors[i]; // a real race: the racer's own fan
    const nr = s.rayCount;
    const x = ep.cars.x[i];
    const y = ep.cars.y[i];
    const sn = ep.cars.sin[i];
    const cs = ep.cars.cos[i];
    if (ep.status[i] === RUNNING) {
      ctx.lineWidth = 1.5 * px;
      for (let r = 0; r < nr; r++) {
        const d = ep.dists[i * nr + r];
        const dx = -(sn * s.cosRel[r] + cs * s.sinRel[r]);
        const dy = -(cs * s.cosRel[r] - sn * s.sinRel[r]);
        ctx.strokeStyle = COLORS.ray;
        ctx.beginPath();
        ctx.moveTo(x, y);
        ctx.lineTo(x + dx * d, y + dy * d);
        ctx.stroke();
        if (d < s.rayLengthPx) {
          ctx.fillStyle = COLORS.hit;
          ctx.beginPath();
          ctx.arc(x + dx * d, y + dy * d, 4 * px, 0, 2 * Math.PI);
          ctx.fill();
        }
      }
    }
    const driven = ep.status[i] === RUNNING || ep.status[i] === car.STATUS.FINISHED;
    ctx.fillStyle = driven ? color || COLORS.focus : COLORS.dead;
    carsPath(ctx, ep, (k) => k === i);
    ctx.fill();
    ctx.strokeStyle = '#fff';
    ctx.lineWidth = 1.5 * px;
    ctx.stroke();
  }

  return { COLORS, roadPaths, fitView, toWorld, drawScene, drawRoad, drawHeat };
});
