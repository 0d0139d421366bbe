/* page/editui.js — the track editor in the page: tools on the canvas (road, move, curve, obstacle,
 * start, destination, traffic, delete), the selected segment's width / lanes / one-way, undo and
 * redo, problems drawn where they are, save to localStorage, export / import a track file, and
 * one click to train on the track and back. Browser-only wiring; the model is editor.js.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/editui', [], function () {
  'use strict';

  const KEY = 'neuroevo.editor.v1'; // localStorage: the drawing in progress
  const HELP = {
    road: 'Click to place points; each click joins the last point to the next. Click the first point again to close a circuit. Esc ends the road.',
    move: 'Drag points, obstacles or empty ground (to pan). Click a segment to set its width, lanes and one-way flag.',
    bend: 'Drag a segment to curve it through the pointer.',
    obstacle: 'Click on the road to place a block.',
    start: 'Click the point where cars start (click it again to drive a circuit the other way).',
    destination: 'Click the point to drive to (a closed circuit needs none: the route is one lap).',
    traffic: 'Click a point, then another: a traffic car drives between them.',
    delete: 'Click a point, segment or obstacle to delete it.',
  };

  /** o: { S, Session, editor (editor.js), render, store, $, notify, guarded, onTrain (name), onExit () }. */
  function attach(o) {
    const { S, Session, $, editor } = o;
    const E = editor;
    let ed = E.createEditor();
    let tool = 'road';
    let last = -1;
    let selEdge = -1;
    let pendingTraffic = -1;
    let active = false;
    let cache = { key: '', result: null };
    const view = { x: 400, y: 300, zoom: 0.6 };
    restore();

    function restore() {
      if (!o.store) return;
      const text = o.store.getItem(KEY);
      if (!text) return;
      try {
        ed = E.createEditor(JSON.parse(text));
        if (!Array.isArray(ed.doc.nodes)) throw new Error('no nodes');
      } catch (e) {
        ed = E.createEditor();
        o.notify(`The saved drawing could not be read (${e.message}); it stays stored until you save over it.`, true);
      }
    }

    function result() {
      const key = JSON.stringify(ed.doc);
      if (cache.key !== key) cache = { key, result: E.check(ed.doc) };
      return cache.result;
    }

    const canvas = $('scene');
    const toWorld = (e) => {
      const r = canvas.getBoundingClientRect();
      return o.render.toWorld(view, r.width, r.height, e.clientX - r.left, e.clientY - r.top);
    };
    let drag = null;
    canvas.addEventListener('pointerdown', (e) => {
      if (!active) return;
      const p = toWorld(e);
      const d = ed.doc;
      const n = E.nodeAt(d, p.x, p.y, 18 / Math.min(1, view.zoom));
      const ob = E.obstacleAt(d, p.x, p.y);
      const edge = E.edgeAt(d, p.x, p.y);
      drag = {
        x: e.clientX,
        y: e.clientY,
        moved: 0,
        before: JSON.stringify(d),
        node: -1,
        obstacle: -1,
        edge: -1,
        pan: false,
      };
      if (tool === 'move') {
        if (n >= 0) drag.node = n;
        else if (ob >= 0) drag.obstacle = ob;
        else drag.pan = true;
      } else if (tool === 'bend' && edge >= 0) drag.edge = edge;
      else drag.pan = true;
      drag.hit = { n, ob, edge, p };
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointermove', (e) => {
      if (!active || !drag) return;
      drag.moved += Math.abs(e.clientX - drag.x) + Math.abs(e.clientY - drag.y);
      const p = toWorld(e);
      const d = ed.doc;
      if (drag.node >= 0) {
        d.nodes[drag.node].x = E.snap(p.x);
        d.nodes[drag.node].y = E.snap(p.y);
      } else if (drag.obstacle >= 0) {
        d.obstacles[drag.obstacle].x = E.snap(p.x);
        d.obstacles[drag.obstacle].y = E.snap(p.y);
      } else if (drag.edge >= 0) d.edges[drag.edge].bend = [E.snap(p.x), E.snap(p.y)];
      else if (drag.pan && drag.moved > 4) {
        view.x -= (e.clientX - drag.x) / view.zoom;
        view.y -= (e.clientY - drag.y) / view.zoom;
      }
      drag.x = e.clientX;
      drag.y = e.clientY;
    });
    canvas.addEventListener(
      'pointerup',
      o.guarded(() => {
        if (!active || !drag) return;
        const dr = drag;
        drag = null;
        if (dr.node >= 0 || dr.obstacle >= 0 || dr.edge >= 0) {
          if (dr.moved > 3) {
            E.commit(ed, dr.before);
            return;
          }
        }
        if (dr.moved > 4) return; // a pan
        click(dr.hit);
      }),
    );
    canvas.addEventListener(
      'wheel',
      (e) => {
        if (!active) return;
        e.preventDefault();
        view.zoom = Math.min(8, Math.max(0.05, view.zoom * Math.exp(-e.deltaY * 0.0015)));
      },
      { passive: false },
    );

    /** One click of the current tool on what is under the pointer. */
    function click({ n, ob, edge, p }) {
      const d = ed.doc;
      if (tool === 'road') {
        if (last >= 0 && n === last) {
          last = -1;
          return;
        } // clicking the end again ends the road
        const i = n >= 0 ? n : E.addNode(ed, p.x, p.y);
        if (last >= 0) E.connect(ed, last, i);
        if (last >= 0 && n >= 0 && d.edges.filter((e) => e.a === n || e.b === n).length >= 2) {
          last = -1;
          return;
        } // joined an existing point: the road ends there
        last = i;
        if (d.start < 0) E.setStart(ed, i);
      } else if (tool === 'move') selEdge = n < 0 && ob < 0 ? edge : selEdge;
      else if (tool === 'obstacle') E.addObstacle(ed, p.x, p.y);
      else if (tool === 'start' && n >= 0) E.setStart(ed, n);
      else if (tool === 'destination' && n >= 0) E.setDestination(ed, n);
      else if (tool === 'traffic' && n >= 0) {
        if (pendingTraffic < 0) pendingTraffic = n;
        else {
          E.addTraffic(ed, pendingTraffic, n);
          pendingTraffic = -1;
        }
      } else if (tool === 'delete') {
        if (n >= 0) E.deleteNode(ed, n);
        else if (ob >= 0) E.deleteObstacle(ed, ob);
        else if (edge >= 0) E.deleteEdge(ed, edge);
        last = -1;
        selEdge = -1;
      }
    }

    function setTool(t) {
      tool = t;
      last = -1;
      pendingTraffic = -1;
      document
        .querySelectorAll('#editor-tools button')
        .forEach((b) => b.setAttribute('aria-pressed', String(b.dataset.tool === t)));
      $('editor-help').textContent = HELP[t];
    }
    document
      .querySelectorAll('#editor-tools button')
      .forEach((b) => b.addEventListener('click', () => setTool(b.dataset.tool)));
    const edgeInput = (id, key, conv) =>
      $(id).addEventListener(
        'change',
        o.guarded(() => {
          if (selEdge >= 0 && ed.doc.edges[selEdge]) E.setEdge(ed, selEdge, { [key]: conv($(id)) });
        }),
      );
    edgeInput('edge-width', 'width', (el) => Math.max(40, Math.min(400, Number(el.value) || 120)));
    edgeInput('edge-lanes', 'lanes', (el) => Math.max(1, Math.min(6, Math.round(Number(el.value) || 1))));
    edgeInput('edge-oneway', 'oneway', (el) => el.checked);
    $('editor-name').addEventListener(
      'change',
      o.guarded(() => E.setName(ed, $('editor-name').value.slice(0, 60) || 'My track')),
    );

    const actions = {
      undo: () => {
        E.undo(ed);
        last = -1;
      },
      redo: () => {
        E.redo(ed);
        last = -1;
      },
      clear: () => {
        E.edit(ed, (d) => Object.assign(d, E.emptyDoc(), { name: d.name, title: d.title }));
        last = -1;
        selEdge = -1;
      },
      save: () => {
        if (!o.store) throw new Error('This browser gives the page no localStorage.');
        o.store.setItem(KEY, JSON.stringify(ed.doc));
        o.notify('Drawing saved in this browser.');
      },
      exportText: () => {
        const r = result();
        if (!r.rd) throw new Error(`The track cannot be driven yet: ${r.problems[0].message}.`);
        return JSON.stringify(r.track, null, 1);
      },
      exportFile: () => {
        const text = actions.exportText();
        const url = URL.createObjectURL(new Blob([text], { type: 'application/json' }));
        const a = document.createElement('a');
        a.href = url;
        a.download = `${ed.doc.name}.json`;
        document.body.appendChild(a);
        a.click();
        a.remove();
        setTimeout(() => URL.revokeObjectURL(url), 1000);
      },
      importText: (text, name) => {
        let obj;
        try {
          obj = JSON.parse(text);
        } catch (e) {
          throw new Error(`${name}: (file): not valid JSON: ${e.message}`);
        }
        const doc = E.fromTrack(obj);
        E.edit(ed, (d) => Object.assign(d, doc));
        last = -1;
        selEdge = -1;
        o.notify(`Opened ${name} in the editor.`);
      },
      train: () => {
        const r = result();
        if (!r.rd) throw new Error(`The track cannot be driven yet: ${r.problems[0].message}.`);
        const name = `edit-${ed.doc.name}`;
        S.tracks[name] = Object.assign({}, r.track, { name });
        o.onTrain(name);
        exit();
      },
      enter: () => {
        active = true;
        S.paused = true;
        $('editor-section').hidden = false;
        setTool(tool);
        if (ed.doc.nodes.length) fitView();
      },
      exit,
    };
    function exit() {
      active = false;
      $('editor-section').hidden = true;
      o.onExit();
    }
    $('editor-undo').addEventListener('click', o.guarded(actions.undo));
    $('editor-redo').addEventListener('click', o.guarded(actions.redo));
    $('editor-new').addEventListener('click', o.guarded(actions.clear));
    $('editor-save').addEventListener('click', o.guarded(actions.save));
    $('editor-export').addEventListener('click', o.guarded(actions.exportFile));
    $('editor-train').addEventListener('click', o.guarded(actions.train));
    $('editor-close').addEventListener('click', o.guarded(exit));
    $('editor-import').addEventListener('change', (e) => {
      const f = e.target.files[0];
      e.target.value = '';
      if (!f) return;
      f.text().then(
        o.guarded((text) => actions.importText(text, f.name)),
        (err) => o.notify(`${f.name}: could not be read (${err.message})`, true),
      );
    });
    window.addEventListener(
      'keydown',
      (e) => {
        if (!active || (e.target.closest && e.target.closest('input, select, textarea'))) return;
        const k = e.key.toLowerCase();
        if ((e.ctrlKey || e.metaKey) && k === 'z') {
          e.preventDefault();
          o.guarded(e.shiftKey ? actions.redo : actions.undo)();
        } else if ((e.ctrlKey || e.metaKey) && k === 'y') {
          e.preventDefault();
          o.guarded(actions.redo)();
        } else if (k === 'escape') {
          last = -1;
          pendingTraffic = -1;
        }
      },
      true,
    );

    function fitView() {
      const d = ed.doc;
      const xs = d.nodes.map((p) => p.x);
      const ys = d.nodes.map((p) => p.y);
      const r = canvas.getBoundingClientRect();
      const x0 = Math.min(...xs);
      const x1 = Math.max(...xs);
      const y0 = Math.min(...ys);
      const y1 = Math.max(...ys);
      view.x = (x0 + x1) / 2;
      view.y = (y0 + y1) / 2;
      view.zoom = Math.min(
        1.5,
        Math.min((r.width - 120) / Math.max(200, x1 - x0 + 200), (r.height - 120) / Math.max(200, y1 - y0 + 200)),
      );
    }

    /** Draws the drawing: the road it builds (when it builds), then points, segments, handles,
     * the start and destination, traffic spawns, obstacles and the problems where they are. */
    function draw(ctx, w, h) {
      const r = result();
      const d = ed.doc;
      const px = 1 / view.zoom;
      ctx.fillStyle = '#2f3b2f';
      ctx.fillRect(0, 0, w, h);
      if (r.rd) o.render.drawRoad(ctx, w, h, view, r.rd);
      ctx.save();
      ctx.translate(w / 2, h / 2);
      ctx.scale(view.zoom, view.zoom);
      ctx.translate(-view.x, -view.y);
      ctx.lineWidth = 2 * px;
      d.edges.forEach((e, i) => {
        const pts = E.edgePoints(d, e);
        ctx.strokeStyle = i === selEdge ? '#ffd60a' : r.rd ? 'rgba(74,163,255,0.6)' : '#4aa3ff';
        ctx.lineWidth = (i === selEdge ? 4 : 2) * px;
        ctx.beginPath();
        pts.forEach((q, k) => (k ? ctx.lineTo(q[0], q[1]) : ctx.moveTo(q[0], q[1])));
        ctx.stroke();
        if (!r.rd) {
          ctx.globalAlpha = 0.25;
          ctx.lineWidth = e.width;
          ctx.lineCap = 'round';
          ctx.stroke();
          ctx.globalAlpha = 1;
          ctx.lineCap = 'butt';
        }
        if (e.oneway) {
          const m = pts[Math.floor(pts.length / 2)];
          const q = pts[Math.min(pts.length - 1, Math.floor(pts.length / 2) + 1)];
          arrow(ctx, m, q, px);
        }
        if (tool === 'bend' && e.bend) {
          ctx.fillStyle = '#ffd60a';
          ctx.fillRect(e.bend[0] - 5 * px, e.bend[1] - 5 * px, 10 * px, 10 * px);
        }
      });
      ctx.fillStyle = '#8b5a2b';
      for (const ob of d.obstacles) ctx.fillRect(ob.x - ob.w / 2, ob.y - ob.h / 2, ob.w, ob.h);
      ctx.strokeStyle = '#d9534f';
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
      d.nodes.forEach((n, i) => {
        ctx.beginPath();
        ctx.arc(n.x, n.y, (i === d.start || i === d.destination ? 11 : 7) * px, 0, 2 * Math.PI);
        ctx.fillStyle =
          i === d.start
            ? '#5ee07a'
            : i === d.destination
              ? '#fff'
              : i === last || i === pendingTraffic
                ? '#ffd60a'
                : '#e8e8e8';
        ctx.fill();
      });
      ctx.font = `${13 * px}px system-ui, sans-serif`;
      for (const p of r.problems) {
        ctx.strokeStyle = '#ff3b30';
        ctx.lineWidth = 3 * px;
        ctx.beginPath();
        ctx.arc(p.x, p.y, 16 * px, 0, 2 * Math.PI);
        ctx.stroke();
        ctx.fillStyle = '#ff6b5e';
        ctx.fillText(p.message, p.x + 20 * px, p.y + 4 * px); // canvas text: never parsed as HTML
      }
      ctx.restore();
    }

    function arrow(ctx, a, b, px) {
      const dx = b[0] - a[0];
      const dy = b[1] - a[1];
      const l = Math.hypot(dx, dy) || 1;
      const ux = dx / l;
      const uy = dy / l;
      const s = 14 * px;
      ctx.fillStyle = '#ffd60a';
      ctx.beginPath();
      ctx.moveTo(a[0] + ux * s, a[1] + uy * s);
      ctx.lineTo(a[0] - uy * s * 0.6, a[1] + ux * s * 0.6);
      ctx.lineTo(a[0] + uy * s * 0.6, a[1] - ux * s * 0.6);
      ctx.closePath();
      ctx.fill();
    }

    function update() {
      if (!active) return;
      const r = result();
      const d = ed.doc;
      const e = d.edges[selEdge];
      $('editor-edge').hidden = !e;
      if (e && document.activeElement && !document.activeElement.closest('#editor-edge')) {
        $('edge-width').value = String(e.width);
        $('edge-lanes').value = String(e.lanes);
        $('edge-oneway').checked = !!e.oneway;
      }
      if (document.activeElement !== $('editor-name')) $('editor-name').value = d.title;
      $('editor-undo').disabled = !ed.undo.length;
      $('editor-redo').disabled = !ed.redo.length;
      const list = $('editor-problems');
      list.textContent = '';
      for (const p of r.problems) {
        const li = document.createElement('li');
        li.textContent = p.message;
        list.appendChild(li);
      }
      $('editor-status').textContent = r.rd
        ? `drivable: ${r.rd.totalCheckpoints} checkpoints, ${(r.rd.routeLengthPx / 16).toFixed(0)} m${E.lapOf(d) ? ', a closed circuit' : ''}`
        : 'not drivable yet';
      $('editor-train').disabled = !r.rd;
    }

    return {
      actions,
      draw,
      update,
      view,
      get active() {
        return active;
      },
      get doc() {
        return ed.doc;
      },
      get ed() {
        return ed;
      },
      setTool,
    };
  }

  return { attach, KEY };
});
