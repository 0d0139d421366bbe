/* page/settings.js — the page's settings: the paper's defaults (Table 2, Section 3) and what a set
 * of settings makes — the network's shape, the sensor, the trainer's options. DOM-free; the
 * modules that own each setting (genetic.js, network.js, sensor.js) validate it.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/settings', [
  'genetic',
  'network',
  'sensor',
  'trainer',
  'optimizers/index',
], function (genetic, network, sensor, trainer, optimizers) {
  'use strict';

  /** The page's settings, with the paper's defaults (Table 2, Section 3). */
  const DEFAULT_SETTINGS = Object.freeze({
    populationSize: genetic.DEFAULTS.populationSize,
    mutationRate: genetic.DEFAULTS.mutationRate,
    tournamentSize: genetic.DEFAULTS.tournamentSize,
    eliteFraction: genetic.DEFAULTS.eliteFraction,
    crossoverProbability: genetic.DEFAULTS.crossoverProbability,
    crossover: genetic.DEFAULTS.crossover,
    selection: genetic.DEFAULTS.selection,
    rayCount: sensor.DEFAULTS.rayCount,
    rayLengthPx: sensor.DEFAULTS.rayLengthPx,
    raySpreadDeg: 180,
    // 'paper': one reading per ray; beyond the paper: 'split', borders and obstacles/vehicles apart,
    // two readings per ray (sensor.js split); 'route', the rays and the bearings of the route ahead
    // (sensor.js route); 'split-route', both; 'route-lane', the route's bearings taken on the car's lane (sensor.js
    // routeLane); 'route-steep', the route's bearings read 4 × as strong, clamped (sensor.js routeGain); 'route-near',
    // those of nearer points, 20 and 90 px ahead, as strong (sensor.js routeAheadPx)
    sensorKind: 'paper',
    speedInput: false, // beyond the paper: the car's own speed as one more input, the last (sensor.js speed)
    cruise: false, // beyond the paper: the network's a is a target speed the car holds (sensor.js cruise)
    emergencyBrake: false, // beyond the paper: the car brakes for what its middle rays see (sensor.js emergencyBrake)
    backOut: false, // beyond the paper, with emergencyBrake: it backs out when the brakes hold it (sensor.js backOut)
    backOutTurn: false, // beyond the paper, with backOut: it turns as it backs out (sensor.js backOutTurn)
    brakeArc: false, // beyond the paper, with emergencyBrake: the brakes look along the turn too (sensor.js brakeArc)
    hiddenSize: 10,
    seed: 1,
    dropoutP: trainer.DEFAULTS.dropoutP,
    optimizer: 'ga', // the paper's GA, or a baseline of optimizers.js
  });
  const SENSOR_KINDS = Object.freeze([
    'paper',
    'split',
    'route',
    'split-route',
    'route-lane',
    'route-steep',
    'route-near',
  ]);
  const STEEP_ROUTE_GAIN = 4; // 'route-steep' and 'route-near': sensor.routeGain
  const NEAR_ROUTE_AHEAD_PX = Object.freeze([20, 90]); // 'route-near': sensor.routeAheadPx (docs/navigate.md)
  const isSteep = (settings) => settings.sensorKind === 'route-steep' || settings.sensorKind === 'route-near';
  const isSplit = (settings) => settings.sensorKind === 'split' || settings.sensorKind === 'split-route';
  const isLane = (settings) => settings.sensorKind === 'route-lane';
  const ROUTE_KINDS = Object.freeze(['route', 'split-route', 'route-lane', 'route-steep', 'route-near']);
  const isRoute = (settings) => ROUTE_KINDS.includes(settings.sensorKind);

  function shapeOf(settings) {
    const route = isRoute(settings) ? sensor.ROUTE_AHEAD_PX.length : 0;
    const speed = settings.speedInput ? 1 : 0;
    return [settings.rayCount * (isSplit(settings) ? 2 : 1) + route + speed, settings.hiddenSize, 2];
  }

  function sensorOf(settings) {
    return {
      rayCount: settings.rayCount,
      rayLengthPx: settings.rayLengthPx,
      raySpreadRad: (settings.raySpreadDeg * Math.PI) / 180,
      split: isSplit(settings),
      route: isRoute(settings),
      routeLane: isLane(settings),
      routeGain: isSteep(settings) ? STEEP_ROUTE_GAIN : 1,
      routeAheadPx: settings.sensorKind === 'route-near' ? NEAR_ROUTE_AHEAD_PX.slice() : sensor.ROUTE_AHEAD_PX.slice(),
      speed: settings.speedInput,
      cruise: settings.cruise,
      emergencyBrake: settings.emergencyBrake,
      backOut: settings.backOut,
      backOutTurn: settings.backOutTurn,
      brakeArc: settings.brakeArc,
    };
  }

  /** Trainer options from page settings (validated by the modules that own them). */
  function trainerOptions(settings) {
    return {
      seed: settings.seed,
      shape: shapeOf(settings),
      dropoutP: settings.dropoutP,
      sensor: sensorOf(settings),
      populationSize: settings.populationSize,
      mutationRate: settings.mutationRate,
      tournamentSize: settings.tournamentSize,
      eliteFraction: settings.eliteFraction,
      crossoverProbability: settings.crossoverProbability,
      crossover: settings.crossover,
      selection: settings.selection,
      optimizer: settings.optimizer,
    };
  }

  /** Throws an Error naming the first bad setting (`where`: what the settings came from), before
   * anyone adopts them: each field of the defaults' type, then the owners' own checks. */
  function check(settings, where) {
    const at = where ? `${where}: ` : '';
    if (!settings || typeof settings !== 'object' || Array.isArray(settings))
      throw new Error(`${at}settings: expected an object`);
    for (const [k, def] of Object.entries(DEFAULT_SETTINGS)) {
      const v = settings[k];
      const ok = typeof def === 'number' ? typeof v === 'number' && Number.isFinite(v) : typeof v === typeof def;
      if (!ok) throw new Error(`${at}settings.${k}: expected a ${typeof def}, got ${JSON.stringify(v)}`);
    }
    if (!SENSOR_KINDS.includes(settings.sensorKind)) {
      const kinds = SENSOR_KINDS.map((k) => JSON.stringify(k)).join(', ');
      throw new Error(`${at}settings.sensorKind: expected one of ${kinds}, got ${JSON.stringify(settings.sensorKind)}`);
    }
    const trainable = Object.keys(optimizers.REGISTRY); // the page breeds populations; bc and ppo train in Node
    if (!trainable.includes(settings.optimizer))
      throw new Error(`${at}settings.optimizer: expected one of ${trainable.join(', ')}`);
    try {
      genetic.options(trainerOptions(settings));
      network.createNetwork(shapeOf(settings));
      sensor.createSensor(sensorOf(settings));
    } catch (e) {
      throw new Error(`${at}settings: ${e.message}`);
    }
    return settings;
  }

  return { DEFAULT_SETTINGS, SENSOR_KINDS, shapeOf, sensorOf, trainerOptions, check };
});
