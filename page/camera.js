/* page/camera.js — where the 2D view looks: the whole track, or following the focused car, with
 * the user's zoom and pan on top. DOM-free state and arithmetic; page/input.js moves it,
 * page/picture.js draws through it.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/camera', [
  'draw/render',
], function (render) {
  'use strict';

  const ZOOM = Object.freeze({ min: 0.05, max: 20, perWheelPx: 0.0015 }); // zoom factor e^(−Δy · perWheelPx)

  function createCamera() {
    return { mode: 'whole', zoom: 1, panX: 0, panY: 0 }; // mode: 'whole' | 'follow'
  }

  /** The view ({ x, y, zoom }: world point at the centre, px per world px) for a w × h box. */
  function viewOf(cam, S, w, h) {
    if (cam.mode === 'whole') {
      const v = render.fitView(S.road, w, h);
      return { x: v.x + cam.panX, y: v.y + cam.panY, zoom: v.zoom * cam.zoom };
    }
    const cars = S.episode.cars;
    return { x: cars.x[S.focus] + cam.panX, y: cars.y[S.focus] + cam.panY, zoom: cam.zoom };
  }

  /** No pan: the view centred on the track or the car again. */
  function recentre(cam) {
    cam.panX = 0;
    cam.panY = 0;
  }

  /** No zoom and no pan. */
  function reset(cam) {
    recentre(cam);
    cam.zoom = 1;
  }

  /** What a run wants to show: the whole circuit while training on a closed track, else the car. */
  function aim(cam, S) {
    cam.mode = S.road.path.closed && S.mode === 'train' ? 'whole' : 'follow';
  }

  /** Whole track ↔ follow the car. */
  function toggle(cam) {
    cam.mode = cam.mode === 'whole' ? 'follow' : 'whole';
    reset(cam);
  }

  function zoomBy(cam, wheelDeltaY) {
    cam.zoom = Math.min(ZOOM.max, Math.max(ZOOM.min, cam.zoom * Math.exp(-wheelDeltaY * ZOOM.perWheelPx)));
  }

  /** Moves the view by a drag of (dx, dy) screen px at the current zoom. */
  function panBy(cam, S, w, h, dx, dy) {
    const v = viewOf(cam, S, w, h);
    cam.panX -= dx / v.zoom;
    cam.panY -= dy / v.zoom;
  }

  return { createCamera, viewOf, recentre, reset, aim, toggle, zoomBy, panBy };
});
