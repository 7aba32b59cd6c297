// The design state in and out: a new undo step for what was just drawn or
// chosen (shown at once, then recorded on the server), the view saved as the
// design's camera_state, and a state from the server (a design opened, undo,
// redo, a conflict) shown.
//
//   commit(page, 'Path stroke');            // page.state already holds the new state
//   viewChanged(page, true);                // a switch of stage or limb: saved at once
//   applyState(page, design.state, true);   // true: take its cameras, stage and limb too

import { LIMB_NAMES } from './context.js';
import { emptyState, rememberDesign } from './design.js';
import { defaultGlobalCamera, isGlobalCamera } from './global_camera.js';
import { defaultLocalCamera, isLocalCamera } from './local_camera.js';
import { track } from './page.js';
import { clearReference, restoreReference } from './reference_motion.js';
import { toast } from './toast.js';
import { refreshPanels, showState } from './views.js';

/** Show the new state at once and record it as an undo step. */
export function commit(page, label) {
  page.state = { ...page.state, camera_state: cameraState(page) };
  showState(page);
  track(page, page.design.step(label, page.state)).then((d) => {
    // A refused step leaves the server where it was: show that, not our guess.
    if (!d) applyState(page, page.design.design?.state ?? emptyState(page.state.mode), false);
  });
}

function cameraState({ ui, state }) {
  // A copy: the cameras in `ui` keep changing under a drag.
  return structuredClone({
    global: ui.globalCam, local: ui.localCam, stage: state.stage, limb: state.limb,
    target: ui.target, timeline: ui.timeline, interval: ui.interval,
  });
}

/** The view changed: `settled` for a switch (saved at once), not for each step of a drag. */
export function viewChanged(page, settled = false) {
  page.design.saveCamera(cameraState(page), settled ? 0 : undefined);
  refreshPanels(page);
}

/** Show a state from the server; `restoreView` also takes its cameras, stage and limb. */
export function applyState(page, next, restoreView) {
  const { ui } = page;
  const { stage, limb } = page.state;
  const state = { ...emptyState(next.mode), ...next, limbs: next.limbs ?? {} };
  page.state = state;
  const v = state.camera_state ?? {};
  if (restoreView) {
    ui.globalCam = isGlobalCamera(v.global) ? structuredClone(v.global) : defaultGlobalCamera();
    ui.localCam = isLocalCamera(v.local) ? structuredClone(v.local) : defaultLocalCamera();
    ui.target = ['body', ...Object.keys(LIMB_NAMES)].includes(v.target) ? v.target : 'body';
    ui.timeline = v.timeline === true;
    ui.interval = Number.isInteger(v.interval) ? v.interval : 10;
    if (v.stage === 'global' || v.stage === 'local') state.stage = v.stage;
    if (LIMB_NAMES[v.limb]) state.limb = v.limb;
  } else {
    state.stage = stage;
    state.limb = limb;
  }
  if (state.mode === 'one-stage' || !(state.global || state.sequence)) state.stage = 'global';
  showState(page);
}

/** The DesignStore's news: a design created, opened, stepped, renamed, undone, redone or in conflict. */
export function designChanged(page, d, why) {
  // A design just created holds the default state until its first step lands.
  rememberDesign(d.id, why === 'created' ? page.state.mode : d.state.mode);
  if (why === 'open') restoreReference(page, d);
  if (why === 'open' || why === 'conflict') applyState(page, d.state, true);
  else if (why === 'undo' || why === 'redo') {
    applyState(page, d.state, false);
    toast(why === 'undo' ? 'Undone' : 'Redone');
  }
  refreshPanels(page);
}

export function newDesign(page, mode) {
  page.design.close();
  rememberDesign(null, mode);
  applyState(page, emptyState(mode), true);
  clearReference(page);
}
