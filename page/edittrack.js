/* page/edittrack.js — the track editor's drawing as a track: the lap of a closed drawing, the
 * track file (formats/trackformat.js) it makes, the problems of the drawing each placed where it is on
 * the map (a point on no road, an obstacle off the road, an unreachable destination, a border
 * gap), and a drawing made again from a track file. DOM-free; the drawing is page/editor.js.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/edittrack', [
  'road',
  'formats/trackformat',
  'city/envelope',
  'city/graph',
  'page/editor',
], function (road, trackformat, envelope, graph, editor) {
  'use strict';

  const { edgePoints, emptyDoc } = editor;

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

  /** The track file (the project's format, formats/trackformat.js) of the drawing. */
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

  /** An editor document from a track file the editor made (or any graph track); errors name
   * fileName (default: the track's name + .json). */
  function fromTrack(track, fileName) {
    const file = fileName || `${track && track.name}.json`;
    trackformat.validateTrack(track, file);
    if (!track.graph)
      throw new trackformat.TrackError(
        file,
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

  return { lapOf, toTrack, check, fromTrack };
});
