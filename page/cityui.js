/* page/cityui.js — the page's city-map controls: routes (new route from a pool), opening an .osm
 * file, the map attribution, and the crash heat map (which generations it shows). Browser-only
 * wiring like main.js, which hands it the session and its helpers; all text from map files is
 * set with textContent, never as HTML.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/cityui', [], function () {
  'use strict';

  /** o: { S, Session, cityroutes, crashmap, cityroad, mapload, g (window), $, notify, guarded, afterTrackChange () }. */
  function attach(o) {
    const { S, Session, $ } = o;
    const nextSeed = { train: 0, test: 0, heldout: 0 };
    let heatCache = null;
    let followLatest = true;

    function addOption(name) {
      const opt = document.createElement('option');
      opt.value = name;
      opt.textContent = S.tracks[name].title || name; // text from a map file: textContent only
      $('track').appendChild(opt);
    }

    const actions = {
      newRoute: () => {
        const pool = $('route-pool').value;
        const range = o.cityroutes.RANGES[pool];
        Session.setRoute(S, range[0] + nextSeed[pool]++, Number($('route-adv').value));
        o.afterTrackChange();
      },
      toggleHeat: () => {
        $('heat-on').checked = !$('heat-on').checked;
      },
      importMap: (file) => {
        $('map-status').textContent = `reading ${file.name} …`;
        o.mapload.load(file).then(
          o.guarded(({ track, report }) => {
            const name = Session.addMap(S, track);
            addOption(name);
            o.afterTrackChange();
            $('map-status').textContent = '';
            const warn = report.warnings.length ? ` Note: ${report.warnings.join(' ')}` : '';
            o.notify(
              `Opened ${file.name}: ${report.edges} streets, ${report.buildings} buildings, ${report.parked} parked cars; driving a ${(S.road.routeLengthPx / track.osm.pxPerMetre) | 0} m route. ${track.attribution}.${warn}`,
              false,
              true,
            );
          }),
          (e) => {
            $('map-status').textContent = '';
            o.notify(e.message, true);
          },
        );
      },
    };

    $('route-next').addEventListener('click', o.guarded(actions.newRoute));
    $('map-import').addEventListener('change', (e) => {
      if (e.target.files[0]) actions.importMap(e.target.files[0]);
      e.target.value = '';
    });
    $('heat-gen').addEventListener('input', () => {
      followLatest = Number($('heat-gen').value) >= Number($('heat-gen').max);
    });

    /** The heat grid to draw now, or null. */
    function heat() {
      if (S.mode !== 'train' || !$('heat-on').checked || !S.crashes) return null;
      const n = S.crashes.generations.length;
      if (!n) return null;
      const last = S.crashes.generations[n - 1].generation;
      const g1 = followLatest ? last : Math.min(last, Number($('heat-gen').value) - 1);
      const w = $('heat-window').value;
      const g0 = w === 'all' ? 0 : g1 - Number(w) + 1;
      const key = `${n}|${g0}|${g1}|${last}`;
      if (!heatCache || heatCache.key !== key || heatCache.map !== S.crashes)
        heatCache = { key, map: S.crashes, heat: o.crashmap.heat(S.crashes, g0, g1), g0, g1 };
      return heatCache.heat;
    }

    function update() {
      const rd = S.road;
      const city = !!rd.city;
      $('city-row').hidden = !city;
      const attribution = rd.source.attribution || '';
      $('attribution').hidden = !attribution;
      $('attribution').textContent = attribution;
      if (city) {
        const ppm = (rd.source.osm && rd.source.osm.pxPerMetre) || 16;
        $('route-label').textContent =
          `${rd.title.split(' · ')[1] || "the map's route"}: ${(rd.routeLengthPx / ppm).toFixed(0)} m, ${rd.totalCheckpoints} checkpoints`;
        const map = Session.mapName(S);
        if (map && $('track').value !== map) $('track').value = map;
      }
      $('crash-section').hidden = S.mode !== 'train';
      const gens = S.crashes ? S.crashes.generations : [];
      const slider = $('heat-gen');
      slider.max = String(Math.max(1, gens.length ? gens[gens.length - 1].generation + 1 : 1));
      if (followLatest) slider.value = slider.max;
      const h = heat();
      $('heat-label').textContent =
        heatCache && h
          ? `generation ${heatCache.g1 + 1}${heatCache.g0 < heatCache.g1 ? ` (from ${Math.max(1, heatCache.g0 + 1)})` : ''}: ${h.total} crashes`
          : 'no crashes recorded yet';
      const trend = o.crashmap.perGeneration(S.crashes || { generations: [] }).slice(-8);
      $('crash-trend').textContent = trend.length
        ? `crashes per generation: ${trend.map((t) => t.crashes).join(' → ')}`
        : '';
    }

    /** The street the followed car is on, for the HUD (route progress → the route's edge). */
    function street(i) {
      const rd = S.road;
      return rd.city ? o.cityroad.streetAt(rd.city, rd.startAlong + S.episode.progress[i]) : '';
    }

    return { actions, heat, update, street, addOption };
  }

  return { attach };
});
