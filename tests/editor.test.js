'use strict';
const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { execFileSync } = require('child_process');
const editor = require('../page/editor.js');
const edittrack = require('../page/edittrack.js');
const nodeio = require('../cli/nodeio.js');

/** A five-point closed circuit with a block on its first side, drawn through the editor's edits. */
function circuit() {
  const ed = editor.createEditor();
  const ids = [
    [0, 0],
    [700, 0],
    [900, 400],
    [500, 700],
    [-100, 500],
  ].map(([x, y]) => editor.addNode(ed, x, y));
  ids.forEach((id, k) => editor.connect(ed, id, ids[(k + 1) % ids.length]));
  editor.addObstacle(ed, 340, 20);
  return ed;
}

test('a closed circuit drawn in the editor is one lap from the start, checks clean, and its file trains and ' +
  'evaluates with the Node tools', () => {
  const ed = circuit();
  assert.deepEqual(edittrack.lapOf(ed.doc), [0, 1, 2, 3, 4]);
  const r = edittrack.check(ed.doc);
  assert.deepEqual(r.problems, []);
  assert.deepEqual(r.track.route, { from: 0, to: 0, via: [1, 2, 3, 4], closeSideStreets: true });
  assert.ok(r.rd.totalCheckpoints > 15);
  editor.setStart(ed, 0);
  assert.deepEqual(edittrack.lapOf(ed.doc), [0, 1, 2, 3, 4]);
  editor.setStart(ed, 0); // again: the other way round
  assert.deepEqual(edittrack.lapOf(ed.doc), [0, 4, 3, 2, 1]);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'editor-'));
  const file = path.join(dir, 'my-track.json');
  fs.writeFileSync(file, JSON.stringify(edittrack.check(ed.doc).track));
  assert.ok(nodeio.loadTrack(file).totalCheckpoints > 15);
  const out = execFileSync(
    process.execPath,
    [
      path.join(__dirname, '..', 'cli', 'train.js'),
      '--tracks',
      file,
      '--generations',
      '2',
      '--workers',
      '1',
      '--out',
      path.join(dir, 'b.json'),
    ],
    { encoding: 'utf8' },
  );
  assert.match(out, /stopped after 2 generations: the generation limit \(2\)/);
  const ev = JSON.parse(
    execFileSync(
      process.execPath,
      [
        path.join(__dirname, '..', 'cli', 'evaluate.js'),
        '--brain',
        path.join(dir, 'b.json'),
        '--tracks',
        file,
        '--json',
      ],
      { encoding: 'utf8' },
    ),
  );
  assert.equal(ev.perTrack[0].track, 'my-track');
  assert.deepEqual(
    edittrack.toTrack(edittrack.fromTrack(edittrack.toTrack(ed.doc))),
    edittrack.toTrack(ed.doc),
    'a file from the editor opens in it again unchanged',
  );
});

test('every edit is undone and redone exactly, and a new edit clears the redo list', () => {
  const ed = circuit();
  const states = [JSON.stringify(ed.doc)];
  editor.setEdge(ed, 1, { width: 200, oneway: true });
  states.push(JSON.stringify(ed.doc));
  const before = JSON.stringify(ed.doc);
  editor.drag(ed, { edge: 0 }, 350, -150); // a drag of the curve handle: one edit when committed
  editor.drag(ed, { edge: 0 }, 340, -160);
  assert.equal(editor.commit(ed, before), true);
  states.push(JSON.stringify(ed.doc));
  editor.deleteNode(ed, 3);
  states.push(JSON.stringify(ed.doc));
  for (let k = states.length - 2; k >= 0; k--) {
    assert.ok(editor.undo(ed));
    assert.equal(JSON.stringify(ed.doc), states[k]);
  }
  for (let k = 1; k < states.length; k++) {
    assert.ok(editor.redo(ed));
    assert.equal(JSON.stringify(ed.doc), states[k]);
  }
  editor.undo(ed);
  editor.addObstacle(ed, 100, 100);
  assert.equal(editor.redo(ed), false);
  assert.equal(
    editor.edit(ed, () => {}),
    false,
    'an edit that changes nothing is not recorded',
  );
});

test(
  'problems are placed where they are: a point on no road, an obstacle off the road, an unreachable ' +
    'destination',
  () => {
  const ed = circuit();
  editor.addNode(ed, 2000, 2000);
  editor.addObstacle(ed, 400, 350);
  let r = edittrack.check(ed.doc);
  assert.deepEqual(
    r.problems.map((p) => [p.x, p.y, p.message]),
    [
      [2000, 2000, 'this point is on no road'],
      [400, 360, 'this obstacle is off the road'],
    ],
  );
  const open = editor.createEditor();
  const [a, b, c] = [
    [0, 0],
    [600, 0],
    [1200, 0],
  ].map(([x, y]) => editor.addNode(open, x, y));
  editor.connect(open, a, b, { oneway: true });
  editor.connect(open, c, b, { oneway: true });
  editor.setDestination(open, c);
  r = edittrack.check(open.doc);
  assert.equal(r.rd, null);
  assert.deepEqual(
    r.problems.map((p) => [p.x, p.y]),
    [[1200, 0]],
  );
  assert.match(r.problems[0].message, /cannot be reached from the start/);
  assert.match(edittrack.check(editor.emptyDoc()).problems[0].message, /^Draw a road/);
});

test('points snap to the grid and to nearby points; a segment is not drawn twice', () => {
  const ed = editor.createEditor();
  const a = editor.addNode(ed, 13, 27);
  const b = editor.addNode(ed, 9, 31);
  assert.equal(a, b);
  assert.deepEqual(ed.doc.nodes[0], { x: 20, y: 20 });
  const c = editor.addNode(ed, 400, 0);
  editor.connect(ed, a, c);
  assert.equal(editor.connect(ed, c, a), false);
  assert.equal(ed.doc.edges.length, 1);
});
