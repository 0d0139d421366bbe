/* page/raceui.js — the page's race controls (Phase 3, race.js): a destination and stops picked by
 * clicking the map, the racers (the person at the keys, the shipped evolved city brains, the
 * stored brain, the best of the current training run), the start with its countdown, live
 * places, the results table and the replay. Browser-only wiring like main.js; text from brain
 * files and maps is set with textContent.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/raceui', [], function () {
  'use strict';

  const COLORS = ['#ffd60a', '#4aa3ff', '#ff6bd6', '#5ee07a', '#ff9f43', '#b58cff', '#38e8e0', '#ff5e5e'];

  /** o: { S, Session, race (race.js), graph (graph.js), network, storage, store, $, notify, guarded, demoBrains, onStart () }. */
  function attach(o) {
    const { S, Session, $ } = o;
    const pick = { to: -1, via: [], g: null }; // g: the map graph the nodes belong to

    function candidates() {
      const list = [{ id: 'you', name: 'You (arrow keys)', genome: null, on: true }];
      (o.demoBrains || []).forEach((b, k) =>
        list.push({
          id: `demo${k}`,
          name: b.name || `City brain ${k + 1}`,
          genome: Float64Array.from(b.genome),
          on: true,
        }),
      );
      const stored = o.store ? o.storage.readBrain(o.store) : { status: 'none' };
      if (stored.status === 'ok' && stored.brain.net.shape.join('-') === '8-10-2')
        list.push({ id: 'stored', name: 'Stored brain', genome: stored.brain.genome, on: false });
      if (S.watchBrain && S.watchBrain.net.shape.join('-') === '8-10-2')
        list.push({ id: 'watched', name: 'The watched (imported) brain', genome: S.watchBrain.genome, on: false });
      if (S.trainer && S.trainer.best.genome && S.trainer.net.shape.join('-') === '8-10-2')
        list.push({
          id: 'training',
          name: `Best of this training run (gen ${S.trainer.best.generation + 1})`,
          genome: S.trainer.best.genome,
          on: false,
        });
      return list;
    }

    let shown = '';
    function fillRacers() {
      const list = candidates();
      const key = list.map((c) => c.id).join(',');
      if (key === shown) return list;
      const box = $('race-racers');
      const was = new Map([...box.querySelectorAll('input')].map((i) => [i.value, i.checked]));
      box.textContent = '';
      list.forEach((c) => {
        const label = document.createElement('label');
        const input = document.createElement('input');
        input.type = 'checkbox';
        input.value = c.id;
        input.checked = was.has(c.id) ? was.get(c.id) : c.on;
        label.appendChild(input);
        label.appendChild(document.createTextNode(` ${c.name}`));
        box.appendChild(label);
      });
      shown = key;
      return list;
    }

    const actions = {
      start: () => {
        if (pick.to < 0 || !S.road.city || pick.g !== S.road.city.g)
          throw new Error('Click a destination on the map first.');
        const list = fillRacers();
        const ticked = new Set([...$('race-racers').querySelectorAll('input:checked')].map((i) => i.value));
        const racers = list.filter((c) => ticked.has(c.id)).map((c) => ({ name: c.name, genome: c.genome }));
        if (!racers.length) throw new Error('Tick at least one racer.');
        Session.startRace(S, pick.to, racers, {
          via: pick.via.slice(),
          adversaries: Number($('race-adv').value),
          seed: S.settings.seed,
        });
        o.onStart();
      },
      replay: () => {
        Session.replayRace(S);
        o.onStart();
      },
      clear: () => {
        pick.to = -1;
        pick.via = [];
      },
      /** A click on the map at world (x, y): the destination, or (shift) a stop on the way. */
      click: (x, y, shift) => {
        if (!S.road.city || (S.mode === 'race' && S.race.state !== 'done')) return false;
        const g = S.road.city.g;
        const near = o.graph.nearestNode(g, x, y);
        if (near.node < 0 || near.distPx > 400) {
          o.notify('Click nearer a street to choose a destination.');
          return true;
        }
        if (pick.g !== g) {
          pick.to = -1;
          pick.via = [];
        }
        if (shift && pick.to >= 0) {
          pick.via.push(pick.to);
        }
        pick.to = near.node;
        pick.g = g;
        const name = g.edges.find((e) => e.a === near.node || e.b === near.node);
        o.notify(
          `Destination: ${name && name.name ? name.name : `node ${near.node}`}${pick.via.length ? ` (after ${pick.via.length} stop${pick.via.length > 1 ? 's' : ''})` : ''}. Start the race when ready.`,
        );
        return true;
      },
    };
    $('race-start').addEventListener('click', o.guarded(actions.start));
    $('race-replay').addEventListener('click', o.guarded(actions.replay));
    $('race-clear').addEventListener('click', o.guarded(actions.clear));

    /** What render.js draws for the race: destination and stops, and each racer's colour. */
    function scene() {
      const city = S.road.city;
      const marks = [];
      if (S.mode === 'race') {
        const r = S.race;
        marks.push({ x: r.rd.path.x[r.rd.path.n - 1], y: r.rd.path.y[r.rd.path.n - 1], kind: 'destination' });
        for (const v of r.options.via || []) marks.push({ x: city.g.nodes[v][0], y: city.g.nodes[v][1], kind: 'stop' });
        return {
          marks,
          racers: r.racers.map((rc, i) => ({ index: i, color: COLORS[i % COLORS.length], name: rc.name })),
        };
      }
      if (city && pick.g !== city.g) {
        pick.to = -1;
        pick.via = [];
        pick.g = null;
      } // another map: its node numbers mean nothing here
      if (city && pick.to >= 0) {
        marks.push({ x: city.g.nodes[pick.to][0], y: city.g.nodes[pick.to][1], kind: 'destination' });
        for (const v of pick.via) marks.push({ x: city.g.nodes[v][0], y: city.g.nodes[v][1], kind: 'stop' });
      }
      return { marks, racers: null };
    }

    /** The HUD text in a race: countdown, then places. */
    function hud() {
      const r = S.race;
      const rows = o.race.standings(r);
      const lines = [r.replayOf ? 'replay' : r.state === 'done' ? 'finished' : 'race'];
      for (const row of rows)
        lines.push(
          `${String(row.place).padStart(2)}. ${row.name.slice(0, 28).padEnd(28)} ${row.timeS !== null ? `${row.timeS.toFixed(2)} s` : row.status === 'running' ? `${(100 * row.progressShare).toFixed(0)} %` : row.status}`,
        );
      return lines.join('\n');
    }

    function update() {
      const city = !!S.road.city;
      $('race-section').hidden = !city;
      if (!city) return;
      fillRacers();
      $('race-replay').disabled = !S.race;
      const cd =
        S.mode === 'race' && S.race.countdown > 0
          ? String(Math.ceil(S.race.countdown / 60))
          : S.mode === 'race' && S.race.step < 60 && !S.race.replayOf
            ? 'GO'
            : '';
      $('countdown').textContent = cd;
      const table = $('race-table');
      table.textContent = '';
      if (S.mode !== 'race') return;
      const head = table.insertRow();
      for (const h of ['', 'racer', 'time / progress']) {
        const th = document.createElement('th');
        th.textContent = h;
        head.appendChild(th);
      }
      for (const row of o.race.standings(S.race)) {
        const tr = table.insertRow();
        const sw = document.createElement('span');
        sw.className = 'racer-swatch';
        sw.style.background = COLORS[row.index % COLORS.length];
        tr.insertCell().textContent = `${row.place}.`;
        const cell = tr.insertCell();
        cell.appendChild(sw);
        cell.appendChild(document.createTextNode(row.name));
        tr.insertCell().textContent =
          row.timeS !== null
            ? `${row.timeS.toFixed(2)} s`
            : `${(100 * row.progressShare).toFixed(0)} % · ${row.status}`;
      }
    }

    return { actions, scene, hud, update, pick, COLORS };
  }

  return { attach, COLORS };
});
