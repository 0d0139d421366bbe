/* define.js — how a module names its dependencies: once, as paths from the repository root.
 *
 *   (typeof module === 'object' ? require('./define.js')(module) : define)('sensor', ['grid'], function (grid) {
 *     'use strict';
 *     …
 *     return { Sensor };
 *   });
 *
 * In Node the definer requires each dependency's file and sets module.exports. In the page,
 * where every module is a classic <script> (ES modules do not load from file://), `define` is a
 * global: it hands each module the modules loaded before it, refuses one whose dependency is not
 * loaded yet, and keeps every factory, so a Web Worker can be built from the very code the page
 * runs (define.source: the modules an entry needs, in load order — nothing written by hand).
 * Owns: the module registry. Imports nothing; never touches the DOM.
 */
(function (root, makeDefine) {
  'use strict';
  if (typeof module === 'object' && module.exports) {
    const path = require('path');
    /** The definer of one Node module: its dependencies are files under this folder. */
    module.exports = function forModule(mod) {
      return function define(name, deps, factory) {
        const expected = path.join(__dirname, `${name}.js`);
        if (mod.filename !== expected) throw new Error(`${mod.filename} defines itself as "${name}" (${expected})`);
        mod.exports = factory(...deps.map((d) => require(path.join(__dirname, `${d}.js`))));
        return mod.exports;
      };
    };
    module.exports.makeDefine = makeDefine; // tests load the page's definer in Node
  } else root.define = makeDefine();
})(typeof self !== 'undefined' ? self : this, function makeDefine() {
  'use strict';
  const modules = new Map(); // name → { name, deps, factory, exports }, in load order

  function define(name, deps, factory) {
    if (modules.has(name)) throw new Error(`${name}.js is loaded twice`);
    const missing = deps.filter((d) => !modules.has(d));
    if (missing.length) throw new Error(`${name}.js needs ${missing.join(', ')}: load it before ${name}.js`);
    const exports = factory(...deps.map((d) => modules.get(d).exports));
    modules.set(name, { name, deps, factory, exports });
    return exports;
  }

  /** The exports of a loaded module. */
  define.get = function get(name) {
    if (!modules.has(name)) throw new Error(`${name}.js is not loaded`);
    return modules.get(name).exports;
  };

  /** The names of the loaded modules `entries` need, themselves included, in load order. */
  define.closure = function closure(entries) {
    const need = new Set();
    const visit = (name) => {
      if (need.has(name)) return;
      if (!modules.has(name)) throw new Error(`${name}.js is not loaded`);
      need.add(name);
      modules.get(name).deps.forEach(visit);
    };
    entries.forEach(visit);
    return [...modules.keys()].filter((name) => need.has(name));
  };

  /** The source of a Web Worker that defines what `entry` needs, then calls entry.attach(self). */
  define.source = function source(entry) {
    const parts = ["'use strict';", `self.define = (${makeDefine.toString()})();`];
    for (const name of define.closure([entry])) {
      const m = modules.get(name);
      parts.push(`define(${JSON.stringify(name)}, ${JSON.stringify(m.deps)}, ${m.factory.toString()});`);
    }
    parts.push(`define.get(${JSON.stringify(entry)}).attach(self);`);
    return parts.join('\n');
  };

  return define;
});
