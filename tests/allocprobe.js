'use strict';
// Run by tests/noalloc.test.js in a process of its own, with --expose-gc: steps each scene until its code is
// optimised, then measures how much the heap grows over windows of steps, and prints one JSON line per scene:
// { scene, windows: [bytes per window] }. A step that allocates (a boxed double, an array made per car) grows the
// heap by hundreds of bytes a car-step in every window; the steady state of a step that allocates nothing grows it
// by none, but for the odd window in which V8 compiles or tiers something.
const nodeio = require('../cli/nodeio.js');
const utils = require('../utils.js');
const network = require('../network.js');
const sensor = require('../sensor.js');
const simulation = require('../simulation.js');

const CARS = 150;
const WARMUP = 2000;
const WINDOW = 300;
const WINDOWS = 6;

const SCENES = [
  { scene: 'highway', track: 'highway' },
  // training drives with dropout (0.2, Section 3.B): a number passed as a double to the pass was boxed every car-step
  { scene: "highway, training's dropout", track: 'highway', dropoutP: 0.2 },
  { scene: 'hairpins', track: 'hairpins' },
  { scene: 'kamppi', track: 'kamppi' },
  { scene: 'helsinki', track: 'helsinki' },
  // adversaries (Phase 3) and traffic that yields ride per car (adversary.js)
  { scene: 'adversaries, level 2', track: 'helsinki-r5-a2' },
  { scene: 'traffic that yields', track: 'helsinki-r5-t9-y' },
  // open streets, the route inputs, the brakes and backing out: the beyond-the-paper paths of the step
  {
    scene: 'open streets, route-aware',
    track: 'helsinki-r5-open',
    sensor: { route: true, routeGain: 4, emergencyBrake: true, backOut: true },
  },
  // a real race's cars are solid to each other; one backing out looks behind it for them (brakes.js vehicleBehind)
  {
    scene: 'solid cars that back out',
    track: 'helsinki-r5-open',
    sensor: { route: true, emergencyBrake: true, backOut: true },
    solidCars: true,
  },
  { scene: 'open streets of Kamppi, route inputs', track: 'kamppi-r3-open', sensor: { route: true } },
  // brakes that remember the blocks their rays saw (brakes.js rememberBlocks)
  { scene: 'brakes that remember', track: 'helsinki-r5', sensor: { emergencyBrake: true, brakeMemory: true } },
  // brakes that look along the turn, among the blocks and traffic of open streets (brakes.js arcClear), and a car
  // that backs out turning (car.js backOut)
  {
    scene: 'brakes that look along the turn',
    track: 'helsinki-r5-open',
    sensor: { route: true, routeGain: 4, emergencyBrake: true, backOut: true, backOutTurn: true, brakeArc: true },
  },
];

function scene(s) {
  const rd = nodeio.loadTrack(s.track);
  const sens = sensor.createSensor(s.sensor || {});
  const net = network.createNetwork([sens.inputs, 10, 2]);
  const rng = utils.createRng(1);
  const genomes = new Float64Array(CARS * net.size);
  for (let i = 0; i < CARS; i++) network.initGenome(net, rng, genomes, i * net.size);
  const opts = { count: CARS, net, sensor: sens, respawn: true, maxSteps: 1e9, solidCars: !!s.solidCars };
  opts.dropoutP = s.dropoutP || 0;
  const ep = simulation.createEpisode(rd, opts);
  simulation.resetEpisode(ep, genomes, Array.from({ length: CARS }, (_, i) => i + 1));
  return ep;
}

for (const s of SCENES) {
  const ep = scene(s);
  for (let k = 0; k < WARMUP; k++) simulation.stepEpisode(ep);
  const windows = [];
  for (let w = 0; w < WINDOWS; w++) {
    global.gc();
    const before = process.memoryUsage().heapUsed;
    for (let k = 0; k < WINDOW; k++) simulation.stepEpisode(ep);
    windows.push(process.memoryUsage().heapUsed - before);
  }
  process.stdout.write(JSON.stringify({ scene: s.scene, carSteps: CARS * WINDOW, windows }) + '\n');
}
