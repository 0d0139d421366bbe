/* cli/generaliseconfigs.js — the configurations `npm run generalise` trains (--configs): the
 * paper protocol's fixed list, fresh draws, and each lever measured in docs/generalise.md, and
 * the trainer options (trainer.js, eval/curriculum.js) a configuration stands for. Node-only.
 */
'use strict';
const nodeio = require('./nodeio.js');

const FIXED = 'oval,scurves,hairpins,obstacles,train:8'; // npm run reproduce's list: the paper protocol

/** Configuration c (label and shape first) trained, as most of them are, on the default curriculum plus 8
 * circuits drawn afresh every generation. */
function drawn(c) {
  const { label, shape, ...rest } = c;
  return { label, shape, tracks: nodeio.DEFAULT_CURRICULUM.join(','), fresh: 8, ...rest };
}

const CONFIGS = Object.freeze({
  fixed: { label: "paper's [8-10-2], a fixed list of 12 tracks (before)", shape: '8-10-2', tracks: FIXED, fresh: 0 },
  fresh: drawn({
    label: "paper's [8-10-2], 4 tracks + 8 circuits drawn afresh each generation (after)",
    shape: '8-10-2',
  }),
  'busy-fresh': drawn({
    label: "paper's [8-10-2], fresh draws of busy circuits (3–9 obstacles)",
    shape: '8-10-2',
    family: 'busy',
  }),
  'mixed-fresh': drawn({
    label: "paper's [8-10-2], fresh draws half 2-lane, half 3-lane circuits",
    shape: '8-10-2',
    family: 'mixed',
  }),
  'mixed-notarget': drawn({
    label: "paper's [8-10-2], fresh draws half 2-lane, half 3-lane, no mean-fitness target (75 generations)",
    shape: '8-10-2',
    family: 'mixed',
    targetMeanFitness: Infinity,
  }),
  'mixed16-fresh': {
    label: "paper's [8-10-2], 16 fresh draws, half 2-lane, half 3-lane circuits",
    shape: '8-10-2',
    tracks: nodeio.DEFAULT_CURRICULUM.join(','),
    fresh: 16,
    family: 'mixed',
  },
  'wide-mixed': drawn({
    label: 'beyond the paper: [8-16-2], 16 hidden units, fresh draws half 2-lane, half 3-lane',
    shape: '8-16-2',
    family: 'mixed',
  }),
  'fresh-then-mixed': drawn({
    label: "paper's [8-10-2], two stages: fresh 2-lane draws, then from that brain half 2-lane, half 3-lane",
    shape: '8-10-2',
    then: { family: 'mixed' }, // stage 2: the same, these fields changed, from stage 1's saved brain
  }),
  'fresh-feedback': drawn({
    label: 'fresh draws, with the crash penalty of collision feedback on circuits too',
    shape: '8-10-2',
    collisionFeedback: 'on',
  }),
  'wide-fresh': drawn({
    label: 'beyond the paper: [9-12-2], a ninth ray straight ahead, fresh draws',
    shape: '9-12-2',
  }),
  'rays9-fresh': drawn({
    label: 'beyond the paper: [9-10-2], a ninth ray straight ahead, fresh draws',
    shape: '9-10-2',
  }),
  'spread90-fresh': drawn({
    label: "paper's [8-10-2], its 8 rays over 90° instead of 180° (the paper gives no angle), fresh draws",
    shape: '8-10-2',
    spreadDeg: 90,
  }),
  'spread75-fresh': drawn({
    label: "paper's [8-10-2], its 8 rays over 75°, fresh draws",
    shape: '8-10-2',
    spreadDeg: 75,
  }),
  'spread105-fresh': drawn({
    label: "paper's [8-10-2], its 8 rays over 105°, fresh draws",
    shape: '8-10-2',
    spreadDeg: 105,
  }),
  'spread90-mixed': drawn({
    label: "paper's [8-10-2], its 8 rays over 90°, fresh draws half 2-lane, half 3-lane circuits",
    shape: '8-10-2',
    spreadDeg: 90,
    family: 'mixed',
  }),
  'spread120-mixed': drawn({
    label: "paper's [8-10-2], its 8 rays over 120°, fresh draws half 2-lane, half 3-lane circuits",
    shape: '8-10-2',
    spreadDeg: 120,
    family: 'mixed',
  }),
  'spread90-notarget': drawn({
    label: "paper's [8-10-2], its 8 rays over 90°, fresh draws, no mean-fitness target (75 generations)",
    shape: '8-10-2',
    spreadDeg: 90,
    targetMeanFitness: Infinity,
  }),
  'fresh-notarget': drawn({
    label: "paper's [8-10-2], fresh draws, no mean-fitness target (75 generations)",
    shape: '8-10-2',
    targetMeanFitness: Infinity,
  }),
  'spread90-fresh16': {
    label: "paper's [8-10-2], its 8 rays over 90°, 16 fresh draws a generation (not 8)",
    shape: '8-10-2',
    spreadDeg: 90,
    tracks: nodeio.DEFAULT_CURRICULUM.join(','),
    fresh: 16,
  },
  'spread90-ramp': drawn({
    label: "paper's [8-10-2], its 8 rays over 90°, fresh draws by competence: default circuits, then busy ones",
    shape: '8-10-2',
    spreadDeg: 90,
    families: ['circuits', 'busy'],
    rise: 0.8,
  }),
  'spread90-select100': drawn({
    label: "paper's [8-10-2], its 8 rays over 90°, fresh draws, the saved brain chosen on 100 circuits (not 20)",
    shape: '8-10-2',
    spreadDeg: 90,
    select: 100,
  }),
  'select100-fresh': drawn({
    label: "paper's [8-10-2], fresh draws, the saved brain chosen on 100 training-range circuits (not 20)",
    shape: '8-10-2',
    select: 100,
  }),
  'finished-fresh': drawn({
    label: "paper's [8-10-2], fresh draws, the saved brain the one that finished most of the 24 (not the fittest)",
    shape: '8-10-2',
    finalChoice: 'finished',
  }),
  'finished100-fresh': drawn({
    label: "paper's [8-10-2], fresh draws, the saved brain the candidate that finished most of 104 circuits",
    shape: '8-10-2',
    select: 100,
    finalChoice: 'finished',
  }),
  'spread90-finished100': drawn({
    label: "paper's [8-10-2], 8 rays over 90°, fresh draws, the saved brain the one that finished most of 104",
    shape: '8-10-2',
    spreadDeg: 90,
    select: 100,
    finalChoice: 'finished',
  }),
  'worst50-fresh': drawn({
    label: "beyond the paper: [8-10-2], fresh draws, a car's fitness its mean over its worse half of the tracks",
    shape: '8-10-2',
    worstShare: 0.5,
  }),
  'worst25-fresh': drawn({
    label: "beyond the paper: [8-10-2], fresh draws, a car's fitness its mean over its worst quarter of the tracks",
    shape: '8-10-2',
    worstShare: 0.25,
  }),
  'spread90-worst50': drawn({
    label: "beyond the paper: [8-10-2], 8 rays over 90°, fresh draws, fitness over a car's worse half of the tracks",
    shape: '8-10-2',
    spreadDeg: 90,
    worstShare: 0.5,
  }),
  'nodropout-fresh': drawn({
    label: "the paper's [8-10-2] without its training dropout (p = 0, not 0.2), fresh draws",
    shape: '8-10-2',
    dropoutP: 0,
  }),
  'dropout35-fresh': drawn({
    label: "beyond the paper: [8-10-2] with training dropout p = 0.35 (the paper's 0.2), fresh draws",
    shape: '8-10-2',
    dropoutP: 0.35,
  }),
  'spread90-dropout35': drawn({
    label: 'beyond the paper: [8-10-2], 8 rays over 90°, training dropout p = 0.35, fresh draws',
    shape: '8-10-2',
    spreadDeg: 90,
    dropoutP: 0.35,
  }),
  'dropout5-fresh': drawn({
    label: "beyond the paper: [8-10-2] with training dropout p = 0.5 (the paper's 0.2), fresh draws",
    shape: '8-10-2',
    dropoutP: 0.5,
  }),
  'reach200-fresh': drawn({
    label: "paper's [8-10-2], its 8 rays 200 px long instead of 150 (the paper gives no length), fresh draws",
    shape: '8-10-2',
    reachPx: 200,
  }),
  'reach250-fresh': drawn({
    label: "paper's [8-10-2], its 8 rays 250 px long instead of 150 (the paper gives no length), fresh draws",
    shape: '8-10-2',
    reachPx: 250,
  }),
  'spread60-fresh': drawn({
    label: "paper's [8-10-2], its 8 rays over 60°, fresh draws",
    shape: '8-10-2',
    spreadDeg: 60,
  }),
  'spread120-fresh': drawn({
    label: "paper's [8-10-2], its 8 rays over 120°, fresh draws",
    shape: '8-10-2',
    spreadDeg: 120,
  }),
  'focus15-fresh': drawn({
    label: "paper's [8-10-2], 8 rays over 180° crowded to the heading (focus 1.5: ±4.9°, ±25°, ±54°, ±90°)",
    shape: '8-10-2',
    focus: 1.5,
  }),
  'focus2-fresh': drawn({
    label: "paper's [8-10-2], its 8 rays over 180° crowded to the heading (focus 2: ±1.8°, ±16°, ±46°, ±90°)",
    shape: '8-10-2',
    focus: 2,
  }),
  'route-fresh': drawn({
    label: 'beyond the paper: route inputs [10-10-2], the bearings of the route ahead, fresh draws',
    shape: '10-10-2',
    route: true,
  }),
  'speed-fresh': drawn({
    label: "beyond the paper: the car's own speed as a ninth input [9-10-2], fresh draws",
    shape: '9-10-2',
    speed: true,
  }),
  'ramp-fresh': drawn({
    label: "paper's [8-10-2], fresh draws by competence: default circuits, then busy ones (3–9 obstacles)",
    shape: '8-10-2',
    families: ['circuits', 'busy'],
    rise: 0.8,
  }),
  'brake-fresh': drawn({
    label: "beyond the paper: the paper's [8-10-2] in a car with emergency braking (emergencyBrake), fresh draws",
    shape: '8-10-2',
    brake: true,
  }),
  'backout-fresh': drawn({
    label: "beyond the paper: the paper's [8-10-2], emergency braking that backs out (backOut), fresh draws",
    shape: '8-10-2',
    brake: true,
    backOut: true,
  }),
  'spread90-h16': drawn({
    label: "beyond the paper: [8-16-2], 16 hidden units, its 8 rays over 90°, fresh draws",
    shape: '8-16-2',
    spreadDeg: 90,
  }),
  'h16-fresh': drawn({
    label: 'beyond the paper: [8-16-2], 16 hidden units, fresh draws',
    shape: '8-16-2',
  }),
  'spread90-speed': drawn({
    label: "beyond the paper: the car's own speed as a ninth input [9-10-2], its 8 rays over 90°, fresh draws",
    shape: '9-10-2',
    speed: true,
    spreadDeg: 90,
  }),
  'spread90-reach200': drawn({
    label: "paper's [8-10-2], its 8 rays over 90° and 200 px long (the paper gives neither), fresh draws",
    shape: '8-10-2',
    spreadDeg: 90,
    reachPx: 200,
  }),
  'spread90-backout': drawn({
    label: "beyond the paper: the paper's [8-10-2] over 90°, emergency braking that backs out (backOut), fresh draws",
    shape: '8-10-2',
    spreadDeg: 90,
    brake: true,
    backOut: true,
  }),
  'arc-backout-fresh': drawn({
    label: "beyond the paper: the paper's [8-10-2], brakes that look along the turn (brakeArc), backing out, fresh",
    shape: '8-10-2',
    brake: true,
    backOut: true,
    brakeArc: true,
  }),
  'spread90-arc-backout': drawn({
    label: "beyond the paper: the paper's [8-10-2] over 90°, brakes that look along the turn, backing out, fresh",
    shape: '8-10-2',
    spreadDeg: 90,
    brake: true,
    backOut: true,
    brakeArc: true,
  }),
  'turn-backout-fresh': drawn({
    label: "beyond the paper: the paper's [8-10-2], emergency braking that backs out turning (backOutTurn), fresh",
    shape: '8-10-2',
    brake: true,
    backOut: true,
    backOutTurn: true,
  }),
  'split-fresh': drawn({
    label: 'beyond the paper: split rays [16-10-2], borders and objects read apart, fresh draws',
    shape: '16-10-2',
    split: true,
  }),
});
const DEFAULT_CONFIGS = 'fixed,fresh,split-fresh,mixed-fresh'; // the others: see docs/generalise.md

/** The trainer options of configuration c for seed k, capped at `generations`. */
function trainerOptions(c, k, generations) {
  const opts = { seed: k, shape: c.shape, fresh: c.fresh, family: c.family, maxGenerations: generations };
  opts.collisionFeedback = c.collisionFeedback || 'auto';
  if (c.targetMeanFitness !== undefined) opts.targetMeanFitness = c.targetMeanFitness;
  if (c.select) opts.select = c.select;
  if (c.finalChoice) opts.finalChoice = c.finalChoice;
  if (c.worstShare) opts.worstShare = c.worstShare;
  if (c.dropoutP !== undefined) opts.dropoutP = c.dropoutP;
  if (c.families) Object.assign(opts, { families: c.families, rise: c.rise });
  if (c.split || c.route || c.speed || c.spreadDeg || c.focus || c.reachPx || c.brake)
    opts.sensor = { rayCount: 8, split: !!c.split, route: !!c.route, speed: !!c.speed, emergencyBrake: !!c.brake };
  if (c.backOut) opts.sensor.backOut = true;
  if (c.backOutTurn) opts.sensor.backOutTurn = true;
  if (c.brakeArc) opts.sensor.brakeArc = true;
  if (c.spreadDeg) opts.sensor.raySpreadRad = (c.spreadDeg * Math.PI) / 180;
  if (c.focus) opts.sensor.rayFocus = c.focus;
  if (c.reachPx) opts.sensor.rayLengthPx = c.reachPx;
  return opts;
}

module.exports = { CONFIGS, DEFAULT_CONFIGS, trainerOptions };
