/* optimizers/bc.js — the gradient-based baseline: behaviour cloning. A scripted expert drives, its
 * (sensor readings → controls) pairs are recorded, and the same [8-10-2] network is trained by
 * backpropagation on the weighted squared error of Eq. 1 with dropout p = 0.2 and Table 2's
 * learning rate (0.02). DOM-free; demonstrations may also come from a person driving in the page.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('optimizers/bc', [
  'utils',
  'roadpath',
  'network',
  'simulation',
], function (utils, roadpath, network, simulation) {
  'use strict';

  const DEFAULTS = Object.freeze({
    lookaheadPx: 90, // pure pursuit: the target point this far along the chosen lane
    steerGain: 2.5, // θ = gain × heading error (rad), clamped to [−1, 1]
    clearAheadPx: 260, // the expert changes lane for an obstacle this far ahead on its lane
    brakeReading: -0.55, // brake when the straight-ahead rays read below this (Eq. 5 scale: −1 touching)
    learningRate: 0.02, // Table 2
    dropoutP: 0.2, // Section 3.B
    epochs: 30, // passes over the demonstrations
    batchSize: 32, // samples per gradient step (mean gradient)
    outputWeights: [1, 1], // w_i of Eq. 1 for (a, θ)
    executionNoise: 0.6, // σ of noise on the steering the expert *executes* while recording (its clean
    //                      controls are what is recorded), so the data show how to recover from drift (DART)
  });

  /** The expert's controls for car i of ep, written into out[o], out[o + 1]. It is privileged: it
   * knows the route and the obstacles. It follows the centre of the nearest lane that is clear of
   * obstacles ahead (pure pursuit), and brakes when the rays straight ahead see something close.
   * options.blind: the same lane follower blind to obstacles and traffic — it keeps the lane it is
   * nearest and never brakes (a reference controller: eval/references.js). */
  function expertControls(ep, i, out, o, options) {
    const opt = Object.assign({}, DEFAULTS, options || {});
    const rd = ep.road;
    const cars = ep.cars;
    const tmp = new Float64Array(5);
    const s = rd.startAlong + (ep.progress[i] % (rd.path.closed ? rd.path.length : Infinity));
    roadpath.pointAt(rd.path, s, tmp, 0);
    const w = tmp[4];
    const lanes = rd.lanes;
    const lateral = (cars.x[i] - tmp[0]) * -tmp[3] + (cars.y[i] - tmp[1]) * tmp[2];
    const blocked = new Array(lanes).fill(false);
    for (const ob of opt.blind ? [] : rd.obstacles) {
      const dx = ob.x - tmp[0];
      const dy = ob.y - tmp[1];
      const ahead = dx * tmp[2] + dy * tmp[3];
      const side = dx * -tmp[3] + dy * tmp[2];
      if (ahead < -30 || ahead > opt.clearAheadPx) continue;
      for (let l = 0; l < lanes; l++)
        if (Math.abs(side - rd.laneOffset(l, w)) < w / lanes / 2 + ob.w / 2 + 12) blocked[l] = true;
    }
    let lane = 0;
    let best = Infinity;
    for (let l = 0; l < lanes; l++) {
      const cost = Math.abs(rd.laneOffset(l, w) - lateral) + (blocked[l] ? 1e6 : 0);
      if (cost < best) {
        best = cost;
        lane = l;
      }
    }
    roadpath.pointAt(rd.path, s + opt.lookaheadPx, tmp, 0);
    const off = lanes > 1 ? rd.laneOffset(lane, tmp[4]) : 0;
    const tx = tmp[0] - tmp[3] * off;
    const ty = tmp[1] + tmp[2] * off;
    let err = Math.atan2(-(tx - cars.x[i]), -(ty - cars.y[i])) - cars.angle[i];
    err = Math.atan2(Math.sin(err), Math.cos(err));
    out[o + 1] = utils.clamp(opt.steerGain * err, -1, 1);
    const nr = ep.sensor.rayCount;
    const mid = Math.floor(nr / 2);
    const ahead = Math.min(ep.readings[i * nr + mid - 1] || 1, ep.readings[i * nr + mid] || 1);
    out[o] = ahead < opt.brakeReading && !opt.blind ? -0.6 : Math.abs(err) > 0.6 ? 0.3 : 1;
  }

  /** Drives the expert once on each road and records every step's readings and controls.
   * Returns { inputs: Float64Array (n × nIn), targets: Float64Array (n × 2), count, envSteps, perTrack }. */
  function recordExpert(roads, options) {
    const o = options || {};
    const noise = o.executionNoise !== undefined ? o.executionNoise : DEFAULTS.executionNoise;
    const rng = utils.createRng(utils.deriveSeed(o.seed || 1, 17));
    const xs = [];
    const ys = [];
    const perTrack = [];
    let envSteps = 0;
    for (const rd of roads) {
      const ep = simulation.createEpisode(rd, { count: 1, net: o.net, sensor: o.sensor, dropoutP: 0 });
      simulation.resetEpisode(ep, new Float64Array(ep.net.size), [0]);
      ep.overrideIndex = 0;
      const nr = ep.sensor.rayCount;
      // readings are those of the previous step's sense; the first step senses from the start pose
      while (ep.running > 0 && ep.time < ep.maxSteps) {
        if (ep.time > 0) {
          expertControls(ep, 0, ep.override, 0, o.expert);
          for (let k = 0; k < nr; k++) xs.push(ep.readings[k]);
          ys.push(ep.override[0], ep.override[1]);
          if (noise > 0) ep.override[1] = utils.clamp(ep.override[1] + noise * utils.gaussian(rng), -1, 1);
        }
        simulation.stepEpisode(ep);
        envSteps++;
      }
      perTrack.push({
        track: rd.name,
        status: ep.status[0],
        checkpoints: ep.checkpoints[0],
        total: rd.totalCheckpoints,
      });
    }
    return {
      inputs: Float64Array.from(xs),
      targets: Float64Array.from(ys),
      count: ys.length / 2,
      envSteps,
      perTrack,
    };
  }

  /** Loss of Eq. 1 over a dataset, without dropout: mean over samples of Σ_i w_i (y_i − ŷ_i)². */
  function loss(net, genome, data, options) {
    const opt = Object.assign({}, DEFAULTS, options || {});
    const out = new Float64Array(2);
    const h = new Float64Array(net.nHidden);
    let e = 0;
    for (let k = 0; k < data.count; k++) {
      network.forward(net, genome, 0, data.inputs, k * net.nIn, out, 0, h, 0, null, 0);
      for (let m = 0; m < 2; m++) {
        const d = data.targets[k * 2 + m] - out[m];
        e += opt.outputWeights[m] * d * d;
      }
    }
    return e / data.count;
  }

  /** Adds the gradient of one sample's Eq. 1 loss into grad (same layout as the genome). mask
   * (length nHidden, or null) holds the inverted-dropout factors of the hidden units. */
  function accumulateGradient(net, genome, x, xo, y, yo, grad, mask, weights) {
    const nIn = net.nIn;
    const nH = net.nHidden;
    const ofs = net.offsets;
    const z1 = new Float64Array(nH);
    const h = new Float64Array(nH);
    for (let j = 0; j < nH; j++) {
      let s = genome[ofs.b1 + j];
      for (let i = 0; i < nIn; i++) s += genome[j * nIn + i] * x[xo + i];
      z1[j] = s;
      h[j] = (s > 0 ? s : 0) * (mask ? mask[j] : 1);
    }
    const dh = new Float64Array(nH);
    for (let m = 0; m < 2; m++) {
      let s = genome[ofs.b2 + m];
      for (let j = 0; j < nH; j++) s += genome[ofs.w2 + m * nH + j] * h[j];
      const yhat = Math.tanh(s);
      const dz = 2 * weights[m] * (yhat - y[yo + m]) * (1 - yhat * yhat); // d/dz of w (y − tanh z)²
      grad[ofs.b2 + m] += dz;
      for (let j = 0; j < nH; j++) {
        grad[ofs.w2 + m * nH + j] += dz * h[j];
        dh[j] += dz * genome[ofs.w2 + m * nH + j];
      }
    }
    for (let j = 0; j < nH; j++) {
      const dz1 = z1[j] > 0 ? dh[j] * (mask ? mask[j] : 1) : 0;
      grad[ofs.b1 + j] += dz1;
      for (let i = 0; i < nIn; i++) grad[j * nIn + i] += dz1 * x[xo + i];
    }
  }

  /** Trains genome (in place) on data by minibatch gradient descent with inverted dropout.
   * Returns the loss after each epoch. */
  function train(net, genome, data, seed, options) {
    const opt = Object.assign({}, DEFAULTS, options || {});
    const rng = utils.createRng(utils.deriveSeed(seed, 16));
    const order = Array.from({ length: data.count }, (_, k) => k);
    const grad = new Float64Array(net.size);
    const mask = new Float64Array(net.nHidden);
    const losses = [];
    for (let epoch = 0; epoch < opt.epochs; epoch++) {
      for (let k = order.length - 1; k > 0; k--) {
        const j = utils.randInt(rng, k + 1);
        const t = order[k];
        order[k] = order[j];
        order[j] = t;
      }
      for (let b = 0; b < order.length; b += opt.batchSize) {
        grad.fill(0);
        const end = Math.min(order.length, b + opt.batchSize);
        for (let q = b; q < end; q++) {
          for (let j = 0; j < net.nHidden; j++) mask[j] = rng() < opt.dropoutP ? 0 : 1 / (1 - opt.dropoutP);
          accumulateGradient(
            net,
            genome,
            data.inputs,
            order[q] * net.nIn,
            data.targets,
            order[q] * 2,
            grad,
            opt.dropoutP > 0 ? mask : null,
            opt.outputWeights,
          );
        }
        const scale = opt.learningRate / (end - b);
        for (let g = 0; g < net.size; g++) genome[g] -= scale * grad[g];
      }
      losses.push(loss(net, genome, data, opt));
    }
    return losses;
  }

  /** The whole baseline: record the expert on roads, then train a fresh network of net's shape
   * (initialised per Eq. 10 from the seed) on the recording. Returns { genome, data, losses }. */
  function cloneExpert(roads, net, sensorObj, seed, options) {
    const data = recordExpert(roads, { net, sensor: sensorObj, seed });
    const genome = network.initGenome(net, utils.createRng(utils.deriveSeed(seed, 1)));
    const losses = train(net, genome, data, seed, options);
    return { genome, data, losses };
  }

  return { DEFAULTS, expertControls, recordExpert, loss, accumulateGradient, train, cloneExpert };
});
