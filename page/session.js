/* page/session.js — what the page is doing: training, watching a brain, or driving by hand, on one
 * track, at some speed. DOM-free (page/ wires it to the page, draw/ only reads this state), so
 * it runs under node --test.
 * Owns: page settings and their defaults, the mode, the frame budget (1× / 4× / 16× /
 * fast-forward in time slices), generation turnover, the car the camera follows, city routes
 * (MAP-rSEED) and imported maps, and where each generation crashed (crashmap.js). Brains in and
 * out (train from a brain, resume, save, clone) are page/sessionbrains.js.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/session', [
  'road',
  'network',
  'sensor',
  'simulation',
  'genetic',
  'trainer',
  'controls',
  'eval/cityexpert',
  'city/cityroutes',
  'eval/crashmap',
  'city/race',
  'page/settings',
  'car',
], function (
  road,
  network,
  sensor,
  simulation,
  genetic,
  trainer,
  controls,
  cityexpert,
  cityroutes,
  crashmap,
  race,
  settings,
  car,
) {
  'use strict';

  const MAX_DEMOS = 30000; // samples kept from a person's driving, for behaviour cloning

  const SPEEDS = Object.freeze([1, 4, 16, Infinity]); // steps per frame; Infinity = fast-forward
  const HOLD_STEPS = 60; // a person's crash stays in view for 1 s before the run starts again

  const { DEFAULT_SETTINGS, shapeOf, sensorOf, trainerOptions } = settings;

  /** tracks: name → track data (the page's TRACKS registry). */
  function createSession(tracks, options) {
    const o = options || {};
    const s = {
      tracks,
      trackName: o.track || 'oval',
      road: null,
      settings: Object.assign({}, DEFAULT_SETTINGS, o.settings || {}),
      mode: 'train',
      paused: false,
      speedIndex: 1, // 4×: lively, and every car still visible
      trainer: null, // training: the run (trainer.js); set by restart
      episode: null, // the episode on screen (simulation.js); set by restart
      crashes: null, // training: where each generation crashed (eval/crashmap.js)
      race: null, // race mode: the race (city/race.js)
      raceControls: new Float64Array(2), // race mode: the person's controls, from the keys
      watchBrain: null,
      initFrom: null, // { genome, label }: training starts from this brain (trainFrom)
      watchSource: '', // which brain is watched: 'stored', a file name, 'your cloned driving'
      holdSteps: 0, // steps a person's ended run has stayed in view (HOLD_STEPS, then a new run)
      keys: controls.createKeyState(),
      notice: '',
      focus: 0,
      stepsDone: 0,
      demos: { inputs: [], targets: [] }, // (readings → controls) pairs of a person driving in manual mode
    };
    setTrack(s, s.trackName);
    return s;
  }

  /** The data of track `name`: a registered track, or MAP-rSEED (route SEED of a city map),
   * made and registered on first use. */
  function trackData(s, name) {
    if (s.tracks[name]) return s.tracks[name];
    const v = cityroutes.parseName(name);
    if (v && s.tracks[v.map] && s.tracks[v.map].graph)
      return (s.tracks[name] = cityroutes.variant(s.tracks[v.map], v.seed, v.level, v.open, v.traffic, v.yielding));
    return null;
  }

  function setTrack(s, name) {
    const data = trackData(s, name);
    if (!data) throw new Error(`no track named "${name}"`);
    const built = road.buildRoad(data, `tracks/${name}.js`); // a track that does not build changes nothing
    if (s.mode === 'race') {
      s.mode = 'train';
      s.race = null;
    }
    s.road = built;
    s.trackName = name;
    restart(s);
  }

  /** The city map a track belongs to (its own name, or MAP of MAP-rSEED); null on a circuit. */
  function mapName(s) {
    if (!s.road.city) return null;
    const v = cityroutes.parseName(s.trackName);
    return v && s.tracks[v.map] ? v.map : s.trackName;
  }

  /** Drives route `seed` of the current city map (cityroutes pools: train, test, heldout), with
   * adversaries at that level, on open streets, and with traffic that yields when asked. */
  function setRoute(s, seed, adversaries, open, yielding) {
    const map = mapName(s);
    if (!map) throw new Error('This track is a circuit: routes belong to city maps.');
    const a = adversaries ? `-a${adversaries}` : '';
    setTrack(s, `${map}-r${seed}${a}${yielding ? '-y' : ''}${open ? '-open' : ''}`);
  }

  /** Registers an imported map (osm.toTrack result) and drives on it. A name already taken gets
   * a suffix, so nothing loaded before is replaced. */
  function addMap(s, track) {
    let name = track.name;
    let k = 2;
    while (s.tracks[name]) name = `${track.name}-${k++}`;
    const data = Object.assign({}, track, { name });
    s.tracks[name] = data;
    try {
      setTrack(s, name);
    } catch (e) {
      delete s.tracks[name]; // a map that does not build is not offered
      throw e;
    }
    return name;
  }

  /** Race mode (race.js): racers [{ name, genome | null for the person at the keys }] from the
   * current route's start to node `to` (options.via: stops on the way; options.adversaries). */
  function startRace(s, to, racers, options) {
    const map = mapName(s);
    if (!map) throw new Error('Races are run on city maps: pick Helsinki or open an .osm file.');
    const from = s.road.city.route.nodes[0];
    if (to === from && !(options && options.via && options.via.length))
      throw new Error('The destination is the start: click somewhere else on the map.');
    const r = race.createRace(s.tracks[map], from, to, racers, options);
    enterRace(s, r);
    return r;
  }

  function enterRace(s, r) {
    s.race = r;
    s.mode = 'race';
    s.paused = false;
    s.road = r.rd;
    s.episode = r.ep;
    s.focus = Math.max(0, r.ep.overrideIndex);
    s.stepsDone = 0;
  }

  /** Runs the last race again, step for step, with the person's recorded driving. */
  function replayRace(s) {
    if (!s.race) throw new Error('No race to replay yet.');
    enterRace(s, race.replay(s.race));
  }

  /** Starts the current mode over, running (training restarts from generation 0 with the settings). */
  function restart(s) {
    s.notice = '';
    s.paused = false;
    s.holdSteps = 0;
    if (s.mode === 'race') {
      enterRace(s, race.createRace(s.race.mapData, s.race.from, s.race.to, s.race.racers, s.race.options));
      return;
    }
    if (s.mode === 'train') {
      const from = s.initFrom ? { initGenome: s.initFrom.genome } : {}; // train.js --init
      s.trainer = trainer.createTrainer([s.road], Object.assign(trainerOptions(s.settings), from));
      s.episode = trainer.startEpisode(s.trainer, 0);
      s.crashes = crashmap.createCrashMap();
    } else {
      const shape = s.mode === 'watch' ? s.watchBrain.net.shape : shapeOf(s.settings);
      const net = network.createNetwork(shape);
      const sens = sensor.createSensor(
        s.mode === 'watch' && s.watchBrain.meta.sensor ? pickSensor(s.watchBrain.meta.sensor) : sensorOf(s.settings),
      );
      s.episode = simulation.createEpisode(s.road, { count: 1, net, sensor: sens, dropoutP: 0 });
      simulation.resetEpisode(s.episode, s.mode === 'watch' ? s.watchBrain.genome : new Float64Array(net.size), [0]);
      if (s.mode === 'manual' || s.mode === 'expert') s.episode.overrideIndex = 0;
    }
    s.focus = 0;
    s.stepsDone = 0;
  }

  function pickSensor(m) {
    return sensor.settingsOf(m);
  }

  /** Switches mode: 'train', 'watch' (needs brain = network.fromJSON result), 'manual' (a person
   * drives; the driving is recorded for behaviour cloning) or 'expert' (the privileged scripted
   * driver: eval/cityexpert.js). */
  function setMode(s, mode, brain) {
    if (mode === 'watch') {
      if (!brain) throw new Error('watch mode needs a brain');
      s.watchBrain = brain;
    }
    if (s.mode === 'race' && mode !== 'race')
      s.road = road.buildRoad(trackData(s, s.trackName), `tracks/${s.trackName}.js`); // back to the route
    s.mode = mode;
    s.paused = false;
    restart(s);
  }

  function applySettings(s, settings) {
    const next = Object.assign({}, s.settings, settings);
    // Let the modules that own each setting refuse bad values before anything changes.
    genetic.options(trainerOptions(next));
    network.createNetwork(shapeOf(next));
    sensor.createSensor(sensorOf(next));
    s.settings = next;
    if (s.mode === 'train') restart(s);
  }

  /** One simulation step of the current mode, with generation turnover when training. */
  function stepOnce(s) {
    const ep = s.episode;
    if (s.mode === 'race') {
      controls.keysToControls(s.keys, s.raceControls, 0);
      const before = ep.running;
      race.stepRace(s.race, s.raceControls);
      s.stepsDone += s.race.countdown > 0 ? 0 : before;
      return;
    }
    if (s.mode === 'manual') {
      controls.keysToControls(s.keys, ep.override, 0);
      if (ep.time > 0 && ep.running > 0 && s.demos.targets.length < 2 * MAX_DEMOS) {
        // what the person saw, and did
        for (let k = 0; k < ep.sensor.inputs; k++) s.demos.inputs.push(ep.readings[k]);
        s.demos.targets.push(ep.override[0], ep.override[1]);
      }
    } else if (s.mode === 'expert') cityexpert.expertControls(ep, 0, ep.override, 0);
    if (ep.running > 0 && ep.time < ep.maxSteps) {
      simulation.stepEpisode(ep);
      s.stepsDone += ep.running;
    }
    if (ep.running > 0) return;
    if (s.mode === 'train') {
      const tr = s.trainer;
      trainer.recordEpisode(tr, 0);
      crashmap.recordEpisode(s.crashes, tr.generation, ep);
      trainer.finishGeneration(tr);
      if (tr.stopped) stoppedRun(s);
      s.episode = trainer.startEpisode(tr, 0);
    } else if ((s.mode === 'manual' || s.mode === 'expert') && !s.paused) {
      // a person's run ends where they crash: the crash stays in view a moment, then a new run starts
      if (s.holdSteps++ === 0) s.notice = `${runEnd(ep)}; starting again.`;
      if (s.holdSteps < HOLD_STEPS) return;
      s.holdSteps = 0;
      simulation.resetEpisode(ep, ep.genomes, [0]);
    }
  }

  /** How a driven run ended, in words. */
  function runEnd(ep) {
    const how = { finished: 'Finished', crashed: 'Crashed', offroad: 'Off the road', timeout: 'Out of time' };
    const name = car.statusName(ep.status[0]);
    return `${how[name] || name} after ${(ep.steps[0] / 60).toFixed(1)} s, ${ep.checkpoints[0]} checkpoints`;
  }

  /** A stopping rule of Algorithm 1 was met: pause, say which, and get ready to evolve on
   * (without the rule that stopped it) when the user resumes. */
  function stoppedRun(s) {
    const tr = s.trainer;
    s.paused = true;
    const after = `after ${tr.generation} generations`;
    s.notice = `Evolution stopped (${stopText(tr.stopped)}) ${after}. Resume to keep evolving.`;
    trainer.evolvePastStop(tr);
  }

  /** The message a worker (trainworker.js) needs to evolve this session's run further. */
  function workerStart(s) {
    const track = trackData(s, s.trackName);
    const trackFile = `tracks/${s.trackName}.js`;
    return { type: 'start', options: trainerOptions(s.settings), track, trackFile, state: trainer.snapshot(s.trainer) };
  }

  /** Mirrors a generation finished in the worker, so the page shows it and can go on from it. */
  function adoptGeneration(s, msg) {
    const tr = s.trainer;
    tr.history.push(msg.record);
    if (msg.crashes) crashmap.recordPoints(s.crashes, msg.record.generation, msg.crashes.xs, msg.crashes.ys);
    trainer.restore(tr, msg.state);
    if (tr.stopped) stoppedRun(s);
    s.episode = trainer.startEpisode(tr, 0); // the page's own episode picks up from here
  }

  function stopText(reason) {
    return (
      {
        generations: 'the generation limit',
        target: 'the mean fitness passed the target',
        stagnation: `${genetic.DEFAULTS.stagnationLimit} generations without a new best`,
      }[reason] || reason
    );
  }

  /** Advances one animation frame: 1, 4 or 16 steps (always 1 when a person drives), or
   * (fast-forward) as many as fit in
   * budgetMs by the clock now() — checked every few steps, so the page keeps drawing.
   * Returns the number of steps taken. */
  function frame(s, budgetMs, now) {
    if (s.paused) return 0;
    const person = s.mode === 'manual' || (s.mode === 'race' && s.race.ep.overrideIndex >= 0 && !s.race.replayOf);
    const speed = person ? 1 : SPEEDS[s.speedIndex]; // a person drives in real time
    let steps = 0;
    if (speed !== Infinity) {
      for (; steps < speed; steps++) stepOnce(s);
    } else {
      const t0 = now();
      do {
        for (let k = 0; k < 8; k++) stepOnce(s);
        steps += 8;
      } while (now() - t0 < budgetMs && !s.paused);
    }
    s.focus = s.mode === 'train' ? simulation.leader(s.episode) : s.mode === 'race' ? raceFocus(s) : 0;
    return steps;
  }

  /** The racer the camera follows: the person while they drive, else the leader. */
  function raceFocus(s) {
    const ep = s.race.ep;
    const p = ep.overrideIndex;
    return p >= 0 && ep.status[p] === simulation.STATUS.RUNNING ? p : race.standings(s.race)[0].index;
  }

  return {
    SPEEDS,
    createSession,
    trackData,
    setTrack,
    mapName,
    setRoute,
    addMap,
    startRace,
    replayRace,
    restart,
    setMode,
    applySettings,
    stepOnce,
    frame,
    workerStart,
    adoptGeneration,
  };
});
