/* page/editui.js — the track editor in the page: its panel (the selected segment's width / lanes /
 * one-way, the name, undo and redo, the problems, save to localStorage, export / import a track
 * file, one click to train on the track and back) around the canvas tools of page/edittools.js
 * and the drawing of draw/editview.js. The model is page/editor.js. Browser-only.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/editui', [
  'formats/datafile',
  'page/dom',
  'page/session',
  'page/editor',
  'page/edittrack',
  'page/edittools',
  'draw/editview',
], function (datafile, dom, session, editor, edittrack, edittools, editview) {
  'use strict';

  const $ = dom.$;
  const KEY = 'neuroevo.editor.v1'; // localStorage: the drawing in progress
  const EDGE_LIMITS = Object.freeze({ width: [40, 400], lanes: [1, 6] }); // px, lanes
  const PX_PER_M = 16; // the editor's scale, for the length it reports

  /** store: localStorage or null. hooks: onTrain (track name) — drive the drawn track, which is
   * registered in S.tracks; onExit () — the editor closed. */
  function attach(S, store, notices, hooks) {
    const es = { ed: restore(store, notices), tool: 'road', last: -1, selEdge: -1, pendingTraffic: -1 };
    Object.assign(es, { active: false, drag: null, view: { x: 400, y: 300, zoom: 0.6 }, cache: { key: '' } });
    edittools.bind(es, $('scene'), notices);
    const ui = { S, store, notices, hooks, es };
    const actions = {
      undo: () => edittools.undo(es),
      redo: () => edittools.redo(es),
      clear: () => clear(es),
      save: () => save(ui),
      exportText: () => exportText(es),
      exportFile: () => dom.download(`${es.ed.doc.name}.json`, exportText(es)),
      importText: (text, name) => importText(ui, text, name),
      train: () => train(ui),
      enter: () => enter(ui),
      exit: () => exit(ui),
    };
    bindPanel(ui, actions);
    return {
      actions,
      draw: (ctx, w, h) => draw(es, ctx, w, h),
      update: () => update(es),
      view: es.view,
      get active() {
        return es.active;
      },
      get doc() {
        return es.ed.doc;
      },
      get ed() {
        return es.ed;
      },
      setTool: (t) => edittools.setTool(es, t),
    };
  }

  /** The drawing saved in this browser, or an empty one (a corrupt entry is kept and reported). */
  function restore(store, notices) {
    const text = store ? store.getItem(KEY) : null;
    if (!text) return editor.createEditor();
    try {
      const doc = editor.checkDoc(datafile.parseJSON(text, `localStorage ${KEY}`), `localStorage ${KEY}`);
      return editor.createEditor(doc);
    } catch (e) {
      const why = `The saved drawing could not be read (${e.message}); it stays stored until you save over it.`;
      notices.notify(why, true);
      return editor.createEditor();
    }
  }

  /** edittrack.check of the drawing, computed again only when the drawing changed. */
  function result(es) {
    const key = JSON.stringify(es.ed.doc);
    if (es.cache.key !== key) es.cache = { key, result: edittrack.check(es.ed.doc) };
    return es.cache.result;
  }

  function draw(es, ctx, w, h) {
    const d = es.ed.doc;
    editview.drawEditor(ctx, w, h, es, result(es), d.edges.map((e) => editor.edgePoints(d, e)));
  }

  function bindPanel(ui, actions) {
    const { es, notices } = ui;
    const edgeInput = (id, field, read) => {
      dom.on(id, 'change', notices.guarded(() => {
        if (es.selEdge >= 0 && es.ed.doc.edges[es.selEdge]) editor.setEdge(es.ed, es.selEdge, { [field]: read($(id)) });
      }));
    };
    const clamp = (v, [lo, hi]) => Math.max(lo, Math.min(hi, v));
    edgeInput('edge-width', 'width', (el) => clamp(Number(el.value) || 120, EDGE_LIMITS.width));
    edgeInput('edge-lanes', 'lanes', (el) => clamp(Math.round(Number(el.value) || 1), EDGE_LIMITS.lanes));
    edgeInput('edge-oneway', 'oneway', (el) => el.checked);
    const name = () => editor.setName(es.ed, $('editor-name').value.slice(0, 60) || 'My track');
    dom.on('editor-name', 'change', notices.guarded(name));
    const buttons = {
      'editor-undo': actions.undo,
      'editor-redo': actions.redo,
      'editor-new': actions.clear,
      'editor-save': actions.save,
      'editor-export': actions.exportFile,
      'editor-train': actions.train,
      'editor-close': actions.exit,
    };
    for (const [id, fn] of Object.entries(buttons)) dom.on(id, 'click', notices.guarded(fn));
    dom.on('editor-import', 'change', (e) => {
      const f = e.target.files[0];
      e.target.value = '';
      if (!f) return;
      const failed = (err) => {
        notices.notify(err.fileName ? err.message : `${f.name}: could not be read (${err.message})`, true);
      };
      dom.readText(f).then(notices.guarded((text) => actions.importText(text, f.name)), failed);
    });
  }

  /** A new, empty drawing (undoable); the name stays. */
  function clear(es) {
    editor.edit(es.ed, (d) => Object.assign(d, editor.emptyDoc(), { name: d.name, title: d.title }));
    es.last = -1;
    es.selEdge = -1;
  }

  function save(ui) {
    if (!ui.store) throw new Error('This browser gives the page no localStorage.');
    ui.store.setItem(KEY, JSON.stringify(ui.es.ed.doc));
    ui.notices.notify('Drawing saved in this browser.');
  }

  /** The drawn track as a track file's text; throws with the first problem while it cannot be driven. */
  function exportText(es) {
    const r = drivable(es);
    return JSON.stringify(r.track, null, 1);
  }

  function drivable(es) {
    const r = result(es);
    if (!r.rd) throw new Error(`The track cannot be driven yet: ${r.problems[0].message}.`);
    return r;
  }

  function importText(ui, text, name) {
    const doc = edittrack.fromTrack(datafile.parseJSON(text, name), name);
    editor.edit(ui.es.ed, (d) => Object.assign(d, doc));
    ui.es.last = -1;
    ui.es.selEdge = -1;
    ui.notices.notify(`Opened ${name} in the editor.`);
  }

  /** Registers the drawn track as edit-NAME and trains on it. */
  function train(ui) {
    const r = drivable(ui.es);
    const name = `edit-${ui.es.ed.doc.name}`;
    ui.S.tracks[name] = Object.assign({}, r.track, { name });
    ui.hooks.onTrain(name);
    exit(ui);
  }

  function enter(ui) {
    const es = ui.es;
    if (ui.S.mode === 'race') session.setMode(ui.S, 'train'); // no race HUD or standings over the drawing
    es.active = true;
    ui.S.paused = true;
    $('editor-section').hidden = false;
    edittools.setTool(es, es.tool);
    const r = $('scene').getBoundingClientRect();
    if (es.ed.doc.nodes.length) edittools.fitView(es, r.width, r.height);
  }

  function exit(ui) {
    ui.es.active = false;
    $('editor-section').hidden = true;
    ui.hooks.onExit();
  }

  /** The panel: the selected segment's fields, the name, undo / redo, problems and status. */
  function update(es) {
    if (!es.active) return;
    $('race-section').hidden = true; // the editor's panel, not the race's
    const r = result(es);
    const d = es.ed.doc;
    const e = d.edges[es.selEdge];
    $('editor-edge').hidden = !e;
    if (e && document.activeElement && !document.activeElement.closest('#editor-edge')) {
      $('edge-width').value = String(e.width);
      $('edge-lanes').value = String(e.lanes);
      $('edge-oneway').checked = !!e.oneway;
    }
    if (document.activeElement !== $('editor-name')) $('editor-name').value = d.title;
    $('editor-undo').disabled = !es.ed.undo.length;
    $('editor-redo').disabled = !es.ed.redo.length;
    const list = $('editor-problems');
    list.textContent = '';
    for (const p of r.problems) {
      const li = document.createElement('li');
      li.textContent = p.message;
      list.appendChild(li);
    }
    $('editor-status').textContent = r.rd ? statusText(r.rd, d) : 'not drivable yet';
    $('editor-train').disabled = !r.rd;
  }

  function statusText(rd, doc) {
    const lap = edittrack.lapOf(doc) ? ', a closed circuit' : '';
    return `drivable: ${rd.totalCheckpoints} checkpoints, ${(rd.routeLengthPx / PX_PER_M).toFixed(0)} m${lap}`;
  }

  return { attach, KEY };
});
