/* eval/svgchart.js — convergence curves as an SVG file, with no library: for each series, the median
 * across runs as a line and the interquartile range as a band, per generation. DOM-free (it
 * builds text).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('eval/svgchart', [
  'eval/stats',
], function (stats) {
  'use strict';

  const ENTITIES = { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' };
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ENTITIES[c]);

  /** A series' median as a polyline through `points` ("x,y" strings). */
  const medianLine = (points, color) =>
    `<polyline points="${points.join(' ')}" fill="none" stroke="${color}" stroke-width="2"/>`;

  /** A panel's title, its box and five labelled grid lines from lo to hi (Y maps a value). */
  function frame(parts, f) {
    const { left, right, W, top, ph, lo, hi, Y } = f;
    parts.push(`<text x="${left}" y="${f.titleY}" font-weight="bold">${esc(f.title)}</text>`);
    parts.push(`<rect x="${left}" y="${top}" width="${W - left - right}" height="${ph}" fill="none" stroke="#999"/>`);
    for (let t = 0; t <= 4; t++) {
      const v = lo + ((hi - lo) * t) / 4;
      parts.push(
        `<line x1="${left}" x2="${W - right}" y1="${Y(v)}" y2="${Y(v)}" stroke="#eee"/><text x="${left - 6}" ` +
          `y="${Y(v) + 4}" text-anchor="end">${Math.round(v)}</text>`,
      );
    }
  }

  /** panels: [{ title, runs: [[value per generation], …], color }]; returns SVG text. */
  function convergenceSvg(panels, caption) {
    const W = 900;
    const H = 260 * panels.length + 40;
    const left = 70;
    const right = 20;
    const ph = 200;
    const parts = [
      `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" ` +
        `font-family="sans-serif" font-size="12">`,
      `<rect width="${W}" height="${H}" fill="#ffffff"/>`,
      `<text x="${left}" y="20" font-size="14">${esc(caption)}</text>`,
    ];
    panels.forEach((p, k) => {
      const top = 40 + k * 260;
      const G = Math.max(...p.runs.map((r) => r.length));
      const per = [];
      for (let g = 0; g < G; g++) {
        const v = p.runs
          .map((r) => r[Math.min(g, r.length - 1)])
          .filter((x) => x !== null && Number.isFinite(x))
          .sort((a, b) => a - b);
        per.push({
          q1: stats.quantileSorted(v, 0.25),
          med: stats.quantileSorted(v, 0.5),
          q3: stats.quantileSorted(v, 0.75),
        });
      }
      const all = per.flatMap((x) => [x.q1, x.q3]);
      let lo = Math.min(0, ...all);
      let hi = Math.max(...all);
      if (!(hi > lo)) hi = lo + 1;
      const X = (g) => left + ((W - left - right) * g) / Math.max(1, G - 1);
      const Y = (v) => top + ph - (ph * (v - lo)) / (hi - lo);
      frame(parts, { title: p.title, titleY: top - 6, left, right, W, top, ph, lo, hi, Y });
      for (let g = 0; g < G; g += Math.max(1, Math.round(G / 10)))
        parts.push(`<text x="${X(g)}" y="${top + ph + 16}" text-anchor="middle">${g + 1}</text>`);
      const band = per
        .map((x, g) => `${X(g)},${Y(x.q3)}`)
        .concat(per.map((x, g) => `${X(g)},${Y(x.q1)}`).reverse())
        .join(' ');
      parts.push(`<polygon points="${band}" fill="${p.color}" fill-opacity="0.25" stroke="none"/>`);
      parts.push(medianLine(per.map((x, g) => `${X(g)},${Y(x.med)}`), p.color));
    });
    parts.push(
      `<text x="${W / 2}" y="${H - 6}" text-anchor="middle">generation (median across seeds, band: interquartile ` +
        `range; a stopped run holds its last value)</text>`,
    );
    parts.push('</svg>');
    return parts.join('\n') + '\n';
  }

  /** Several series per panel against a shared x grid: panels = [{ title, series: [{ label, color,
   * runs: [[value per x], …] }] }], xs = the grid's values (for the axis labels). */
  function seriesSvg(panels, xs, xTitle, caption) {
    const W = 900;
    const ph = 220;
    const left = 70;
    const right = 150;
    const H = 60 + panels.length * (ph + 60);
    const parts = [
      `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" ` +
        `font-family="sans-serif" font-size="12">`,
      `<rect width="${W}" height="${H}" fill="#ffffff"/>`,
      `<text x="${left}" y="20" font-size="14">${esc(caption)}</text>`,
    ];
    const X = (k) => left + ((W - left - right) * k) / Math.max(1, xs.length - 1);
    panels.forEach((p, pi) => {
      const top = 50 + pi * (ph + 60);
      const stat = p.series.map((se) =>
        xs.map((_, k) => {
          const v = se.runs
            .map((r) => r[k])
            .filter((x) => x !== null && Number.isFinite(x))
            .sort((a, b) => a - b);
          return {
            q1: stats.quantileSorted(v, 0.25),
            med: stats.quantileSorted(v, 0.5),
            q3: stats.quantileSorted(v, 0.75),
          };
        }),
      );
      const all = stat
        .flat()
        .flatMap((x) => [x.q1, x.q3])
        .filter((v) => v !== null);
      let lo = Math.min(0, ...all);
      let hi = Math.max(...all, 1);
      if (!(hi > lo)) hi = lo + 1;
      const Y = (v) => top + ph - (ph * (v - lo)) / (hi - lo);
      frame(parts, { title: p.title, titleY: top - 8, left, right, W, top, ph, lo, hi, Y });
      for (let k = 0; k < xs.length; k += Math.max(1, Math.round(xs.length / 6)))
        parts.push(`<text x="${X(k)}" y="${top + ph + 16}" text-anchor="middle">${esc(xs[k])}</text>`);
      parts.push(
        `<text x="${left + (W - left - right) / 2}" y="${top + ph + 32}" text-anchor="middle">${esc(xTitle)}</text>`,
      );
      p.series.forEach((se, si) => {
        const st = stat[si];
        const pts = st.map((x, k) => (x.med === null ? null : [X(k), x])).filter(Boolean);
        if (pts.length === 0) return;
        const band = pts
          .map(([x, q]) => `${x},${Y(q.q3)}`)
          .concat(pts.map(([x, q]) => `${x},${Y(q.q1)}`).reverse())
          .join(' ');
        parts.push(`<polygon points="${band}" fill="${se.color}" fill-opacity="0.15" stroke="none"/>`);
        parts.push(medianLine(pts.map(([x, q]) => `${x},${Y(q.med)}`), se.color));
        parts.push(
          `<rect x="${W - right + 12}" y="${top + 8 + si * 18}" width="10" height="10" fill="${se.color}"/><text ` +
            `x="${W - right + 28}" y="${top + 17 + si * 18}">${esc(se.label)}</text>`,
        );
      });
    });
    parts.push('</svg>');
    return parts.join('\n') + '\n';
  }

  return { convergenceSvg, seriesSvg };
});
