/* page/storage.js — keeping the best brain and the population in a key–value store (the page's
 * localStorage). DOM-free: the store is passed in (anything with getItem / setItem / removeItem),
 * so Node tests run it against a plain object.
 * Owns: the storage keys and versions, reading with validation, compatibility with the current
 * settings, and the rule that an unreadable entry is never silently replaced.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/storage', [
  'network',
  'sensor',
  'trainer',
  'page/settings',
], function (network, sensor, trainer, settings) {
  'use strict';

  const KEYS = Object.freeze({
    brain: 'neuroevo-drive.brain.v1', // one brain file object (network.toJSON + metadata)
    population: 'neuroevo-drive.population.v1', // a whole training run, to resume
  });
  const POPULATION_FORMAT = 'neuroevo-population';
  const POPULATION_VERSION = 1;

  /** What is stored under the brain key: { status: 'none' } | { status: 'ok', brain } |
   * { status: 'corrupt', error } (the entry is left where it is). */
  function readBrain(store) {
    let text;
    try {
      text = store.getItem(KEYS.brain);
    } catch (e) {
      return { status: 'corrupt', error: `localStorage ${KEYS.brain}: cannot be read: ${e.message}` };
    }
    if (text === null || text === undefined) return { status: 'none' };
    let obj;
    try {
      obj = JSON.parse(text);
    } catch (e) {
      return { status: 'corrupt', error: `localStorage ${KEYS.brain}: (entry): not valid JSON: ${e.message}` };
    }
    try {
      return { status: 'ok', brain: network.fromJSON(obj, `localStorage ${KEYS.brain}`) };
    } catch (e) {
      return { status: 'corrupt', error: e.message };
    }
  }

  /** '' when a brain can drive with the current network shape and sensor, else why not. */
  function incompatibility(brain, shape, sensorSettings) {
    const have = brain.net.shape.join('-');
    const want = shape.join('-');
    if (have !== want) return `the brain is [${have}] but the current settings make [${want}]`;
    const s = brain.meta.sensor;
    if (s && sensorSettings) {
      if (s.rayLengthPx !== undefined && s.rayLengthPx !== sensorSettings.rayLengthPx)
        return `the brain was trained with ${s.rayLengthPx} px rays, the current sensor has ` +
          `${sensorSettings.rayLengthPx} px`;
      if (!!s.split !== !!sensorSettings.split)
        return s.split
          ? 'the brain reads borders and obstacles apart (split rays), the current sensor does not'
          : 'the brain has one reading per ray, the current sensor reads borders and obstacles apart';
      if (!!s.occlude !== !!sensorSettings.occlude)
        return s.occlude
          ? "the brain's object readings stop at walls (occlude), the page's split rays see through them"
          : "the brain's object readings see through walls, the current sensor's stop at them (occlude)";
      if (!!s.route !== !!sensorSettings.route)
        return s.route
          ? 'the brain also reads the route ahead (route inputs), the current sensor does not'
          : 'the brain reads no route, the current sensor gives it the route ahead';
      if (!!s.routeLane !== !!sensorSettings.routeLane)
        return s.routeLane
          ? "the brain's route inputs point at its lane (Ray readings: + route ahead on its lane), the current " +
            "sensor's at the centre line"
          : "the brain's route inputs point at the centre line, the current sensor's at the lane";
      const gain = (set) => (set.routeGain === undefined ? 1 : set.routeGain);
      if (gain(s) !== gain(sensorSettings))
        return `the brain's route readings have gain ${gain(s)}, the current sensor's ${gain(sensorSettings)} ` +
          '(Ray readings: + route ahead, bends × 4 has gain 4)';
      const ahead = (set) => (set.routeAheadPx === undefined ? sensor.ROUTE_AHEAD_PX : set.routeAheadPx).join(' and ');
      if (s.route && ahead(s) !== ahead(sensorSettings))
        return `the brain's route readings look ${ahead(s)} px ahead, the current sensor's ${ahead(sensorSettings)} px`;
      if (!!s.speed !== !!sensorSettings.speed)
        return s.speed
          ? 'the brain also reads its own speed (speed input), the current sensor does not'
          : 'the brain reads no speed, the current sensor gives it its own speed';
      if (!!s.cruise !== !!sensorSettings.cruise)
        return s.cruise
          ? "the brain's throttle is a target speed (Throttle: target speed), the current settings' an acceleration"
          : "the brain's throttle is an acceleration, the current settings read it as a target speed";
      if (!!s.emergencyBrake !== !!sensorSettings.emergencyBrake)
        return s.emergencyBrake
          ? 'the brain was trained with emergency braking (Emergency braking: on), the current settings have none'
          : 'the brain was trained without emergency braking, the current settings brake for it';
      if (!!s.backOut !== !!sensorSettings.backOut)
        return s.backOut
          ? 'the brain was trained in a car that backs out when its brakes hold it (Held by the brakes: backs out), ' +
            'the current settings stay'
          : 'the brain was trained in a car that stays where its brakes hold it, the current settings back out';
      if (!!s.backOutTurn !== !!sensorSettings.backOutTurn)
        return s.backOutTurn
          ? 'the brain was trained in a car that turns as it backs out (Backing out: turning), the current settings ' +
            'back out straight'
          : 'the brain was trained in a car that backs out straight, the current settings turn as it backs out';
      if (!!s.brakeMemory !== !!sensorSettings.brakeMemory)
        return s.brakeMemory
          ? 'the brain was trained in a car whose brakes remember the blocks its rays saw (npm run navigate -- ' +
            '--route-brake-memory), which the page does not offer'
          : "the brain was trained in a car whose brakes forget, the current settings' remember";
      if (!!s.brakeArc !== !!sensorSettings.brakeArc)
        return s.brakeArc
          ? 'the brain was trained in a car whose brakes look along the arc it turns on (Brakes look: along the ' +
            'turn), the current settings straight ahead'
          : "the brain was trained in a car whose brakes look straight ahead, the current settings' along the turn";
      if (s.raySpreadRad !== undefined && Math.abs(s.raySpreadRad - sensorSettings.raySpreadRad) > 1e-9) {
        const deg = (r) => Math.round((r * 180) / Math.PI);
        const now = deg(sensorSettings.raySpreadRad);
        return `the brain was trained with a ${deg(s.raySpreadRad)}° ray spread, the current sensor spreads ${now}°`;
      }
      const focus = s.rayFocus === undefined ? 1 : s.rayFocus;
      const nowFocus = sensorSettings.rayFocus === undefined ? 1 : sensorSettings.rayFocus;
      if (Math.abs(focus - nowFocus) > 1e-9)
        return `the brain's rays crowd to the heading with focus ${focus}, the current sensor's with ${nowFocus}`;
    }
    return '';
  }

  /** Stores a brain object. Refuses (throws) when the stored entry is unreadable: the user
   * discards it first, so nothing unreadable is lost by accident. */
  function saveBrain(store, brainObject) {
    if (readBrain(store).status === 'corrupt')
      throw new Error('the stored brain is unreadable; discard it before saving a new one');
    network.fromJSON(brainObject, 'brain to save'); // never store what could not be read back
    store.setItem(KEYS.brain, JSON.stringify(brainObject));
  }

  function discardBrain(store) {
    store.removeItem(KEYS.brain);
  }

  /** Everything needed to resume a training run: settings, track, generation counters, best,
   * history and the population itself. */
  function populationRecord(tr, settings, trackName) {
    const st = trainer.snapshot(tr);
    return {
      format: POPULATION_FORMAT,
      version: POPULATION_VERSION,
      settings,
      track: trackName,
      shape: tr.net.shape,
      generation: st.generation,
      stagnant: st.stagnant,
      history: tr.history,
      best: st.best ? Object.assign(st.best, { genome: Array.from(st.best.genome) }) : null,
      population: Array.from(st.population),
      savedAt: new Date().toISOString(),
    };
  }

  function savePopulation(store, record) {
    store.setItem(KEYS.population, JSON.stringify(record));
  }

  /** { status: 'none' } | { status: 'ok', record } | { status: 'corrupt', error }. */
  function readPopulation(store) {
    const where = `localStorage ${KEYS.population}`;
    let text;
    try {
      text = store.getItem(KEYS.population);
    } catch (e) {
      return { status: 'corrupt', error: `${where}: cannot be read: ${e.message}` };
    }
    if (text === null || text === undefined) return { status: 'none' };
    let r;
    try {
      r = JSON.parse(text);
    } catch (e) {
      return { status: 'corrupt', error: `${where}: (entry): not valid JSON: ${e.message}` };
    }
    const fail = (field, problem) => ({ status: 'corrupt', error: `${where}: ${field}: ${problem}` });
    if (!r || r.format !== POPULATION_FORMAT) return fail('format', `expected "${POPULATION_FORMAT}"`);
    if (r.version !== POPULATION_VERSION) return fail('version', `expected ${POPULATION_VERSION}`);
    let net;
    try {
      net = network.createNetwork(r.shape);
    } catch (e) {
      return fail('shape', e.message);
    }
    if (!Array.isArray(r.population) || r.population.length === 0 || r.population.length % net.size !== 0)
      return fail('population', `expected whole genomes of ${net.size} numbers`);
    if (!r.population.every((v) => typeof v === 'number' && Number.isFinite(v)))
      return fail('population', 'every gene must be a finite number');
    if (!Number.isInteger(r.generation) || r.generation < 0) return fail('generation', 'expected a whole number');
    const why = recordProblem(r, net);
    if (why) return fail(why[0], why[1]);
    return { status: 'ok', record: r };
  }

  const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
  const isCount = (v) => Number.isInteger(v) && v >= 0;

  /** [field, problem] for the first part of a population record that cannot be resumed, or null:
   * settings, track, stagnation count, the best genome and the history the chart draws. */
  function recordProblem(r, net) {
    try {
      settings.check(Object.assign({}, settings.DEFAULT_SETTINGS, r.settings));
    } catch (e) {
      return ['settings', e.message];
    }
    if (typeof r.settings !== 'object') return ['settings', 'missing'];
    if (r.track !== undefined && typeof r.track !== 'string') return ['track', 'expected a track name'];
    if (r.stagnant !== undefined && !isCount(r.stagnant)) return ['stagnant', 'expected a whole number'];
    const b = r.best;
    if (b !== null && b !== undefined) {
      if (typeof b !== 'object' || !isNum(b.fitness) || !isCount(b.generation))
        return ['best', 'expected { fitness, generation, genome }'];
      if (!Array.isArray(b.genome) || b.genome.length !== net.size || !b.genome.every(isNum))
        return ['best.genome', `expected ${net.size} finite numbers`];
    }
    if (r.history !== undefined && !Array.isArray(r.history)) return ['history', 'expected a list of generations'];
    const bad = (r.history || []).findIndex((h) => !h || !isCount(h.generation) || !isNum(h.best) || !isNum(h.mean));
    if (bad >= 0) return [`history[${bad}]`, 'expected { generation, best, mean, … } with numbers'];
    return null;
  }

  function discardPopulation(store) {
    store.removeItem(KEYS.population);
  }

  return {
    KEYS,
    readBrain,
    incompatibility,
    saveBrain,
    discardBrain,
    populationRecord,
    savePopulation,
    readPopulation,
    discardPopulation,
  };
});
