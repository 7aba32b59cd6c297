// The DualMotion page: makes the view's parts and wires the panels, the
// pointer and the dialogs to the modules that act on them. Everything the
// page holds is one object (page.js) that those modules take; what each
// concept does lives in its own module:
//
//   context.js         what is being drawn (stage, limb), its record and camera
//   shadow_layer.js    the 2-D layer: the context's stroke and shadows
//   strokes.js         a stroke: partial queries while drawn, the best match applied
//   queries.js         which query a stroke asks
//   search_status.js   "Searching…" beside the stroke when an answer is slow
//   choices.js         taking another shadow, a sequence's segment, hover previews
//   character.js       the character on show: motion, preview or rest pose
//   design_state.js    undo steps, the saved view, a state from the server shown
//   stages.js          switching stage and limb
//   camera_gestures.js orbit, pan and zoom of the stage's camera
//   reference_motion.js the reference BVH kept with the design
//   downloads.js       Save as BVH or glTF
//   balance_toggle.js  the design's Balance toggle
//   settings.js        toggles and small controls kept in this browser
//   pace_controls.js   the Timing control and the action-word box
//   follow.js          Follow stroke: the chosen motion bent onto the path as drawn
//   panels.js          toolbar, hint, caption and status line from the state
//   views.js           what shows the state, registered here for what changes it
//   frame_loop.js      drawing every animation frame
//   test_hook.js       window.dualmotion.state() for tests

import * as api from './api.js';
import { bindBalance } from './balance_toggle.js';
import { cameraGestures, resetView } from './camera_gestures.js';
import { motionCache, refreshMotion, showCharacter } from './character.js';
import { hover, selectSegment, tap } from './choices.js';
import { bindControls } from './control_panel.js';
import { DesignStore, emptyState, rememberDesign, requestedDesign } from './design.js';
import { applyState, designChanged, newDesign, viewChanged } from './design_state.js';
import { offerSave, save } from './downloads.js';
import { bindFollow } from './follow.js';
import { startFrameLoop } from './frame_loop.js';
import { LimbPath } from './limb_path.js';
import { bindLoadDialog, showLoadDialog } from './load_dialog.js';
import { withGlb } from './mannequin_view.js';
import { Overlay } from './overlay.js';
import { bindPaceControls } from './pace_controls.js';
import { $, createPage, track } from './page.js';
import { refreshUi } from './panels.js';
import { Player } from './player.js';
import { closeReference, loadReference } from './reference_motion.js';
import { ReferenceView } from './reference_view.js';
import { bindSaveDialog } from './save_dialog.js';
import { createScene } from './scene.js';
import { SearchStatus } from './search_status.js';
import { SegmentBar } from './segment_bar.js';
import { syncShadows } from './shadow_layer.js';
import { bindSetting } from './settings.js';
import { Shadows } from './shadows.js';
import { bindSignIn } from './sign_in.js';
import { setLimb, setStage } from './stages.js';
import { StrokeInput } from './stroke_input.js';
import { strokeHandlers } from './strokes.js';
import { installTestHook } from './test_hook.js';
import { Timeline } from './timeline.js';
import { initToasts, reporting, toastError } from './toast.js';
import { bindToolbar } from './toolbar.js';
import { refreshWith, showWith } from './views.js';

// What shows the state, for the modules that change it (views.js): shadows, then the character.
showWith(syncShadows, refreshMotion);
refreshWith(refreshUi);

const canvas = $('canvas');
const view = createScene(canvas);
const page = createPage({
  canvas,
  view,
  overlay: new Overlay(document.getElementById('overlay')),
  player: new Player(),
  shadows: new Shadows(),
  timeline: new Timeline(view.scene),
  limbPath: new LimbPath(view.scene),
  reference: new ReferenceView(view.scene, $('reference')),
  segmentBar: new SegmentBar($('segments'), (i) => reporting(selectSegment)(page, i), document.querySelector('.stages')),
  search: new SearchStatus($('searching')),
});
page.design = new DesignStore({
  changed: (d, why) => designChanged(page, d, why),
  error: toastError,
  saving: (on) => { page.ui.saving = on; refreshUi(page); },
});
page.motions = motionCache(page);
initToasts($('toasts'));
bindSignIn($('sign-in'));

// ---- the panels, the dialogs and the pointer ----

const { design, player, ui } = page;

bindToolbar(document, {
  undo: reporting(() => design.design?.can_undo && design.undo()),
  redo: reporting(() => design.design?.can_redo && design.redo()),
  load: reporting(() => showLoadDialog($('load-dialog'), design.id)),
  save: () => offerSave(page),
  saveGlb: reporting(() => save(page, 'glb')),
  tool: (tool) => { ui.tool = tool; refreshUi(page); },
  stage: (stage) => setStage(page, stage),
  limb: (limb) => setLimb(page, limb),
  togglePlay: () => player.toggle(),
  resetView: () => resetView(page),
});

bindControls(document.querySelector('.controls'), {
  togglePlay: () => player.toggle(),
  seek: (f) => player.seek(f),
  timeline: (on) => { ui.timeline = on; showCharacter(page); viewChanged(page, true); },
  interval: (k) => { ui.interval = k; showCharacter(page); viewChanged(page); },
  radius: (r) => { ui.localCam.distance = r; viewChanged(page); },
});

bindSaveDialog($('save-dialog'), {
  database: reporting(() => save(page, 'bvh')),
  target: reporting((file) => save(page, 'bvh', file)),
});

bindLoadDialog($('load-dialog'), {
  openDesign: reporting((id) => design.open(id)),
  newDesign: reporting((mode) => newDesign(page, mode)),
  reference: reporting((file) => loadReference(page, file)),
  rename: reporting((id, name) => (String(id) === String(design.id) ? design.rename(name) : api.renameDesign(id, name))),
});

$('reference-close').addEventListener('click', () => closeReference(page));
bindSetting('mannequin', (on) => page.character?.showMannequin(on));
bindPaceControls(page);
bindFollow(page);
bindBalance(page);

new StrokeInput(canvas, {
  mode: () => ui.tool,
  ...strokeHandlers(page),
  tap: (point) => tap(page, point),
  hover: (point) => hover(page, point),
  ...cameraGestures(page),
});

window.addEventListener('pagehide', () => design.flushCamera());
// Whatever slips past the handlers above still reaches the person, never only the console.
window.addEventListener('error', (e) => toastError(e.error ?? e.message));
window.addEventListener('unhandledrejection', (e) => toastError(e.reason));

installTestHook(page);

async function start() {
  const asked = requestedDesign();
  const mode = asked.mode === 'one-stage' ? 'one-stage' : 'two-stage';
  applyState(page, emptyState(mode), true);
  track(page, api.info()).then((i) => { page.fps = i.fps; page.windowSeconds = i.window_length / i.fps; refreshUi(page); }, toastError);
  track(page, api.restPose()).then((m) => { page.rest = withGlb(m, () => track(page, api.restPoseGlb())); showCharacter(page); }, toastError);
  if (asked.id && !(await design.open(asked.id))) newDesign(page, mode);
  if (!asked.id) rememberDesign(null, mode);
  refreshUi(page);
  startFrameLoop(page);
}

start();
