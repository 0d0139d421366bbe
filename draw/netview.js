/* draw/netview.js — draws a network live (the paper's Fig. 2): nodes lit by their activation for
 * the current readings, edges coloured by weight sign and sized by magnitude.
 * Only reads the genome and the readings; browser-only (needs a CanvasRenderingContext2D).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('draw/netview', [
  'network',
], function (network) {
  'use strict';

  const scratch = { hidden: new Float64Array(64), out: new Float64Array(2) };

  function layerY(count, k, top, height) {
    return top + ((k + 0.5) * height) / count;
  }

  /** Draws net with genome[g ..] fed the readings inputs[i ..], into w × h CSS px; names: a label
   * per input (sensor.inputNames; "ray k" when not given). */
  function drawNetwork(ctx, w, h, net, genome, g, inputs, i, names) {
    network.forward(net, genome, g, inputs, i, scratch.out, 0, scratch.hidden, 0, null, 0);
    ctx.save();
    ctx.fillStyle = '#15181c';
    ctx.fillRect(0, 0, w, h);
    const cols = [84, w / 2, w - 60]; // room left of the inputs for "route 180 −0.55"
    const top = 8;
    const height = h - 16;
    const sizes = [net.nIn, net.nHidden, net.nOut];
    const value = (layer, k) => (layer === 0 ? inputs[i + k] : layer === 1 ? scratch.hidden[k] : scratch.out[k]);
    const weight = (layer, to, from) =>
      layer === 0 ? genome[g + to * net.nIn + from] : genome[g + net.offsets.w2 + to * net.nHidden + from];
    for (let layer = 0; layer < 2; layer++) {
      for (let to = 0; to < sizes[layer + 1]; to++) {
        for (let from = 0; from < sizes[layer]; from++) {
          const wv = weight(layer, to, from);
          const a = Math.min(1, Math.abs(wv));
          ctx.strokeStyle = wv >= 0 ? `rgba(76,217,100,${0.15 + 0.75 * a})` : `rgba(255,69,58,${0.15 + 0.75 * a})`;
          ctx.lineWidth = 0.5 + 2.5 * a;
          ctx.beginPath();
          ctx.moveTo(cols[layer], layerY(sizes[layer], from, top, height));
          ctx.lineTo(cols[layer + 1], layerY(sizes[layer + 1], to, top, height));
          ctx.stroke();
        }
      }
    }
    ctx.font = '10px system-ui, sans-serif';
    for (let layer = 0; layer < 3; layer++) {
      for (let k = 0; k < sizes[layer]; k++) {
        const v = value(layer, k);
        const y = layerY(sizes[layer], k, top, height);
        const lit = layer === 1 ? Math.min(1, v) : (v + 1) / 2; // inputs and outputs live in [−1, 1]
        ctx.fillStyle = `rgb(${Math.round(40 + 215 * lit)},${Math.round(40 + 174 * lit)},${Math.round(40 - 30 * lit)})`;
        ctx.strokeStyle = '#c8ccd0';
        ctx.lineWidth = 1;
        ctx.beginPath();
        ctx.arc(cols[layer], y, 7, 0, 2 * Math.PI);
        ctx.fill();
        ctx.stroke();
        ctx.fillStyle = '#c8ccd0';
        if (layer === 0) {
          ctx.textAlign = 'right';
          const name = names && names[k] ? names[k] : `ray ${k + 1}`;
          ctx.fillText(`${name} ${v.toFixed(2)}`, cols[0] - 10, y + 3); // which input is which ray
        }
        if (layer === 2) {
          ctx.textAlign = 'left';
          ctx.fillText(`${k === 0 ? 'a' : 'θ'} ${v.toFixed(2)}`, cols[2] + 10, y + 3);
        }
      }
    }
    ctx.restore();
  }

  return { drawNetwork };
});
