/* eval/references.js — the controllers every learning result is shown beside, on the same routes:
 * its floor and its ceiling. parked (zero controls), random (a brain of random weights, Eq. 10,
 * one per route from the seed), blind (the scripted lane follower of optimizers/bc.js, blind to
 * obstacles and traffic: it keeps its lane and never brakes) and expert (eval/cityexpert.js: on
 * circuits the same follower with the privilege of knowing where the obstacles are, so it changes
 * lane and brakes; on a city route a planner that also knows where the traffic will be). DOM-free.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/references', [
  'utils',
  'network',
  'sensor',
  'simulation',
  'optimizers/bc',
  'eval/metrics',
  'eval/cityexpert',
], function (utils, network, sensor, simulation, bc, metrics, cityexpert) {
  'use strict';

  const NAMES = Object.freeze(['parked', 'random', 'blind', 'expert']);
  const TITLES = Object.freeze({
    parked: 'parked car (zero controls)',
    random: 'random brain (Eq. 10 weights)',
    blind: 'lane follower blind to obstacles',
    expert: 'privileged expert',
  });

  /** The metrics of reference `name` driving alone once per road: { perTrack, summary } as
   * eval/measure.js's measureBrain gives for a brain. options: { seed, sensor (settings), expert:
   * 'follower' (the default: the planner on city routes, bc.js's lane follower elsewhere) or
   * 'planner' (eval/cityexpert.js's planner on every road, circuits too) }. */
  function measureReference(name, roads, options) {
    if (!NAMES.includes(name)) throw new Error(`unknown reference controller "${name}" (${NAMES.join(', ')})`);
    const o = options || {};
    // the brain's sensor (ray count, length, spread, split), so that "a ray saw it" means the same
    const sens = sensor.createSensor(o.sensor ? sensor.settingsOf(o.sensor, sensor.DEFAULTS.rayCount) : {});
    const net = network.createNetwork([sens.inputs, 10, 2]);
    const perTrack = roads.map((rd, k) => {
      const ep = simulation.createEpisode(rd, { count: 1, net, sensor: sens, dropoutP: 0 });
      const genome = new Float64Array(net.size);
      if (name === 'random') network.initGenome(net, utils.createRng(utils.deriveSeed(o.seed || 1, 29, k)), genome, 0);
      simulation.resetEpisode(ep, genome, [0]);
      const scripted = name === 'blind' || name === 'expert';
      if (scripted) ep.overrideIndex = 0; // the script drives, not the brain
      const rec = metrics.createRecorder(ep);
      const expert = o.expert === 'planner' ? cityexpert.cityExpertControls : cityexpert.expertControls;
      const script = name === 'blind' ? bc.expertControls : expert;
      const blind = { blind: name === 'blind' };
      while (ep.running > 0 && ep.time < ep.maxSteps) {
        if (scripted) script(ep, 0, ep.override, 0, blind);
        simulation.stepEpisode(ep);
        metrics.observe(rec);
      }
      return Object.assign({ track: rd.name }, metrics.carMetrics(rec, 0));
    });
    return { perTrack, summary: metrics.summarize(perTrack) };
  }

  /** Every reference on the same roads: { parked: { perTrack, summary }, … }. */
  function measureAll(roads, options) {
    return Object.fromEntries(NAMES.map((n) => [n, measureReference(n, roads, options)]));
  }

  return { NAMES, TITLES, measureReference, measureAll };
});
