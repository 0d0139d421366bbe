/* page/raceui.js — the page's race controls (Phase 3, city/race.js): a destination and stops
 * picked by clicking the map, the racers (the person at the keys, the shipped evolved city
 * brains, the stored brain, the best of the current training run), the start with its
 * countdown, live places, the results table and the replay. Browser-only; text from brain files
 * and maps is set with textContent.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/raceui', [
  'page/dom',
  'page/session',
  'page/storage',
  'city/race',
  'city/graph',
], function (dom, session, storage, race, graph) {
  'use strict';

  const $ = dom.$;
  const COLORS = ['#ffd60a', '#4aa3ff', '#ff6bd6', '#5ee07a', '#ff9f43', '#b58cff', '#38e8e0', '#ff5e5e'];
  const PICK_REACH_PX = 400; // a click farther than this from every node picks nothing

  /** store: localStorage or null (its brain may race). demoBrains: the shipped city brains
   * (demos/city-brains.js); routeBrains: the shipped route-aware brains (demos/route-brains.js),
   * which race in a real race. onStart (): after a race or its replay began (the camera follows). */
  function attach(S, store, notices, demoBrains, onStart, routeBrains) {
    const ui = { S, store, notices, demoBrains: demoBrains || [], onStart, shown: '' };
    ui.routeBrains = routeBrains || [];
    ui.pick = { to: -1, via: [], g: null }; // g: the map graph the picked nodes belong to
    ui.previewKey = ''; // the stops previewLine (the route shown before the race) was found for
    ui.previewG = null;
    ui.previewLine = null;
    const actions = {
      start: () => start(ui),
      replay: () => {
        session.replayRace(S);
        onStart();
      },
      clear: () => forget(ui.pick),
      click: (x, y, shift) => click(ui, x, y, shift),
    };
    dom.on('race-start', 'click', notices.guarded(actions.start));
    dom.on('race-replay', 'click', notices.guarded(actions.replay));
    dom.on('race-clear', 'click', notices.guarded(actions.clear));
    return { actions, scene: () => scene(ui), hud: () => hud(S), update: () => update(ui), pick: ui.pick, COLORS };
  }

  /** Every brain that can race now (in a real race, route-aware brains too), with whether it is
   * ticked at first. */
  function candidates(ui) {
    const S = ui.S;
    const open = $('race-open').checked;
    const can = open ? race.canRaceOpen : race.canRace;
    const list = [{ id: 'you', name: 'You (arrow keys)', genome: null, on: true }];
    // the shipped city brains drive corridors: in a real race they do not know the way, so they are offered unticked
    ui.demoBrains.forEach((b, k) => {
      const name = (b.name || `City brain ${k + 1}`) + (open ? ' (corridor driver: does not know the way)' : '');
      const id = open ? `corridor${k}` : `demo${k}`; // its own tick in each kind of race
      list.push({ id, name, genome: Float64Array.from(b.genome), fan: race.fanOf(b.sensor), on: !open });
    });
    if (open) {
      ui.routeBrains.forEach((b, k) => {
        const name = b.name || `Route-aware brain ${k + 1}`;
        const genome = Float64Array.from(b.genome);
        list.push({ id: `route${k}`, name, genome, route: true, fan: race.fanOf(b.sensor), on: true });
      });
    }
    const offer = (id, name, shape, sens, genome) => {
      const fan = race.fanOf(sens); // each racer drives a real race with the fan it was trained with
      if (can(shape, sens)) list.push({ id, name, genome, route: !!(sens && sens.route), fan, on: false });
    };
    const stored = ui.store ? storage.readBrain(ui.store) : { status: 'none' };
    const b = stored.status === 'ok' ? stored.brain : null;
    if (b) offer('stored', 'Stored brain', b.net.shape, b.meta.sensor, b.genome);
    const w = S.watchBrain;
    if (w) offer('watched', 'The watched (imported) brain', w.net.shape, w.meta.sensor, w.genome);
    if (S.trainer && S.trainer.best.genome) {
      const name = `Best of this training run (gen ${S.trainer.best.generation + 1})`;
      offer('training', name, S.trainer.net.shape, S.trainer.sensor, S.trainer.best.genome);
    }
    return list;
  }

  /** The racer check boxes, rebuilt only when the candidates change (ticks are kept). */
  function fillRacers(ui) {
    const list = candidates(ui);
    const key = list.map((c) => c.id).join(',');
    if (key === ui.shown) return list;
    const box = $('race-racers');
    const was = new Map([...box.querySelectorAll('input')].map((i) => [i.value, i.checked]));
    box.textContent = '';
    for (const c of list) {
      const label = document.createElement('label');
      const input = document.createElement('input');
      input.type = 'checkbox';
      input.value = c.id;
      input.checked = was.has(c.id) ? was.get(c.id) : c.on;
      label.appendChild(input);
      label.appendChild(document.createTextNode(` ${c.name}`));
      box.appendChild(label);
    }
    ui.shown = key;
    return list;
  }

  function start(ui) {
    const { S, pick } = ui;
    const picked = pick.to >= 0 && S.road.city && pick.g === S.road.city.g;
    if (!picked) throw new Error('Click a destination on the map first.');
    const list = fillRacers(ui);
    const ticked = new Set([...$('race-racers').querySelectorAll('input:checked')].map((i) => i.value));
    const chosen = list.filter((c) => ticked.has(c.id));
    const racers = chosen.map((c) => ({ name: c.name, genome: c.genome, route: c.route, fan: c.fan }));
    if (!racers.length) throw new Error('Tick at least one racer.');
    const open = $('race-open').checked;
    if (open && pick.via.length) throw new Error('A real race leads to one destination: clear the stops (Clear).');
    const options = { via: pick.via.slice(), adversaries: Number($('race-adv').value), seed: S.settings.seed, open };
    session.startRace(S, pick.to, racers, options);
    ui.onStart();
  }

  function forget(pick) {
    pick.to = -1;
    pick.via = [];
  }

  /** A click on the map at world (x, y): the destination, or (shift) a stop on the way. */
  function click(ui, x, y, shift) {
    const { S, pick } = ui;
    if (!S.road.city || (S.mode === 'race' && S.race.state !== 'done')) return false;
    const g = S.road.city.g;
    const near = graph.nearestNode(g, x, y);
    if (near.node < 0 || near.distPx > PICK_REACH_PX) {
      ui.notices.notify('Click nearer a street to choose a destination.');
      return true;
    }
    if (pick.g !== g) forget(pick);
    if (shift && pick.to >= 0) pick.via.push(pick.to);
    pick.to = near.node;
    pick.g = g;
    const street = g.edges.find((e) => e.a === near.node || e.b === near.node);
    const where = street && street.name ? street.name : `node ${near.node}`;
    const stops = pick.via.length;
    const after = stops ? ` (after ${stops} stop${stops > 1 ? 's' : ''})` : '';
    ui.notices.notify(`Destination: ${where}${after}. Start the race when ready.`);
    return true;
  }

  /** What draw/render.js draws for the race: destination and stops, and each racer's colour. */
  function scene(ui) {
    const { S, pick } = ui;
    const city = S.road.city;
    const marks = [];
    const node = (v, kind) => marks.push({ x: city.g.nodes[v][0], y: city.g.nodes[v][1], kind });
    if (S.mode === 'race') {
      const r = S.race;
      marks.push({ x: r.rd.path.x[r.rd.path.n - 1], y: r.rd.path.y[r.rd.path.n - 1], kind: 'destination' });
      for (const v of r.options.via || []) node(v, 'stop');
      const racers = r.racers.map((rc, i) => ({ index: i, color: COLORS[i % COLORS.length], name: rc.name }));
      return { marks, racers };
    }
    if (city && pick.g !== city.g) {
      forget(pick); // another map: its node numbers mean nothing here
      pick.g = null;
    }
    if (city && pick.to >= 0) {
      node(pick.to, 'destination');
      for (const v of pick.via) node(v, 'stop');
    }
    return { marks, racers: null, preview: city && pick.to >= 0 ? preview(ui, city) : null };
  }

  /** The race's route before it starts: Dijkstra from the route's start through the stops to the
   * picked destination, as the race will build it ({ xs, ys }, or null when unreachable). */
  function preview(ui, city) {
    const pick = ui.pick;
    const stops = [city.route.nodes[0]].concat(pick.via, [pick.to]);
    const key = stops.join(',');
    if (ui.previewKey === key && ui.previewG === city.g) return ui.previewLine;
    const route = graph.routeThrough(city.g, stops);
    ui.previewKey = key;
    ui.previewG = city.g;
    ui.previewLine = route ? graph.routePolyline(city.g, route) : null;
    return ui.previewLine;
  }

  /** One racer's time, progress or outcome, as the HUD and the table show it. */
  function standing(row, withStatus) {
    if (row.timeS !== null) return `${row.timeS.toFixed(2)} s`;
    const share = `${(100 * row.progressShare).toFixed(0)} %`;
    const status = row.status === 'offroad' ? 'off-road' : row.status;
    if (withStatus) return `${share} · ${status}`;
    return row.status === 'running' ? share : status;
  }

  /** The HUD text in a race: countdown, then places. */
  function hud(S) {
    const r = S.race;
    const rows = race.standings(r);
    const lines = [race.headline(r, rows)];
    for (const row of rows) {
      lines.push(`${String(row.place).padStart(2)}. ${row.name.slice(0, 28).padEnd(28)} ${standing(row, false)}`);
    }
    return lines.join('\n');
  }

  /** The race section: shown on city maps, the racers, the countdown and the results table. */
  function update(ui) {
    const S = ui.S;
    const city = !!S.road.city;
    $('race-section').hidden = !city;
    if (!city) return;
    fillRacers(ui);
    $('race-replay').disabled = !S.race;
    $('countdown').textContent = countdownText(S);
    const table = $('race-table');
    table.textContent = '';
    if (S.mode !== 'race') return;
    const head = table.insertRow();
    for (const h of ['', 'racer', 'time / progress']) {
      const th = document.createElement('th');
      th.textContent = h;
      head.appendChild(th);
    }
    for (const row of race.standings(S.race)) {
      const tr = table.insertRow();
      const swatch = document.createElement('span');
      swatch.className = 'racer-swatch';
      swatch.style.background = COLORS[row.index % COLORS.length];
      tr.insertCell().textContent = `${row.place}.`;
      const cell = tr.insertCell();
      cell.appendChild(swatch);
      cell.appendChild(document.createTextNode(row.name));
      tr.insertCell().textContent = standing(row, true);
    }
  }

  /** 3, 2, 1 during the countdown, GO for the first second of the race, else nothing. */
  function countdownText(S) {
    if (S.mode !== 'race') return '';
    if (S.race.countdown > 0) return String(Math.ceil(S.race.countdown / 60));
    return S.race.step < 60 && !S.race.replayOf ? 'GO' : '';
  }

  return { attach, COLORS };
});
