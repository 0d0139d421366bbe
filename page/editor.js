/* page/editor.js — the track editor's model: a road graph being drawn (nodes, road segments with a
 * width, lanes, one-way flag and an optional bend), the start, the destination or a lap, static
 * obstacles and traffic spawns, and every edit undoable. The track file it makes and the problems
 * of a drawing are page/edittrack.js. DOM-free (page/editui.js is the page's side); must not
 * import anything but utils.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/editor', ['utils'], function (utils) {
  'use strict';

  const DEFAULTS = Object.freeze({
    snapPx: 20, // grid step new points snap to
    nodeSnapPx: 18, // a point this near a node is that node
    widthPx: 120, // new road segments
    lanes: 2,
    bendSamples: 8, // polyline pieces of a bent segment (a quadratic Bézier through its handle)
    obstacle: [40, 30], // px: across, along
    trafficSpeed: 1.5, // px/step
    undoDepth: 200,
  });

  function createEditor(doc) {
    return { doc: doc || emptyDoc(), undo: [], redo: [] };
  }

  /** Throws an Error naming the first field of a stored drawing the editor could not work with
   * (`where`: what it came from); returns the drawing. Checked before anything adopts it. */
  function checkDoc(doc, where) {
    const fail = (field, problem) => {
      throw new Error(`${where}: ${field}: ${problem}`);
    };
    const num = (v) => typeof v === 'number' && Number.isFinite(v);
    const index = (v, n) => Number.isInteger(v) && v >= -1 && v < n;
    const list = (field) => {
      if (!Array.isArray(doc[field])) fail(field, 'expected a list');
      return doc[field];
    };
    if (!doc || typeof doc !== 'object' || Array.isArray(doc)) fail('(top level)', 'expected a drawing object');
    for (const k of ['name', 'title']) if (typeof doc[k] !== 'string') fail(k, 'expected text');
    const nodes = list('nodes');
    nodes.forEach((p, i) => {
      if (!p || !num(p.x) || !num(p.y)) fail(`nodes[${i}]`, 'expected { x, y } with numbers');
    });
    list('edges').forEach((e, i) => {
      const ends = e && Number.isInteger(e.a) && Number.isInteger(e.b) && index(e.a, nodes.length) && e.a >= 0;
      if (!ends || !index(e.b, nodes.length) || e.b < 0) fail(`edges[${i}]`, 'expected { a, b } naming two nodes');
      if (!num(e.width) || e.width <= 0 || !Number.isInteger(e.lanes) || e.lanes < 1)
        fail(`edges[${i}]`, 'expected a positive width and a whole number of lanes');
      if (e.bend !== null && e.bend !== undefined && !(Array.isArray(e.bend) && num(e.bend[0]) && num(e.bend[1])))
        fail(`edges[${i}].bend`, 'expected null or [x, y]');
    });
    for (const k of ['start', 'destination']) if (!index(doc[k], nodes.length)) fail(k, 'expected a node index or -1');
    if (typeof doc.reverse !== 'boolean') fail('reverse', 'expected true or false');
    list('obstacles').forEach((o, i) => {
      if (!o || !num(o.x) || !num(o.y) || !num(o.w) || !num(o.h)) fail(`obstacles[${i}]`, 'expected { x, y, w, h }');
    });
    list('traffic').forEach((t, i) => {
      if (!t || !index(t.from, nodes.length) || !index(t.to, nodes.length) || !num(t.speed))
        fail(`traffic[${i}]`, 'expected { from, to, speed }');
    });
    return doc;
  }

  function emptyDoc() {
    return {
      name: 'my-track',
      title: 'My track',
      nodes: [],
      edges: [],
      start: -1,
      destination: -1,
      reverse: false,
      obstacles: [],
      traffic: [],
    };
  }

  /** Applies fn(doc) as one undoable edit. */
  function edit(ed, fn) {
    const before = JSON.stringify(ed.doc);
    fn(ed.doc);
    if (JSON.stringify(ed.doc) === before) return false;
    ed.undo.push(before);
    if (ed.undo.length > DEFAULTS.undoDepth) ed.undo.shift();
    ed.redo = [];
    return true;
  }
  /** Records an edit made directly on ed.doc (a drag) whose start state was `before` (JSON). */
  function commit(ed, before) {
    if (JSON.stringify(ed.doc) === before) return false;
    ed.undo.push(before);
    if (ed.undo.length > DEFAULTS.undoDepth) ed.undo.shift();
    ed.redo = [];
    return true;
  }
  function undo(ed) {
    if (!ed.undo.length) return false;
    ed.redo.push(JSON.stringify(ed.doc));
    ed.doc = JSON.parse(ed.undo.pop());
    return true;
  }
  function redo(ed) {
    if (!ed.redo.length) return false;
    ed.undo.push(JSON.stringify(ed.doc));
    ed.doc = JSON.parse(ed.redo.pop());
    return true;
  }

  const snap = (v) => Math.round(v / DEFAULTS.snapPx) * DEFAULTS.snapPx;

  /** The node at (x, y) within nodeSnapPx, or −1. */
  function nodeAt(doc, x, y, reach) {
    let best = -1;
    let d = reach || DEFAULTS.nodeSnapPx;
    doc.nodes.forEach((n, i) => {
      const e = Math.hypot(n.x - x, n.y - y);
      if (e <= d) {
        d = e;
        best = i;
      }
    });
    return best;
  }

  /** The segment whose centre line passes within its half-width of (x, y), or −1. */
  function edgeAt(doc, x, y) {
    let best = -1;
    let d = Infinity;
    doc.edges.forEach((e, i) => {
      const pts = edgePoints(doc, e);
      for (let k = 1; k < pts.length; k++) {
        const q = utils.pointSegmentDistance(x, y, pts[k - 1][0], pts[k - 1][1], pts[k][0], pts[k][1]);
        if (q < d && q <= e.width / 2) {
          d = q;
          best = i;
        }
      }
    });
    return best;
  }

  /** A segment's centre line: straight, or a quadratic Bézier through its bend handle. */
  function edgePoints(doc, e) {
    const a = doc.nodes[e.a];
    const b = doc.nodes[e.b];
    if (!e.bend)
      return [
        [a.x, a.y],
        [b.x, b.y],
      ];
    // the curve passes through the handle at t = ½: control point c = 2·handle − (a + b)/2
    const cx = 2 * e.bend[0] - (a.x + b.x) / 2;
    const cy = 2 * e.bend[1] - (a.y + b.y) / 2;
    const out = [];
    for (let k = 0; k <= DEFAULTS.bendSamples; k++) {
      const t = k / DEFAULTS.bendSamples;
      const u = 1 - t;
      out.push([
        Math.round((u * u * a.x + 2 * u * t * cx + t * t * b.x) * 10) / 10,
        Math.round((u * u * a.y + 2 * u * t * cy + t * t * b.y) * 10) / 10,
      ]);
    }
    return out;
  }

  // ---- edits -------------------------------------------------------------------------------------
  /** A node at the snapped point (or the node already there); returns its index. */
  function addNode(ed, x, y) {
    const hit = nodeAt(ed.doc, x, y);
    if (hit >= 0) return hit;
    edit(ed, (d) => d.nodes.push({ x: snap(x), y: snap(y) }));
    return ed.doc.nodes.length - 1;
  }
  function deleteNode(ed, i) {
    return edit(ed, (d) => {
      d.edges = d.edges
        .filter((e) => e.a !== i && e.b !== i)
        .map((e) => Object.assign({}, e, { a: e.a > i ? e.a - 1 : e.a, b: e.b > i ? e.b - 1 : e.b }));
      d.nodes.splice(i, 1);
      const fix = (v) => (v === i ? -1 : v > i ? v - 1 : v);
      d.start = fix(d.start);
      d.destination = fix(d.destination);
      d.traffic = d.traffic
        .filter((t) => t.from !== i && t.to !== i)
        .map((t) => Object.assign({}, t, { from: fix(t.from), to: fix(t.to) }));
    });
  }
  /** A road segment a–b (not twice, not to itself). */
  function connect(ed, a, b, props) {
    if (a === b || a < 0 || b < 0) return false;
    return edit(ed, (d) => {
      if (d.edges.some((e) => (e.a === a && e.b === b) || (e.a === b && e.b === a))) return;
      d.edges.push(
        Object.assign(
          { a, b, width: DEFAULTS.widthPx, lanes: DEFAULTS.lanes, oneway: false, bend: null },
          props || {},
        ),
      );
    });
  }
  function deleteEdge(ed, i) {
    return edit(ed, (d) => {
      d.edges.splice(i, 1);
    });
  }
  function setEdge(ed, i, props) {
    return edit(ed, (d) => {
      Object.assign(d.edges[i], props);
    });
  }
  function addObstacle(ed, x, y) {
    return edit(ed, (d) =>
      d.obstacles.push({ x: snap(x), y: snap(y), w: DEFAULTS.obstacle[0], h: DEFAULTS.obstacle[1], angleRad: 0 }),
    );
  }
  /** Moves what a drag holds to (x, y), snapped: a node, an obstacle, or a segment's bend handle
   * (grip: { node } | { obstacle } | { edge }). Not an undo step by itself: the drag is one edit,
   * recorded by commit(ed, before) when it ends. */
  function drag(ed, grip, x, y) {
    const d = ed.doc;
    if (grip.node >= 0) Object.assign(d.nodes[grip.node], { x: snap(x), y: snap(y) });
    else if (grip.obstacle >= 0) Object.assign(d.obstacles[grip.obstacle], { x: snap(x), y: snap(y) });
    else if (grip.edge >= 0) d.edges[grip.edge].bend = [snap(x), snap(y)];
  }
  function deleteObstacle(ed, i) {
    return edit(ed, (d) => {
      d.obstacles.splice(i, 1);
    });
  }
  function obstacleAt(doc, x, y) {
    return doc.obstacles.findIndex((o) => Math.abs(o.x - x) <= o.w && Math.abs(o.y - y) <= o.w);
  }
  /** The start node; clicking the start again reverses a lap. */
  function setStart(ed, i) {
    return edit(ed, (d) => {
      if (d.start === i) d.reverse = !d.reverse;
      else d.start = i;
      if (d.destination === i) d.destination = -1;
    });
  }
  function setDestination(ed, i) {
    return edit(ed, (d) => {
      d.destination = i === d.start ? -1 : i;
    });
  }
  function addTraffic(ed, from, to) {
    if (from === to) return false;
    return edit(ed, (d) => d.traffic.push({ from, to, speed: DEFAULTS.trafficSpeed }));
  }
  function setName(ed, title) {
    return edit(ed, (d) => {
      d.title = title;
      d.name = (
        title
          .toLowerCase()
          .replace(/[^a-z0-9_-]+/g, '-')
          .replace(/^[^a-z0-9]+|-+$/g, '') || 'my-track'
      ).slice(0, 40);
    });
  }

  return {
    DEFAULTS,
    createEditor,
    checkDoc,
    emptyDoc,
    edit,
    commit,
    undo,
    redo,
    snap,
    nodeAt,
    edgeAt,
    obstacleAt,
    edgePoints,
    addNode,
    deleteNode,
    connect,
    deleteEdge,
    setEdge,
    addObstacle,
    drag,
    deleteObstacle,
    setStart,
    setDestination,
    addTraffic,
    setName,
  };
});
