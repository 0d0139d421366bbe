/* draw/render3d.js — the 3D view (Phase 3, Fig. 10): a perspective view of the road, lane markings,
 * kerbs, barriers, obstacles, extruded buildings (on OSM maps), traffic and every car, with a
 * chase camera or the followed car's first-person view. WebGL 2, no library; it only reads
 * simulation state. Browser-only, loaded by the page alone.
 *
 * World px (x, y down the screen) map to GL as X = x, Z = y, Y = height (px; 16 px = 1 m on maps).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('draw/render3d', [
  'car',
  'draw/mesh3d',
], function (car, mesh3d) {
  'use strict';

  const { C, H, FLOATS, UP, mesh, box, staticMesh } = mesh3d;

  const RUNNING = car.STATUS.RUNNING;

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

  return { create };
});
