/* draw/chart.js — the fitness chart (the paper's Fig. 11): best and mean fitness and the maximum
 * distance travelled, per generation, drawn on a canvas with no library.
 * Only reads the trainer's history; browser-only (needs a CanvasRenderingContext2D).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('draw/chart', [], function () {
  'use strict';

  const SERIES = Object.freeze([
    { key: 'best', label: 'best fitness', color: '#4cd964', axis: 'left' },
    { key: 'mean', label: 'mean fitness', color: '#4aa3ff', axis: 'left' },
    { key: 'maxProgressPx', label: 'max distance (px)', color: '#ff9f0a', axis: 'right', dash: [4, 3] },
  ]);

  function niceMax(v) {
    if (!(v > 0)) return 1;
    const p = Math.pow(10, Math.floor(Math.log10(v)));
    return Math.ceil(v / p) * p;
  }

  /** Draws history (records with generation, best, mean, maxProgressPx) into w × h CSS px;
   * emptyText: what an empty chart says (default: it fills in as generations finish). */
  function drawChart(ctx, w, h, history, emptyText) {
    ctx.save();
    ctx.fillStyle = '#15181c';
    ctx.fillRect(0, 0, w, h);
    const left = 38;
    const right = 44;
    const top = 18;
    const bottom = 20;
    const pw = w - left - right;
    const ph = h - top - bottom;
    ctx.font = '10px system-ui, sans-serif';
    ctx.fillStyle = '#9aa0a6';
    if (history.length === 0) {
      ctx.fillText(emptyText || 'the chart fills in as generations finish', left, top + ph / 2);
      ctx.restore();
      return;
    }
    let fMin = 0;
    let fMax = 0;
    let dMax = 0;
    for (const r of history) {
      fMin = Math.min(fMin, r.mean, r.best);
      fMax = Math.max(fMax, r.best);
      dMax = Math.max(dMax, r.maxProgressPx);
    }
    fMax = niceMax(fMax);
    dMax = niceMax(dMax);
    const n = Math.max(2, history.length);
    const X = (g) => left + (pw * g) / (n - 1);
    const YL = (v) => top + ph - (ph * (v - fMin)) / (fMax - fMin || 1);
    const YR = (v) => top + ph - (ph * v) / dMax;
    ctx.strokeStyle = '#2c3136';
    ctx.lineWidth = 1;
    ctx.beginPath();
    for (let k = 0; k <= 4; k++) {
      const y = top + (ph * k) / 4;
      ctx.moveTo(left, y);
      ctx.lineTo(left + pw, y);
    }
    ctx.stroke();
    ctx.textAlign = 'right';
    ctx.fillText(String(Math.round(fMax)), left - 4, top + 4);
    ctx.fillText(String(Math.round(fMin)), left - 4, top + ph + 3);
    ctx.textAlign = 'left';
    ctx.fillText(String(Math.round(dMax)), left + pw + 4, top + 4);
    ctx.fillText('0', left + pw + 4, top + ph + 3);
    ctx.textAlign = 'center';
    ctx.fillText(`generation ${history.length}`, left + pw / 2, h - 5);
    for (const s of SERIES) {
      ctx.strokeStyle = s.color;
      ctx.lineWidth = 1.5;
      ctx.setLineDash(s.dash || []);
      ctx.beginPath();
      history.forEach((r, g) => {
        const y = s.axis === 'left' ? YL(r[s.key]) : YR(r[s.key]);
        if (g === 0) ctx.moveTo(X(g), y);
        else ctx.lineTo(X(g), y);
      });
      ctx.stroke();
    }
    ctx.setLineDash([]);
    ctx.textAlign = 'left';
    SERIES.forEach((s, k) => {
      ctx.fillStyle = s.color;
      ctx.fillRect(left + k * 92, 5, 8, 8);
      ctx.fillStyle = '#c8ccd0';
      ctx.fillText(s.label, left + 11 + k * 92, 12);
    });
    ctx.restore();
  }

  return { SERIES, drawChart };
});
