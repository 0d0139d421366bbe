/* eval/diagnose.js — why a brain fails: every episode it does not finish, with where and how.
 * Owns: the failure record (what ended the episode, where on the route, the speed and controls at
 * the end, the bend there, the object it hit and when a ray first saw it, the side it left the
 * road; for a vehicle, which way it was going, which of the two drove into the other, and whether it
 * came out through a barrier of a city corridor that hid it; on open streets, whether any drive still
 * reached the destination from where it ended) and the failure classes a report counts.
 * DOM-free; cli/diagnose.js prints it, and the findings are written down in docs/generalise.md.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/diagnose', [
  'sensor',
  'car',
  'simulation',
  'roadpath',
  'eval/metrics',
  'utils',
  'city/navigate',
], function (sensor, car, simulation, roadpath, metrics, utils, navigate) {
  'use strict';

  const DEFAULTS = Object.freeze({
    bendSpanPx: 60, // px either side of the failure point for the bend radius of the centre line
    tightBendPx: 160, // a failure where the centre line bends tighter than this is "in a bend"
    lateSightPx: 90, // an object first seen in the way closer than this was seen too late to steer round
    sameWayRad: Math.PI / 4, // a vehicle hit heading within this of the car's heading went the same way
    aheadPx: 15, // px: the car's centre this far ahead of a vehicle's, along the car, has the vehicle in front
    recentPx: 250, // route px: an obstacle passed or hit this recently makes an off-road "after an obstacle"
    junctionPx: 60, // px: a failure this near a junction zone of a city route (city/cityroad.js) is "at a junction"
    barrierWindowSteps: 120, // steps before a crash in which a traffic car's passage through a barrier is told
  });

  const S = simulation.STATUS;

  /** Radius (px) of the circle through the centre line at along − span, along, along + span. */
  function bendRadius(path, along, span) {
    const p = new Float64Array(5);
    const pts = [];
    for (const d of [-span, 0, span]) {
      let s = along + d;
      if (path.closed) s = ((s % path.length) + path.length) % path.length;
      else s = Math.max(0, Math.min(path.length, s));
      roadpath.pointAt(path, s, p, 0);
      pts.push(p[0], p[1]);
    }
    const [ax, ay, bx, by, cx, cy] = pts;
    const cross = Math.abs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax));
    if (cross < 1e-9) return Infinity;
    return (Math.hypot(bx - ax, by - ay) * Math.hypot(cx - bx, cy - by) * Math.hypot(cx - ax, cy - ay)) / (2 * cross);
  }

  /** Lateral offset (px, + = right) of the car from the centre line at its route position. */
  function lateralAt(rd, along, x, y) {
    const p = new Float64Array(5);
    roadpath.pointAt(rd.path, rd.path.closed ? along % rd.path.length : along, p, 0);
    return { lat: (x - p[0]) * -p[3] + (y - p[1]) * p[2], width: p[4] };
  }

  /** Runs brain ({ net, genome, meta }) alone on road rd and returns its outcome record. */
  function diagnoseRun(brain, rd, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const sens = sensor.createSensor(sensor.settingsOf(brain.meta.sensor, brain.net.nIn));
    const ep = simulation.createEpisode(rd, { count: 1, net: brain.net, sensor: sens, dropoutP: 0 });
    simulation.resetEpisode(ep, brain.genome, [0]);
    const rec = metrics.createRecorder(ep);
    const nObj = rec.objects;
    const sight = Array.from({ length: nObj }, () => null); // first sighting in the way: ray, distance
    const bars = barrierWatch(ep);
    let speedSum = 0;
    while (ep.running > 0 && ep.time < ep.maxSteps) {
      simulation.stepEpisode(ep);
      metrics.observe(rec);
      if (bars) watchBarriers(ep, bars);
      speedSum += Math.abs(ep.cars.speed[0]);
      for (const q of rec.met[0]) if (!sight[q]) sight[q] = firstRay(ep, rec, q); // the objects met so far
    }
    const status = ep.status[0];
    const along = rd.startAlong + ep.progress[0];
    const out = {
      track: rd.name,
      status: car.statusName(status),
      routeShare: ep.progress[0] / rd.routeLengthPx,
      steps: ep.steps[0],
      meanSpeed: ep.steps[0] ? speedSum / ep.steps[0] / ep.spec.maxSpeedPx : 0, // share of top speed
      // the car's last step: the speed it ended with (a crash does not zero it), the controls it drove
      endSpeed: ep.cars.speed[0] / ep.spec.maxSpeedPx,
      endSteer: ep.outputs[1],
      endThrottle: ep.outputs[0],
      bendPx: bendRadius(rd.path, along, o.bendSpanPx),
      side: null,
      hit: null,
      recentObstacle: false,
      atJunction: atJunction(rd, along, o.junctionPx),
    };
    if (status === S.OFFROAD) {
      const l = lateralAt(rd, along, ep.cars.x[0], ep.cars.y[0]);
      out.side = l.lat > 0 ? 'right' : 'left';
      out.recentObstacle = rd.obstacles.some((ob) => {
        const behind = ob.along === undefined ? Infinity : ep.progress[0] - routeOf(rd, ob.along);
        return behind > -60 && behind < o.recentPx; // from just ahead of the car to recentPx behind it
      });
    }
    if (status === S.CRASHED) out.hit = hitRecord(ep, rec, sight, o, bars);
    if (status === S.TIMEOUT) out.facing = facing(ep);
    // on open streets: the car ended on a street from which no drive reaches the destination (a one-way street
    // that leads off the map), so no clock could have let it arrive
    out.noWayOn = !!rd.nav && navigate.toGoAt(rd.nav, ep.navCur[0], ep.navAlong[0]) === Infinity;
    out.cause = classify(out, o);
    return out;
  }

  const KIND_NAMES = ['nothing', 'a wall', 'an obstacle', 'a vehicle']; // raycast.js kinds 0–3; above: vehicles too

  /** What a car that timed out faces at the end: the nearer hit of its two middle rays (what emergency
   * braking, beyond the paper, brakes for), { object, clearPx } from the body's front; nothing within reach
   * gives 'nothing' and null. */
  function facing(ep) {
    const [a, b] = ep.sensor.midRays;
    const clear = (r) => (ep.rayKinds[r] === 0 ? Infinity : ep.dists[r] - ep.rayExtent[r]);
    const r = clear(a) <= clear(b) ? a : b;
    const kind = ep.rayKinds[r];
    return { object: KIND_NAMES[Math.min(kind, 3)], clearPx: kind === 0 ? null : clear(r) };
  }

  /** Is arc length `along` of a city route's centre line within margin px of a junction zone? */
  function atJunction(rd, along, margin) {
    if (!rd.city) return false;
    return rd.city.zones.some(([a, b]) => along >= a - margin && along <= b + margin);
  }

  function routeOf(rd, along) {
    const s = along - rd.startAlong;
    return rd.path.closed ? ((s % rd.path.length) + rd.path.length) % rd.path.length : s;
  }

  /** The ray that first saw object q in the car's way (the shortest reading of its kind). */
  function firstRay(ep, rec, q) {
    const nr = ep.sensor.rayCount;
    const kind = q < ep.road.obstacles.length ? 2 : 3;
    let best = -1;
    for (let r = 0; r < nr; r++) {
      if (ep.rayKinds[r] !== kind && !(kind === 3 && ep.rayKinds[r] > 3)) continue;
      if (best < 0 || ep.dists[r] < ep.dists[best]) best = r;
    }
    return { step: rec.seenAt[q], ray: best, distPx: best >= 0 ? ep.dists[best] : null,
      speed: ep.cars.speed[0] / ep.spec.maxSpeedPx };
  }

  /** A city corridor's barriers (segments of kind 2: road.js) and, per traffic car, the step it last
   * drove through one and the steps a barrier hid it from car 0 within the rays' reach; null without
   * barriers or traffic. Traffic keeps to its own streets, through the barriers that close them to the
   * car (city/cityroutes.js), and a ray stops at a barrier: so such a car is seen only once through. */
  function barrierWatch(ep) {
    const rd = ep.road;
    const list = [];
    for (let q = 0; q < rd.segKind.length; q++) if (rd.segKind[q] === 2) list.push(q);
    const n = ep.traffic.count;
    if (!list.length || !n) return null;
    const t = ep.traffic;
    return {
      list,
      reachPx: ep.sensor.rayLengthPx + t.radius,
      px: Float64Array.from(t.x),
      py: Float64Array.from(t.y),
      crossedAt: new Int32Array(n).fill(-1),
      hidden: Array.from({ length: n }, () => []), // the steps it was hidden
      line: new Float64Array(4),
    };
  }

  /** Does the line line[0..3] cross a barrier of the watch? */
  function crossesBarrier(segs, w) {
    for (const q of w.list) if (utils.edgesCross(w.line, 0, 2, segs, q * 4, q * 4 + 2)) return true;
    return false;
  }

  /** After a step: which traffic cars drove through a barrier, and which a barrier hides from car 0. */
  function watchBarriers(ep, w) {
    const t = ep.traffic;
    const segs = ep.road.segs;
    const line = w.line;
    for (let k = 0; k < t.count; k++) {
      line[0] = w.px[k];
      line[1] = w.py[k];
      line[2] = t.x[k];
      line[3] = t.y[k];
      if (!t.restarted[k] && crossesBarrier(segs, w)) w.crossedAt[k] = ep.steps[0];
      w.px[k] = t.x[k];
      w.py[k] = t.y[k];
      line[0] = ep.cars.x[0];
      line[1] = ep.cars.y[0];
      if (Math.hypot(line[2] - line[0], line[3] - line[1]) <= w.reachPx && crossesBarrier(segs, w))
        w.hidden[k].push(ep.steps[0]);
    }
  }

  /** For traffic car k that car 0 hit: { stepsSince } its drive through a barrier of the corridor (0: it
   * hit the car on its way through, its centre still behind the barrier), and { hiddenSteps } a barrier hid
   * it within the rays' reach, over the window before the crash; null when it drove through none then. */
  function barrierRecord(ep, w, k, o) {
    if (!w || k >= ep.traffic.count) return null;
    const now = ep.steps[0];
    const seen = w.hidden[k];
    const through = seen.length && seen[seen.length - 1] === now;
    if (w.crossedAt[k] < 0 && !through) return null;
    const stepsSince = through ? 0 : now - w.crossedAt[k];
    if (stepsSince > o.barrierWindowSteps) return null;
    const hiddenSteps = w.hidden[k].filter((s) => s > now - o.barrierWindowSteps).length;
    return { stepsSince, hiddenSteps };
  }

  /** What the crashed car hit: the nearest object, and when and how it was first seen. */
  function hitRecord(ep, rec, sight, o, bars) {
    let q = -1;
    for (let k = 0; k < rec.objects; k++) if (rec.contact[k]) q = k;
    if (q < 0) return { object: null };
    const s = sight[q];
    const vehicle = q >= ep.road.obstacles.length;
    const v = q - ep.road.obstacles.length;
    const vr = vehicle ? Object.assign(vehicleRecord(ep, v, o), { barrier: barrierRecord(ep, bars, v, o) }) : {};
    return Object.assign(vr, {
      object: vehicle ? 'vehicle' : 'obstacle',
      seen: !!s,
      ray: s ? s.ray : null,
      seenDistPx: s ? s.distPx : null,
      seenSpeed: s ? s.speed : null,
      stepsFromSight: s ? ep.steps[0] - s.step : null,
      answered: rec.respondedAt[q] >= 0,
      late: !!s && s.distPx !== null && s.distPx < o.lateSightPx,
    });
  }

  /** Vehicle k (traffic first, then car 0's adversaries) that car 0 crashed into: what it is (traffic,
   * or the behaviour of an adversary), its heading against the car's (same way, crossing, oncoming) and
   * who drove into whom. The vehicle drove into the car when the car is ahead of it along its lane and
   * the vehicle is not ahead of the car; otherwise the car drove into the vehicle. */
  function vehicleRecord(ep, k, o) {
    const t = ep.traffic;
    const v = k < t.count ? t : ep.adversaries;
    const j = k < t.count ? k : k - t.count; // car 0's adversaries come first
    const b = k < t.count ? null : v.specs[j].behaviour;
    const kind = b === null ? 'traffic' : b === 'yield' ? 'traffic that yields' : `${b} adversary`;
    const dx = ep.cars.x[0] - v.x[j];
    const dy = ep.cars.y[0] - v.y[j];
    const fx = -ep.cars.sin[0]; // the car's heading (car.js: angle 0 drives up the screen)
    const fy = -ep.cars.cos[0];
    const carAhead = dx * v.tx[j] + dy * v.ty[j] > 0; // along the vehicle's lane
    const vehicleAhead = -(dx * fx + dy * fy) > o.aheadPx; // along the car
    const cos = fx * v.tx[j] + fy * v.ty[j];
    const heading = cos > Math.cos(o.sameWayRad) ? 'same way' : cos < -Math.cos(o.sameWayRad) ? 'oncoming' : 'crossing';
    const struck = carAhead && !vehicleAhead ? 'the vehicle drove into the car' : 'the car drove into it';
    return { vehicle: kind, heading, struck };
  }

  /** One failure class per episode. */
  function classify(r, o) {
    if (r.status === 'finished') return 'finished';
    if (r.status === 'timeout' && r.noWayOn) return 'timed out: no way on from its street';
    if (r.status === 'timeout') return r.endSpeed < 0.05 ? 'stalled' : 'too slow';
    if (r.status === 'crashed') {
      const h = r.hit;
      if (!h || !h.object) return 'crash: unknown object';
      if (!h.seen) return `crash: ${h.object} never seen in the way`;
      if (h.late) return `crash: ${h.object} seen late`;
      return h.answered ? `crash: ${h.object} seen, answered too little` : `crash: ${h.object} seen, not answered`;
    }
    if (r.recentObstacle) return 'off-road: round an obstacle';
    if (r.atJunction) return 'off-road: at a junction';
    return r.bendPx < o.tightBendPx ? 'off-road: in a bend' : 'off-road: on a straight';
  }

  /** Runs brain on every road: { runs, counts: { cause: n }, episodes }. */
  function diagnoseBrain(brain, roads, options) {
    const runs = roads.map((rd) => diagnoseRun(brain, rd, options));
    const counts = {};
    for (const r of runs) counts[r.cause] = (counts[r.cause] || 0) + 1;
    return { runs, counts, episodes: runs.length };
  }

  return { DEFAULTS, bendRadius, diagnoseRun, diagnoseBrain, classify };
});
