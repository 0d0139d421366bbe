/* draw/mesh3d.js — the triangles of the 3D view: a growable triangle list, walls, boxes and
 * flat polygons, ear-clipped building roofs, and the static scene of a road (ground, surface,
 * lane marks, kerbs, barriers, obstacles, buildings) with its colours and heights. DOM-free:
 * it builds arrays that draw/render3d.js uploads, and reads the road only.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('draw/mesh3d', [], function () {
  'use strict';

  const C = Object.freeze({
    grass: [0.2, 0.27, 0.2],
    road: [0.33, 0.35, 0.38],
    lane: [0.85, 0.85, 0.8],
    kerb: [0.78, 0.78, 0.76],
    barrier: [0.95, 0.32, 0.28],
    obstacle: [0.55, 0.36, 0.18],
    traffic: [0.85, 0.33, 0.31],
    adversary: [1, 0.62, 0.11],
    car: [0.29, 0.64, 1],
    focus: [0.12, 0.56, 1],
    dead: [0.54, 0.56, 0.59],
    building: [0.62, 0.6, 0.56],
    roof: [0.42, 0.4, 0.38],
    sky: [0.53, 0.68, 0.85],
  });
  const H = Object.freeze({ road: 0.5, lane: 0.9, kerb: 6, barrier: 14, car: 22, obstacle: 22, building: [160, 400] });

  const FLOATS = 9; // per vertex: position 3, normal 3, colour 3

  /** A growable list of triangles. */
  function mesh() {
    const a = [];
    return {
      a,
      tri(p, q, r, n, c) {
        for (const v of [p, q, r]) a.push(v[0], v[1], v[2], n[0], n[1], n[2], c[0], c[1], c[2]);
      },
      quad(p, q, r, s, n, c) {
        this.tri(p, q, r, n, c);
        this.tri(p, r, s, n, c);
      },
    };
  }

  const UP = [0, 1, 0];
  const flat = (m, xy, h, c) => {
    for (let k = 1; k + 1 < xy.length / 2; k++)
      m.tri([xy[0], h, xy[1]], [xy[2 * k], h, xy[2 * k + 1]], [xy[2 * k + 2], h, xy[2 * k + 3]], UP, c);
  };

  /** A vertical wall on segment (x1, y1)–(x2, y2) from h0 to h1. */
  function wall(m, x1, y1, x2, y2, h0, h1, c) {
    const dx = x2 - x1;
    const dy = y2 - y1;
    const l = Math.hypot(dx, dy) || 1;
    const n = [dy / l, 0, -dx / l];
    m.quad([x1, h0, y1], [x2, h0, y2], [x2, h1, y2], [x1, h1, y1], n, c);
  }

  /** A box on a quad footprint (4 corners, flat array from offset o) of height h. */
  function box(m, c8, o, h, col) {
    for (let k = 0; k < 4; k++) {
      const j = (k + 1) % 4;
      wall(m, c8[o + 2 * k], c8[o + 2 * k + 1], c8[o + 2 * j], c8[o + 2 * j + 1], 0, h, col);
    }
    m.quad(
      [c8[o], h, c8[o + 1]],
      [c8[o + 2], h, c8[o + 3]],
      [c8[o + 4], h, c8[o + 5]],
      [c8[o + 6], h, c8[o + 7]],
      UP,
      col,
    );
  }

  /** Ear clipping of a simple polygon [[x, y], …] into triangles (indices); a fan when it fails. */
  function earClip(pts) {
    const n = pts.length;
    const idx = Array.from({ length: n }, (_, i) => i);
    const out = [];
    let area = 0;
    for (let i = 0; i < n; i++) {
      const p = pts[i];
      const q = pts[(i + 1) % n];
      area += p[0] * q[1] - q[0] * p[1];
    }
    const s = area > 0 ? 1 : -1;
    const cross = (a, b, c) => s * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    const inside = (p, a, b, c) => cross(a, b, p) > 0 && cross(b, c, p) > 0 && cross(c, a, p) > 0;
    let guard = 0;
    while (idx.length > 3 && guard++ < 10 * n) {
      let cut = false;
      for (let k = 0; k < idx.length; k++) {
        const i0 = idx[(k + idx.length - 1) % idx.length];
        const i1 = idx[k];
        const i2 = idx[(k + 1) % idx.length];
        const a = pts[i0];
        const b = pts[i1];
        const c = pts[i2];
        if (cross(a, b, c) <= 0) continue;
        if (idx.some((j) => j !== i0 && j !== i1 && j !== i2 && inside(pts[j], a, b, c))) continue;
        out.push(i0, i1, i2);
        idx.splice(k, 1);
        cut = true;
        break;
      }
      if (!cut) break;
    }
    if (idx.length === 3) out.push(idx[0], idx[1], idx[2]);
    else for (let k = 1; k + 1 < idx.length; k++) out.push(idx[0], idx[k], idx[k + 1]);
    return out;
  }

  /** The static scene of a road: ground, surface, lane marks, kerbs, barriers, obstacles, buildings. */
  function staticMesh(rd) {
    const m = mesh();
    ground(m, rd);
    if (rd.city) {
      for (const p of rd.city.pieces) flat(m, p.poly, H.road, C.road);
      for (const e of rd.city.g.edges) {
        if (!e.oneway) dashes(m, e.pts.map((q) => q[0]), e.pts.map((q) => q[1]), 3, 30, 40);
      }
      buildings(m, rd.source.buildings || []);
    } else for (const r of rd.roads) circuit(m, r);
    for (let i = 0; i < rd.segKind.length; i++) {
      const k = rd.segKind[i];
      const o = i * 4;
      if (k === 1) continue;
      const s = rd.segs;
      wall(m, s[o], s[o + 1], s[o + 2], s[o + 3], 0, k === 2 ? H.barrier : H.kerb, k === 2 ? C.barrier : C.kerb);
    }
    for (const ob of rd.obstacles) box(m, ob.poly, 0, H.obstacle, C.obstacle);
    return Float32Array.from(m.a);
  }

  /** Grass under the whole road, 3000 px beyond its segments. */
  function ground(m, rd) {
    let x0 = Infinity;
    let y0 = Infinity;
    let x1 = -Infinity;
    let y1 = -Infinity;
    for (let i = 0; i < rd.segs.length; i += 2) {
      x0 = Math.min(x0, rd.segs[i]);
      x1 = Math.max(x1, rd.segs[i]);
      y0 = Math.min(y0, rd.segs[i + 1]);
      y1 = Math.max(y1, rd.segs[i + 1]);
    }
    const g = 3000;
    m.quad([x0 - g, 0, y0 - g], [x1 + g, 0, y0 - g], [x1 + g, 0, y1 + g], [x0 - g, 0, y1 + g], UP, C.grass);
  }

  /** Extruded buildings (a height of their own each) with flat roofs. */
  function buildings(m, list) {
    let k = 0;
    for (const b of list) {
      const h = H.building[0] + (((k++ * 2654435761) % 1000) / 1000) * (H.building[1] - H.building[0]);
      for (let i = 0; i < b.length; i++) {
        const p = b[i];
        const q = b[(i + 1) % b.length];
        wall(m, p[0], p[1], q[0], q[1], 0, h, C.building);
      }
      const t = earClip(b);
      const roof = (v) => [b[v][0], h, b[v][1]];
      for (let i = 0; i < t.length; i += 3) m.tri(roof(t[i]), roof(t[i + 1]), roof(t[i + 2]), UP, C.roof);
    }
  }

  /** A circuit road's surface between its borders, and dashed lines between its lanes. */
  function circuit(m, r) {
    const b = r.borders;
    const n = b.lx.length;
    const segs = r.path.closed ? n : n - 1;
    for (let i = 0; i < segs; i++) {
      const j = (i + 1) % n;
      const l = (k) => [b.lx[k], H.road, b.ly[k]];
      const rt = (k) => [b.rx[k], H.road, b.ry[k]];
      m.quad(l(i), rt(i), rt(j), l(j), UP, C.road);
    }
    for (let lane = 1; lane < r.lanes; lane++) {
      const f = lane / r.lanes;
      const xs = [];
      const ys = [];
      for (let i = 0; i <= segs; i++) {
        const k = i % n;
        xs.push(b.lx[k] + (b.rx[k] - b.lx[k]) * f);
        ys.push(b.ly[k] + (b.ry[k] - b.ly[k]) * f);
      }
      dashes(m, xs, ys, 3, 14, 12);
    }
  }

  /** A dashed lane mark along the polyline xs, ys: width, dash and gap in px. */
  function dashes(m, xs, ys, width, dash, gap) {
    let phase = 0;
    for (let i = 0; i + 1 < xs.length; i++) {
      const dx = xs[i + 1] - xs[i];
      const dy = ys[i + 1] - ys[i];
      const l = Math.hypot(dx, dy);
      if (!l) continue;
      const ux = dx / l;
      const uy = dy / l;
      const nx = (-uy * width) / 2;
      const ny = (ux * width) / 2;
      for (let s = -phase; s < l; s += dash + gap) {
        const a = Math.max(0, s);
        const e = Math.min(l, s + dash);
        if (e <= a) continue;
        const ax = xs[i] + ux * a;
        const ay = ys[i] + uy * a;
        const ex = xs[i] + ux * e;
        const ey = ys[i] + uy * e;
        const p1 = [ax - nx, H.lane, ay - ny];
        const p2 = [ax + nx, H.lane, ay + ny];
        m.quad(p1, p2, [ex + nx, H.lane, ey + ny], [ex - nx, H.lane, ey - ny], UP, C.lane);
      }
      phase = (phase + l) % (dash + gap);
    }
  }

  return { C, H, FLOATS, UP, mesh, flat, wall, box, earClip, staticMesh };
});
