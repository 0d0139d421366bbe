/* draw/render3d.js — the 3D view (Phase 3, Fig. 10): a perspective view of the road, lane markings,
 * kerbs, barriers, obstacles, extruded buildings (on OSM maps), traffic and every car, with a
 * chase camera or the followed car's first-person view. WebGL 2, no library; it only reads
 * simulation state. Browser-only, loaded by the page alone.
 *
 * World px (x, y down the screen) map to GL as X = x, Z = y, Y = height (px; 16 px = 1 m on maps).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('draw/render3d', ['car'], function (car) {
  'use strict';

  const RUNNING = car.STATUS.RUNNING;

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

  const VS = `#version 300 es
  in vec3 aPos; in vec3 aNormal; in vec3 aColor;
  uniform mat4 uViewProj; uniform vec3 uEye;
  out vec3 vColor; out vec3 vPos;
  void main() {
    vec3 light = normalize(vec3(0.4, 1.0, 0.3));
    float l = 0.45 + 0.55 * max(dot(normalize(aNormal), light), 0.0);
    vColor = aColor * l;
    vPos = aPos;
    gl_Position = uViewProj * vec4(aPos, 1.0);
  }`;
  const FS = `#version 300 es
  precision highp float;
  in vec3 vColor; in vec3 vPos; uniform vec3 uSky; uniform vec3 uEye; out vec4 outColor;
  void main() {
    float fog = clamp((distance(vPos, uEye) - 2500.0) / 8000.0, 0.0, 0.85); // per fragment: the ground is one big quad
    outColor = vec4(mix(vColor, uSky, fog), 1.0);
  }`;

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

  // ---- matrices (column-major, as WebGL wants) ---------------------------------------------------
  function perspective(fovy, aspect, near, far) {
    const f = 1 / Math.tan(fovy / 2);
    const nf = 1 / (near - far);
    return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0];
  }
  function lookAt(e, t, u) {
    let zx = e[0] - t[0];
    let zy = e[1] - t[1];
    let zz = e[2] - t[2];
    let l = Math.hypot(zx, zy, zz);
    zx /= l;
    zy /= l;
    zz /= l;
    let xx = u[1] * zz - u[2] * zy;
    let xy = u[2] * zx - u[0] * zz;
    let xz = u[0] * zy - u[1] * zx;
    l = Math.hypot(xx, xy, xz);
    xx /= l;
    xy /= l;
    xz /= l;
    const yx = zy * xz - zz * xy;
    const yy = zz * xx - zx * xz;
    const yz = zx * xy - zy * xx;
    return [
      xx,
      yx,
      zx,
      0,
      xy,
      yy,
      zy,
      0,
      xz,
      yz,
      zz,
      0,
      -(xx * e[0] + xy * e[1] + xz * e[2]),
      -(yx * e[0] + yy * e[1] + yz * e[2]),
      -(zx * e[0] + zy * e[1] + zz * e[2]),
      1,
    ];
  }
  function mul(a, b) {
    const o = new Array(16);
    for (let c = 0; c < 4; c++)
      for (let r = 0; r < 4; r++) {
        let s = 0;
        for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
        o[c * 4 + r] = s;
      }
    return o;
  }

  /** Sets up WebGL 2 on canvas: { ok: true, draw } or { ok: false, reason }. */
  function create(canvas) {
    // MSAA in software GL (headless) costs more than it shows
    const antialias = !/HeadlessChrome/.test(navigator.userAgent);
    const gl = canvas.getContext('webgl2', { antialias, preserveDrawingBuffer: false });
    if (!gl) return { ok: false, reason: 'the 3D view needs WebGL 2, which this browser does not offer here' };
    const prog = program(gl);
    if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) {
      return { ok: false, reason: `the 3D view could not start: ${gl.getProgramInfoLog(prog)}` };
    }
    const loc = {
      pos: gl.getAttribLocation(prog, 'aPos'),
      normal: gl.getAttribLocation(prog, 'aNormal'),
      color: gl.getAttribLocation(prog, 'aColor'),
      vp: gl.getUniformLocation(prog, 'uViewProj'),
      eye: gl.getUniformLocation(prog, 'uEye'),
      sky: gl.getUniformLocation(prog, 'uSky'),
    };
    const r = { canvas, gl, prog, loc };
    r.stat = { rd: null, buf: gl.createBuffer(), vao: null, count: 0 };
    r.stat.vao = vertexArray(gl, loc, r.stat.buf);
    r.dyn = { buf: gl.createBuffer(), vao: null, data: new Float32Array(0) };
    r.dyn.vao = vertexArray(gl, loc, r.dyn.buf);
    return { ok: true, draw: (w, h, scene, mode, scale) => draw(r, w, h, scene, mode, scale), gl };
  }

  /** The linked shader program (its link status is for the caller to check). */
  function program(gl) {
    const sh = (type, src) => {
      const s = gl.createShader(type);
      gl.shaderSource(s, src);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
      return s;
    };
    const prog = gl.createProgram();
    gl.attachShader(prog, sh(gl.VERTEX_SHADER, VS));
    gl.attachShader(prog, sh(gl.FRAGMENT_SHADER, FS));
    gl.linkProgram(prog);
    return prog;
  }

  /** A vertex array reading position, normal and colour (FLOATS per vertex) from buf. */
  function vertexArray(gl, loc, buf) {
    const v = gl.createVertexArray();
    gl.bindVertexArray(v);
    gl.bindBuffer(gl.ARRAY_BUFFER, buf);
    for (const [l, off] of [[loc.pos, 0], [loc.normal, 3], [loc.color, 6]]) {
      gl.enableVertexAttribArray(l);
      gl.vertexAttribPointer(l, 3, gl.FLOAT, false, FLOATS * 4, off * 4);
    }
    gl.bindVertexArray(null);
    return v;
  }

  /** Draws the scene (draw/render.js's { road, episode, focus, racers? }) from camera mode 'chase'
   * or 'first', on a backing store of scale × the CSS size × devicePixelRatio (draw/resolution.js;
   * the canvas is stretched to its CSS size, so a lower scale draws fewer, bigger pixels). */
  function draw(r, w, h, scene, mode, scale) {
    const { canvas, gl, loc, stat, dyn } = r;
    const dpr = (window.devicePixelRatio || 1) * (scale > 0 ? scale : 1);
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    if (stat.rd !== scene.road) {
      const data = staticMesh(scene.road);
      gl.bindBuffer(gl.ARRAY_BUFFER, stat.buf);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      stat.count = data.length / FLOATS;
      stat.rd = scene.road;
    }
    const data = carsMesh(scene, mode);
    gl.bindBuffer(gl.ARRAY_BUFFER, dyn.buf);
    if (data.length > dyn.data.length) {
      gl.bufferData(gl.ARRAY_BUFFER, data.length * 4 * 2, gl.DYNAMIC_DRAW);
      dyn.data = new Float32Array(data.length * 2);
    }
    gl.bufferSubData(gl.ARRAY_BUFFER, 0, data);
    const cam = cameraOf(scene, mode, w, h);
    gl.viewport(0, 0, canvas.width, canvas.height);
    gl.clearColor(C.sky[0], C.sky[1], C.sky[2], 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.useProgram(r.prog);
    gl.uniformMatrix4fv(loc.vp, false, cam.vp);
    gl.uniform3fv(loc.eye, cam.eye);
    gl.uniform3fv(loc.sky, C.sky);
    gl.bindVertexArray(stat.vao);
    gl.drawArrays(gl.TRIANGLES, 0, stat.count);
    gl.bindVertexArray(dyn.vao);
    gl.drawArrays(gl.TRIANGLES, 0, data.length / FLOATS);
    gl.bindVertexArray(null);
    return { triangles: (stat.count + data.length / FLOATS) / 3, pixels: canvas.width * canvas.height };
  }

  /** This frame's cars, traffic and the focused car's adversaries, as triangles. */
  function carsMesh(scene, mode) {
    const ep = scene.episode;
    const f = Math.max(0, scene.focus);
    const m = mesh();
    const cars = ep.cars;
    const t = ep.traffic;
    const a = ep.adversaries;
    const colorOf = (i) => {
      if (scene.racers && scene.racers[i]) {
        const c = scene.racers[i].color;
        return [1, 3, 5].map((k) => parseInt(c.slice(k, k + 2), 16) / 255);
      }
      return i === f ? C.focus : ep.status[i] === RUNNING ? C.car : C.dead;
    };
    for (let i = 0; i < ep.count; i++) {
      // first person: no own bonnet, and the population's ghosts would fill the view
      if (mode === 'first' && (i === f || !scene.racers)) continue;
      if (i === f || ep.status[i] === RUNNING || scene.racers) box(m, cars.corners, i * 8, H.car, colorOf(i));
    }
    for (let k = 0; k < t.count; k++) box(m, t.corners, k * 8, H.car, C.traffic);
    if (a && a.per) for (let j = 0; j < a.per; j++) box(m, a.corners, (f * a.per + j) * 8, H.car, C.adversary);
    return Float32Array.from(m.a);
  }

  /** The eye and the view-projection matrix: behind and above the focused car, or at its wheel. */
  function cameraOf(scene, mode, w, h) {
    const cars = scene.episode.cars;
    const f = Math.max(0, scene.focus);
    const x = cars.x[f];
    const y = cars.y[f];
    const fx = -cars.sin[f];
    const fy = -cars.cos[f];
    const first = mode === 'first';
    const eye = first ? [x + fx * 8, 17, y + fy * 8] : [x - fx * 230, 120, y - fy * 230];
    const target = first ? [x + fx * 400, 12, y + fy * 400] : [x + fx * 160, 10, y + fy * 160];
    const fov = ((first ? 70 : 55) * Math.PI) / 180;
    const vp = mul(perspective(fov, w / h, 2, 12000), lookAt(eye, target, UP)); // near 2 px, far 12,000 px
    return { eye, vp };
  }

  return { create, earClip, staticMesh };
});
