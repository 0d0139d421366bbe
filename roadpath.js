/* roadpath.js — a road's centre line: Catmull–Rom expansion of its control points, arc length,
 * the point and heading at any distance along it, its borders offset by the half-width (mitred,
 * and checked for curves too tight for the width), and the nearest point of the line to a place.
 * Must not import anything but utils, grid and trackformat; never touches the browser.
 *
 * Coordinates are canvas pixels, y down; heading angle 0 points up the screen (−y), as in the
 * classic course. "along" is arc length in px from the first point of the road.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('roadpath', [
  'utils',
  'grid',
  'formats/trackformat',
], function (utils, grid, trackformat) {
  'use strict';

  const DEFAULTS = Object.freeze({
    smooth: 0, // Catmull–Rom subdivisions per control segment (0 = straight segments)
    maxMiter: 3, // cap on the border offset at sharp corners, in half-widths
  });

  /** Catmull–Rom expansion of a road's control points; widths are interpolated linearly. */
  function expandRoad(road) {
    const pts = road.points;
    const n = pts.length;
    const closed = !!road.closed;
    const widths = road.widths || pts.map(() => road.width);
    const sub = road.smooth || DEFAULTS.smooth;
    const xs = [];
    const ys = [];
    const ws = [];
    const at = (i) => (closed ? pts[(i + n) % n] : pts[Math.max(0, Math.min(n - 1, i))]);
    const segCount = closed ? n : n - 1;
    for (let i = 0; i < segCount; i++) {
      const p0 = at(i - 1);
      const p1 = at(i);
      const p2 = at(i + 1);
      const p3 = at(i + 2);
      const w1 = widths[i];
      const w2 = widths[(i + 1) % n];
      const steps = sub > 0 ? sub : 1;
      for (let k = 0; k < steps; k++) {
        const t = k / steps;
        const t2 = t * t;
        const t3 = t2 * t;
        if (sub > 0) {
          xs.push(
            0.5 *
              (2 * p1[0] +
                (-p0[0] + p2[0]) * t +
                (2 * p0[0] - 5 * p1[0] + 4 * p2[0] - p3[0]) * t2 +
                (-p0[0] + 3 * p1[0] - 3 * p2[0] + p3[0]) * t3),
          );
          ys.push(
            0.5 *
              (2 * p1[1] +
                (-p0[1] + p2[1]) * t +
                (2 * p0[1] - 5 * p1[1] + 4 * p2[1] - p3[1]) * t2 +
                (-p0[1] + 3 * p1[1] - 3 * p2[1] + p3[1]) * t3),
          );
        } else {
          xs.push(p1[0]);
          ys.push(p1[1]);
        }
        ws.push(w1 + (w2 - w1) * t);
      }
    }
    if (!closed) {
      xs.push(pts[n - 1][0]);
      ys.push(pts[n - 1][1]);
      ws.push(widths[n - 1]);
    }
    return makePath(xs, ys, ws, closed);
  }

  /** A polyline with cumulative arc length; closed paths wrap from the last point to the first. */
  function makePath(xs, ys, ws, closed) {
    const n = xs.length;
    const segs = closed ? n : n - 1;
    const cum = new Float64Array(segs + 1);
    for (let i = 0; i < segs; i++) {
      const j = (i + 1) % n;
      cum[i + 1] = cum[i] + Math.hypot(xs[j] - xs[i], ys[j] - ys[i]);
    }
    return {
      x: Float64Array.from(xs),
      y: Float64Array.from(ys),
      w: Float64Array.from(ws),
      closed,
      n,
      segs,
      cum,
      length: cum[segs],
    };
  }

  /** Point, unit tangent and width at arc length s on a path, written into out
   * ([x, y, tx, ty, width]); hint (a segment index) makes sequential look-ups O(1).
   * Returns the segment index, to pass back as the next hint. Allocation-free. */
  function pointAt(path, s, out, hint) {
    out[0] = s;
    return pointAtInPlace(path, out, hint);
  }

  /** pointAt with s read from out[0]: the hot-loop form (a double passed as an argument to a
   * call that is not inlined is boxed on the heap; one read from an array is not). */
  function pointAtInPlace(path, out, hint) {
    let s = out[0];
    const L = path.length;
    const cum = path.cum;
    if (path.closed) {
      s %= L;
      if (s < 0) s += L;
    } else s = s < 0 ? 0 : s > L ? L : s;
    let i = hint > 0 && hint < path.segs ? hint : 0;
    while (i > 0 && cum[i] > s) i--;
    while (i < path.segs - 1 && cum[i + 1] < s) i++;
    const j = (i + 1) % path.n;
    const len = cum[i + 1] - cum[i];
    const t = len > 0 ? (s - cum[i]) / len : 0;
    const dx = path.x[j] - path.x[i];
    const dy = path.y[j] - path.y[i];
    out[0] = path.x[i] + dx * t;
    out[1] = path.y[i] + dy * t;
    out[2] = len > 0 ? dx / len : 0;
    out[3] = len > 0 ? dy / len : -1;
    out[4] = path.w[i] + (path.w[j] - path.w[i]) * t;
    return i;
  }

  /** Heading angle (0 = up, the classic convention) of a unit direction (tx, ty). */
  function headingOf(tx, ty) {
    return Math.atan2(-tx, -ty);
  }

  /** Left and right border polylines of a path (offset by ± width / 2 along the mitred normal). */
  function offsetBorders(path) {
    const n = path.n;
    const lx = new Float64Array(n);
    const ly = new Float64Array(n);
    const rx = new Float64Array(n);
    const ry = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      const hasPrev = path.closed || i > 0;
      const hasNext = path.closed || i < n - 1;
      const p = (i - 1 + n) % n;
      const q = (i + 1) % n;
      let ax = 0;
      let ay = 0;
      let bx = 0;
      let by = 0;
      if (hasPrev) {
        const d = Math.hypot(path.x[i] - path.x[p], path.y[i] - path.y[p]);
        ax = -(path.y[i] - path.y[p]) / d;
        ay = (path.x[i] - path.x[p]) / d;
      }
      if (hasNext) {
        const d = Math.hypot(path.x[q] - path.x[i], path.y[q] - path.y[i]);
        bx = -(path.y[q] - path.y[i]) / d;
        by = (path.x[q] - path.x[i]) / d;
      }
      if (!hasPrev) {
        ax = bx;
        ay = by;
      }
      if (!hasNext) {
        bx = ax;
        by = ay;
      }
      let nx = ax + bx;
      let ny = ay + by;
      const nl = Math.hypot(nx, ny) || 1;
      nx /= nl;
      ny /= nl;
      const cos = nx * bx + ny * by;
      const scale = Math.min(DEFAULTS.maxMiter, 1 / Math.max(cos, 1e-6)) * path.w[i] * 0.5;
      rx[i] = path.x[i] + nx * scale;
      ry[i] = path.y[i] + ny * scale;
      lx[i] = path.x[i] - nx * scale;
      ly[i] = path.y[i] - ny * scale;
    }
    return { lx, ly, rx, ry };
  }

  /** Throws a TrackError when a border polyline of path runs backwards against the centre line
   * or crosses itself: both mean a curve too tight for the road's width. */
  function checkBorder(path, xs, ys, fileName, field, pointsPerControl) {
    const n = xs.length;
    const closed = path.closed;
    const segs = closed ? n : n - 1;
    const tooTight = (i) =>
      new trackformat.TrackError(
        fileName,
        field,
        `the road border crosses itself near point ${Math.floor(i / pointsPerControl)} (a curve too tight for the ` +
          `road width)`,
      );
    const flat = new Float64Array(segs * 4);
    for (let i = 0; i < segs; i++) {
      const j = (i + 1) % n;
      flat.set([xs[i], ys[i], xs[j], ys[j]], i * 4);
      const dot = (xs[j] - xs[i]) * (path.x[j] - path.x[i]) + (ys[j] - ys[i]) * (path.y[j] - path.y[i]);
      if (dot <= 0) throw tooTight(i);
    }
    const g = grid.buildSegmentGrid(flat);
    const near = new Int32Array(segs);
    for (let i = 0; i < segs; i++) {
      const o = i * 4;
      const box = [
        Math.min(flat[o], flat[o + 2]),
        Math.min(flat[o + 1], flat[o + 3]),
        Math.max(flat[o], flat[o + 2]),
        Math.max(flat[o + 1], flat[o + 3]),
      ];
      const k = grid.collectSegments(g, box, near);
      for (let a = 0; a < k; a++) {
        const j = near[a];
        if (j <= i + 1 || (closed && i === 0 && j === segs - 1)) continue;
        const p = j * 4;
        if (
          utils.segmentHit(
            flat[o],
            flat[o + 1],
            flat[o + 2],
            flat[o + 3],
            flat[p],
            flat[p + 1],
            flat[p + 2],
            flat[p + 3],
          ) >= 0
        ) {
          throw tooTight(i);
        }
      }
    }
  }

  /** Route position (arc length) of the point of path nearest (x, y), or undefined when the point
   * is farther from the centre line than half the road's width plus reachPx. */
  function alongOf(path, x, y, reachPx) {
    let best = Infinity;
    let bestS = 0;
    let bestW = 0;
    for (let i = 0; i < path.segs; i++) {
      const j = (i + 1) % path.n;
      const ax = path.x[i];
      const ay = path.y[i];
      const vx = path.x[j] - ax;
      const vy = path.y[j] - ay;
      const l2 = vx * vx + vy * vy;
      let t = l2 > 0 ? ((x - ax) * vx + (y - ay) * vy) / l2 : 0;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      const d = Math.hypot(ax + t * vx - x, ay + t * vy - y);
      if (d < best) {
        best = d;
        bestS = path.cum[i] + t * (path.cum[i + 1] - path.cum[i]);
        bestW = path.w[i];
      }
    }
    return best <= bestW / 2 + reachPx ? bestS : undefined;
  }

  return { DEFAULTS, expandRoad, makePath, pointAt, pointAtInPlace, headingOf, offsetBorders, checkBorder, alongOf };
});
