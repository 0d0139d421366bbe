/* tools/cdp.js — a zero-dependency driver for headless Chromium over the DevTools protocol: Node
 * 20's WebSocket (behind --experimental-websocket, which `npm test` passes) and fetch, nothing
 * else. The browser tests, bench/page.js and tools/screenshots.js drive the page through it.
 */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn, spawnSync } = require('child_process');

const FLAGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--disable-default-apps',
  '--mute-audio',
  '--remote-debugging-port=0',
  '--enable-unsafe-swiftshader',
]; // software WebGL for the 3D view (Chromium asks for this flag to use it without a GPU)

/** The browser to use: CHROME_PATH, else chromium / google-chrome on the PATH, else null. */
function findBrowser() {
  if (process.env.CHROME_PATH) return fs.existsSync(process.env.CHROME_PATH) ? process.env.CHROME_PATH : null;
  for (const name of ['chromium', 'chromium-browser', 'google-chrome', 'google-chrome-stable']) {
    const r = spawnSync('sh', ['-c', `command -v ${name}`], { encoding: 'utf8' });
    if (r.status === 0 && r.stdout.trim()) return r.stdout.trim();
  }
  return null;
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Starts the browser on url (fresh profile) and connects to its page. */
async function launch(url, { width = 1400, height = 900 } = {}) {
  const exe = findBrowser();
  if (!exe) throw new Error('no browser');
  if (typeof WebSocket === 'undefined') {
    const how = 'run with node --experimental-websocket (npm test and npm run bench:page pass it)';
    throw new Error(`this Node has no WebSocket: ${how}`);
  }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'cdp-profile-'));
  const args = [...FLAGS, `--user-data-dir=${profile}`, `--window-size=${width},${height}`, url];
  const proc = spawn(exe, args, { stdio: ['ignore', 'ignore', 'pipe'] });
  let stderr = '';
  proc.stderr.on('data', (d) => {
    stderr += d;
  });
  const port = await devToolsPort(profile, proc, () => stderr);
  let page;
  for (let k = 0; k < 100 && !page; k++) {
    const list = await (await fetch(`http://127.0.0.1:${port}/json/list`)).json();
    page = list.find((t) => t.type === 'page');
    if (!page) await sleep(50);
  }
  const ws = new WebSocket(page.webSocketDebuggerUrl);
  await new Promise((res, rej) => {
    ws.onopen = res;
    ws.onerror = () => rej(new Error('cannot connect to the page'));
  });
  const conn = { ws, nextId: 1, pending: new Map(), listeners: [] };
  ws.onmessage = (m) => receive(conn, JSON.parse(m.data));
  return client(conn, proc, profile);
}

/** The port the browser's DevTools listen on, once it wrote it into the profile. */
async function devToolsPort(profile, proc, stderr) {
  const portFile = path.join(profile, 'DevToolsActivePort');
  for (let k = 0; k < 200 && !fs.existsSync(portFile); k++) await sleep(50);
  if (!fs.existsSync(portFile)) {
    proc.kill('SIGKILL');
    throw new Error(`the browser did not start: ${stderr().slice(-500)}`);
  }
  await sleep(100);
  return fs.readFileSync(portFile, 'utf8').split('\n')[0].trim();
}

/** A protocol message: the answer to a request, or an event for the listeners. */
function receive(conn, msg) {
  if (msg.id && conn.pending.has(msg.id)) {
    const { resolve, reject } = conn.pending.get(msg.id);
    conn.pending.delete(msg.id);
    if (msg.error) reject(new Error(`${msg.error.message} ${msg.error.data || ''}`));
    else resolve(msg.result);
  } else if (msg.method) for (const l of conn.listeners.slice()) l(msg.method, msg.params);
}

const KEY_CODES = { ArrowUp: 38, ArrowDown: 40, ArrowLeft: 37, ArrowRight: 39, ' ': 32 };

/** What the tests and tools call: protocol requests, events, and the helpers built on them. */
function client(conn, proc, profile) {
  const send = (method, params) =>
    new Promise((resolve, reject) => {
      const id = conn.nextId++;
      conn.pending.set(id, { resolve, reject });
      conn.ws.send(JSON.stringify({ id, method, params: params || {} }));
    });
  const c = {
    send,
    /** Calls fn(method, params) for every event; returns a function that stops it. */
    on: (fn) => {
      conn.listeners.push(fn);
      return () => {
        const k = conn.listeners.indexOf(fn);
        if (k >= 0) conn.listeners.splice(k, 1);
      };
    },
    /** Evaluates an expression in the page (awaiting promises) and returns its value. */
    async eval(expression) {
      const r = await send('Runtime.evaluate', { expression, awaitPromise: true, returnByValue: true });
      if (r.exceptionDetails) {
        const d = r.exceptionDetails;
        throw new Error(`in page: ${d.exception ? d.exception.description : d.text}`);
      }
      return r.result.value;
    },
    /** Puts file into the file input matching selector, as a user choosing it would. The element is
     * taken as a live object of the page's current document: a DOM nodeId from DOM.getDocument can
     * belong to a document a late navigation has replaced (CI once failed with "Could not find node
     * with given id"). */
    async setFile(selector, file) {
      const r = await send('Runtime.evaluate', { expression: `document.querySelector(${JSON.stringify(selector)})` });
      if (!r.result || r.result.subtype !== 'node') throw new Error(`setFile: no element ${selector} in the page`);
      await send('DOM.setFileInputFiles', { objectId: r.result.objectId, files: [file] });
      await send('Runtime.releaseObject', { objectId: r.result.objectId });
    },
    async waitFor(expression, timeoutMs = 15000) {
      const t0 = Date.now();
      for (;;) {
        if (await c.eval(`!!(${expression})`)) return;
        if (Date.now() - t0 > timeoutMs) throw new Error(`timed out waiting for ${expression}`);
        await sleep(50);
      }
    },
    async key(key, code, type) {
      const windowsVirtualKeyCode = KEY_CODES[key] || key.toUpperCase().charCodeAt(0);
      const text = type === 'keyDown' && key.length === 1 ? key : undefined;
      await send('Input.dispatchKeyEvent', { type, key, code, windowsVirtualKeyCode, text });
    },
    async screenshot(file) {
      const r = await send('Page.captureScreenshot', { format: 'png' });
      const buf = Buffer.from(r.data, 'base64');
      if (file) fs.writeFileSync(file, buf);
      return buf;
    },
    close: () => close(conn, proc, profile),
  };
  return c;
}

/** Closes the connection, ends the browser (killed after 3 s) and removes its profile. */
async function close(conn, proc, profile) {
  try {
    conn.ws.close();
  } catch (e) {
    /* already closed */
  }
  proc.kill('SIGTERM');
  await new Promise((r) => {
    if (proc.exitCode !== null) r();
    else {
      proc.once('exit', r);
      setTimeout(() => {
        proc.kill('SIGKILL');
        r();
      }, 3000);
    }
  });
  // Chromium's helper processes may still be writing for a moment: retry, and never fail a test over it
  try {
    fs.rmSync(profile, { recursive: true, force: true, maxRetries: 10, retryDelay: 100 });
  } catch (e) {
    /* left in the temp folder */
  }
}

module.exports = { findBrowser, launch, sleep };
