#!/usr/bin/env node
/* tools/demo-brains.js — writes the evolved brains the page offers as racers (so a newcomer can race
 * evolved cars without training first): demos/city-brains.js from the brain files `npm run city`
 * wrote, or with --route demos/route-brains.js from the route-aware brains `npm run navigate` wrote
 * (seeds 1–3 each): node tools/demo-brains.js [--route] [FOLDER]. Node-only.
 */
'use strict';
const fs = require('fs');
const path = require('path');
const nodeio = require('../cli/nodeio.js');

const KINDS = {
  city: {
    prefix: 'city-brain',
    dir: path.join('reports', 'city-ghostfix'), // trained since the restart fix (docs/city.md)
    out: 'city-brains.js',
    global: 'DEMO_BRAINS',
    shape: '8-10-2',
    label: 'City brain',
    about: [
      'evolved by `npm run city` (circuits, then Helsinki',
      " * routes drawn afresh each generation, with collision feedback), offered in the page's race mode as",
      ' * evolved racers',
    ].join('\n'),
    run: 'npm run city',
  },
  route: {
    prefix: 'route-brain',
    dir: path.join('reports', 'navigate-full150'), // every seed 150 generations on open streets: the best (navigate.md)
    out: 'route-brains.js',
    global: 'ROUTE_BRAINS',
    shape: '10-10-2',
    label: 'Route-aware brain',
    about: [
      'evolved by `npm run navigate` (circuits, then Helsinki',
      ' * routes on open streets drawn afresh each generation, reading the route ahead), offered in the',
      " * page's real race as route-aware racers",
    ].join('\n'),
    run: 'npm run navigate',
  },
};

const args = process.argv.slice(2);
const kind = KINDS[args.includes('--route') ? 'route' : 'city'];
const dir = args.find((a) => !a.startsWith('--')) || path.join(__dirname, '..', kind.dir);
const COUNT = 3; // the page races seeds 1–3: the first three, not the three that measured best
const pattern = new RegExp(`^${kind.prefix}-(\\d+)\\.json$`);
const seedOf = (f) => Number(pattern.exec(f)[1]);
const files = fs
  .readdirSync(dir)
  .filter((f) => pattern.test(f))
  .sort((a, b) => seedOf(a) - seedOf(b))
  .slice(0, COUNT);
if (!files.length) {
  process.stderr.write(`demo-brains.js: ${dir}: no ${kind.prefix}-SEED.json (run ${kind.run} first)\n`);
  process.exit(1);
}
const brains = files.map((f) => {
  const file = path.join(dir, f);
  nodeio.readBrain(file, kind.shape); // validates
  const obj = JSON.parse(fs.readFileSync(file, 'utf8'));
  return Object.assign(obj, { name: `${kind.label} ${obj.seed}` });
});
const text = `/* demos/${kind.out} — ${brains.length} brains ${kind.about} (seeds 1–3). Written by
 * tools/demo-brains.js; each is an ordinary brain file (docs/formats.md).
 */
(function (root, brains) {
  if (typeof module === 'object' && module.exports) module.exports = brains;
  else root.${kind.global} = brains;
})(typeof self !== 'undefined' ? self : this, ${JSON.stringify(brains)});
`;
nodeio.writeFileAtomic(path.join(__dirname, '..', 'demos', kind.out), text);
process.stdout.write(`demos/${kind.out}: ${brains.map((b) => b.name).join(', ')}\n`);
