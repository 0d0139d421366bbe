/* optimizers/ppo-rollout.js — PPO's interaction with the simulator: the population's cars (150)
 * are parallel environments spread over the training roads; each drives with actions drawn from
 * the Gaussian policy (optimizers/ppo.js), every step is a sample, and after rolloutSteps ticks the
 * learner updates on them. A road whose cars have all finished, crashed or timed out starts again.
 * DOM-free, and allocation-free in the step (every buffer is made in createRunner).
 *
 * Rewards (issue 19). dense: the change of the car's Eq. 7 score over the step (fitness.carScore),
 * so a car's undiscounted return is exactly the fitness the GA selects on — checkpoints and
 * progress earn, every step and every violation step costs, collision feedback on city roads as the
 * trainer scores it. sparse: the change of the sparse form, 0.4·C − crash penalty: a reward at each
 * checkpoint and a penalty on a crash, nothing else. Finishing, crashing and leaving the road end an
 * episode (no value after it); a timeout is a truncation (the value of the state it left is
 * bootstrapped), as is the end of a rollout.
 *
 * Streams: the action noise draws from deriveSeed(seed, 20), minibatch shuffles from
 * deriveSeed(seed, 21, update, epoch), the value net from deriveSeed(seed, 22); the policy starts
 * from Eq. 10 weights drawn as the GA's first car is (deriveSeed(seed, 1)).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('optimizers/ppo-rollout', [
  'utils',
  'network',
  'sensor',
  'car',
  'simulation',
  'fitness',
  'trainer',
  'optimizers/ppo',
], function (utils, network, sensor, car, simulation, fitness, trainer, ppo) {
  'use strict';

  const STATUS = car.STATUS;
  const REWARDS = Object.freeze(['dense', 'sparse']);

  /** The fitness options a road's rewards follow: trainer options o with the form of the reward. */
  function rewardScoring(o, rd, reward) {
    const sc = Object.assign({}, fitness.DEFAULTS, trainer.scoring(o, rd));
    if (reward === 'sparse') sc.form = 'sparse';
    return sc;
  }

  /** Cars per road: n cars shared out over m roads, the first roads taking one more when uneven. */
  function shareCars(n, m) {
    return Array.from({ length: m }, (_, k) => Math.floor(n / m) + (k < n % m ? 1 : 0));
  }

  /** roads: built training roads; options: trainer options (seed, shape, sensor, car, sim,
   * populationSize, fitness settings), `ppo` (ppo.DEFAULTS) and roadAt(round, k): with fresh draws
   * (eval/curriculum.js schedule.roadAt), the road the k-th environment's round-th episode is on. */
  function createRunner(roads, options) {
    const o = Object.assign({}, trainer.DEFAULTS, { populationSize: 150 }, options || {});
    const sparse = !!o.ppo && o.ppo.reward === 'sparse';
    const po = Object.assign({}, ppo.DEFAULTS, sparse ? ppo.SPARSE : {}, o.ppo || {});
    if (!REWARDS.includes(po.reward)) throw new Error(`ppo reward must be dense or sparse, got ${po.reward}`);
    const net = network.createNetwork(o.shape);
    const sens = sensor.forInputs(net.nIn, o.sensor);
    const spec = car.carSpec(o.car);
    const learner = ppo.createLearner(net, o.seed, po);
    const counts = shareCars(o.populationSize, roads.length).filter((c) => c > 0);
    const cap = po.rolloutSteps * o.populationSize;
    const R = {
      options: o,
      ppoOptions: po,
      net,
      sensor: sens,
      carSpec: spec,
      roads,
      learner,
      noise: utils.createRng(utils.deriveSeed(o.seed, 20)),
      n: 0, // samples in the buffer
      buf: createBuffer(cap, net.nIn),
      idx: new Int32Array(cap),
      envs: [],
      iterations: 0,
      envSteps: 0,
      act: new Float64Array(2),
      zeros: new Float64Array(o.populationSize * net.size), // the genomes an episode wants and the policy ignores
    };
    R.envs = counts.map((count, k) => createEnv(R, roads[k], count, k));
    return R;
  }

  function createBuffer(cap, nIn) {
    return {
      obs: new Float64Array(cap * nIn),
      act: new Float64Array(cap * 2),
      logp: new Float64Array(cap),
      values: new Float64Array(cap),
      rewards: new Float64Array(cap),
      next: new Int32Array(cap),
      terminal: new Uint8Array(cap),
      bootV: new Float64Array(cap),
      adv: new Float64Array(cap),
      ret: new Float64Array(cap),
      car: new Int32Array(cap),
    };
  }

  /** One road's episode of `count` cars, driven by the policy. */
  function createEnv(R, rd, count, k) {
    const env = {
      k,
      count,
      road: null,
      round: 0,
      ep: null,
      scoring: null,
      last: new Int32Array(count).fill(-1), // each car's latest sample in the buffer
      score: new Float64Array(count), // each car's score after its last step
      // completed episodes since the last report: count, checkpoint share, finished
      done: { episodes: 0, share: 0, finished: 0 },
    };
    useRoad(R, env, rd);
    simulation.resetEpisode(env.ep, R.zeros, null);
    return env;
  }

  /** env's episodes are on road rd from now on: a new episode, its policy hook and its scoring. */
  function useRoad(R, env, rd) {
    const settings = { count: env.count, net: R.net, sensor: R.sensor, car: R.carSpec, dropoutP: 0 };
    env.ep = simulation.createEpisode(rd, Object.assign({}, R.options.sim || {}, settings));
    env.ep.policy = () => act(R, env);
    env.road = rd;
    env.scoring = rewardScoring(R.options, rd, R.ppoOptions.reward);
  }

  /** env's next episode: on the same road, or on a fresh draw (options.roadAt). */
  function restart(R, env) {
    env.round++;
    const rd = R.options.roadAt ? R.options.roadAt(env.round, env.k) : env.road;
    if (rd !== env.road) useRoad(R, env, rd);
    simulation.resetEpisode(env.ep, R.zeros, null);
    env.score.fill(0);
  }

  /** The policy hook (ep.policy): every running car of env draws its action, and is a sample. */
  function act(R, env) {
    const ep = env.ep;
    const L = R.learner;
    const b = R.buf;
    const nIn = R.net.nIn;
    const p = L.params;
    const ls = L.offsets.logStd;
    const sig0 = Math.exp(p[ls]); // the parameters hold still through a rollout
    const sig1 = Math.exp(p[ls + 1]);
    const mu = L.mu;
    const a = R.act;
    for (let i = 0; i < ep.count; i++) {
      if (ep.status[i] !== STATUS.RUNNING) continue;
      const s = R.n++;
      const x = i * nIn;
      for (let q = 0; q < nIn; q++) b.obs[s * nIn + q] = ep.readings[x + q];
      ppo.mean(L, ep.readings, x, mu, 0);
      b.values[s] = ppo.value(L, ep.readings, x);
      a[0] = mu[0] + sig0 * utils.gaussian(R.noise);
      a[1] = mu[1] + sig1 * utils.gaussian(R.noise);
      b.act[2 * s] = a[0];
      b.act[2 * s + 1] = a[1];
      b.logp[s] = ppo.logProb(mu, p, ls, a, 0);
      // the car executes the action clipped to the controls' range; the sample keeps the draw
      ep.outputs[2 * i] = utils.clamp(a[0], -1, 1);
      ep.outputs[2 * i + 1] = utils.clamp(a[1], -1, 1);
      b.next[s] = -1;
      b.terminal[s] = 0;
      b.car[s] = i;
      if (env.last[i] >= 0) b.next[env.last[i]] = s;
      env.last[i] = s;
    }
  }

  /** One tick of env: a new episode if the last one is over, a step, the step's rewards. */
  function tick(R, env) {
    if (env.ep.running === 0) restart(R, env);
    const ep = env.ep;
    const b = R.buf;
    const from = R.n;
    simulation.stepEpisode(ep);
    const scale = R.ppoOptions.rewardScale;
    for (let s = from; s < R.n; s++) {
      const i = b.car[s];
      const f = fitness.carScore(ep, i, env.scoring);
      b.rewards[s] = (f - env.score[i]) * scale;
      env.score[i] = f;
      const st = ep.status[i];
      if (st === STATUS.RUNNING) continue;
      env.last[i] = -1;
      if (st === STATUS.TIMEOUT) b.bootV[s] = bootstrap(R, ep, i);
      else b.terminal[s] = 1;
      env.done.episodes++;
      env.done.share += ep.checkpoints[i] / env.road.totalCheckpoints;
      if (st === STATUS.FINISHED) env.done.finished++;
    }
  }

  /** The value of the state car i is in now (after its last step): its rays sensed again. */
  function bootstrap(R, ep, i) {
    simulation.senseCar(ep, i);
    return ppo.value(R.learner, ep.readings, i * R.net.nIn);
  }

  /** Collects one rollout (rolloutSteps ticks of every road), then updates the learner on it.
   * Returns { carSteps, episodes, success (% of checkpoints in the episodes that ended), stats }. */
  function iterate(R) {
    R.n = 0;
    for (let t = 0; t < R.ppoOptions.rolloutSteps; t++) for (const env of R.envs) tick(R, env);
    const b = R.buf;
    for (const env of R.envs) {
      for (let i = 0; i < env.ep.count; i++) {
        const s = env.last[i];
        if (s < 0) continue;
        b.bootV[s] = bootstrap(R, env.ep, i); // cut here: the next rollout goes on from this state
        env.last[i] = -1;
      }
    }
    const n = R.n;
    const po = R.ppoOptions;
    ppo.gae(n, b.rewards, b.values, b.next, b.terminal, b.bootV, po.gamma, po.lambda, b.adv, b.ret);
    const stats = n >= 2 ? Object.assign({}, ppo.update(R.learner, b, n, R.idx)) : null;
    R.iterations++;
    R.envSteps += n;
    let episodes = 0;
    let share = 0;
    let finished = 0;
    for (const env of R.envs) {
      episodes += env.done.episodes;
      share += env.done.share;
      finished += env.done.finished;
      env.done = { episodes: 0, share: 0, finished: 0 };
    }
    const success = episodes ? (100 * share) / episodes : null;
    return { carSteps: n, episodes, finished, success, stats };
  }

  /** The mean policy driving alone without noise on each road: { meanFitness, success (%), perTrack },
   * scored with the trainer's fitness (Eq. 7, whatever the reward). */
  function evaluateMean(R, roads) {
    const genome = ppo.policyGenome(R.learner);
    let steps = 0;
    const perTrack = roads.map((rd) => {
      const settings = { count: 1, net: R.net, sensor: R.sensor, car: R.carSpec, dropoutP: 0 };
      const ep = simulation.createEpisode(rd, Object.assign({}, R.options.sim || {}, settings));
      simulation.resetEpisode(ep, genome, [0]);
      simulation.runEpisode(ep);
      steps += ep.steps[0];
      const fit = fitness.scoreEpisode(ep, new Float64Array(1), 0, trainer.scoring(R.options, rd))[0];
      return { track: rd.name, fitness: fit, share: ep.checkpoints[0] / rd.totalCheckpoints };
    });
    const mean = (f) => perTrack.reduce((s, t) => s + f(t), 0) / perTrack.length;
    return { genome, steps, perTrack, meanFitness: mean((t) => t.fitness), success: 100 * mean((t) => t.share) };
  }

  return { REWARDS, shareCars, rewardScoring, createRunner, tick, iterate, evaluateMean }; // tick: for tests
});
