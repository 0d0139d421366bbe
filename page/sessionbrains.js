/* page/sessionbrains.js — the brains a page session takes and gives: training from a brain (as
 * train.js --init), resuming a stored population, the best brain to save or export, and behaviour
 * cloning of the person's driving. DOM-free, like page/session.js, whose session it works on.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/sessionbrains', [
  'road',
  'network',
  'sensor',
  'trainer',
  'optimizers/finalchoice',
  'utils',
  'optimizers/bc',
  'page/settings',
  'page/session',
], function (road, network, sensor, trainer, finalchoice, utils, bc, settings, session) {
  'use strict';

  const { DEFAULT_SETTINGS, shapeOf, sensorOf, trainerOptions } = settings;

  /** Training that starts from a brain (as train.js --init): car 0 drives it unchanged, the others
   * are perturbed copies. The brain must fit the settings (storage.incompatibility); Restart keeps
   * starting from it, the Train button starts from random weights again. */
  function trainFrom(s, brain, label) {
    s.initFrom = { genome: Array.from(brain.genome), label };
    session.setMode(s, 'train');
  }

  /** Behaviour cloning from the person's recorded driving (bc.js: backpropagation on Eq. 1 with
   * dropout); returns a brain (network.fromJSON form) of the current shape, to watch or save. */
  function cloneDemos(s, epochs) {
    const net = network.createNetwork(shapeOf(s.settings));
    const count = s.demos.targets.length / 2;
    if (count < 200) throw new Error(`Drive a little longer first: ${count} samples recorded, 200 needed.`);
    if (s.demos.inputs.length !== count * net.nIn)
      throw new Error('The recorded driving used another sensor; drive again with the current settings.');
    const data = { inputs: Float64Array.from(s.demos.inputs), targets: Float64Array.from(s.demos.targets), count };
    const genome = network.initGenome(net, utils.createRng(utils.deriveSeed(s.settings.seed, 1)));
    const losses = bc.train(net, genome, data, s.settings.seed, {
      epochs: epochs || bc.DEFAULTS.epochs,
      dropoutP: s.settings.dropoutP,
    });
    const sens = sensorOf(s.settings);
    return network.fromJSON(
      network.toJSON(net, genome, {
        sensor: Object.assign({}, sens, { mu: sens.rayLengthPx / 2, sigma: sens.rayLengthPx / 2 }),
        optimizer: 'bc',
        demonstrations: count,
        finalLoss: losses[losses.length - 1],
        tracks: [s.trackName],
        createdBy: 'index.html',
      }),
      'cloned brain',
    );
  }

  /** Continues a saved run (storage.populationRecord): same settings, track, counters, best,
   * history and population, so the next generations are those the run would have bred. */
  function resumePopulation(s, record) {
    const next = settings.check(Object.assign({}, DEFAULT_SETTINGS, record.settings), 'the stored population');
    const stored = record.population.length / network.createNetwork(shapeOf(next)).size;
    if (stored !== next.populationSize)
      throw new Error(`the saved population has ${stored} genomes, its settings ask for ${next.populationSize}`);
    s.settings = next; // nothing changed before this line
    s.initFrom = null;
    s.mode = 'train';
    const saved = record.track ? session.trackData(s, record.track) : null;
    if (saved) s.road = road.buildRoad(saved, `tracks/${record.track}.js`);
    s.trackName = saved ? record.track : s.trackName;
    session.restart(s);
    const tr = s.trainer;
    const history = record.history || [];
    const state = { population: record.population, generation: record.generation, stagnant: record.stagnant || 0 };
    trainer.restore(tr, Object.assign(state, { history, best: record.best }));
    s.episode = trainer.startEpisode(tr, 0);
  }

  /** A brain file object of the best car: when training, the best of the current population and
   * the best seen, re-run without dropout (as train.js saves); else the watched brain. */
  function bestBrain(s) {
    if (s.mode === 'watch') return network.toJSON(s.watchBrain.net, s.watchBrain.genome, s.watchBrain.meta);
    const tr = s.trainer;
    if (!tr.best.genome) return null;
    const best = finalchoice.finalBest(tr); // as train.js saves: re-run without dropout, keep the best
    return network.toJSON(tr.net, best.genome, {
      sensor: sensor.sensorSettings(tr.sensor),
      seed: s.settings.seed,
      tracks: [s.trackName],
      generation: best.fromPopulation ? tr.generation : tr.best.generation,
      evaluationFitness: best.fitness,
      bestTrainingFitness: tr.best.fitness,
      bestTrainingGeneration: tr.best.generation,
      options: trainerOptions(s.settings),
      createdBy: 'index.html',
    });
  }

  return { trainFrom, resumePopulation, bestBrain, cloneDemos };
});
