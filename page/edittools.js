/* page/edittools.js — the track editor's tools on the canvas: road, move, curve, obstacle, start,
 * destination, traffic and delete; dragging points, obstacles and curve handles (one undo step
 * per drag), panning and zooming the drawing, Ctrl+Z / Ctrl+Y and Esc. It changes the drawing
 * only through page/editor.js. Browser-only.
 *
 * es, the editing state page/editui.js makes: { ed (the editor model), tool, last (the point a
 * road goes on from, or −1), selEdge, pendingTraffic, active, view ({ x, y, zoom }) }.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/edittools', [
  'page/dom',
  'page/editor',
  'draw/render',
], function (dom, editor, render) {
  'use strict';

  const HELP = Object.freeze({
    road:
      'Click to place points; each click joins the last point to the next. Click the first point again to ' +
      'close a circuit. Esc ends the road.',
    move: 'Drag points, obstacles or empty ground (to pan). Click a segment to set its width, lanes and one-way flag.',
    bend: 'Drag a segment to curve it through the pointer.',
    obstacle: 'Click on the road to place a block.',
    start: 'Click the point where cars start (click it again to drive a circuit the other way).',
    destination: 'Click the point to drive to (a closed circuit needs none: the route is one lap).',
    traffic: 'Click a point, then another: a traffic car drives between them.',
    delete: 'Click a point, segment or obstacle to delete it.',
  });
  const MOVED_PX = { drag: 3, pan: 4 }; // pointer travel that makes a press a drag or a pan, not a click
  const ZOOM = Object.freeze({ min: 0.05, max: 8, perWheelPx: 0.0015 });
  const NODE_REACH_PX = 18; // screen px around a point that grab it

  /** Listens to the canvas, the tool buttons and the keyboard while the editor is open. */
  function bind(es, canvas, notices) {
    const toWorld = (e) => {
      const r = canvas.getBoundingClientRect();
      return render.toWorld(es.view, r.width, r.height, e.clientX - r.left, e.clientY - r.top);
    };
    canvas.addEventListener('pointerdown', (e) => {
      if (!es.active) return;
      press(es, e.clientX, e.clientY, toWorld(e));
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointermove', (e) => {
      if (es.active && es.drag) move(es, e.clientX, e.clientY, toWorld(e));
    });
    canvas.addEventListener('pointerup', notices.guarded(() => es.active && release(es)));
    canvas.addEventListener('wheel', (e) => wheel(es, e), { passive: false });
    document.querySelectorAll('#editor-tools button').forEach((b) => {
      b.addEventListener('click', () => setTool(es, b.dataset.tool));
    });
    window.addEventListener('keydown', (e) => es.active && !dom.typing(e) && key(es, e, notices), true);
  }

  /** A press: what is under the pointer, and what a drag from here would move. */
  function press(es, sx, sy, p) {
    const d = es.ed.doc;
    const n = editor.nodeAt(d, p.x, p.y, NODE_REACH_PX / Math.min(1, es.view.zoom));
    const ob = editor.obstacleAt(d, p.x, p.y);
    const edge = editor.edgeAt(d, p.x, p.y);
    const grip = { node: -1, obstacle: -1, edge: -1 };
    if (es.tool === 'move' && n >= 0) grip.node = n;
    else if (es.tool === 'move' && ob >= 0) grip.obstacle = ob;
    else if (es.tool === 'bend' && edge >= 0) grip.edge = edge;
    const held = grip.node >= 0 || grip.obstacle >= 0 || grip.edge >= 0;
    es.drag = { x: sx, y: sy, moved: 0, before: JSON.stringify(d), grip, held, hit: { n, ob, edge, p } };
  }

  function move(es, sx, sy, p) {
    const dr = es.drag;
    dr.moved += Math.abs(sx - dr.x) + Math.abs(sy - dr.y);
    if (dr.held) editor.drag(es.ed, dr.grip, p.x, p.y);
    else if (dr.moved > MOVED_PX.pan) {
      es.view.x -= (sx - dr.x) / es.view.zoom;
      es.view.y -= (sy - dr.y) / es.view.zoom;
    }
    dr.x = sx;
    dr.y = sy;
  }

  /** The end of a press: a drag becomes one undo step, a pan is done, anything else is a click. */
  function release(es) {
    const dr = es.drag;
    es.drag = null;
    if (!dr) return;
    if (dr.held && dr.moved > MOVED_PX.drag) editor.commit(es.ed, dr.before);
    else if (dr.moved <= MOVED_PX.pan) click(es, dr.hit);
  }

  function wheel(es, e) {
    if (!es.active) return;
    e.preventDefault();
    es.view.zoom = Math.min(ZOOM.max, Math.max(ZOOM.min, es.view.zoom * Math.exp(-e.deltaY * ZOOM.perWheelPx)));
  }

  function key(es, e, notices) {
    const k = e.key.toLowerCase();
    const mod = e.ctrlKey || e.metaKey;
    if (mod && (k === 'z' || k === 'y')) {
      e.preventDefault();
      notices.guarded(() => (k === 'y' || e.shiftKey ? redo(es) : undo(es)))();
    } else if (k === 'escape') endRoad(es);
  }

  /** One click of the current tool on what is under the pointer. */
  function click(es, hit) {
    const { n, ob, edge, p } = hit;
    const ed = es.ed;
    if (es.tool === 'road') road(es, n, p);
    else if (es.tool === 'move') es.selEdge = n < 0 && ob < 0 ? edge : es.selEdge;
    else if (es.tool === 'obstacle') editor.addObstacle(ed, p.x, p.y);
    else if (es.tool === 'start' && n >= 0) editor.setStart(ed, n);
    else if (es.tool === 'destination' && n >= 0) editor.setDestination(ed, n);
    else if (es.tool === 'traffic' && n >= 0) traffic(es, n);
    else if (es.tool === 'delete') remove(es, n, ob, edge);
  }

  /** The road tool: a point (or the point clicked) joined to the last one. */
  function road(es, n, p) {
    const ed = es.ed;
    if (es.last >= 0 && n === es.last) {
      es.last = -1; // clicking the end again ends the road
      return;
    }
    const i = n >= 0 ? n : editor.addNode(ed, p.x, p.y);
    if (es.last >= 0) editor.connect(ed, es.last, i);
    const joined = n >= 0 && ed.doc.edges.filter((e) => e.a === n || e.b === n).length >= 2;
    if (es.last >= 0 && joined) {
      es.last = -1; // joined an existing point: the road ends there
      return;
    }
    es.last = i;
    if (ed.doc.start < 0) editor.setStart(ed, i);
  }

  function traffic(es, n) {
    if (es.pendingTraffic < 0) {
      es.pendingTraffic = n;
      return;
    }
    editor.addTraffic(es.ed, es.pendingTraffic, n);
    es.pendingTraffic = -1;
  }

  function remove(es, n, ob, edge) {
    if (n >= 0) editor.deleteNode(es.ed, n);
    else if (ob >= 0) editor.deleteObstacle(es.ed, ob);
    else if (edge >= 0) editor.deleteEdge(es.ed, edge);
    es.last = -1;
    es.selEdge = -1;
  }

  function setTool(es, t) {
    es.tool = t;
    endRoad(es);
    document.querySelectorAll('#editor-tools button').forEach((b) => {
      b.setAttribute('aria-pressed', String(b.dataset.tool === t));
    });
    dom.$('editor-help').textContent = HELP[t];
  }

  /** Esc: the road being drawn and a traffic car half placed end here. */
  function endRoad(es) {
    es.last = -1;
    es.pendingTraffic = -1;
  }

  function undo(es) {
    editor.undo(es.ed);
    es.last = -1;
  }

  function redo(es) {
    editor.redo(es.ed);
    es.last = -1;
  }

  /** Fits the drawing into a w × h canvas. */
  function fitView(es, w, h) {
    const d = es.ed.doc;
    const xs = d.nodes.map((q) => q.x);
    const ys = d.nodes.map((q) => q.y);
    const x0 = Math.min(...xs);
    const x1 = Math.max(...xs);
    const y0 = Math.min(...ys);
    const y1 = Math.max(...ys);
    es.view.x = (x0 + x1) / 2;
    es.view.y = (y0 + y1) / 2;
    const fit = Math.min((w - 120) / Math.max(200, x1 - x0 + 200), (h - 120) / Math.max(200, y1 - y0 + 200));
    es.view.zoom = Math.min(1.5, fit);
  }

  return { HELP, bind, click, setTool, undo, redo, fitView };
});
