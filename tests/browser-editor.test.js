'use strict';
// The track editor in a real browser (tests/page.js): a circuit built through the editor's own input events, trained
// on, exported and read in Node.
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const nodeio = require('../cli/nodeio.js');
const trainer = require('../trainer.js');
const { pageTest, sleep } = require('./page.js');

pageTest('the track editor in the page', async (t, page) => {
  const { c } = page;
  await t.test(
    'the track editor: a circuit drawn with the mouse, undo, an obstacle, a generation trained on it, and the ' +
      'exported file valid in Node',
    async () => {
      await c.key('y', 'KeyY', 'keyDown');
      await c.key('y', 'KeyY', 'keyUp');
      assert.equal(await c.eval('app.editor.active'), true);
      await c.eval(
        "document.getElementById('editor-new').click(); " +
          'document.querySelector(\'#editor-tools [data-tool="road"]\').click()',
      );
      const clickAt = async (x, y) => {
        const p = await c.eval(
          `(() => { const cv = document.getElementById('scene'), r = cv.getBoundingClientRect(), v = ` +
            `app.editor.view; return [r.left + r.width / 2 + (${x} - v.x) * v.zoom, r.top + r.height / 2 + (${y} - ` +
            `v.y) * v.zoom]; })()`,
        );
        await page.clickScreen(p[0], p[1]);
        await sleep(40);
      };
      for (const [x, y] of [
        [0, 0],
        [700, 0],
        [900, 400],
        [500, 700],
        [-100, 500],
        [-300, 300],
      ])
        await clickAt(x, y);
      assert.equal(await c.eval('app.editor.doc.edges.length'), 5);
      // Ctrl+Z twice: the last segment, then its point, go
      await c.send('Input.dispatchKeyEvent', {
        type: 'keyDown',
        key: 'z',
        code: 'KeyZ',
        modifiers: 2,
        windowsVirtualKeyCode: 90,
      });
      await c.send('Input.dispatchKeyEvent', {
        type: 'keyUp',
        key: 'z',
        code: 'KeyZ',
        modifiers: 2,
        windowsVirtualKeyCode: 90,
      });
      await c.send('Input.dispatchKeyEvent', {
        type: 'keyDown',
        key: 'z',
        code: 'KeyZ',
        modifiers: 2,
        windowsVirtualKeyCode: 90,
      });
      await c.send('Input.dispatchKeyEvent', {
        type: 'keyUp',
        key: 'z',
        code: 'KeyZ',
        modifiers: 2,
        windowsVirtualKeyCode: 90,
      });
      assert.deepEqual(await c.eval('[app.editor.doc.nodes.length, app.editor.doc.edges.length]'), [5, 4]);
      await c.eval('document.querySelector(\'#editor-tools [data-tool="road"]\').click()');
      await clickAt(-100, 500);
      await clickAt(0, 0); // close the circuit
      await c.eval('document.querySelector(\'#editor-tools [data-tool="obstacle"]\').click()');
      await clickAt(340, 20);
      await c
        .waitFor("document.getElementById('editor-status').textContent.startsWith('drivable')", 10000)
        .catch(() => {});
      assert.match(
        await c.eval("document.getElementById('editor-status').textContent"),
        /^drivable: \d+ checkpoints, \d+ m, a closed circuit$/,
      );
      assert.equal(await c.eval("document.getElementById('editor-problems').children.length"), 0);
      await c.eval('document.querySelector(\'#editor-tools [data-tool="obstacle"]\').click()');
      await clickAt(400, 350); // off the road: shown as a problem
      await c.waitFor("document.getElementById('editor-problems').children.length > 0", 10000).catch(() => {});
      assert.equal(
        await c.eval("document.getElementById('editor-problems').textContent"),
        'this obstacle is off the road',
      );
      await c.send('Input.dispatchKeyEvent', {
        type: 'keyDown',
        key: 'z',
        code: 'KeyZ',
        modifiers: 2,
        windowsVirtualKeyCode: 90,
      });
      await c.send('Input.dispatchKeyEvent', {
        type: 'keyUp',
        key: 'z',
        code: 'KeyZ',
        modifiers: 2,
        windowsVirtualKeyCode: 90,
      });
      await c.waitFor("document.getElementById('editor-problems').children.length === 0", 10000).catch(() => {});
      assert.equal(await c.eval("document.getElementById('editor-problems').children.length"), 0);
      await c.eval("document.getElementById('editor-train').click()");
      assert.equal(await c.eval('app.session.trackName'), 'edit-my-track');
      await c.eval('document.querySelector(\'.speed[data-speed="2"]\').click()');
      await c.waitFor('app.session.trainer.history.length >= 1', 60000);
      // Export, as the user clicks it: the browser's own download lands in dir
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'editor-'));
      const file = path.join(dir, 'my-track.json');
      await c.send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: dir });
      await c.eval("document.getElementById('editor-export').click()");
      for (let k = 0; k < 200 && !fs.existsSync(file); k++) await sleep(50);
      assert.ok(
        fs.existsSync(file),
        `the Export button downloaded my-track.json (in ${dir}: ${fs.readdirSync(dir).join(', ')})`,
      );
      const rd = nodeio.loadTrack(file);
      assert.equal(rd.obstacles.length, 1);
      const node = trainer.createTrainer([rd], { seed: 1 });
      assert.equal(
        await c.eval('app.session.trainer.history[0].best'),
        trainer.step(node).best,
        'the page trained on the very track the file holds',
      );
      await c.key('y', 'KeyY', 'keyDown');
      await c.key('y', 'KeyY', 'keyUp'); // and back to the drawing
      assert.equal(await c.eval('app.editor.active && app.editor.doc.edges.length'), 5);
      await c.key('y', 'KeyY', 'keyDown');
      await c.key('y', 'KeyY', 'keyUp');
      assert.equal(await c.eval('app.editor.active'), false);
    },
  );
});
