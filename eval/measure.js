/* eval/measure.js — how one brain does driving alone, without dropout, on each of a list of
 * roads: its fitness as the trainer scores it (scoreBrain), and the paper's metrics (Section
 * 3.F, Table 3; measureBrain) with the table that shows them. DOM-free; cli/evaluate.js prints
 * them, cli/train.js, cli/reproduce.js, cli/experiment.js and cli/city.js report them.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/measure', [
  'sensor',
  'car',
  'simulation',
  'fitness',
  'trainer',
  'eval/metrics',
  'eval/stats',
], function (sensor, car, simulation, fitness, trainer, metrics, stats) {
  'use strict';

  /** The fitness (Eq. 7, as the trainer scores it) of one genome driving alone without dropout on
   * each road: { perTrack: [{ track, fitness, status, checkpoints, … }], meanFitness }. options:
   * trainer options (sensor, car, sim, the fitness form and collision feedback). */
  function scoreBrain(net, genome, roads, options) {
    const o = Object.assign({}, trainer.DEFAULTS, options || {});
    const sens =
      options && options.sensorObj
        ? options.sensorObj
        : sensor.forInputs(net.nIn, o.sensor);
    const spec = car.carSpec(o.car);
    const perTrack = roads.map((rd) => {
      const ep = simulation.createEpisode(
        rd,
        Object.assign({}, o.sim || {}, { count: 1, net, sensor: sens, car: spec, dropoutP: 0 }),
      );
      simulation.resetEpisode(ep, genome, [0]);
      simulation.runEpisode(ep);
      const fit = fitness.scoreEpisode(ep, new Float64Array(1), 0, trainer.scoring(o, rd))[0];
      return {
        track: rd.name,
        fitness: fit,
        status: car.statusName(ep.status[0]),
        checkpoints: ep.checkpoints[0],
        totalCheckpoints: rd.totalCheckpoints,
        steps: ep.steps[0],
        violations: ep.violations[0],
        nearMisses: ep.nearMisses[0],
        progressPx: ep.progress[0],
        routeLengthPx: rd.routeLengthPx,
      };
    });
    return { perTrack, meanFitness: perTrack.reduce((s, r) => s + r.fitness, 0) / perTrack.length };
  }

  /** The metrics of a brain ({ net, genome, meta }, network.fromJSON) driving alone, once per
   * road: { perTrack: [metrics.carMetrics + track], summary: metrics.summarize }. */
  function measureBrain(brain, roads) {
    const sens = sensor.createSensor(sensor.settingsOf(brain.meta.sensor, brain.net.nIn));
    const perTrack = roads.map((rd) => {
      const ep = simulation.createEpisode(rd, { count: 1, net: brain.net, sensor: sens, dropoutP: 0 });
      simulation.resetEpisode(ep, brain.genome, [0]);
      return Object.assign({ track: rd.name }, metrics.runAndMeasure(ep)[0]);
    });
    return { perTrack, summary: metrics.summarize(perTrack) };
  }

  const f1 = (v, d = 1) => (v === null || v === undefined ? '–' : v.toFixed(d));
  const words = (status) => (status === 'offroad' ? 'off-road' : status); // files keep the name, tables words

  /** measureBrain's result as a text table, a row per track, then the summary. */
  function table(r) {
    const rows = [
      'track             outcome    success %  nav score  efficiency %  time s  deviation %  avoided  response s',
    ];
    for (const t of r.perTrack) rows.push(trackRow(t));
    const s = r.summary;
    rows.push('');
    const nav = f1(s.navigationScore, 3);
    const rates = `success rate ${f1(s.successRate)} % (finished ${f1(s.finishRate)} %)`;
    rows.push(`over ${s.episodes} episodes: ${rates}, navigation score ${nav}, efficiency ${f1(s.efficiency)} %,`);
    const avoidance = `collision avoidance ${f1(s.collisionAvoidance)} % (${s.avoided}/${s.encounters})`;
    const times = `completion time ${f1(s.completionTimeS)} s, path deviation ${f1(s.pathDeviation)} %`;
    const unanswered = s.unanswered ? ` (${s.unanswered} not answered)` : '';
    rows.push(`${times}, ${avoidance}, obstacle response ${f1(s.obstacleResponseS, 2)} s${unanswered}`);
    if (s.trackAdaptation !== undefined) {
      rows.push(`track adaptation ${f1(s.trackAdaptation)} % (success on obstacle-dense circuits, never trained on)`);
    }
    if (s.adversaryEncounters) {
      const adv = `${f1(s.adversaryAvoidance)} % (${s.adversaryAvoided}/${s.adversaryEncounters})`;
      rows.push(`adversarial vehicles (apart from the above): avoided ${adv}`);
    }
    if (s.wrongTurnsPerKm !== null && s.wrongTurnsPerKm !== undefined) {
      const detour = `detour ${f1(s.detourM)} m beyond the shortest way (reached destinations)`;
      rows.push(`open streets: ${s.wrongTurns} wrong turns, ${f1(s.wrongTurnsPerKm, 2)} per km driven; ${detour}`);
    }
    const outcomes = Object.entries(s.outcomes).map(([k, v]) => `${words(k)} ${f1(100 * v)} %`);
    rows.push(`outcomes: ${outcomes.join(', ')}`);
    return rows.join('\n') + '\n';
  }

  function trackRow(t) {
    const cells = [
      t.track.padEnd(17),
      words(t.status).padEnd(9),
      f1(t.successRate).padStart(9),
      ` ${f1(t.navigationScore, 3).padStart(9)}`,
      ` ${f1(t.efficiency).padStart(12)}`,
      ` ${f1(t.completionTimeS).padStart(6)}`,
      ` ${f1(t.pathDeviation).padStart(11)}`,
      ` ${`${t.avoided}/${t.encounters}`.padStart(7)}`,
      ` ${f1(t.obstacleResponseS, 2).padStart(10)}`,
    ];
    return cells.join(' ');
  }

  /** One summary row per controller, the brain's first, so every figure stands beside its floor
   * and its ceiling: rows = [{ label, summary }]. */
  function beside(rows) {
    const head =
      'controller                         finished %  success %  nav score  efficiency %  avoided %  response s' +
      '  adaptation %';
    const out = [head];
    for (const { label, summary: s } of rows) {
      const avoided = s.encounters ? `${f1(s.collisionAvoidance)} (${s.avoided}/${s.encounters})` : '–';
      const cells = [
        label.slice(0, 34).padEnd(34),
        f1(s.finishRate).padStart(10),
        f1(s.successRate).padStart(10),
        f1(s.navigationScore, 3).padStart(10),
        f1(s.efficiency).padStart(13),
        avoided.padStart(10),
        f1(s.obstacleResponseS, 2).padStart(11),
        f1(s.trackAdaptation).padStart(13),
      ];
      out.push(cells.join(' '));
    }
    return out.join('\n') + '\n';
  }

  /** Routes finished %, the mean with a 95 % interval across the seeds and the routes (stats.bootstrapSeedsRoutes),
   * from each seed's statuses on the same routes in the same order (measureBrain's perTrack status); null when a
   * seed has none (results saved before they were kept). Every seed drives the same routes, so an interval across
   * the seeds alone, or Wilson's over the pooled drives, leaves out how other routes of the pool would go. seed: the
   * bootstrap's (1 unless given). */
  function finishedAcross(statusRows, seed) {
    if (!statusRows.length || !statusRows.every(Array.isArray)) return null;
    const rows = statusRows.map((r) => r.map((st) => (st === 'finished' ? 100 : 0)));
    return stats.bootstrapSeedsRoutes(rows, seed === undefined ? 1 : seed);
  }

  return { scoreBrain, measureBrain, table, beside, finishedAcross };
});
