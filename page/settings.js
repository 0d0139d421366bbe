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
    // 'paper': one reading per ray; 'split' (beyond the paper): borders and obstacles/vehicles apart,
    // two readings per ray (sensor.js split)
    sensorKind: 'paper',
    hiddenSize: 10,
    seed: 1,
    dropoutP: trainer.DEFAULTS.dropoutP,
    optimizer: 'ga', // the paper's GA, or a baseline of optimizers.js
  });
  function shapeOf(settings) {
    return [settings.rayCount * (settings.sensorKind === 'split' ? 2 : 1), settings.hiddenSize, 2];
  }

  function sensorOf(settings) {
    return {
      rayCount: settings.rayCount,
      rayLengthPx: settings.rayLengthPx,
      raySpreadRad: (settings.raySpreadDeg * Math.PI) / 180,
      split: settings.sensorKind === 'split',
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
    if (!['paper', 'split'].includes(settings.sensorKind))
      throw new Error(
        `${at}settings.sensorKind: expected "paper" or "split", got ${JSON.stringify(settings.sensorKind)}`,
      );
    if (!optimizers.NAMES.includes(settings.optimizer))
      throw new Error(`${at}settings.optimizer: expected one of ${optimizers.NAMES.join(', ')}`);
    try {
      genetic.options(trainerOptions(settings));
      network.createNetwork(shapeOf(settings));
      sensor.createSensor(sensorOf(settings));
    } catch (e) {
      throw new Error(`${at}settings: ${e.message}`);
    }
    return settings;
  }

  return { DEFAULT_SETTINGS, shapeOf, sensorOf, trainerOptions, check };
});
