/* city/race.js — race mode (Phase 3, Fig. 9): several cars — evolved brains and a person at the keys —
 * start together and race to a destination along the shortest route (Dijkstra, graph.js).
 * Owns: the race's track (the map with the route from → via… → to), the countdown, finish
 * detection, standings, and the record that replays a race exactly (the brains are
 * deterministic without dropout, so the person's controls per step are all it needs).
 * DOM-free; must not import anything but utils, road, roadpath, car, network, sensor, simulation
 * and cityroutes.
 *
 * Two kinds of race. The corridor race (the default, as the paper's Phase 3): the route's side
 * streets are closed, and the racers are ghosts to one another (as the population is in
 * training): they race the same road, traffic and adversaries, and do not collide. The real race
 * (options.open, issue 17): the streets are open, each racer finds its own way to the destination
 * (progress and standings are the drive still to go, city/navigate.js, re-planned from wherever it
 * is), the racers are solid to each other and seen by each other's rays, and they start in single
 * file on the route's lane, in an order drawn from the race's seed. Every racer reads the
 * route-aware sensor (the rays plus two route readings); a paper [8-10-2] brain races as one with
 * zero weights on the route readings, which drives exactly as it does alone (embedRays).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/race', [
  'utils',
  'road',
  'roadpath',
  'car',
  'network',
  'sensor',
  'simulation',
  'city/cityroutes',
], function (utils, road, roadpath, car, network, sensor, simulation, cityroutes) {
  'use strict';

  const DEFAULTS = Object.freeze({
    countdownSteps: 180, // steps (3 s) of "3, 2, 1" before the start
    stallSteps: 900, // steps (15 s) without a checkpoint before a racer is out
    seed: 1, // traffic and adversaries of the race
    adversaries: 0, // adversary level on the route (cityroutes.js): 0 none, 1–3
    extras: true, // the route's passive traffic and road-works blocks (cityroutes.js)
    open: false, // a real race: open streets, solid racers, each its own way (see above)
    // px between racers on the real race's starting grid (a car is 50 px long; at 60 px, 37 of 60
    // racers on validation routes were out by hitting another, at 150 px 10: docs/navigate.md)
    gridGapPx: 150,
    // rad between the outermost rays of every racer's fan (a race shares one sensor): the page's
    // 180°, or the angle the racers were trained with (cli/city.js --ray-spread)
    raySpreadRad: sensor.DEFAULTS.raySpreadRad,
    rayFocus: sensor.DEFAULTS.rayFocus, // and how its rays crowd to the heading (sensor.js rayFocus)
  });

  const ROUTE_SHAPE = Object.freeze([10, 10, 2]); // the real race's network: 8 rays + 2 route readings

  /** The race's track: map data with the route from → via… → to and its traffic. */
  function raceTrack(mapData, from, to, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const r = cityroutes.routeExtras(
      mapData,
      { from, to, via: o.via || [] },
      o.seed,
      Object.assign({ adversaries: o.adversaries }, o.extras ? {} : { traffic: 0, blocks: 0 }),
    );
    const route = Object.assign({}, mapData.route, { from, to, via: o.via || [] });
    if (o.open) {
      if (o.via && o.via.length) throw new Error('a real race leads to one destination: it has no stops on the way');
      delete route.via;
      delete route.closeSideStreets;
      route.open = true;
    }
    return Object.assign({}, mapData, {
      name: `${mapData.name}-race`,
      title: `${mapData.title || mapData.name} · ${o.open ? 'real race' : 'race'}`,
      route,
      traffic: r.traffic,
      obstacles: (mapData.obstacles || []).filter((ob) => !ob.block).concat(r.blocks),
      start: undefined,
    });
  }

  /** Can a brain of this network shape and sensor (a brain file's sensor settings, or a sensor;
   * unset fields are the paper's) race? A race drives every racer as the paper's [8-10-2] car with
   * the paper's 8 rays (sensor.js DEFAULTS) over the race's spreadRad, crowded by its focus
   * (default: DEFAULTS'), so a brain trained on another sensor — split rays, route inputs, another
   * fan — cannot. A brain that reads its a as a target speed (sensor.js cruise) races with it: its
   * racer's fan says so (fanOf). */
  function canRace(shape, s, spreadRad, focus) {
    if (shape.join('-') !== '8-10-2') return false;
    const d = sensor.DEFAULTS;
    const spread = spreadRad === undefined ? DEFAULTS.raySpreadRad : spreadRad;
    const same = (v, want) => Math.abs(v - want) < 1e-9;
    const set = s || {}; // unset fields are the paper's
    const rays = set.rayCount === undefined ? d.rayCount : set.rayCount;
    const length = set.rayLengthPx === undefined ? d.rayLengthPx : set.rayLengthPx;
    const fan = set.raySpreadRad === undefined ? d.raySpreadRad : set.raySpreadRad;
    const crowd = set.rayFocus === undefined ? d.rayFocus : set.rayFocus;
    const raceFocus = focus === undefined ? DEFAULTS.rayFocus : focus;
    const sameFan = same(fan, spread) && same(crowd, raceFocus);
    return !set.split && !set.route && rays === d.rayCount && same(length, d.rayLengthPx) && sameFan;
  }

  /** Can a brain of this shape and sensor race in a real race? The paper's 8 rays over any fan (a
   * real race gives each racer its own, fanOf), as [8-10-2] brains or, route-aware, [10-10-2] ones. */
  function canRaceOpen(shape, s) {
    const set = s || {};
    const fan = fanOf(set);
    const rays = canRace([8, 10, 2], Object.assign({}, set, { route: false }), fan.raySpreadRad, fan.rayFocus);
    if (shape.join('-') === '8-10-2') return rays && !set.route;
    return rays && shape.join('-') === ROUTE_SHAPE.join('-') && !!set.route;
  }

  /** The fan of a brain file's sensor settings (unset fields are the paper's), and whether the brain
   * reads its a as a target speed (sensor.js cruise) and brakes by itself (emergencyBrake): a racer's `fan`,
   * what its own sensor takes. */
  function fanOf(s) {
    const d = sensor.DEFAULTS;
    const set = s || {};
    const raySpreadRad = set.raySpreadRad === undefined ? d.raySpreadRad : set.raySpreadRad;
    const fan = { raySpreadRad, rayFocus: set.rayFocus === undefined ? d.rayFocus : set.rayFocus };
    if (set.cruise === true) fan.cruise = true;
    if (set.emergencyBrake === true) fan.emergencyBrake = true;
    if (set.backOut === true) fan.backOut = true; // and backs out when they hold it (sensor.js backOut)
    if (set.backOutTurn === true) fan.backOutTurn = true; // turning as it does (sensor.js backOutTurn)
    if (set.brakeMemory === true) fan.brakeMemory = true; // brakes that remember blocks (sensor.js brakeMemory)
    if (set.brakeArc === true) fan.brakeArc = true; // and that look along the turn (sensor.js brakeArc)
    if (set.routeLane === true) fan.routeLane = true; // route inputs that point at the lane (sensor.js routeLane)
    if (typeof set.routeGain === 'number' && set.routeGain !== 1) fan.routeGain = set.routeGain; // sensor.js routeGain
    const ahead = set.routeAheadPx; // sensor.js routeAheadPx: only other points than the default need a sensor
    if (Array.isArray(ahead) && !sensor.sameAhead(ahead, sensor.ROUTE_AHEAD_PX)) fan.routeAheadPx = ahead.slice();
    return fan;
  }

  /** A sensor per racer when the racers were trained with different fans, or read their a apart
   * (racer.fan, as fanOf gives), else null: every racer reads the race's sensor. Only a real race
   * gives racers fans of their own. */
  function racerSensors(racers, base, open) {
    const sameFan = (f) => !f || (f.raySpreadRad === base.raySpreadRad && f.rayFocus === base.rayFocus);
    // (backOut, backOutTurn, brakeMemory and brakeArc come only with emergencyBrake)
    const own = (f) => f.cruise || f.emergencyBrake || f.routeLane || f.routeGain || f.routeAheadPx;
    const same = (f) => sameFan(f) && !(f && own(f));
    if (racers.every((r) => same(r.fan))) return null;
    if (!open && !racers.every((r) => sameFan(r.fan)))
      throw new Error('the racers of a race on corridors share one fan: race them in a real race');
    return racers.map((r) => sensor.createSensor(Object.assign({}, base, r.fan || {})));
  }

  /** An [8-10-2] genome as a [10-10-2] one whose two extra inputs (the route readings) have zero
   * weight: the same sums in the same order plus two zero terms, so it drives bit for bit the same. */
  function embedRays(genome) {
    const small = network.createNetwork([8, 10, 2]);
    const big = network.createNetwork(ROUTE_SHAPE);
    const out = new Float64Array(big.size);
    for (let j = 0; j < 10; j++) for (let k = 0; k < 8; k++) out[j * 10 + k] = genome[j * 8 + k];
    out.set(genome.subarray(small.offsets.b1), big.offsets.b1); // b1, w2, b2: the same after w1
    return out;
  }

  /** The racers' genomes in one array for the race's network: [8-10-2] brains in a corridor race;
   * in a real race [10-10-2] route-aware brains (racer.route) as they are, [8-10-2] ones embedded. */
  function raceGenomes(racers, net, open) {
    const genomes = new Float64Array(racers.length * net.size);
    const paper = network.createNetwork([8, 10, 2]).size;
    racers.forEach((r, i) => {
      if (!r.genome) return;
      const fits = r.route ? open && r.genome.length === net.size : r.genome.length === paper;
      if (!fits) {
        const want = open ? `[8-10-2] or, route-aware, [10-10-2] (${paper} or ${net.size} numbers)` : '[8-10-2]';
        const what = r.route && !open ? ' (route-aware brains race in a real race only)' : '';
        throw new Error(`${r.name}: a racer's brain must be ${want}, got ${r.genome.length}${what}`);
      }
      genomes.set(r.route || !open ? r.genome : embedRays(r.genome), i * net.size);
    });
    return genomes;
  }

  /** The real race's grid: single file on the route's lane from its start line, every gridGapPx,
   * in an order drawn from the race's seed (the person draws like everyone). */
  function placeGrid(ep, o) {
    const rd = ep.road;
    const order = Array.from({ length: ep.count }, (_, i) => i);
    const rng = utils.createRng(utils.deriveSeed(o.seed, 79));
    for (let k = order.length - 1; k > 0; k--) {
      const j = utils.randInt(rng, k + 1); // Fisher–Yates
      [order[k], order[j]] = [order[j], order[k]];
    }
    const span = (ep.count - 1) * o.gridGapPx;
    if (span > rd.routeLengthPx / 2) {
      const ppm = (rd.source.osm && rd.source.osm.pxPerMetre) || 16;
      const need = Math.ceil((2 * span) / ppm);
      const have = Math.round(rd.routeLengthPx / ppm);
      const what = `a real race of ${ep.count} racers starts in single file over ${Math.round(span / ppm)} m`;
      const pick = 'pick a destination farther away';
      throw new Error(`${what}, so it needs a route of at least ${need} m; this one is ${have} m: ${pick}`);
    }
    const tmp = new Float64Array(5);
    const off = rd.city.startOffsetPx;
    order.forEach((i, k) => {
      roadpath.pointAt(rd.path, rd.startAlong + k * o.gridGapPx, tmp, 0);
      const x = tmp[0] - tmp[3] * off;
      const y = tmp[1] + tmp[2] * off;
      simulation.placeAt(ep, i, x, y, roadpath.headingOf(tmp[2], tmp[3]));
    });
    return order;
  }

  /** A race on map data. racers: [{ name, genome (Float64Array of an [8-10-2] brain, or with route
   * true of a route-aware [10-10-2] one) | null for the person, fan (in a real race: the rays'
   * raySpreadRad and rayFocus it was trained with; unset: the race's) }], at most one person. options:
   * DEFAULTS plus via (node indices; not in a real race). */
  function createRace(mapData, from, to, racers, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    if (!racers.length) throw new Error('a race needs at least one racer');
    if (racers.filter((r) => !r.genome).length > 1) throw new Error('only one person can drive (the keyboard)');
    const data = raceTrack(mapData, from, to, o);
    const rd = road.buildRoad(data, `${mapData.name} race`);
    const net = network.createNetwork(o.open ? ROUTE_SHAPE : [8, 10, 2]);
    const genomes = raceGenomes(racers, net, o.open);
    const fan = fanOf({ raySpreadRad: o.raySpreadRad, rayFocus: o.rayFocus });
    const base = Object.assign({ route: o.open }, fan);
    const sens = sensor.createSensor(base);
    const settings = { count: racers.length, net, sensor: sens, dropoutP: 0, stallSteps: o.stallSteps };
    settings.carSensors = racerSensors(racers, base, o.open);
    const ep = simulation.createEpisode(rd, Object.assign(settings, { solidCars: o.open }));
    simulation.resetEpisode(
      ep,
      genomes,
      racers.map((_, i) => i),
    );
    const grid = o.open ? placeGrid(ep, o) : null;
    ep.overrideIndex = racers.findIndex((r) => !r.genome);
    return {
      grid, // a real race: the racers' order on the grid, front last
      options: o,
      mapData,
      from,
      to,
      racers,
      rd,
      ep,
      data,
      countdown: o.countdownSteps,
      finishStep: new Int32Array(racers.length).fill(-1),
      step: 0,
      inputs: [], // the person's controls, two numbers a step
      replayOf: null,
      state: 'countdown', // 'countdown' | 'racing' | 'done'
    };
  }

  /** One fixed step. controls: the person's [a, θ] (ignored in a replay, which plays the record). */
  function stepRace(race, controls) {
    if (race.state === 'done') return race;
    if (race.countdown > 0) {
      race.countdown--;
      if (race.countdown === 0) race.state = 'racing';
      return race;
    }
    const ep = race.ep;
    if (ep.overrideIndex >= 0) {
      const k = race.step * 2;
      if (race.replayOf) {
        ep.override[0] = race.replayOf[k] || 0;
        ep.override[1] = race.replayOf[k + 1] || 0;
      } else {
        ep.override[0] = controls ? controls[0] : 0;
        ep.override[1] = controls ? controls[1] : 0;
      }
      race.inputs.push(ep.override[0], ep.override[1]);
    }
    simulation.stepEpisode(ep);
    race.step++;
    for (let i = 0; i < ep.count; i++)
      if (race.finishStep[i] < 0 && ep.status[i] === simulation.STATUS.FINISHED) race.finishStep[i] = ep.steps[i];
    if (ep.running === 0 || ep.time >= ep.maxSteps) race.state = 'done';
    return race;
  }

  /** Places, best first: finished racers by time, then racers still driving (or out of time) by
   * route progress, then crashed or off-road racers by progress: a crashed racer is behind every
   * racer that did not crash. */
  function standings(race) {
    const ep = race.ep;
    const S = simulation.STATUS;
    const rows = race.racers.map((r, i) => ({
      index: i,
      name: r.name,
      person: !r.genome,
      status: Object.keys(S)
        .find((k) => S[k] === ep.status[i])
        .toLowerCase(),
      progressPx: ep.progress[i],
      progressShare: ep.progress[i] / race.rd.routeLengthPx,
      timeS: race.finishStep[i] >= 0 ? race.finishStep[i] / 60 : null,
      // what a crashed racer hit: 'border', 'obstacle', 'traffic', 'adversary' or 'racer' (null: no crash)
      crashedInto: ep.endHit[i] ? hitName(ep.endHit[i]) : null,
    }));
    const group = (r) => (r.timeS !== null ? 0 : r.status === 'crashed' || r.status === 'offroad' ? 2 : 1);
    rows.sort((a, b) => {
      const g = group(a) - group(b);
      if (g) return g;
      if (group(a) === 0) return a.timeS - b.timeS || a.index - b.index;
      return b.progressPx - a.progressPx || a.index - b.index;
    });
    rows.forEach((r, k) => {
      r.place = k + 1;
    });
    return rows;
  }

  const hitName = (h) =>
    Object.keys(car.HIT)
      .find((k) => car.HIT[k] === h)
      .toLowerCase();

  /** The HUD's first line: 'replay', 'race' while it runs, and at the end 'race over' — or, when
   * every racer crashed or ran out of time, that nobody reached the finish. */
  function headline(race, rows) {
    if (race.replayOf) return 'replay';
    if (race.state !== 'done') return 'race';
    const someoneFinished = (rows || standings(race)).some((row) => row.timeS !== null);
    return someoneFinished ? 'race over' : 'race over: nobody reached the finish';
  }

  /** A new race that replays this one step for step (same route, racers, traffic; the person's
   * recorded controls). */
  function replay(race) {
    const again = createRace(race.mapData, race.from, race.to, race.racers, race.options);
    again.replayOf = Float32Array.from(race.replayOf || race.inputs);
    return again;
  }

  return {
    DEFAULTS,
    ROUTE_SHAPE,
    canRace,
    canRaceOpen,
    fanOf,
    embedRays,
    raceTrack,
    createRace,
    stepRace,
    standings,
    headline,
    replay,
  };
});
