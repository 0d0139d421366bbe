/* trackformat.js — what a track file may contain, and the check that rejects a bad one.
 * Owns: validateTrack(data, fileName) which throws one Error naming the file, the field and
 * what is wrong. Must not import anything but utils; never touches the browser. The format is described
 * in README.md ("Track format").
 */
(function (root, factory) {
  if (typeof module === 'object' && module.exports) module.exports = factory(require('./utils.js'));
  else {
    root.trackformat = factory(root.utils);
    (root.moduleFactories = root.moduleFactories || []).push({ name: 'trackformat', deps: ['utils'], factory }); // lets the page rebuild it in a Web Worker
  }
})(typeof self !== 'undefined' ? self : this, function (utils) {
  'use strict';

  const FORMAT = 'neuroevo-track';
  const VERSION = 1;

  class TrackError extends utils.DataError {
    constructor(fileName, field, problem) {
      super(fileName, field, problem);
      this.name = 'TrackError';
    }
  }

  const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
  const show = (v) => {
    try { const s = JSON.stringify(v); return s === undefined ? String(v) : s.length > 40 ? s.slice(0, 40) + '…' : s; } catch (e) { return String(v); }
  };

  function validateTrack(data, fileName) {
    const file = fileName || 'track';
    const fail = (field, problem) => { throw new TrackError(file, field, problem); };
    const num = (v, field, min, max) => {
      if (!isNum(v)) fail(field, `expected a finite number, got ${show(v)}`);
      if (min !== undefined && v < min) fail(field, `must be at least ${min}, got ${v}`);
      if (max !== undefined && v > max) fail(field, `must be at most ${max}, got ${v}`);
    };
    const int = (v, field, min, max) => {
      num(v, field, min, max);
      if (!Number.isInteger(v)) fail(field, `expected a whole number, got ${v}`);
    };
    if (!data || typeof data !== 'object' || Array.isArray(data)) fail('(top level)', `expected a track object, got ${show(data)}`);
    if (data.format !== FORMAT) fail('format', `expected "${FORMAT}", got ${show(data.format)}`);
    if (data.version !== VERSION) fail('version', `expected ${VERSION}, got ${show(data.version)}`);
    if (typeof data.name !== 'string' || !/^[a-z0-9][a-z0-9_-]*$/i.test(data.name)) fail('name', `expected a name of letters, digits, - or _, got ${show(data.name)}`);
    if (!Array.isArray(data.roads) || data.roads.length === 0) fail('roads', `expected a non-empty array of roads, got ${show(data.roads)}`);
    data.roads.forEach((road, r) => {
      const f = `roads[${r}]`;
      if (!road || typeof road !== 'object') fail(f, `expected a road object, got ${show(road)}`);
      if (!Array.isArray(road.points)) fail(`${f}.points`, `expected an array of [x, y] points, got ${show(road.points)}`);
      const minPts = road.closed ? 3 : 2;
      if (road.points.length < minPts) fail(`${f}.points`, `a ${road.closed ? 'closed' : 'open'} road needs at least ${minPts} points, got ${road.points.length}`);
      road.points.forEach((p, i) => {
        if (!Array.isArray(p) || p.length !== 2 || !isNum(p[0]) || !isNum(p[1])) fail(`${f}.points[${i}]`, `expected [x, y] with finite numbers, got ${show(p)}`);
        const q = road.points[(i + 1) % road.points.length];
        if ((road.closed || i + 1 < road.points.length) && Array.isArray(q) && q[0] === p[0] && q[1] === p[1]) fail(`${f}.points[${i}]`, 'repeats the next point (a road segment of length 0)');
      });
      if (road.closed !== undefined && typeof road.closed !== 'boolean') fail(`${f}.closed`, `expected true or false, got ${show(road.closed)}`);
      if (road.widths !== undefined) {
        if (!Array.isArray(road.widths) || road.widths.length !== road.points.length) fail(`${f}.widths`, `expected one width per point (${road.points.length}), got ${show(road.widths)}`);
        road.widths.forEach((w, i) => num(w, `${f}.widths[${i}]`, 20, 2000));
      } else num(road.width, `${f}.width`, 20, 2000);
      if (road.lanes !== undefined) int(road.lanes, `${f}.lanes`, 1, 16);
      if (road.smooth !== undefined) int(road.smooth, `${f}.smooth`, 0, 64);
    });
    const route = data.route || {};
    if (data.route !== undefined && (typeof data.route !== 'object' || data.route === null)) fail('route', `expected an object, got ${show(data.route)}`);
    if (route.road !== undefined) int(route.road, 'route.road', 0, data.roads.length - 1);
    if (route.checkpointSpacingPx !== undefined) num(route.checkpointSpacingPx, 'route.checkpointSpacingPx', 10, 10000);
    if (route.laps !== undefined) int(route.laps, 'route.laps', 1, 100);
    if (route.laps !== undefined && route.laps > 1 && !data.roads[route.road || 0].closed) fail('route.laps', 'more than one lap needs a closed road');
    const lanesOf = data.roads[route.road || 0].lanes || 1;
    const start = data.start || {};
    if (data.start !== undefined && (typeof data.start !== 'object' || data.start === null)) fail('start', `expected an object, got ${show(data.start)}`);
    if (start.along !== undefined) num(start.along, 'start.along', 0);
    if (start.lane !== undefined) int(start.lane, 'start.lane', 0, lanesOf - 1);
    if (data.obstacles !== undefined && !Array.isArray(data.obstacles)) fail('obstacles', `expected an array, got ${show(data.obstacles)}`);
    (data.obstacles || []).forEach((o, i) => {
      const f = `obstacles[${i}]`;
      if (!o || typeof o !== 'object') fail(f, `expected an obstacle object, got ${show(o)}`);
      if (o.x !== undefined || o.y !== undefined) { num(o.x, `${f}.x`); num(o.y, `${f}.y`); } else num(o.along, `${f}.along`, 0);
      if (o.offsetPx !== undefined) num(o.offsetPx, `${f}.offsetPx`);
      if (o.angleRad !== undefined) num(o.angleRad, `${f}.angleRad`);
      num(o.w, `${f}.w`, 1, 1000);
      num(o.h, `${f}.h`, 1, 1000);
    });
    if (data.traffic !== undefined && !Array.isArray(data.traffic)) fail('traffic', `expected an array, got ${show(data.traffic)}`);
    (data.traffic || []).forEach((t, i) => {
      const f = `traffic[${i}]`;
      if (!t || typeof t !== 'object') fail(f, `expected a traffic object, got ${show(t)}`);
      num(t.along, `${f}.along`, 0);
      int(t.lane, `${f}.lane`, 0, lanesOf - 1);
      num(t.speed, `${f}.speed`, 0, 20);
    });
    if (data.maxSteps !== undefined) int(data.maxSteps, 'maxSteps', 10, 1e7);
    return data;
  }

  return { FORMAT, VERSION, TrackError, validateTrack };
});
