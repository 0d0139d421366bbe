/* page/editor.js — the track editor's model: a road graph being drawn (nodes, road segments with a
 * width, lanes, one-way flag and an optional bend), the start, the destination or a lap, static
 * obstacles and traffic spawns; every edit undoable; the track file it makes; and the problems
 * of the current drawing, each placed where it is on the map. DOM-free (editui.js is the page's
 * side); must not import anything but utils, road, trackformat, envelope and graph.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/editor', [
  'utils',
  'road',
  'trackformat',
  'city/envelope',
  'city/graph',
], function (utils, road, trackformat, envelope, graph) {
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

  // ---- the track ---------------------------------------------------------------------------------
  /** The nodes of the lap, when the drawing is one closed loop (every node on exactly two
   * segments, all connected), from the start node; else null. */
  function lapOf(doc) {
    const adj = doc.nodes.map(() => []);
    for (const e of doc.edges) {
      adj[e.a].push(e.b);
      adj[e.b].push(e.a);
    }
    const used = adj.filter((l) => l.length > 0).length;
    const n = used; // points on no road do not count (check() reports them)
    if (n < 3 || doc.edges.length !== n || adj.some((l) => l.length !== 0 && l.length !== 2)) return null;
    const s = doc.start >= 0 && adj[doc.start].length ? doc.start : adj.findIndex((l) => l.length);
    const order = [s];
    let prev = -1;
    let cur = s;
    for (;;) {
      const next = adj[cur][0] !== prev ? adj[cur][0] : adj[cur][1];
      if (next === s) break;
      if (order.includes(next)) return null;
      order.push(next);
      prev = cur;
      cur = next;
    }
    if (order.length !== n) return null;
    return doc.reverse ? [s].concat(order.slice(1).reverse()) : order;
  }

  /** The track file (the project's format, trackformat.js) of the drawing. */
  function toTrack(doc) {
    const lap = lapOf(doc);
    const start = lap ? lap[0] : doc.start >= 0 ? doc.start : Math.max(0, doc.edges.length ? doc.edges[0].a : 0);
    const route = lap
      ? { from: start, to: start, via: lap.slice(1), closeSideStreets: true }
      : { from: start, to: doc.destination >= 0 ? doc.destination : farthest(doc, start), closeSideStreets: true };
    const edges = doc.edges.map((e) => {
      const pts = edgePoints(doc, e);
      const out = { a: e.a, b: e.b, width: e.width, lanes: e.lanes, oneway: !!e.oneway };
      if (pts.length > 2) out.points = pts.slice(1, -1);
      return out;
    });
    const segments = `${doc.edges.length} road segments${lap ? ', a closed circuit' : ''}`;
    return {
      format: trackformat.FORMAT,
      version: trackformat.VERSION,
      name: doc.name,
      title: doc.title,
      description: `drawn in the track editor: ${doc.nodes.length} nodes, ${segments}`,
      graph: { nodes: doc.nodes.map((p) => [p.x, p.y]), edges },
      route,
      obstacles: doc.obstacles.map((o) => ({ x: o.x, y: o.y, angleRad: o.angleRad, w: o.w, h: o.h })),
      traffic: doc.traffic.map((t) => ({ from: t.from, to: t.to, along: 0, speed: t.speed })),
    };
  }

  function farthest(doc, s) {
    let best = -1;
    let d = -1;
    doc.nodes.forEach((p, i) => {
      if (!doc.edges.some((ed) => ed.a === i || ed.b === i)) return; // a point on no road cannot be a destination
      const e = Math.hypot(p.x - doc.nodes[s].x, p.y - doc.nodes[s].y);
      if (i !== s && e > d) {
        d = e;
        best = i;
      }
    });
    return best;
  }

  /** Builds the drawing: { rd, track, problems: [{ x, y, message }] } — rd null when it cannot
   * be driven. Problems sit where they are: the field a TrackError names is mapped to its place. */
  function check(doc) {
    const problems = [];
    const at = (x, y, message) => problems.push({ x, y, message });
    if (doc.nodes.length < 2 || !doc.edges.length) {
      at(0, 0, 'Draw a road: click two points, then more (a loop of three or more makes a circuit).');
      return { rd: null, track: null, problems };
    }
    doc.nodes.forEach((p, i) => {
      if (!doc.edges.some((e) => e.a === i || e.b === i)) at(p.x, p.y, 'this point is on no road');
    });
    const track = toTrack(doc);
    let rd = null;
    try {
      rd = road.buildRoad(track, `${doc.name}.json`);
    } catch (e) {
      const f = e.field || '';
      const m = /graph\.edges\[(\d+)\]/.exec(f);
      const ob = /obstacles\[(\d+)\]/.exec(f);
      const tf = /traffic\[(\d+)\]/.exec(f);
      if (m) {
        const ed = doc.edges[Number(m[1])];
        const a = doc.nodes[ed.a];
        const b = doc.nodes[ed.b];
        at((a.x + b.x) / 2, (a.y + b.y) / 2, e.problem || e.message);
      } else if (ob) {
        const o = doc.obstacles[Number(ob[1])];
        at(o.x, o.y, e.problem || e.message);
      } else if (tf) {
        const t = doc.traffic[Number(tf[1])];
        const p = doc.nodes[t.from];
        at(p.x, p.y, e.problem || e.message);
      } else if (/^route/.test(f)) {
        const p = doc.nodes[track.route.to] || doc.nodes[0];
        at(
          p.x,
          p.y,
          /no drivable route/.test(e.message)
            ? 'the destination cannot be reached from the start (one-way segments, or a gap between roads)'
            : e.problem || e.message,
        );
      } else at(doc.nodes[0].x, doc.nodes[0].y, e.message);
      return { rd: null, track, problems };
    }
    // obstacles must stand on the road, and the borders must close (a gap would let a car out)
    for (const o of doc.obstacles)
      if (!envelope.containsPoint(rd.city.pieces, o.x, o.y)) at(o.x, o.y, 'this obstacle is off the road');
    const deg = new Map();
    const b = rd.city.borders;
    for (let i = 0; i < b.length; i += 2) {
      const k = `${b[i]},${b[i + 1]}`;
      deg.set(k, (deg.get(k) || 0) + 1);
    }
    for (const [k, d] of deg)
      if (d % 2) {
        const [x, y] = k.split(',').map(Number);
        at(x, y, 'a gap in a border');
      }
    if (rd.totalCheckpoints < 3)
      at(rd.start.x, rd.start.y, 'the route is too short for checkpoints: draw a longer road');
    return { rd, track, problems };
  }

  /** An editor document from a track file the editor made (or any graph track). */
  function fromTrack(track) {
    trackformat.validateTrack(track, `${track.name}.json`);
    if (!track.graph)
      throw new trackformat.TrackError(
        `${track.name}.json`,
        'graph',
        'the editor opens graph tracks (its own, or an OSM import)',
      );
    const g = graph.createGraph(track.graph);
    const doc = emptyDoc();
    doc.name = track.name;
    doc.title = track.title || track.name;
    doc.nodes = track.graph.nodes.map((p) => ({ x: p[0], y: p[1] }));
    doc.edges = track.graph.edges.map((e, i) => {
      const pts = g.edges[i].pts;
      const mid = pts.length > 2 ? pts[Math.floor(pts.length / 2)] : null;
      return {
        a: e.a,
        b: e.b,
        width: e.width,
        lanes: e.lanes || 1,
        oneway: !!e.oneway,
        bend: mid ? [mid[0], mid[1]] : null,
      };
    });
    doc.start = track.route.from;
    doc.destination = track.route.via && track.route.via.length ? -1 : track.route.to;
    doc.obstacles = (track.obstacles || [])
      .filter((o) => o.x !== undefined)
      .map((o) => ({ x: o.x, y: o.y, w: o.w, h: o.h, angleRad: o.angleRad || 0 }));
    doc.traffic = (track.traffic || []).map((t) => ({ from: t.from, to: t.to, speed: t.speed }));
    if (track.route.via && track.route.via.length) {
      const lap = lapOf(doc);
      doc.reverse = !!lap && lap[1] !== track.route.via[0];
    }
    return doc;
  }

  return {
    DEFAULTS,
    createEditor,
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
    lapOf,
    toTrack,
    check,
    fromTrack,
  };
});
