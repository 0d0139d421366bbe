/* sensor.js — what the ray sensor is: 8 rays by default, each reading the nearest hit among road
 * borders, obstacles and traffic, normalised as Eq. 5; beyond the paper, split readings, route and
 * speed inputs. Owns: the sensor's settings, the ray fan, its inputs and their names, what a brain
 * file stores of it. Casting the rays is raycast.js. Must not import anything; never touches the
 * browser.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('sensor', [], function () {
  'use strict';

  const ROUTE_AHEAD_PX = Object.freeze([60, 180]); // px ahead of the car's route progress, one input each

  const DEFAULTS = Object.freeze({
    rayCount: 8, // rays (Section 3.A: S = {s1 … s8})
    rayLengthPx: 150, // px, the classic course's reach
    raySpreadRad: Math.PI, // rad between the outermost rays, centred on the heading
    // how the rays crowd to the heading: 1 spreads them evenly (the classic course's fan); beyond the
    // paper (opt-in), γ > 1 puts ray r at (spread / 2) · sign(t) · |t|^γ, t = 1 − 2r / (n − 1), so
    // the middle rays look nearly straight ahead while the outermost still look sideways
    rayFocus: 1,
    // beyond the paper (opt-in): each ray gives two readings, the nearest border and the nearest
    // obstacle or vehicle, so a network of 2 × rayCount inputs can tell a bend's wall from a block
    split: false,
    // with split: an object reading stops at a border (a wall hides what is behind it; a barrier
    // closing a side street does not); without it, the object readings see through walls
    occlude: false,
    // beyond the paper (opt-in): two more inputs after the rays, the bearings of the route ahead
    // (sense.js routeReadings), so the car knows which way the route turns before it sees it
    route: false,
    // beyond the paper (opt-in), with route: the route inputs point at the car's lane ahead (on a two-way city
    // street a quarter of its width right of the centre line, as the traffic drives), not at the centre line
    routeLane: false,
    // beyond the paper (opt-in), with route: each route reading is G × the bearing over π, clamped to
    // [−1, 1] (G = 1: the bearing over π, as before). A gene is at most 1 (Eq. 6), so with G = 1 a bend of
    // 10° reads 0.06 and moves a hidden unit by 0.06 at most; at G = 4 it reads 0.22, and any bearing past
    // 45° reads ±1 (docs/navigate.md)
    routeGain: 1,
    // with route: how far ahead of the car's route progress each route reading looks, px, nearest first (the default
    // 60 and 180; beyond the paper, nearer points: a car that steers for a point 60 px on cuts a turn's inside corner)
    routeAheadPx: ROUTE_AHEAD_PX,
    // beyond the paper (opt-in): one more input, last, the car's own speed over its top speed (−0.5 reversing
    // at full speed … 1), so that a network can brake for what is near at speed and not when slow
    speed: false,
    // beyond the paper (opt-in), kept with the sensor because a brain file stores it with these
    // settings: the network's first output is read as a target speed, a × top speed (below 0,
    // reversing), which the car reaches as fast as its acceleration allows (car.js holdSpeed). With the
    // paper's reading, a is the acceleration itself, and any a ≥ 0.25 holds top speed, so a brain gains
    // nothing from easing off until it brakes outright (docs/generalise.md, "Brains that never slow down")
    cruise: false,
    // beyond the paper (opt-in), kept here for the same reason: the car's automatic emergency braking. Whatever
    // drives the car (network or keys), it brakes whenever the car is faster than the free way ahead allows,
    // top speed × (clear − 5 px) / (reach − 5 px), clear the gap from its front to the nearer hit of the two
    // middle rays (car.js emergencyBrake; docs/generalise.md, "Emergency braking")
    emergencyBrake: false,
    // beyond the paper (opt-in), with emergencyBrake: a car its brakes have held at a stop before a wall or a
    // block for 20 steps, its driver asking to go on, backs out straight for 40 steps, then its driver has it
    // again (car.js backOut; docs/navigate.md, "Backing out")
    backOut: false,
    // beyond the paper (opt-in), with backOut: while it backs out, its wheel is turned against its driver's steering,
    // so that its nose swings the way its driver steers, as in a three-point turn (car.js backOut; docs/city.md,
    // "Backing out, turning")
    backOutTurn: false,
    // beyond the paper (opt-in), with emergencyBrake: the brakes also stop the car short of the points its rays hit on
    // a block in its way over the last 600 steps, where it is now (brakes.js rememberBlocks): a block's corner
    // that slips between the middle rays as the car nears it still stops the car (docs/navigate.md, "Brakes that
    // remember")
    brakeMemory: false,
    // beyond the paper (opt-in), with emergencyBrake: the brakes also stop the car short of a block or a vehicle that
    // any ray hit in the path its body will sweep along the arc its steering puts it on (brakes.js arcClear): a
    // turning car's path is not straight ahead, where the middle rays look (docs/navigate.md, "Brakes that look
    // along the turn")
    brakeArc: false,
  });

  /** Refuses brake settings (beyond the paper) that are not true or false, or that need emergencyBrake without it. */
  function checkBrakes(o) {
    if (typeof o.emergencyBrake !== 'boolean')
      throw new Error(`sensor.emergencyBrake must be true or false, got ${o.emergencyBrake}`);
    if (typeof o.backOut !== 'boolean') throw new Error(`sensor.backOut must be true or false, got ${o.backOut}`);
    if (o.backOut && !o.emergencyBrake)
      throw new Error('sensor.backOut needs sensor.emergencyBrake (it backs out when the brakes hold the car)');
    if (typeof o.backOutTurn !== 'boolean')
      throw new Error(`sensor.backOutTurn must be true or false, got ${o.backOutTurn}`);
    if (o.backOutTurn && !o.backOut)
      throw new Error('sensor.backOutTurn needs sensor.backOut (it turns as it backs out)');
    if (typeof o.brakeMemory !== 'boolean')
      throw new Error(`sensor.brakeMemory must be true or false, got ${o.brakeMemory}`);
    if (o.brakeMemory && !o.emergencyBrake)
      throw new Error('sensor.brakeMemory needs sensor.emergencyBrake (what it remembers is for the brakes)');
    if (typeof o.brakeArc !== 'boolean') throw new Error(`sensor.brakeArc must be true or false, got ${o.brakeArc}`);
    if (o.brakeArc && !o.emergencyBrake)
      throw new Error('sensor.brakeArc needs sensor.emergencyBrake (the arc is where the brakes look)');
  }

  /** Refuses a route look-ahead that is not as many whole px (1..1000) as the network has route inputs, or that is
   * not the default without the route inputs. */
  function checkRouteAhead(o) {
    const a = o.routeAheadPx;
    const ok = (d) => Number.isInteger(d) && d >= 1 && d <= 1000;
    if (!(Array.isArray(a) && a.length === ROUTE_AHEAD_PX.length && a.every(ok)))
      throw new Error(`sensor.routeAheadPx must be ${ROUTE_AHEAD_PX.length} whole numbers of px 1..1000, got ${a}`);
    if (!sameAhead(a, ROUTE_AHEAD_PX) && !o.route)
      throw new Error('sensor.routeAheadPx needs sensor.route (it is about the route inputs)');
  }

  /** Do two look-aheads (lists of px) name the same points? */
  function sameAhead(a, b) {
    return a.length === b.length && a.every((d, k) => d === b[k]);
  }

  /** Sensor settings plus the precomputed fan (cos / sin of each ray's angle to the heading;
   * ray 0 is the leftmost, as in the classic course). Eq. 5: s' = (s − μ)/σ with s the hit
   * distance in px (the ray length when nothing is hit), μ = σ = rayLength / 2, so s' runs from
   * −1 (touching) to +1 (clear). */
  function createSensor(options) {
    const o = Object.assign({}, DEFAULTS);
    for (const k of Object.keys(options || {})) if (options[k] !== undefined) o[k] = options[k]; // unset: the default
    if (!Number.isInteger(o.rayCount) || o.rayCount < 1 || o.rayCount > 64)
      throw new Error(`sensor.rayCount must be a whole number 1..64, got ${o.rayCount}`);
    if (!(o.rayLengthPx > 0)) throw new Error(`sensor.rayLengthPx must be positive, got ${o.rayLengthPx}`);
    if (!(o.raySpreadRad >= 0 && o.raySpreadRad <= 2 * Math.PI))
      throw new Error(`sensor.raySpreadRad must be within 0..2π, got ${o.raySpreadRad}`);
    if (!(o.rayFocus >= 1 && o.rayFocus <= 4))
      throw new Error(`sensor.rayFocus must be within 1..4, got ${o.rayFocus}`);
    if (typeof o.split !== 'boolean') throw new Error(`sensor.split must be true or false, got ${o.split}`);
    if (typeof o.route !== 'boolean') throw new Error(`sensor.route must be true or false, got ${o.route}`);
    if (typeof o.routeLane !== 'boolean') throw new Error(`sensor.routeLane must be true or false, got ${o.routeLane}`);
    if (o.routeLane && !o.route) throw new Error('sensor.routeLane needs sensor.route (it is about the route inputs)');
    if (!(typeof o.routeGain === 'number' && o.routeGain >= 1 && o.routeGain <= 8))
      throw new Error(`sensor.routeGain must be a number within 1..8, got ${o.routeGain}`);
    if (o.routeGain !== 1 && !o.route)
      throw new Error('sensor.routeGain needs sensor.route (it is about the route inputs)');
    checkRouteAhead(o);
    if (typeof o.speed !== 'boolean') throw new Error(`sensor.speed must be true or false, got ${o.speed}`);
    if (typeof o.cruise !== 'boolean') throw new Error(`sensor.cruise must be true or false, got ${o.cruise}`);
    checkBrakes(o);
    if (typeof o.occlude !== 'boolean') throw new Error(`sensor.occlude must be true or false, got ${o.occlude}`);
    if (o.occlude && !o.split) throw new Error('sensor.occlude needs sensor.split (it is about the object readings)');
    const n = o.rayCount;
    const cosRel = new Float64Array(n);
    const sinRel = new Float64Array(n);
    for (let r = 0; r < n; r++) {
      const a = n === 1 ? 0 : rayAngle(o.raySpreadRad, o.rayFocus, r, n);
      cosRel[r] = Math.cos(a);
      sinRel[r] = Math.sin(a);
    }
    const sides = raySides(sinRel);
    const left = splitLine(cosRel, sinRel, 0, sides[0]);
    const right = splitLine(cosRel, sinRel, sides[1], n);
    const rayInputs = o.split ? 2 * n : n;
    const afterRoute = rayInputs + (o.route ? o.routeAheadPx.length : 0);
    const s = {
      rayCount: n,
      split: o.split,
      occlude: o.occlude,
      route: o.route,
      routeLane: o.routeLane,
      routeGain: o.routeGain,
      routeAheadPx: Object.freeze(o.routeAheadPx.slice()),
      speed: o.speed,
      cruise: o.cruise,
      emergencyBrake: o.emergencyBrake,
      backOut: o.backOut,
      backOutTurn: o.backOutTurn,
      brakeMemory: o.brakeMemory,
      brakeArc: o.brakeArc,
      midRays: [(n - 1) >> 1, n >> 1], // the two middle rays (one, for an odd fan), which emergencyBrake reads
      routeBase: rayInputs, // where a car's route readings start among its inputs
      speedBase: afterRoute, // where its speed reading is
      inputs: afterRoute + (o.speed ? 1 : 0), // the network's inputs: readings per car
      rayLengthPx: o.rayLengthPx,
      raySpreadRad: o.raySpreadRad,
      rayFocus: o.rayFocus,
      mu: o.rayLengthPx / 2,
      sigma: o.rayLengthPx / 2, // Eq. 5
      cosRel,
      sinRel,
      leftRays: sides[0], // rays 0 .. leftRays − 1 point left of the heading, rightFrom .. n − 1 right (raycast.js)
      rightFrom: sides[1],
      // each side's rays split in two halves by the line half way between the rays either side of the split
      leftSplit: left[0],
      leftCos: left[1],
      leftSin: left[2],
      rightSplit: right[0],
      rightCos: right[1],
      rightSin: right[2],
      names: null, // a label per input, for the network view (filled below: it reads the fields above)
    };
    s.names = inputNames(s);
    return s;
  }

  /** The rays from .. to − 1 (one side of the fan) split in two halves at k, their middle: [k, cos, sin], the cos
   * and sin of the angle half way between rays k − 1 and k; [from, 0, 0] (no split) for fewer than 2 rays. */
  function splitLine(cosRel, sinRel, from, to) {
    const k = from + ((to - from) >> 1);
    if (to - from < 2) return [from, 0, 0];
    const a = (Math.atan2(sinRel[k - 1], cosRel[k - 1]) + Math.atan2(sinRel[k], cosRel[k])) / 2;
    return [k, Math.cos(a), Math.sin(a)];
  }

  /** [a, b]: rays 0 .. a − 1 point left of the heading (sinRel > 0), a .. b − 1 along it, b .. n − 1 right of it;
   * [0, n] (no ray is known to one side) when the fan is not ordered so. */
  function raySides(sinRel) {
    const n = sinRel.length;
    let a = 0;
    while (a < n && sinRel[a] > 0) a++;
    let b = a;
    while (b < n && sinRel[b] === 0) b++;
    for (let r = b; r < n; r++) if (!(sinRel[r] < 0)) return [0, n];
    return [a, b];
  }

  /** Ray r's angle to the heading (rad, left positive) in a fan of n ≥ 2 rays. An even fan
   * (focus 1) keeps the formula the brains were trained with, bit for bit. */
  function rayAngle(spread, focus, r, n) {
    if (focus === 1) return spread / 2 - (spread * r) / (n - 1);
    const t = 1 - (2 * r) / (n - 1);
    return (spread / 2) * Math.sign(t) * Math.pow(Math.abs(t), focus);
  }

  /** The settings a brain file stores, and that must match to drive with it. */
  function sensorSettings(s) {
    const out = { rayCount: s.rayCount, rayLengthPx: s.rayLengthPx, raySpreadRad: s.raySpreadRad };
    out.mu = s.mu;
    out.sigma = s.sigma;
    if (s.rayFocus !== 1) out.rayFocus = s.rayFocus; // written only when not even: the paper's brains keep their files
    if (s.split) out.split = true; // written only when on: the paper's brains keep their files
    if (s.occlude) out.occlude = true;
    if (s.route) out.route = true;
    if (s.routeLane) out.routeLane = true;
    if (s.routeGain !== 1) out.routeGain = s.routeGain; // written only when not 1: older route brains keep their files
    if (!sameAhead(s.routeAheadPx, ROUTE_AHEAD_PX)) out.routeAheadPx = s.routeAheadPx.slice(); // only when not 60, 180
    if (s.speed) out.speed = true;
    if (s.cruise) out.cruise = true;
    if (s.emergencyBrake) out.emergencyBrake = true;
    if (s.backOut) out.backOut = true;
    if (s.backOutTurn) out.backOutTurn = true;
    if (s.brakeMemory) out.brakeMemory = true;
    if (s.brakeArc) out.brakeArc = true;
    return out;
  }

  /** The sensor for a network of nIn inputs with these settings (any may be unset): rayCount
   * defaults to the inputs the rays get (nIn, less the route readings), halved for a split sensor. */
  function forInputs(nIn, settings) {
    const split = !!(settings && settings.split);
    const extra = (settings && settings.route ? ROUTE_AHEAD_PX.length : 0) + (settings && settings.speed ? 1 : 0);
    const rays = nIn - extra;
    return createSensor(Object.assign({ rayCount: split ? rays / 2 : rays }, settings || {}));
  }

  /** A short name per input of sensor s, in the network's order (the network view labels them). */
  function inputNames(s) {
    const out = [];
    for (let r = 0; r < s.rayCount; r++) out.push(s.split ? `wall ${r + 1}` : `ray ${r + 1}`);
    if (s.split) for (let r = 0; r < s.rayCount; r++) out.push(`object ${r + 1}`);
    if (s.route) for (const d of s.routeAheadPx) out.push(`route ${d}`);
    if (s.speed) out.push('speed');
    return out;
  }

  /** The sensor settings of a brain file's `sensor` (network.fromJSON checked them), or of a
   * network of nIn inputs when the file has none. */
  function settingsOf(meta, nIn) {
    if (!meta) return { rayCount: nIn };
    const split = meta.split === true;
    const route = meta.route === true;
    const routeLane = meta.routeLane === true;
    const routeGain = meta.routeGain === undefined ? 1 : meta.routeGain;
    const routeAheadPx = meta.routeAheadPx === undefined ? ROUTE_AHEAD_PX : meta.routeAheadPx;
    const speed = meta.speed === true;
    const occlude = meta.occlude === true;
    const cruise = meta.cruise === true;
    const emergencyBrake = meta.emergencyBrake === true;
    const backOut = meta.backOut === true;
    const backOutTurn = meta.backOutTurn === true;
    const brakeMemory = meta.brakeMemory === true;
    const brakeArc = meta.brakeArc === true;
    const { rayCount, rayLengthPx, raySpreadRad, rayFocus } = meta;
    return {
      rayCount,
      rayLengthPx,
      raySpreadRad,
      rayFocus,
      split,
      occlude,
      route,
      routeLane,
      routeGain,
      routeAheadPx,
      speed,
      cruise,
      emergencyBrake,
      backOut,
      backOutTurn,
      brakeMemory,
      brakeArc,
    };
  }

  return { DEFAULTS, ROUTE_AHEAD_PX, createSensor, forInputs, sensorSettings, settingsOf, inputNames, sameAhead };
});
