/* page/dom.js — the few things every part of the page does with the document: find an element,
 * listen to it, size a canvas to its box, offer a file for download, add an option to a select,
 * reach localStorage, read a file's text. Browser-only; no state of its own. Text is always set as text, never as
 * HTML (names from map and brain files reach the page).
 */
(typeof module === 'object' ? require('../define.js')(module) : define)('page/dom', [
  'formats/datafile',
], function (datafile) {
  'use strict';

  /** The element with this id; a page without it is a broken page, so say which id. */
  function $(id) {
    const el = document.getElementById(id);
    if (!el) throw new Error(`index.html has no element #${id}`);
    return el;
  }

  /** Calls fn on `type` events of element #id (fn is usually notices.guarded(…)). */
  function on(id, type, fn) {
    $(id).addEventListener(type, fn);
  }

  /** Sizes a canvas's backing store to its box (sharp on high-DPI screens); its 2D context, in
   * CSS pixels, with the box's width and height. */
  function fit(canvas) {
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    return { ctx, w, h };
  }

  /** Lets the browser download `text` as a file called fileName. */
  function download(fileName, text, type) {
    const url = URL.createObjectURL(new Blob([text], { type: type || 'application/json' }));
    const a = document.createElement('a');
    a.href = url;
    a.download = fileName;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  }

  /** Appends <option value>text</option> to a select (text from a file: textContent only). */
  function addOption(select, value, text) {
    const opt = document.createElement('option');
    opt.value = value;
    opt.textContent = text;
    select.appendChild(opt);
  }

  /** window.localStorage, or null where the browser gives the page none (then nothing is saved). */
  function localStore() {
    try {
      return window.localStorage;
    } catch (e) {
      return null;
    }
  }

  /** True when a key press is typing into a form field, not a shortcut. */
  function typing(e) {
    return !!(e.target.closest && e.target.closest('input, select, textarea'));
  }

  /** A chosen or dropped file's text, decoded as Node decodes it (datafile.decodeText): resolves
   * with the text, or rejects with an error naming the file (ErrorClass, if given). */
  function readText(file, ErrorClass) {
    return file.arrayBuffer().then((buf) => datafile.decodeText(new Uint8Array(buf), file.name, ErrorClass));
  }

  return { $, on, fit, download, addOption, localStore, typing, readText };
});
