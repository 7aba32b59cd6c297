// What is being drawn: the context (the body's path, or a limb in the local
// stage or in the one-stage view), what the design has recorded for it, and
// the camera the server gets for it.
//
//   const c = context(page);         // { kind: 'global' } | { kind: 'local', limb } | { kind: 'one-stage-limb', limb }
//   const r = record(page, c);       // its stroke, camera and matches, or null
//   const camera = contextCamera(page, c);

import { applyGlobalCamera } from './global_camera.js';
import { localPose } from './local_camera.js';
import { cameraJson } from './scene.js';
import { appliedKey } from './sequence.js';

export const LIMB_NAMES = { head: 'head', left_hand: 'left hand', right_hand: 'right hand', left_foot: 'left foot', right_foot: 'right foot' };

export function context({ state, ui }) {
  if (state.mode === 'one-stage') return ui.target === 'body' ? { kind: 'global' } : { kind: 'one-stage-limb', limb: ui.target };
  return state.stage === 'local' ? { kind: 'local', limb: state.limb } : { kind: 'global' };
}

export function record({ state }, c) {
  if (c.kind === 'global') return state.sequence ?? state.global;
  return (state.sequence ? state.sequence.limbs?.[c.limb] : state.limbs[c.limb]) ?? null;
}

/** What a context has applied, as the shadows know it (matchKey): a window, a sequence's segments,
 * or a limb's pieces over a sequence. */
export function chosenKey(page, c) {
  if (c.kind === 'global') return appliedKey(page.state);
  const r = record(page, c);
  return !r ? null : page.state.sequence ? JSON.stringify(r.pieces) : r.window;
}

// A query's matches: windows, or sequences of segments.
export const found = (result) => result.matches ?? result.sequences;
// Global strokes and shadows stay on the ground as the camera moves, a limb's shadows on their
// 3-D paths (body frame or world).
export const anchoring = (c) => ({ onGround: c.kind === 'global', along3d: c.kind !== 'global' });

/** The camera the server gets for a context: what the main view renders with right now. */
export function contextCamera({ view, ui }, c) {
  // Sized and posed from the view state now, not as the last animation frame left them: before
  // the first frame (a reload opening a design) the camera is still 1 x 1 and unposed.
  view.resize();
  if (c.kind !== 'local') applyGlobalCamera(ui.globalCam, view.camera);
  const inverse = c.kind === 'local' ? localPose(ui.localCam).invert() : view.camera.matrixWorldInverse;
  return cameraJson(view.camera, inverse, view.size);
}
