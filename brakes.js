/* brakes.js — beyond the paper, the step's act phase for the cars that brake by themselves (sensor.js
 * emergencyBrake): the brakes for what the middle rays see, backing out when they hold the car (sensor.js backOut),
 * the blocks the rays saw, kept for the brakes (sensor.js brakeMemory), and what the rays saw along the arc the car
 * is turning on (sensor.js brakeArc); a car backing out looks behind it for vehicles first (vehicleBehind).
 * Whoever drives the car, after its driver has set the controls and before it moves. Must not import anything but
 * car; never touches the browser; allocates nothing.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('brakes', ['car'], function (car) {
  'use strict';

  const STATUS = car.STATUS;

  /** Beyond the paper (sensor.js emergencyBrake): every running car whose sensor has it, whoever drives it
   * (its network, keys or a learner), brakes for what its middle rays see ahead (car.emergencyBrake), and with
   * sensor.backOut backs out when the brakes have held it at a stop before a wall or a block (car.backOut). */
  function emergencyBrakes(ep) {
    const fans = ep.carSensors;
    const nr = ep.sensor.rayCount;
    for (let i = 0; i < ep.count; i++) {
      if (ep.status[i] !== STATUS.RUNNING) continue;
      const s = fans === null ? ep.sensor : fans[i];
      if (!s.emergencyBrake) continue;
      const ext = fans === null ? ep.rayExtent : ep.carExtents[i];
      const m0 = s.midRays[0];
      const m1 = s.midRays[1];
      const c0 = ep.dists[i * nr + m0] - ext[m0];
      const c1 = ep.dists[i * nr + m1] - ext[m1];
      const m = c0 < c1 ? m0 : m1; // the ray of the nearer hit, and its reach
      let clear = c0 < c1 ? c0 : c1;
      if (s.brakeMemory && rememberBlocks(ep, i, s) === 1 && ep.memoryAhead[1] < clear) clear = ep.memoryAhead[1];
      let kind = ep.rayKinds[i * nr + m];
      if (s.brakeArc && arcClear(ep, i, s) === 1 && ep.arcAhead[0] < clear) {
        clear = ep.arcAhead[0];
        kind = ep.rayKinds[i * nr + ep.arcAhead[1]];
      }
      const held = car.emergencyBrake(ep.cars, i, ep.outputs, i * 2, ep.spec, clear, s.rayLengthPx - ext[m]);
      if (!s.backOut) continue;
      // backing out is for what will not move: a border or a block (raycast.js kinds 1, 2), not a vehicle
      const still = kind < 3 ? held : 0;
      const soon = car.backingSoon(ep.cars, i, ep.spec, still);
      const behind = soon === 1 ? vehicleBehind(ep, i) : 0;
      car.backOut(ep.cars, i, ep.outputs, i * 2, ep.spec, still, behind, s.backOutTurn ? 1 : 0);
    }
  }

  /** Beyond the paper (sensor.js brakeMemory): car i keeps, where they are on the map, the points its rays hit on a
   * block that lay in its way (ahead, no farther to the side than half its width + memoryMarginPx), the nearest
   * memoryPoints of them; returns 1 when a kept or new point is in its way now, the gap from its front to the
   * nearest then in memoryAhead[1] (no double returned: it would be boxed). A car nearing a block whose corner has
   * slipped between its middle rays so still brakes for it; one that has turned away from it does not. A block does
   * not move: what is kept stays true, and a point gives way when it is out of the car's way, or farther ahead
   * than a new one. */
  function rememberBlocks(ep, i, s) {
    const front = ep.spec.lengthPx / 2;
    const base = i * ep.spec.memoryPoints;
    const kept = ep.memoryKept; // each kept point's distance ahead now, FAR when out of the way (or none)
    let best = FAR;
    for (let k = 0; k < ep.spec.memoryPoints; k++) {
      kept[k] = keptAhead(ep, i, base + k) === 1 ? ep.memoryAhead[0] : FAR;
      if (kept[k] < FAR && kept[k] - front < best) best = kept[k] - front;
    }
    const cars = ep.cars;
    const nr = ep.sensor.rayCount;
    for (let r = 0; r < s.rayCount; r++) {
      if (ep.rayKinds[i * nr + r] !== 2) continue; // a block (raycast.js kinds)
      const d = ep.dists[i * nr + r];
      const hit = ep.memoryHit;
      hit[0] = cars.x[i] - (cars.sin[i] * s.cosRel[r] + cars.cos[i] * s.sinRel[r]) * d; // as raycast.js
      hit[1] = cars.y[i] - (cars.cos[i] * s.cosRel[r] - cars.sin[i] * s.sinRel[r]) * d;
      if (inTheWay(ep, i, hit, 0) === 0) continue;
      const ahead = ep.memoryAhead[0];
      if (ahead - front < best) best = ahead - front;
      // it takes the slot of a point out of the way (or of none), else of the farthest ahead, if that is farther
      let worst = -1;
      for (let k = 0; k < ep.spec.memoryPoints; k++) if (kept[k] > (worst < 0 ? ahead : kept[worst])) worst = k;
      if (worst < 0) continue; // the kept points are all nearer
      kept[worst] = ahead;
      ep.memoryX[base + worst] = hit[0];
      ep.memoryY[base + worst] = hit[1];
      ep.memoryAt[base + worst] = ep.time;
    }
    ep.memoryAhead[1] = best;
    return best < FAR ? 1 : 0;
  }

  /** Beyond the paper (sensor.js brakeArc): 1 when a ray of car i hit a block or a vehicle (raycast.js kinds 2 and
   * up) in the path its body sweeps along the arc its steering puts it on; then in arcAhead[0] how far the car
   * drives along that arc before its body meets the nearest such hit, and in arcAhead[1] its ray. The arc does not
   * depend on the speed: a car turns θ × steerRadPerStep × v / maxSpeedPx a step and moves v px (car.js
   * accelerateAndTurn), so its curvature is θ × steerRadPerStep / maxSpeedPx per px, the arc it drives at any speed
   * while its driver holds the wheel (θ, read after the driver set it). Every point of the body goes round the
   * arc's centre (radius R = 1 / curvature), so the body sweeps the ring from R − w/2 (its inner side) to
   * √((R + w/2)² + (l/2)²) (its outer front corner), arcMarginPx more either side; a hit in the ring is met
   * first by the front edge, or nearer the centre than the inner front corner by the inner side. Straight ahead
   * (θ = 0) the ring is the strip as wide as the body, met by the front. Written so that every formula holds as θ
   * goes to 0. */
  function arcClear(ep, i, s) {
    const nr = ep.sensor.rayCount;
    let seen = 0;
    for (let r = 0; r < s.rayCount; r++) if (ep.rayKinds[i * nr + r] >= 2) seen = 1;
    if (seen === 0) return 0; // no block or vehicle in sight, as on most steps: nothing to work out
    const spec = ep.spec;
    const k = ep.outputs[i * 2 + 1] * spec.steerRadPerStep / spec.maxSpeedPx; // signed, per px: θ > 0 turns left
    const c = k < 0 ? -k : k;
    const side = k > 0 ? -1 : 1; // lateral (+: right) multiplied by this is toward the arc's centre
    const hw = spec.widthPx / 2;
    const hl = spec.lengthPx / 2;
    const oc = 1 + c * hw;
    const ic = 1 - c * hw;
    const outer = (2 * hw + c * (hw * hw + hl * hl)) / (Math.sqrt(oc * oc + c * hl * c * hl) + 1); // R_out − R
    const frontIn2 = c * hl * c * hl + ic * ic; // (the inner front corner's radius / R)²
    let best = FAR;
    let ray = -1;
    for (let r = 0; r < s.rayCount; r++) {
      if (ep.rayKinds[i * nr + r] < 2) continue; // nothing, or a border: the driver's to steer clear of
      const d = ep.dists[i * nr + r];
      const a = d * s.cosRel[r]; // the hit, ahead of the car's centre
      const t = -d * s.sinRel[r] * side; // and toward the arc's centre (as brakes.js inTheWay's lateral, turned)
      // its radius ρ less R, (ρ² − R²) / (ρ + R)
      const ct = 1 - c * t;
      const beyond = (c * (a * a + t * t) - 2 * t) / (Math.sqrt(c * a * c * a + ct * ct) + 1);
      if (beyond < -hw - spec.arcMarginPx || beyond > outer + spec.arcMarginPx) continue;
      const along = c > 1e-12 ? Math.atan2(c * a, ct) / c : a; // the arc's length to its angle, from the centre's
      const cr = 1 + c * beyond; // ρ / R
      let lead = hl; // the arc's length from the car's centre to the angle of the point of the body that meets it
      if (c > 1e-12 && cr * cr >= frontIn2) lead = Math.atan2(c * hl, Math.sqrt(cr * cr - c * hl * c * hl)) / c;
      else if (c > 1e-12) {
        const b = beyond + hw > 0 ? beyond + hw : 0; // ρ − (R − w/2), within the margin of the inner side
        lead = Math.atan2(Math.sqrt(b * c * (2 + c * (beyond - hw))), ic) / c;
      }
      if (along > lead && along - lead < best) {
        best = along - lead;
        ray = r;
      }
    }
    ep.arcAhead[0] = best;
    ep.arcAhead[1] = ray;
    return ray >= 0 ? 1 : 0;
  }

  const FAR = 1e300; // px: ahead of everything (not Infinity, which a merge with a double boxes: docs/speed.md)

  /** 1 when car i's kept point k is fresh (memorySteps) and in its way now, how far ahead then in memoryAhead[0]. */
  function keptAhead(ep, i, k) {
    if (ep.time - ep.memoryAt[k] > ep.spec.memorySteps) return 0;
    const p = ep.memoryHit;
    p[2] = ep.memoryX[k];
    p[3] = ep.memoryY[k];
    return inTheWay(ep, i, p, 2);
  }

  /** 1 when the point p[k], p[k + 1] lies in car i's way (ahead of its front, no farther to the side than half its
   * width + memoryMarginPx), its distance ahead of the car's centre then in memoryAhead[0]; else 0. Takes and returns
   * no double: a double passed to or from a call V8 does not inline is boxed on the heap. */
  function inTheWay(ep, i, p, k) {
    const cars = ep.cars;
    const dx = p[k] - cars.x[i];
    const dy = p[k + 1] - cars.y[i];
    const ahead = -(dx * cars.sin[i] + dy * cars.cos[i]); // along the heading (0 is up the screen: −y)
    const lat = dx * cars.cos[i] - dy * cars.sin[i];
    const side = ep.spec.widthPx / 2 + ep.spec.memoryMarginPx;
    if (!(ahead > ep.spec.lengthPx / 2 && lat <= side && lat >= -side)) return 0;
    ep.memoryAhead[0] = ahead;
    return 1;
  }

  /** Beyond the paper (sensor.js backOut): 1 when a vehicle — traffic, the car's own adversaries (but its ghosts, as
   * car.hitVehicle), another racer still driving — overlaps the zone backClearPx deep behind car i's rear bumper,
   * as wide as its body and backClearSidePx either side: a parking sensor, asked only when the car backs out. */
  function vehicleBehind(ep, i) {
    const w = ep.world;
    const cars = ep.cars;
    const reach = ep.spec.lengthPx / 2 + ep.spec.backClearPx + w.trafficRadius;
    const reach2 = reach * reach;
    const tn = w.trafficCount;
    for (let k = 0; k < tn; k++) {
      const dx = w.trafficX[k] - cars.x[i];
      const dy = w.trafficY[k] - cars.y[i];
      if (dx * dx + dy * dy > reach2 || w.ghost[i * tn + k] === 1) continue;
      if (inRearZone(ep, i, w.trafficCorners, k * 8) === 1) return 1;
    }
    const a0 = i * w.advPer;
    for (let j = a0; j < a0 + w.advPer; j++) {
      const dx = w.advX[j] - cars.x[i];
      const dy = w.advY[j] - cars.y[i];
      if (dx * dx + dy * dy > reach2 || w.advGhost[j] === 1) continue;
      if (inRearZone(ep, i, w.advCorners, j * 8) === 1) return 1;
    }
    if (w.peerSolid === 0) return 0;
    for (let j = 0; j < w.peerCount; j++) {
      if (j === i || w.peerStatus[j] !== STATUS.RUNNING) continue;
      if (inRearZone(ep, i, cars.corners, j * 8) === 1) return 1;
    }
    return 0;
  }

  /** 1 when the body whose four corners are poly[o..o + 7] overlaps car i's rear zone (vehicleBehind), by separating
   * axes in the car's frame (along its heading, and to its right): the zone's two, the body's two. */
  function inRearZone(ep, i, poly, o) {
    const cars = ep.cars;
    const spec = ep.spec;
    const q = ep.rearQuad;
    for (let c = 0; c < 4; c++) {
      const dx = poly[o + 2 * c] - cars.x[i];
      const dy = poly[o + 2 * c + 1] - cars.y[i];
      q[2 * c] = -(dx * cars.sin[i] + dy * cars.cos[i]); // ahead (0 is up the screen: −y), as inTheWay
      q[2 * c + 1] = dx * cars.cos[i] - dy * cars.sin[i];
    }
    const a1 = -spec.lengthPx / 2; // the zone: along a0..a1, across −side..side
    const a0 = a1 - spec.backClearPx;
    const side = spec.widthPx / 2 + spec.backClearSidePx;
    let aMin = FAR;
    let aMax = -FAR;
    let lMin = FAR;
    let lMax = -FAR;
    for (let c = 0; c < 8; c += 2) {
      if (q[c] < aMin) aMin = q[c];
      if (q[c] > aMax) aMax = q[c];
      if (q[c + 1] < lMin) lMin = q[c + 1];
      if (q[c + 1] > lMax) lMax = q[c + 1];
    }
    if (aMax < a0 || aMin > a1 || lMax < -side || lMin > side) return 0;
    for (let e = 0; e < 4; e += 2) {
      const nx = q[e + 3] - q[e + 1]; // the normal of the body's edge from corner e / 2 to the next
      const ny = q[e] - q[e + 2];
      let bMin = FAR;
      let bMax = -FAR;
      for (let c = 0; c < 8; c += 2) {
        const p = q[c] * nx + q[c + 1] * ny;
        if (p < bMin) bMin = p;
        if (p > bMax) bMax = p;
      }
      const za = (nx < 0 ? a1 : a0) * nx;
      const zb = (nx < 0 ? a0 : a1) * nx;
      const zc = (ny < 0 ? side : -side) * ny;
      const zd = (ny < 0 ? -side : side) * ny;
      if (za + zc > bMax || zb + zd < bMin) return 0; // the zone's projection is [za + zc, zb + zd]
    }
    return 1;
  }

  return { emergencyBrakes, arcClear };
});
