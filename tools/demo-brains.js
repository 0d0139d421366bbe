#!/usr/bin/env node
/* tools/demo-brains.js — writes demos/city-brains.js, the evolved city brains the page offers as
 * racers (so a newcomer can race three evolved cars without training first), from the brain
 * files `npm run city` wrote (seeds 1–3): node tools/demo-brains.js [reports/city]. Node-only.
 */
'use strict';
const fs = require('fs');
const path = require('path');
const nodeio = require('../cli/nodeio.js');

const dir = process.argv[2] || path.join(__dirname, '..', 'reports', 'city');
const COUNT = 3; // the page races seeds 1–3: the first three, not the three that measured best
const seedOf = (f) => Number(/^city-brain-(\d+)\.json$/.exec(f)[1]);
const files = fs
  .readdirSync(dir)
  .filter((f) => /^city-brain-\d+\.json$/.test(f))
  .sort((a, b) => seedOf(a) - seedOf(b))
  .slice(0, COUNT);
if (!files.length) {
  process.stderr.write(`demo-brains.js: ${dir}: no city-brain-SEED.json (run npm run city first)\n`);
  process.exit(1);
}
const brains = files.map((f) => {
  const file = path.join(dir, f);
  nodeio.readBrain(file, '8-10-2'); // validates
  const obj = JSON.parse(fs.readFileSync(file, 'utf8'));
  return Object.assign(obj, { name: `City brain ${obj.seed}` });
});
const text = `/* demos/city-brains.js — ${brains.length} brains evolved by \`npm run city\` (circuits, then Helsinki
 * routes drawn afresh each generation, with collision feedback), offered in the page's race mode as
 * evolved racers (seeds 1–3). Written by
 * tools/demo-brains.js; each is an ordinary brain file (docs/formats.md).
 */
(function (root, brains) {
  if (typeof module === 'object' && module.exports) module.exports = brains;
  else root.DEMO_BRAINS = brains;
})(typeof self !== 'undefined' ? self : this, ${JSON.stringify(brains)});
`;
nodeio.writeFileAtomic(path.join(__dirname, '..', 'demos', 'city-brains.js'), text);
process.stdout.write(`demos/city-brains.js: ${brains.map((b) => b.name).join(', ')}\n`);
