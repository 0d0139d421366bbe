/* page/cityui.js — the page's city-map controls: routes (new route from a pool, adversaries, open
 * streets), opening an .osm file, the map attribution, the crash heat map (which generations it
 * shows), and on open streets the followed car's plan and where it last re-planned. Browser-only;
 * all text from map files is set with textContent, never as HTML.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/cityui', [
  'page/dom',
  'page/session',
  'page/mapload',
  'city/cityroutes',
  'city/cityroad',
  'city/navigate',
  'city/onstreets',
  'eval/crashmap',
], function (dom, session, mapload, cityroutes, cityroad, navigate, onstreets, crashmap) {
  'use strict';

  const $ = dom.$;
  const TREND_GENERATIONS = 8; // the crash trend line shows this many generations

  /** picker: the track selector (page/trackpicker.js), which lists each map opened.
   * onTrackChange (): after the session drives another route or map (camera and chart follow). */
  function attach(S, notices, picker, onTrackChange) {
    // heatChosen: the person set the heat map on or off; until then it is on for city maps only
    // (on a circuit its squares look like obstacles)
    const ui = { S, notices, picker, onTrackChange, heatCache: null, followLatest: true, heatChosen: false };
    ui.nextSeed = { train: 0, test: 0, heldout: 0 }; // per pool: the next route New route draws
    const actions = {
      newRoute: () => newRoute(ui),
      toggleHeat: () => {
        $('heat-on').checked = !$('heat-on').checked;
        ui.heatChosen = true;
      },
      importMap: (file) => importMap(ui, file),
    };
    dom.on('route-next', 'click', notices.guarded(actions.newRoute));
    dom.on('map-import', 'change', (e) => {
      if (e.target.files[0]) actions.importMap(e.target.files[0]);
      e.target.value = '';
    });
    dom.on('route-adv', 'change', notices.guarded(() => setAdversaries(ui)));
    dom.on('route-open', 'change', notices.guarded(() => setAdversaries(ui)));
    dom.on('route-yield', 'change', notices.guarded(() => setAdversaries(ui)));
    ui.planXs = new Float64Array(4096); // the followed car's plan (navigate.planLine), redrawn each frame
    ui.planYs = new Float64Array(4096);
    dom.on('heat-on', 'change', () => {
      ui.heatChosen = true;
    });
    dom.on('heat-gen', 'input', () => {
      ui.followLatest = Number($('heat-gen').value) >= Number($('heat-gen').max);
    });
    const street = (i) => streetOf(S, i);
    return { actions, heat: () => heat(ui), update: () => update(ui), street, plan: () => plan(ui) };
  }

  /** The adversary level, open streets and traffic that yields chosen apply to the route driven now
   * (the same route, rebuilt). */
  function setAdversaries(ui) {
    const level = Number($('route-adv').value);
    const v = cityroutes.parseName(ui.S.trackName);
    if (v) session.setRoute(ui.S, v.seed, level, $('route-open').checked, $('route-yield').checked);
    else newRoute(ui); // the map's own route has no seed: a route of the chosen pool, with them
    ui.onTrackChange();
  }

  /** The next route of the chosen pool on this map (N). */
  function newRoute(ui) {
    const pool = $('route-pool').value;
    const range = cityroutes.RANGES[pool];
    const seed = range[0] + ui.nextSeed[pool]++;
    session.setRoute(ui.S, seed, Number($('route-adv').value), $('route-open').checked, $('route-yield').checked);
    ui.onTrackChange();
  }

  /** On open streets, what draw/render.js draws for the followed car: its plan to the destination
   * from where it is ({ xs, ys }) and where it last turned wrong and re-planned (or null). */
  function plan(ui) {
    const S = ui.S;
    const rd = S.road;
    const ep = S.episode;
    const i = S.focus;
    if (!rd.nav || i < 0 || ep.status[i] !== 0) return null; // 0: car.STATUS.RUNNING
    const at = onstreets.planPlace(ep, i); // the plan its route inputs read
    const n = navigate.planLine(rd.nav, at[0], at[1], at[2] === 1, ui.planXs, ui.planYs);
    const replan = Number.isNaN(ep.replanX[i]) ? null : { x: ep.replanX[i], y: ep.replanY[i] };
    return { xs: ui.planXs.subarray(0, n), ys: ui.planYs.subarray(0, n), replan, wrongTurns: ep.wrongTurns[i] };
  }

  /** An .osm file picked or dropped: read (in a worker when big), then driven on. */
  function importMap(ui, file) {
    $('map-status').textContent = `reading ${file.name} …`;
    const opened = ({ track, report }) => {
      const name = session.addMap(ui.S, track);
      ui.picker.add(name);
      ui.onTrackChange();
      $('map-status').textContent = '';
      const routeM = (ui.S.road.routeLengthPx / track.osm.pxPerMetre) | 0;
      const found = `${report.edges} streets, ${report.buildings} buildings, ${report.parked} parked cars`;
      const warn = report.warnings.length ? ` Note: ${report.warnings.join(' ')}` : '';
      const text = `Opened ${file.name}: ${found}; driving a ${routeM} m route. ${track.attribution}.${warn}`;
      ui.notices.notify(text, false, true);
    };
    const failed = (e) => {
      $('map-status').textContent = '';
      ui.notices.notify(e.message, true);
    };
    mapload.load(file).then(ui.notices.guarded(opened), failed);
  }

  /** The generations the crash section shows now, { g0, g1 } (the slider's, or the newest), or null
   * before any crash is recorded. */
  function shownRange(ui) {
    const S = ui.S;
    if (S.mode !== 'train' || !S.crashes) return null;
    const n = S.crashes.generations.length;
    if (!n) return null;
    const last = S.crashes.generations[n - 1].generation;
    const g1 = ui.followLatest ? last : Math.min(last, Number($('heat-gen').value) - 1);
    const w = $('heat-window').value;
    return { g0: w === 'all' ? 0 : g1 - Number(w) + 1, g1, key: `${n}|${w}|${g1}|${last}` };
  }

  /** The heat grid to draw now, or null (the heat map off, or nothing recorded). */
  function heat(ui) {
    const S = ui.S;
    const r = $('heat-on').checked ? shownRange(ui) : null;
    if (!r) return null;
    const c = ui.heatCache;
    if (!c || c.key !== r.key || c.map !== S.crashes) {
      ui.heatCache = { key: r.key, map: S.crashes, heat: crashmap.heat(S.crashes, r.g0, r.g1), g0: r.g0, g1: r.g1 };
    }
    return ui.heatCache.heat;
  }

  function update(ui) {
    const S = ui.S;
    const rd = S.road;
    const city = !!rd.city;
    if (!ui.heatChosen) $('heat-on').checked = city;
    const route = cityroutes.parseName(S.trackName); // the level shown is the route's own: nothing carries over
    if (S.mode !== 'race') $('route-adv').value = String(route ? route.level : 0);
    if (S.mode !== 'race') $('route-open').checked = !!rd.nav;
    if (S.mode !== 'race') $('route-yield').checked = !!(route && route.yielding);
    $('city-row').hidden = !city;
    const attribution = rd.source.attribution || '';
    $('attribution').hidden = !attribution;
    $('attribution').textContent = attribution;
    if (city) {
      const ppm = (rd.source.osm && rd.source.osm.pxPerMetre) || 16;
      const route = rd.title.split(' · ')[1] || "the map's route";
      const length = `${(rd.routeLengthPx / ppm).toFixed(0)} m, ${rd.totalCheckpoints} checkpoints`;
      $('route-label').textContent = `${route}: ${length}`;
      const map = session.mapName(S);
      if (map && $('track').value !== map) ui.picker.show(map);
    }
    updateCrashes(ui);
  }

  /** The crash section: the generation slider, what the heat map shows, the trend. */
  function updateCrashes(ui) {
    const S = ui.S;
    $('crash-section').hidden = S.mode !== 'train';
    const gens = S.crashes ? S.crashes.generations : [];
    const slider = $('heat-gen');
    slider.max = String(Math.max(1, gens.length ? gens[gens.length - 1].generation + 1 : 1));
    if (ui.followLatest) slider.value = slider.max;
    const perGeneration = crashmap.perGeneration(S.crashes || { generations: [] });
    const r = shownRange(ui);
    if (r) {
      // counted whether or not the heat map is drawn (it is off on circuits until ticked)
      const shown = perGeneration.filter((g) => g.generation >= r.g0 && g.generation <= r.g1);
      const total = shown.reduce((sum, g) => sum + g.crashes, 0);
      const from = r.g0 < r.g1 ? ` (from ${Math.max(1, r.g0 + 1)})` : '';
      $('heat-label').textContent = `generation ${r.g1 + 1}${from}: ${total} crashes`;
    } else $('heat-label').textContent = 'no crashes recorded yet';
    const trend = perGeneration.slice(-TREND_GENERATIONS);
    const counts = trend.map((t) => t.crashes).join(' → ');
    $('crash-trend').textContent = trend.length ? `crashes per generation: ${counts}` : '';
  }

  /** The street the followed car is on, for the HUD: on open streets the one it is on, on a
   * corridor the route's edge at its progress. */
  function streetOf(S, i) {
    const rd = S.road;
    if (!rd.city) return '';
    if (rd.nav) return rd.city.g.edges[S.episode.navCur[i]].name;
    return cityroad.streetAt(rd.city, rd.startAlong + S.episode.progress[i]);
  }

  return { attach };
});
