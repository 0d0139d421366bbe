#!/usr/bin/env node
/* tools/demo-brains.js — writes the evolved brains the page offers as racers (so a newcomer can race
 * evolved cars without training first): demos/city-brains.js from the brain files `npm run city`
 * wrote, or with --route demos/route-brains.js from the route-aware brains `npm run navigate` wrote
 * (seeds 1–3 each, or --seeds A,B,C): node tools/demo-brains.js [--route] [--seeds A,B,C] [FOLDER]. Node-only.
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
    dir: path.join('reports', 'navigate-arc'), // 150 generations on open streets, brakes along the turn: navigate.md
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
const at = args.indexOf('--seeds');
// --seeds: the seeds that reached the most validation routes (docs/navigate.md), never chosen on the test pool
const chosen = at >= 0 ? String(args[at + 1] || '') : '';
const dir = args.find((a, k) => !a.startsWith('--') && k !== at + 1) || path.join(__dirname, '..', kind.dir);
const COUNT = 3; // without --seeds the page races seeds 1–3
const pattern = new RegExp(`^${kind.prefix}-(\\d+)\\.json$`);
const seedOf = (f) => Number(pattern.exec(f)[1]);
const all = fs.readdirSync(dir).filter((f) => pattern.test(f));
let files = all.sort((a, b) => seedOf(a) - seedOf(b)).slice(0, COUNT);
if (at >= 0) {
  files = chosen.split(',').map((t) => `${kind.prefix}-${t.trim()}.json`);
  const missing = files.find((f) => !/^\d+$/.test(f.slice(kind.prefix.length + 1, -5)) || !all.includes(f));
  if (missing !== undefined || !chosen) {
    const why = chosen ? `${dir} has no ${missing}` : 'give the seeds, such as 4,8,3';
    process.stderr.write(`demo-brains.js: --seeds "${chosen}": ${why}\n`);
    process.exit(1);
  }
}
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
const which = at >= 0 ? `seeds ${brains.map((b) => b.seed).join(', ')}` : 'seeds 1–3';
const text = `/* demos/${kind.out} — ${brains.length} brains ${kind.about} (${which}). Written by
 * tools/demo-brains.js; each is an ordinary brain file (docs/formats.md).
 */
(function (root, brains) {
  if (typeof module === 'object' && module.exports) module.exports = brains;
  else root.${kind.global} = brains;
})(typeof self !== 'undefined' ? self : this, ${JSON.stringify(brains)});
`;
nodeio.writeFileAtomic(path.join(__dirname, '..', 'demos', kind.out), text);
process.stdout.write(`demos/${kind.out}: ${brains.map((b) => b.name).join(', ')}\n`);
