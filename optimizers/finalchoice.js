/* optimizers/finalchoice.js — Algorithm 1, step xi: the brain a run saves, whichever optimizer ran. Its candidates
 * (the final population, the best of every generation under fresh draws, the best genome seen) are driven again
 * without dropout on the run's tracks, and one is chosen: the highest mean fitness (the paper's best), or beyond the
 * paper the most tracks finished (trainer.js finalChoice). Must not import anything but the root; never touches the
 * browser. cli/parallel.js drives the candidates in its workers and makes the same choice with chooseFinal.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('optimizers/finalchoice', [
  'simulation',
  'fitness',
  'trainer',
], function (simulation, fitness, trainer) {
  'use strict';

  /** Algorithm 1, step xi: the best-performing vehicle of the final population. Training
   * fitness is measured with dropout, so it is noisy; the final population and the best genome
   * seen so far are re-run without dropout and the one with the highest mean fitness is kept.
   * Returns { genome, fitness, fromPopulation, bestOf (the generation it was the best of, or null) }. */
  function finalBest(tr) {
    const genomes = finalCandidates(tr);
    const count = genomes.length / tr.net.size;
    const perTrack = tr.roads.map((rd) => {
      const ep = simulation.createEpisode(
        rd,
        Object.assign({}, tr.options.sim || {}, {
          count,
          net: tr.net,
          sensor: tr.sensor,
          car: tr.carSpec,
          dropoutP: 0,
        }),
      );
      simulation.resetEpisode(ep, genomes, null);
      simulation.runEpisode(ep);
      const f = fitness.scoreEpisode(ep, new Float64Array(count), 0, trainer.scoring(tr.options, rd));
      return { fitness: f, status: ep.status.slice(0, count) };
    });
    return chooseFinal(tr, genomes, perTrack);
  }

  /** The candidates of finalBest: the population, then (keepGenerationBests) the best of each
   * generation, then the best genome seen (chooseFinal says which one it chose). */
  function finalCandidates(tr) {
    const n = tr.fitness.length;
    const size = tr.net.size;
    const extra = tr.generationBests;
    const genomes = new Float64Array((n + extra.length + 1) * size);
    genomes.set(tr.population.subarray(0, n * size));
    extra.forEach((g, k) => genomes.set(g, (n + k) * size));
    genomes.set(tr.best.genome, (n + extra.length) * size);
    return genomes;
  }

  /** The candidate with the highest mean fitness over the tracks (perTrack: per track { fitness,
   * status } of every candidate); under finalChoice 'finished', the one that finished the most tracks,
   * a tie going to the higher mean fitness, then to the lower index. */
  function chooseFinal(tr, genomes, perTrack) {
    const size = tr.net.size;
    const count = genomes.length / size;
    const total = new Float64Array(count);
    const done = new Int32Array(count);
    const byFinished = tr.options.finalChoice === 'finished';
    for (const r of perTrack)
      for (let i = 0; i < count; i++) {
        total[i] += r.fitness[i] / perTrack.length;
        if (byFinished && r.status[i] === simulation.STATUS.FINISHED) done[i]++;
      }
    let b = 0;
    for (let i = 1; i < count; i++) if (done[i] > done[b] || (done[i] === done[b] && total[i] > total[b])) b = i;
    const n = tr.fitness.length;
    // where the choice came from: the population, a generation's best, or the best seen
    const bestOf = b < n ? null : b < count - 1 ? b - n : tr.best.generation;
    return { genome: genomes.slice(b * size, (b + 1) * size), fitness: total[b], fromPopulation: b < n, bestOf };
  }

  return { finalBest, finalCandidates, chooseFinal };
});
