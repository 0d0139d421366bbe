/* draw/resolution.js — dynamic resolution for the 3D view: when frames come slower than the frame
 * budget, the 3D canvas is drawn with fewer pixels (the page stretches it to the same size), and
 * it climbs back when there is room. A software rasteriser or a weak GPU then keeps the view
 * fluid instead of dropping to 30 fps at full size.
 * Owns the decision only: DOM-free, fed frame times by page/loop.js, read by draw/render3d.js.
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('draw/resolution', [], function () {
  'use strict';

  const DEFAULTS = Object.freeze({
    minScale: 0.5, // of the full backing store's width and height (a quarter of the pixels)
    step: 0.1, // one change of the scale
    windowFrames: 30, // frames averaged for one decision (half a second at 60 fps)
    slowMs: 1000 / 52, // a mean frame time above this is too slow: draw fewer pixels
    fastMs: 1000 / 58, // below this there is room: try more pixels
    holdMs: 8000, // after a climb that had to be undone at once, stay below it this long …
    maxHoldMs: 64000, // … doubled each time the same climb fails again, up to this
    undoWithinMs: 3000, // "at once"
    gapMs: 250, // a frame interval longer than this is a pause (hidden tab, a dialog): not counted
  });

  /** A controller; enabled false keeps the scale at 1. */
  function createResolution(options) {
    const o = Object.assign({}, DEFAULTS, options || {});
    return {
      o,
      enabled: o.enabled !== false,
      scale: 1,
      n: 0,
      sum: 0,
      lastClimbAt: -Infinity,
      ceiling: 1,
      ceilingUntil: -Infinity,
      hold: o.holdMs,
    };
  }

  /** Records one frame: frameMs is the time the frame took that drawing can change (the frame
   * interval minus the simulation's share), now the time in ms. Returns the scale to draw at. */
  function frame(r, frameMs, now) {
    if (!r.enabled) {
      r.scale = 1;
      r.n = r.sum = 0;
      return 1;
    }
    if (!(frameMs >= 0) || frameMs > r.o.gapMs) {
      r.n = r.sum = 0;
      return r.scale;
    }
    r.sum += frameMs;
    if (++r.n < r.o.windowFrames) return r.scale;
    const mean = r.sum / r.n;
    const o = r.o;
    r.n = r.sum = 0;
    const ceiling = now < r.ceilingUntil ? r.ceiling : 1;
    if (mean > o.slowMs && r.scale > o.minScale) {
      const lower = Math.max(o.minScale, round(r.scale - o.step));
      if (now - r.lastClimbAt < o.undoWithinMs) {
        // the climb did not hold: stay below it a while
        r.hold = r.ceiling === lower ? Math.min(o.maxHoldMs, r.hold * 2) : o.holdMs;
        r.ceiling = lower;
        r.ceilingUntil = now + r.hold;
      }
      r.scale = lower;
    } else if (mean < o.fastMs && r.scale < ceiling) {
      r.scale = Math.min(ceiling, round(r.scale + o.step));
      r.lastClimbAt = now;
    }
    return r.scale;
  }

  /** Turns the controller on or off (off: full resolution at once). */
  function setEnabled(r, on) {
    r.enabled = !!on;
    r.n = r.sum = 0;
    if (!on) r.scale = 1;
  }

  const round = (x) => Math.round(x * 100) / 100;

  return { DEFAULTS, createResolution, frame, setEnabled };
});
