/* city/race.js — race mode (Phase 3, Fig. 9): several cars — evolved brains and a person at the keys —
 * start together and race to a destination along the shortest route (Dijkstra, graph.js).
 * Owns: the race's track (the map with the route from → via… → to), the countdown, finish
 * detection, standings, and the record that replays a race exactly (the brains are
 * deterministic without dropout, so the person's controls per step are all it needs).
 * DOM-free; must not import anything but road, network, simulation and cityroutes.
 *
 * Racers are ghosts to one another (as the population is in training): they race the same
 * road, traffic and adversaries, and do not collide with each other.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('city/race', [
  'road',
  'network',
  'sensor',
  'simulation',
  'city/cityroutes',
], function (road, network, sensor, simulation, cityroutes) {
  'use strict';

  const DEFAULTS = Object.freeze({
    countdownSteps: 180, // steps (3 s) of "3, 2, 1" before the start
    stallSteps: 900, // steps (15 s) without a checkpoint before a racer is out
    seed: 1, // traffic and adversaries of the race
    adversaries: 0, // adversary level on the route (cityroutes.js): 0 none, 1–3
    extras: true, // the route's passive traffic and road-works blocks (cityroutes.js)
  });

  /** The race's track: map data with the route from → via… → to and its traffic. */
  function raceTrack(mapData, from, to, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const r = cityroutes.routeExtras(
      mapData,
      { from, to, via: o.via || [] },
      o.seed,
      Object.assign({ adversaries: o.adversaries }, o.extras ? {} : { traffic: 0, blocks: 0 }),
    );
    return Object.assign({}, mapData, {
      name: `${mapData.name}-race`,
      title: `${mapData.title || mapData.name} · race`,
      route: Object.assign({}, mapData.route, { from, to, via: o.via || [] }),
      traffic: r.traffic,
      obstacles: (mapData.obstacles || []).filter((ob) => !ob.block).concat(r.blocks),
      start: undefined,
    });
  }

  /** Can a brain of this network shape and sensor (a brain file's sensor settings, or a sensor;
   * unset fields are the paper's) race? A race drives every racer as the paper's [8-10-2] car with
   * the paper's 8 rays (sensor.js DEFAULTS), so a brain trained on another sensor — split rays,
   * route inputs, other rays of the same count of inputs — cannot. */
  function canRace(shape, s) {
    if (shape.join('-') !== '8-10-2') return false;
    if (!s) return true;
    const d = sensor.DEFAULTS;
    const same = (v, def) => v === undefined || Math.abs(v - def) < 1e-9;
    return !s.split && !s.route && same(s.rayCount, d.rayCount) && same(s.rayLengthPx, d.rayLengthPx) &&
      same(s.raySpreadRad, d.raySpreadRad);
  }

  /** A race on map data. racers: [{ name, genome (Float64Array of an [8-10-2] brain) | null for
   * the person }], at most one person. options: DEFAULTS plus via (node indices). */
  function createRace(mapData, from, to, racers, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    if (!racers.length) throw new Error('a race needs at least one racer');
    if (racers.filter((r) => !r.genome).length > 1) throw new Error('only one person can drive (the keyboard)');
    const data = raceTrack(mapData, from, to, o);
    const rd = road.buildRoad(data, `${mapData.name} race`);
    const net = network.createNetwork('8-10-2');
    const genomes = new Float64Array(racers.length * net.size);
    racers.forEach((r, i) => {
      if (!r.genome) return;
      if (r.genome.length !== net.size)
        throw new Error(`${r.name}: a racer's brain must be [8-10-2] (${net.size} numbers), got ${r.genome.length}`);
      genomes.set(r.genome, i * net.size);
    });
    const ep = simulation.createEpisode(rd, { count: racers.length, net, dropoutP: 0, stallSteps: o.stallSteps });
    simulation.resetEpisode(
      ep,
      genomes,
      racers.map((_, i) => i),
    );
    ep.overrideIndex = racers.findIndex((r) => !r.genome);
    return {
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

  return { DEFAULTS, canRace, raceTrack, createRace, stepRace, standings, headline, replay };
});
