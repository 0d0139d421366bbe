/* controls.js — a person's controls: the key *state* (arrow keys or WASD) and its mapping to a
 * car's two controls (a, θ ∈ [−1, 1]). The network's controls come from network.js, traffic
 * keeps its lane in traffic.js. The keyboard listener itself is attached by page/input.js, so
 * this file stays DOM-free and runs under node --test. Must not import anything.
 *
 * Conventions: a = +1 full throttle, −1 full brake / reverse; θ = +1 full left, −1 full right
 * (the classic course turns left by increasing the heading angle).
 */
(typeof module === 'object' ? require('./define.js')(module) : define)('controls', [], function () {
  'use strict';

  const KEY_BINDINGS = Object.freeze({
    ArrowUp: 'forward',
    KeyW: 'forward',
    ArrowDown: 'reverse',
    KeyS: 'reverse',
    ArrowLeft: 'left',
    KeyA: 'left',
    ArrowRight: 'right',
    KeyD: 'right',
  });

  function createKeyState() {
    return { forward: false, reverse: false, left: false, right: false };
  }

  /** Records a key press or release (by KeyboardEvent.code); returns true when the key is bound. */
  function setKey(state, code, down) {
    const k = KEY_BINDINGS[code];
    if (!k) return false;
    state[k] = !!down;
    return true;
  }

  /** Writes the controls of a key state into out[o], out[o + 1]. */
  function keysToControls(state, out, o) {
    out[o] = (state.forward ? 1 : 0) - (state.reverse ? 1 : 0);
    out[o + 1] = (state.left ? 1 : 0) - (state.right ? 1 : 0);
  }

  return { KEY_BINDINGS, createKeyState, setKey, keysToControls };
});
