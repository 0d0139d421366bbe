/* trainer.js — Algorithm 1: evaluate the population on the curriculum, score it (Eq. 7),
 * stop or breed the next generation (genetic.js).
 * Owns: the generation loop state (population, best so far, stagnation, history) and the
 * seeded streams each part draws from. Used by train.js in Node and by the page, which may
 * instead step the episodes itself and call finishGeneration. The brain a run saves: optimizers/finalchoice.js.
 * Never touches the browser.
 *
 * Streams: everything derives from one run seed. The initial population draws from
 * deriveSeed(seed, 1); breeding after generation g from deriveSeed(seed, 2, g); car i's
 * dropout on track t in generation g from deriveSeed(seed, 3, g, t, i) — so a car's evaluation
 * never depends on the order in which cars or workers run.
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('trainer', [
  'utils',
  'network',
  'sensor',
  'car',
  'simulation',
  'fitness',
  'genetic',
  'optimizers/index',
], function (utils, network, sensor, car, simulation, fitness, genetic, optimizers) {
  'use strict';

  const DEFAULTS = Object.freeze({
    seed: 1, // run seed (any 32-bit integer)
    shape: '8-10-2', // network [inputs-hidden-outputs] (Table 2)
    dropoutP: 0.2, // hidden dropout while training (Section 3.B); evaluation of the best is without
    fitnessForm: 'weighted', // 'weighted' (Eq. 7) or 'points' (Eq. 12–13)
    optimizer: 'ga', // 'ga' (the paper's, genetic.js) or a baseline of optimizers.js
    optimizerOptions: undefined, // settings of a baseline optimizer
    // crash and near-miss penalties (fitness.js): 'auto' = on city tracks (Phase 2), 'on', 'off'
    collisionFeedback: 'auto',
    crashPenalty: fitness.DEFAULTS.crashPenalty, // collision feedback: points taken for a crash (fitness.js)
    nearMissWeight: fitness.DEFAULTS.nearMissWeight, // collision feedback: weight of the near-miss term (fitness.js)
    headwayWeight: fitness.DEFAULTS.headwayWeight, // beyond the paper: collision feedback's tailgating term
    // collision feedback: a stalled car pays the crash penalty too (fitness.js)
    stallIsCrash: fitness.DEFAULTS.stallIsCrash,
    initGenome: undefined, // curriculum: start from this brain (car 0 exactly, the others perturbed) instead of Eq. 10
    initSigma: 0.05, // std. dev. of the Gaussian perturbation of the other cars' genes around initGenome
    // fresh draws (eval/curriculum.js): the best of every generation is a final candidate too, since
    // a generation's fitness is on its own tracks and the best seen may be the best of an easy draw
    keepGenerationBests: false,
    // the saved brain among the final candidates (optimizers/finalchoice.js): 'fitness', the highest mean fitness
    // (Eq. 7, the paper's best); or beyond the paper 'finished', the most tracks finished, ties to the fitness
    finalChoice: 'fitness',
    // beyond the paper: a car's fitness over a generation's tracks is the mean of its worst share of them (1: the
    // mean over all, the paper's one track generalised; 0.5: its worse half), so that selection values doing well on
    // every track over doing very well on most. The mean-fitness target and the history's mean stay the plain mean.
    worstShare: 1,
  });

  /** Does track rd's fitness include collision feedback under options o? */
  function feedbackOn(o, rd) {
    return o.collisionFeedback === 'on' || (o.collisionFeedback === 'auto' && !!rd.city);
  }

  /** The fitness options (fitness.scoreEpisode) of track rd under trainer options o. */
  function scoring(o, rd) {
    return {
      form: o.fitnessForm,
      collisionFeedback: feedbackOn(o, rd),
      crashPenalty: o.crashPenalty,
      nearMissWeight: o.nearMissWeight,
      headwayWeight: o.headwayWeight,
      stallIsCrash: o.stallIsCrash,
    };
  }

  /** roads: built roads (road.buildRoad) of the curriculum, easiest first. options: DEFAULTS,
   * genetic.DEFAULTS, sensor settings under `sensor`, car settings under `car`, simulation
   * settings under `sim`. */
  function createTrainer(roads, options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    const ga = genetic.options(Object.assign({}, o));
    const net = network.createNetwork(o.shape);
    const sens = sensor.forInputs(net.nIn, o.sensor);
    const spec = car.carSpec(o.car);
    const n = optimizers.defaultPopSize(o.optimizer, network.createNetwork(o.shape).size, ga.populationSize);
    const episodes = roads.map((rd) => newEpisode(rd, o, n, net, sens, spec));
    const initRng = utils.createRng(utils.deriveSeed(o.seed, 1));
    const population = new Float64Array(n * net.size);
    if (o.initGenome) {
      if (o.initGenome.length !== net.size)
        throw new Error(
          `the starting brain has ${o.initGenome.length} genes, the network [${net.shape.join('-')}] needs ${net.size}`,
        );
      for (let i = 0; i < n; i++)
        for (let k = 0; k < net.size; k++)
          population[i * net.size + k] = o.initGenome[k] + (i === 0 ? 0 : o.initSigma * utils.gaussian(initRng));
    // Algorithm 1, step i
    } else for (let i = 0; i < n; i++) network.initGenome(net, initRng, population, i * net.size);
    // A baseline optimizer takes over breeding (ask/tell); the paper's GA stays on genetic.js directly.
    const opt =
      o.optimizer === 'ga'
        ? null
        : optimizers.create(o.optimizer, {
            dim: net.size,
            popSize: n,
            seed: o.seed,
            init: population,
            options: o.optimizerOptions,
          });
    return {
      opt,
      options: o,
      ga,
      net,
      sensor: sens,
      carSpec: spec,
      roads,
      episodes,
      population: opt ? opt.ask() : population,
      generation: 0,
      stagnant: 0,
      history: [],
      stopped: '',
      best: { fitness: -Infinity, genome: null, generation: -1 },
      generationBests: [], // with keepGenerationBests: the best genome of each generation
      fitness: new Float64Array(n),
      seeds: new Uint32Array(n),
      results: roads.map(() => createResults(n)), // per track: what each car scored and did
      indexOffset: 0,
      indexStride: 1, // car i is car indexOffset + i·indexStride of the population (workers take every N-th car)
      trackOffset: 0, // road t is road trackOffset + t of the curriculum (a worker holds one road of it)
    };
  }

  /** A training episode of n cars on road rd under trainer options o. */
  function newEpisode(rd, o, n, net, sens, spec) {
    const settings = { count: n, net, sensor: sens, car: spec, dropoutP: o.dropoutP };
    return simulation.createEpisode(rd, Object.assign({}, o.sim || {}, settings));
  }

  /** Puts a new curriculum in place (fresh draws, eval/curriculum.js): the episodes of roads the
   * trainer already has are kept, the others are made. Called between generations, never in a step. A road may be a
   * stand-in, { file, standIn: true }, for one that workers build and judge cars on (cli/parallel.js useDraws): it gets
   * no episode, and this trainer cannot evaluate on it. */
  function setRoads(tr, roads) {
    const n = tr.fitness.length;
    const index = new Map(tr.roads.map((rd, t) => [rd, t]));
    const make = (rd) => (rd.standIn ? null : newEpisode(rd, tr.options, n, tr.net, tr.sensor, tr.carSpec));
    tr.episodes = roads.map((rd) => (index.has(rd) ? tr.episodes[index.get(rd)] : make(rd)));
    tr.results = roads.map((rd) => (index.has(rd) ? tr.results[index.get(rd)] : createResults(n)));
    tr.roads = roads;
    return tr;
  }

  /** Per-car outcome of one track's episode: what finishGeneration needs, and what a worker
   * sends back (typed arrays, so they cross threads as plain copies). */
  function createResults(n) {
    return {
      fitness: new Float64Array(n),
      status: new Uint8Array(n),
      checkpoints: new Int32Array(n),
      progress: new Float64Array(n),
      steps: new Int32Array(n),
      x: new Float32Array(n),
      y: new Float32Array(n), // where each car's episode ended (crash maps)
    };
  }

  /** Resets track t's episode with the current population and its dropout streams. */
  function startEpisode(tr, t) {
    const ep = tr.episodes[t];
    if (!ep) throw new Error(`${tr.roads[t].file} is a stand-in for a road the workers judge: no episode here`);
    const track = tr.trackOffset + t; // the road's place in the curriculum
    for (let i = 0; i < tr.seeds.length; i++)
      tr.seeds[i] = utils.deriveSeed(tr.options.seed, 3, tr.generation, track, tr.indexOffset + i * tr.indexStride);
    simulation.resetEpisode(ep, tr.population, tr.seeds);
    return ep;
  }

  /** Scores track t's finished episode into tr.results[t]. */
  function recordEpisode(tr, t) {
    const ep = tr.episodes[t];
    const r = tr.results[t];
    fitness.scoreEpisode(ep, r.fitness, 0, scoring(tr.options, ep.road));
    r.status.set(ep.status);
    r.checkpoints.set(ep.checkpoints);
    r.progress.set(ep.progress);
    r.steps.set(ep.steps);
    r.x.set(ep.cars.x);
    r.y.set(ep.cars.y);
  }

  /** Runs every car of the population on every track to the end and scores it (step iv). */
  function evaluate(tr) {
    for (let t = 0; t < tr.episodes.length; t++) {
      simulation.runEpisode(startEpisode(tr, t));
      recordEpisode(tr, t);
    }
  }

  /** Summary of the scored generation: mean fitness over tracks per car, and counts; then, under worstShare < 1,
   * each car's fitness the mean over its worst share of the tracks (worstOf). */
  function collect(tr) {
    const n = tr.fitness.length;
    const T = tr.results.length;
    const f = tr.fitness;
    f.fill(0);
    let finished = 0;
    let maxCheckpoints = 0;
    let sumCheckpoints = 0;
    let maxProgress = 0;
    let crashed = 0;
    let carSteps = 0;
    for (const r of tr.results) {
      for (let i = 0; i < n; i++) {
        carSteps += r.steps[i];
        f[i] += r.fitness[i] / T;
        if (r.status[i] === simulation.STATUS.FINISHED) finished++;
        if (car.crashed(r.status[i])) crashed++;
        sumCheckpoints += r.checkpoints[i];
        if (r.checkpoints[i] > maxCheckpoints) maxCheckpoints = r.checkpoints[i];
        if (r.progress[i] > maxProgress) maxProgress = r.progress[i];
      }
    }
    let sum = 0;
    for (let i = 0; i < n; i++) sum += f[i];
    const plainMean = sum / n;
    if (tr.options.worstShare < 1) worstOf(tr, tr.options.worstShare);
    return {
      plainMean,
      finished,
      crashed,
      maxCheckpoints,
      meanCheckpoints: sumCheckpoints / (n * T),
      maxProgressPx: maxProgress,
      carSteps,
    };
  }

  /** worstShare (beyond the paper): car i's fitness is the mean of its lowest k = max(1, round(share × T)) fitnesses
   * over the generation's T tracks, ties in any order (the same values). */
  function worstOf(tr, share) {
    const T = tr.results.length;
    const k = Math.max(1, Math.round(share * T));
    const own = new Float64Array(T);
    for (let i = 0; i < tr.fitness.length; i++) {
      for (let t = 0; t < T; t++) own[t] = tr.results[t].fitness[i];
      own.sort();
      let sum = 0;
      for (let t = 0; t < k; t++) sum += own[t];
      tr.fitness[i] = sum / k;
    }
  }

  /** Scores the evaluated generation, updates the best and the stagnation count (step ix),
   * decides whether to stop, and otherwise breeds the next population (steps v–viii). */
  function finishGeneration(tr) {
    // the plain mean: the stopping rule's and the history's (worstShare changes selection only)
    const { plainMean: mean, ...c } = collect(tr);
    const f = tr.fitness;
    const n = f.length;
    let bestI = 0;
    for (let i = 0; i < n; i++) if (f[i] > f[bestI]) bestI = i;
    if (tr.options.keepGenerationBests)
      tr.generationBests.push(tr.population.slice(bestI * tr.net.size, (bestI + 1) * tr.net.size));
    if (f[bestI] > tr.best.fitness) {
      tr.best = {
        fitness: f[bestI],
        genome: tr.population.slice(bestI * tr.net.size, (bestI + 1) * tr.net.size),
        generation: tr.generation,
      };
      tr.stagnant = 0;
    } else tr.stagnant++;
    const record = Object.assign({ generation: tr.generation, best: f[bestI], mean, bestEver: tr.best.fitness }, c);
    tr.history.push(record);
    tr.generation++; // step x
    tr.stopped = genetic.stopReason({ generation: tr.generation, lastMean: mean, stagnant: tr.stagnant }, tr.ga);
    if (!tr.stopped) breed(tr);
    return record;
  }

  /** The next population from the last scored one (steps v–viii). finishGeneration calls it
   * unless the run stopped; a page that lets the user evolve past a stop calls it itself. */
  function breed(tr) {
    if (tr.opt) {
      tr.opt.tell(tr.fitness);
      tr.population = tr.opt.ask();
      return;
    }
    const rng = utils.createRng(utils.deriveSeed(tr.options.seed, 2, tr.generation));
    const next = genetic.nextGeneration(
      tr.population,
      tr.fitness,
      tr.net.size,
      Object.assign({}, tr.ga, { boundaries: tr.net.boundaries }),
      rng,
    );
    tr.population = next.population;
  }

  /** The run's state as plain data, typed arrays copied: what a Web Worker or a stored population
   * needs to go on exactly where this trainer is (restore puts it back). */
  function snapshot(tr) {
    const b = tr.best;
    return {
      population: tr.population.slice(),
      fitness: tr.fitness.slice(),
      generation: tr.generation,
      stagnant: tr.stagnant,
      stopped: tr.stopped,
      ga: Object.assign({}, tr.ga),
      best: b.genome ? { fitness: b.fitness, generation: b.generation, genome: b.genome.slice() } : null,
    };
  }

  /** Puts the fields a state has (a snapshot, or part of one, with `history` if it has one) back
   * into a trainer made with the same options. ga settings are merged into the trainer's (a page
   * that evolves past a stop lifts the generation cap). */
  function restore(tr, state) {
    if (state.population) {
      const n = state.population.length / tr.net.size;
      if (n !== tr.fitness.length) throw new Error(`the state has ${n} genomes, this trainer ${tr.fitness.length}`);
      tr.population = Float64Array.from(state.population);
    }
    if (state.fitness) tr.fitness.set(state.fitness);
    if (state.generation !== undefined) tr.generation = state.generation;
    if (state.stagnant !== undefined) tr.stagnant = state.stagnant;
    if (state.stopped !== undefined) tr.stopped = state.stopped;
    if (state.ga) tr.ga = Object.assign({}, tr.ga, state.ga);
    if (state.history) tr.history = state.history;
    if (state.best) {
      const b = state.best;
      tr.best = { fitness: b.fitness, generation: b.generation, genome: Float64Array.from(b.genome) };
    }
    return tr;
  }

  /** This trainer evaluates cars first, first + stride, … of a population (a worker's share), on roads that are
   * roads track, track + 1, … of the curriculum (track unset: 0; cli/worker.js holds one road a trainer). */
  function takeSlice(tr, first, stride, track) {
    tr.indexOffset = first;
    tr.indexStride = stride;
    tr.trackOffset = track || 0;
  }

  /** A run a stopping rule ended goes on (the page's Resume): the rule is forgotten, stagnation
   * counts from zero, there is no generation cap and no mean-fitness target (a mean above it
   * would stop the very next generation again), and the next population is bred. */
  function evolvePastStop(tr) {
    tr.stopped = '';
    tr.stagnant = 0;
    tr.ga = Object.assign({}, tr.ga, { maxGenerations: Infinity, targetMeanFitness: Infinity });
    breed(tr);
  }

  /** One whole generation (evaluate, score, breed). Returns its record. */
  function step(tr) {
    evaluate(tr);
    return finishGeneration(tr);
  }

  return {
    DEFAULTS,
    feedbackOn,
    scoring,
    createTrainer,
    createResults,
    setRoads,
    startEpisode,
    recordEpisode,
    evaluate,
    collect,
    finishGeneration,
    breed,
    evolvePastStop,
    step,
    snapshot,
    restore,
    takeSlice,
  };
});
