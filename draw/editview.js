/* draw/editview.js — draws the track editor's drawing: the road it builds (when it builds), then
 * segments, curve handles, one-way arrows, obstacles, traffic spawns, points, the start and
 * destination, and each problem where it is. Reads the editing state (page/edittools.js), the
 * check result (page/edittrack.js) and each segment's centre line; changes none of them.
 * Browser-only (a 2D canvas context).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('draw/editview', [
  'draw/render',
], function (render) {
  'use strict';

  const COLORS = Object.freeze({
    ground: '#2f3b2f',
    selected: '#ffd60a',
    segment: '#4aa3ff',
    segmentOverRoad: 'rgba(74,163,255,0.6)',
    obstacle: '#8b5a2b',
    traffic: '#d9534f',
    start: '#5ee07a',
    destination: '#fff',
    point: '#e8e8e8',
    problem: '#ff3b30',
    problemText: '#ff6b5e',
  });

  /** es: the editing state; result: edittrack.check of its drawing ({ rd, problems }); lines: each
   * segment's centre line ([[x, y], …], editor.edgePoints). */
  function drawEditor(ctx, w, h, es, result, lines) {
    const view = es.view;
    const px = 1 / view.zoom;
    ctx.fillStyle = COLORS.ground;
    ctx.fillRect(0, 0, w, h);
    if (result.rd) render.drawRoad(ctx, w, h, view, result.rd);
    ctx.save();
    ctx.translate(w / 2, h / 2);
    ctx.scale(view.zoom, view.zoom);
    ctx.translate(-view.x, -view.y);
    drawSegments(ctx, es, lines, !!result.rd, px);
    drawObjects(ctx, es.ed.doc, px);
    drawPoints(ctx, es, px);
    drawProblems(ctx, result.problems, px);
    ctx.restore();
  }

  function drawSegments(ctx, es, lines, drivable, px) {
    es.ed.doc.edges.forEach((e, i) => {
      const pts = lines[i];
      const selected = i === es.selEdge;
      ctx.strokeStyle = selected ? COLORS.selected : drivable ? COLORS.segmentOverRoad : COLORS.segment;
      ctx.lineWidth = (selected ? 4 : 2) * px;
      ctx.beginPath();
      pts.forEach((q, k) => (k ? ctx.lineTo(q[0], q[1]) : ctx.moveTo(q[0], q[1])));
      ctx.stroke();
      if (!drivable) {
        // the road's width, faintly, until the drawing builds a road
        ctx.globalAlpha = 0.25;
        ctx.lineWidth = e.width;
        ctx.lineCap = 'round';
        ctx.stroke();
        ctx.globalAlpha = 1;
        ctx.lineCap = 'butt';
      }
      if (e.oneway) {
        const mid = Math.floor(pts.length / 2);
        arrow(ctx, pts[mid], pts[Math.min(pts.length - 1, mid + 1)], px);
      }
      if (es.tool === 'bend' && e.bend) {
        ctx.fillStyle = COLORS.selected;
        ctx.fillRect(e.bend[0] - 5 * px, e.bend[1] - 5 * px, 10 * px, 10 * px);
      }
    });
  }

  function drawObjects(ctx, d, px) {
    ctx.fillStyle = COLORS.obstacle;
    for (const ob of d.obstacles) ctx.fillRect(ob.x - ob.w / 2, ob.y - ob.h / 2, ob.w, ob.h);
    ctx.strokeStyle = COLORS.traffic;
    ctx.setLineDash([8 * px, 6 * px]);
    for (const t of d.traffic) {
      const a = d.nodes[t.from];
      const b = d.nodes[t.to];
      ctx.beginPath();
      ctx.moveTo(a.x, a.y);
      ctx.lineTo(b.x, b.y);
      ctx.stroke();
    }
    ctx.setLineDash([]);
  }

  function drawPoints(ctx, es, px) {
    const d = es.ed.doc;
    d.nodes.forEach((n, i) => {
      const end = i === d.start || i === d.destination;
      ctx.beginPath();
      ctx.arc(n.x, n.y, (end ? 11 : 7) * px, 0, 2 * Math.PI);
      ctx.fillStyle = pointColor(es, i);
      ctx.fill();
    });
  }

  function pointColor(es, i) {
    const d = es.ed.doc;
    if (i === d.start) return COLORS.start;
    if (i === d.destination) return COLORS.destination;
    return i === es.last || i === es.pendingTraffic ? COLORS.selected : COLORS.point;
  }

  function drawProblems(ctx, problems, px) {
    ctx.font = `${13 * px}px system-ui, sans-serif`;
    for (const p of problems) {
      ctx.strokeStyle = COLORS.problem;
      ctx.lineWidth = 3 * px;
      ctx.beginPath();
      ctx.arc(p.x, p.y, 16 * px, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.fillStyle = COLORS.problemText;
      ctx.fillText(p.message, p.x + 20 * px, p.y + 4 * px); // canvas text: never parsed as HTML
    }
  }

  /** A one-way arrow at a, pointing towards b. */
  function arrow(ctx, a, b, px) {
    const dx = b[0] - a[0];
    const dy = b[1] - a[1];
    const l = Math.hypot(dx, dy) || 1;
    const ux = dx / l;
    const uy = dy / l;
    const s = 14 * px;
    ctx.fillStyle = COLORS.selected;
    ctx.beginPath();
    ctx.moveTo(a[0] + ux * s, a[1] + uy * s);
    ctx.lineTo(a[0] - uy * s * 0.6, a[1] + ux * s * 0.6);
    ctx.lineTo(a[0] + uy * s * 0.6, a[1] - ux * s * 0.6);
    ctx.closePath();
    ctx.fill();
  }

  return { drawEditor };
});
