/* page/picture.js — what the page draws each animation frame: the scene in 2D (draw/render.js)
 * or 3D (draw/render3d.js, its resolution set by draw/resolution.js), the followed car's network
 * and the fitness chart; the track editor's drawing instead while it is open. It reads the
 * session and the UI parts' state and changes neither. Browser-only.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/picture', [
  'page/dom',
  'page/camera',
  'draw/render',
  'draw/render3d',
  'draw/resolution',
  'draw/netview',
  'draw/chart',
], function (dom, camera, render, render3d, resolution, netview, chart) {
  'use strict';

  const NEXT_3D = Object.freeze({ none: 'chase', chase: 'first', first: null }); // the 3D button's cycle
  const BUTTON_3D = Object.freeze({ chase: '3D: first person', first: '2D view' });

  /** layers: what the UI parts add to the scene, asked each frame — editor ({ active, draw }),
   * race ({ scene () → { marks, racers } }), city ({ heat (), plan () }). perf: where the 3D view's
   * triangle and pixel counts go. */
  function createPicture(S, cam, perf, layers) {
    return { S, cam, perf, layers, mode3d: null, r3: null, res3d: resolution.createResolution(), chartLength: -1 };
  }

  /** Draws one frame. */
  function draw(pic) {
    const { S, layers } = pic;
    if (layers.editor.active) {
      const { ctx, w, h } = dom.fit(dom.$('scene'));
      layers.editor.draw(ctx, w, h);
      return;
    }
    const rs = layers.race.scene();
    const state = {
      road: S.road,
      episode: S.episode,
      focus: S.focus,
      heat: layers.city.heat(),
      marks: rs.marks,
      racers: rs.racers,
      preview: rs.preview || null,
      plan: layers.city.plan(),
    };
    if (pic.mode3d) draw3d(pic, state);
    else {
      const { ctx, w, h } = dom.fit(dom.$('scene'));
      render.drawScene(ctx, w, h, camera.viewOf(pic.cam, S, w, h), state);
    }
    drawNetwork(S);
    const history = S.mode === 'train' ? S.trainer.history : [];
    if (history.length !== pic.chartLength || S.mode !== 'train') {
      const c = dom.fit(dom.$('chart'));
      chart.drawChart(c.ctx, c.w, c.h, history, S.mode === 'train' ? '' : 'the fitness chart follows training (T)');
      pic.chartLength = history.length;
    }
  }

  function draw3d(pic, state) {
    const stage = dom.$('stage');
    const r = pic.r3.draw(stage.clientWidth, stage.clientHeight, state, pic.mode3d, pic.res3d.scale);
    pic.perf.triangles = r.triangles;
    pic.perf.pixels3d = r.pixels;
    pic.perf.scale3d = pic.res3d.scale;
  }

  /** The followed car's network, lit by its current readings. */
  function drawNetwork(S) {
    const ep = S.episode;
    const n = dom.fit(dom.$('net'));
    const readingsAt = S.focus * ep.sensor.inputs;
    const g = S.focus * ep.genomeStride;
    netview.drawNetwork(n.ctx, n.w, n.h, ep.net, ep.genomes, g, ep.readings, readingsAt, ep.sensor.names);
  }

  /** 2D → 3D chase → 3D first person → 2D. Throws (and stays in 2D) without WebGL 2. */
  function next3d(pic) {
    const next = NEXT_3D[pic.mode3d || 'none'];
    if (next && !pic.r3) {
      const r3 = render3d.create(dom.$('scene3d'));
      if (!r3.ok) throw new Error(`No 3D view: ${r3.reason}. The 2D view stays.`);
      pic.r3 = r3;
    }
    pic.mode3d = next;
    dom.$('scene3d').hidden = !next;
    dom.$('scene').style.visibility = next ? 'hidden' : '';
    dom.$('view3d').textContent = BUTTON_3D[next] || '3D view';
  }

  /** Back to the 2D view (the editor draws in 2D). */
  function leave3d(pic) {
    if (!pic.mode3d) return;
    pic.mode3d = 'first';
    next3d(pic);
  }

  /** The chart is drawn again on the next frame (a new run, other settings). */
  function redrawChart(pic) {
    pic.chartLength = -1;
  }

  /** Feeds the 3D view's resolution controller the frame time drawing can change. */
  function frameTime(pic, drawMs, now) {
    if (pic.mode3d) resolution.frame(pic.res3d, drawMs, now);
  }

  /** The "auto 3D resolution" box: off keeps the 3D view at full resolution. */
  function setAutoResolution(pic, on) {
    resolution.setEnabled(pic.res3d, on);
  }

  return { createPicture, draw, next3d, leave3d, redrawChart, frameTime, setAutoResolution };
});
