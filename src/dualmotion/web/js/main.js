// The DualMotion page: wires the view, the pointer, the queries and the
// design together. The design state (ARCHITECTURE.md, "HTTP API") is the
// single source of truth for what was drawn and chosen; `ui` holds the view
// (tool, cameras, timeline), saved as the design's camera_state.
//
// For tests and debugging, `window.dualmotion.state()` returns a read-only
// snapshot: stage, mode, limb, design id, shadows (count and on-screen
// polylines), chosen windows, which character is drawn (rest, motion or
// preview), frame, reference frames, pending requests and unsaved view
// changes (0 once every edit is acknowledged). Nothing else reads it.

import * as api from './api.js';
import { candidateText } from './candidate_label.js';
import { bindControls, renderControls } from './control_panel.js';
import { DesignStore, emptyState, rememberDesign, requestedDesign } from './design.js';
import { applyGlobalCamera, defaultGlobalCamera, isGlobalCamera, orbitGlobal, panGlobal, zoomGlobal } from './global_camera.js';
import { LimbPath } from './limb_path.js';
import { LiveQuery } from './live_query.js';
import { CharacterView, bindMannequinToggle, mannequinWanted, withGlb } from './mannequin_view.js';
import { bindLoadDialog, showLoadDialog } from './load_dialog.js';
import { applyLocalCamera, defaultLocalCamera, isLocalCamera, localPose, orbitLocal, zoomLocal } from './local_camera.js';
import { MotionCache, choiceOf, choiceWith, sequenceWith } from './motions.js';
import { Overlay } from './overlay.js';
import { Player } from './player.js';
import { ReferenceView } from './reference_view.js';
import { bindSaveDialog } from './save_dialog.js';
import { cameraJson, createScene } from './scene.js';
import { anchorPath } from './screen_path.js';
import { SegmentBar } from './segment_bar.js';
import {
  ONE_WINDOW_METRES, appliedKey, comOnScreen, designSegments, groundLength, junctionFrames, matchKey, segmentAtPoint,
  segmentMarks, startsAtEnd,
} from './sequence.js';
import { Shadows } from './shadows.js';
import { StrokeInput } from './stroke_input.js';
import { Timeline } from './timeline.js';
import { initToasts, toast, toastError } from './toast.js';
import { bindToolbar, renderToolbar } from './toolbar.js';

const LIMB_NAMES = { head: 'head', left_hand: 'left hand', right_hand: 'right hand', left_foot: 'left foot', right_foot: 'right foot' };
const QUERY_TIMES = 200; // the latest queries' times kept for the test hook

const $ = (id) => document.querySelector(`[data-testid="${id}"]`);
const canvas = $('canvas');
const overlay = new Overlay(document.getElementById('overlay'));
const view = createScene(canvas);
const player = new Player();
const shadows = new Shadows();
const timeline = new Timeline(view.scene);
const limbPath = new LimbPath(view.scene);
const reference = new ReferenceView(view.scene, $('reference'));
const segmentBar = new SegmentBar($('segments'), (i) => run(selectSegment)(i));
initToasts($('toasts'));

let state = emptyState();
const ui = {
  tool: 'draw',
  globalCam: defaultGlobalCamera(),
  localCam: defaultLocalCamera(),
  target: 'body', // one-stage mode: the path or a limb, all drawn in the global view
  timeline: false,
  interval: 10,
  hovered: -1,
  saving: false,
};
let motion = null; // DisplayMotion of the design's current choice
let rest = null; // DisplayMotion of one standing frame: the character before the first stroke
let preview = null; // DisplayMotion of a hovered candidate
let character = null;
let stroke = null; // the drawn stroke of the current context, anchored (see screen_path.js)
let session = null; // the stroke being drawn: { context, camera, points, live }
let refused = false; // the stroke being drawn cannot be matched here (said once, then ignored)
let pending = 0;
let fps = null; // the database's frame rate (/api/info), for the caption's seconds
const queryTimes = []; // { kind, partial, server, total } in ms: the engine's time and the page's wait

const design = new DesignStore({
  changed: designChanged,
  error: toastError,
  saving: (on) => { ui.saving = on; refreshUi(); },
});

function track(promise) {
  pending += 1;
  return promise.finally(() => { pending -= 1; });
}

// ---- what is being drawn: the context ----

function context() {
  if (state.mode === 'one-stage') return ui.target === 'body' ? { kind: 'global' } : { kind: 'one-stage-limb', limb: ui.target };
  return state.stage === 'local' ? { kind: 'local', limb: state.limb } : { kind: 'global' };
}

function record(c) {
  if (c.kind === 'global') return state.sequence ?? state.global;
  return (state.sequence ? state.sequence.limbs?.[c.limb] : state.limbs[c.limb]) ?? null;
}

/** What a context has applied, as the shadows know it (matchKey): a window, a sequence's segments,
 * or a limb's pieces over a sequence. */
function chosenKey(c) {
  if (c.kind === 'global') return appliedKey(state);
  const r = record(c);
  return !r ? null : state.sequence ? JSON.stringify(r.pieces) : r.window;
}
// A query's matches: windows, or sequences of segments.
const found = (result) => result.matches ?? result.sequences;
const onGround = (c) => c.kind === 'global';
// Global shadows stay on the ground as the camera moves, a limb's on its 3-D path (body frame or world).
const anchoring = (c) => ({ onGround: onGround(c), along3d: c.kind !== 'global' });

/** The camera the server gets for a context: what the main view renders with right now. */
function contextCamera(c) {
  // Sized and posed from the view state now, not as the last animation frame left them: before
  // the first frame (a reload opening a design) the camera is still 1 x 1 and unposed.
  view.resize();
  if (c.kind !== 'local') applyGlobalCamera(ui.globalCam, view.camera);
  const inverse = c.kind === 'local' ? localPose(ui.localCam).invert() : view.camera.matrixWorldInverse;
  return cameraJson(view.camera, inverse, view.size);
}

function syncShadows() {
  const c = context();
  const r = record(c);
  ui.hovered = -1;
  preview = null;
  if (r) {
    shadows.set(r.matches, r.camera, anchoring(c));
    stroke = anchorPath(r.stroke, r.camera, { onGround: onGround(c) });
  } else {
    shadows.clear();
    stroke = null;
  }
}

// ---- motions ----

const motions = new MotionCache((choice) => (choice.segments
  ? track(api.composeSequence(choice)).then((m) => withGlb(m, () => track(api.exportSequenceGlb(choice))))
  : track(api.compose(choice)).then((m) => withGlb(m, () => track(api.exportGlb(choice))))));

/** The design's motion when it is the applied sequence's (not one still being replaced), else null. */
function sequenceMotion() {
  const segments = state.sequence?.segments;
  if (!segments || !motion) return null;
  return motion.frames === segments.reduce((n, s) => n + s.stop - s.start, 0) ? motion : null;
}

let motionToken = 0;

function refreshMotion() {
  const choice = choiceOf(state);
  const token = ++motionToken;
  if (!choice) {
    motion = null;
    showCharacter();
    return Promise.resolve();
  }
  return motions.get(choice).then((m) => {
    if (token !== motionToken) return;
    motion = m;
    showCharacter();
  }, toastError);
}

function showCharacter() {
  const m = preview ?? motion;
  const shown = m ?? rest; // standing still where the first stroke should start
  if (character?.motion !== shown) {
    character?.dispose();
    character = null;
    if (shown) {
      character = new CharacterView(shown, { color: preview ? 0x7b8bb0 : 0x4c5d7a, mannequin: mannequinWanted(), error: toastError });
      view.scene.add(character.object);
    }
  }
  if (m) player.load(m.frames, m.fps);
  else player.load(0, 30);
  // A sequence's junctions: the shown candidate's, or the design's.
  const segments = m === preview ? shadows.matches[ui.hovered]?.segments : state.sequence?.segments;
  if (m && ui.timeline) timeline.show(m, ui.interval, segments ? junctionFrames(segments) : []);
  else timeline.hide();
  const c = context();
  if (m && c.kind !== 'global') limbPath.show(m, c.limb, c.kind === 'local');
  else limbPath.hide();
  // No stage change here: the stage follows the design (applyState), and a motion
  // still loading (the rest pose can arrive first) must not throw the local stage away.
  refreshUi();
}

// ---- strokes and choices ----

function startStroke(first) {
  const c = context();
  if (c.kind !== 'global' && !motion) {
    toast('Draw where the character should go first.');
    return null;
  }
  const camera = contextCamera(c);
  const extending = extendable(c, camera, first);
  const send = (points, partial, signal) => track(query(c, points, camera, partial, signal, extending));
  const live = new LiveQuery(send, {
    partial: (result) => result && shadows.set(found(result), camera, anchoring(c)),
    error: toastError,
  });
  ui.hovered = -1;
  preview = null;
  shadows.clear();
  stroke = null;
  return { context: c, camera, points: [], live, extending };
}

/** The segments a path stroke starting at `first` goes on from (it starts at the character's
 * last position), or null for a new path. */
function extendable(c, camera, first) {
  if (c.kind !== 'global' || state.mode !== 'two-stage' || !motion || preview) return null;
  if (!startsAtEnd(comOnScreen(motion, camera), first)) return null;
  return designSegments(state, motion.frames);
}

/** A limb's candidates are judged as they will move once grafted onto the current design; a path
 * longer than one window covers is matched by sequences of segments (two-stage), a path drawn on
 * from the character's last position by sequences going on from there. */
function query(c, points, camera, partial, signal, extending) {
  if (c.kind === 'global') {
    if (extending) return timed('extend', partial, api.queryExtend({ segments: extending, points, camera, partial, signal }));
    if (state.mode === 'two-stage' && groundLength(points, camera) > ONE_WINDOW_METRES) {
      return timed('sequence', partial, api.querySequence({ points, camera, partial, signal }));
    }
    return timed('global', partial, api.queryGlobal({ points, camera, partial, signal }));
  }
  const design = choiceOf(state);
  if (c.kind === 'local' && state.sequence) {
    // A limb over a sequence is matched once the stroke is whole (the engine has no partial match).
    if (partial) return Promise.resolve(null);
    return timed('limb-sequence', false, api.queryLimbSequence({ limb: c.limb, points, camera, design }));
  }
  if (c.kind === 'local') return timed('local', partial, api.queryLocal({ limb: c.limb, points, camera, design, partial, signal }));
  return timed('one-stage-limb', partial, api.queryOneStageLimb({ limb: c.limb, points, camera, design, partial, signal }));
}

/** Keep how long a query took, on the server and for the page, for the test hook. */
function timed(kind, partial, request) {
  const start = performance.now();
  return request.then((result) => {
    queryTimes.push({ kind, partial, server: result.elapsed_ms, total: performance.now() - start });
    if (queryTimes.length > QUERY_TIMES) queryTimes.shift();
    return result;
  });
}

async function endStroke(points) {
  const s = session;
  session = null;
  if (!s) return;
  let result;
  try {
    result = await s.live.finish(points);
  } catch (e) {
    toastError(e);
    syncShadows();
    return;
  }
  if (!result) return;
  const matches = found(result);
  if (!matches.length) {
    toast('No motion matches that stroke. Try a longer, simpler one.');
    syncShadows();
    return;
  }
  const best = matches[0];
  if (best.limb) {
    const limb = { pieces: best.limbs[best.limb], stroke: points, camera: s.camera, matches };
    state = { ...state, sequence: { ...state.sequence, limbs: { ...state.sequence.limbs, [best.limb]: limb } } };
    commit(`${LIMB_NAMES[best.limb]} stroke`);
    return;
  }
  if (best.segments) {
    // Limbs stay on: a window design's as a piece each from the first frame.
    const sequence = { ...sequenceWith(state, best.segments), stroke: points, camera: s.camera, matches, segment: null };
    state = { ...state, global: null, limbs: {}, sequence };
    commit(s.extending ? 'Extend the path' : 'Path stroke');
    return;
  }
  const entry = { window: best.window, stroke: points, camera: s.camera, matches };
  if (s.context.kind === 'global' && Object.keys(state.sequence?.limbs ?? {}).length) {
    toast('The limbs over the long path were left out: a path of one window takes limbs of one window.');
  }
  if (s.context.kind === 'global') state = { ...state, sequence: null, global: { ...entry, placement: best.placement } };
  else state = { ...state, limbs: { ...state.limbs, [s.context.limb]: entry } };
  commit(s.context.kind === 'global' ? 'Path stroke' : `${LIMB_NAMES[s.context.limb]} stroke`);
}

function choose(i) {
  const c = context();
  const r = record(c);
  const match = shadows.matches[i];
  if (!r || !match || matchKey(match) === chosenKey(c)) return;
  if (match.limb) state = { ...state, sequence: { ...state.sequence, limbs: { ...state.sequence.limbs, [c.limb]: { ...r, pieces: match.limbs[c.limb] } } } };
  else if (match.segments) state = { ...state, sequence: sequenceWith(state, match.segments) };
  else if (c.kind === 'global') state = { ...state, global: { ...r, window: match.window, placement: match.placement } };
  else state = { ...state, limbs: { ...state.limbs, [c.limb]: { ...r, window: match.window } } };
  commit(`Choose ${c.kind === 'global' ? 'path' : LIMB_NAMES[c.limb]} candidate ${i + 1}`);
}

/** The segment of the applied sequence a tap on its path selects, and how near it passed, or null. */
function segmentTapped(point) {
  const m = sequenceMotion();
  if (!m || context().kind !== 'global') return null;
  return segmentAtPoint(state.sequence.segments, comOnScreen(m, contextCamera(context())), point);
}

/** A tap: on another shadow, take it; on the applied sequence's path (or its own shadow), select that segment. */
function tap(point) {
  const near = shadows.nearest(point);
  const segment = segmentTapped(point);
  const onApplied = near.index >= 0 && matchKey(shadows.matches[near.index]) === chosenKey(context());
  if (segment && (near.index < 0 || onApplied || segment.distance <= near.distance)) run(selectSegment)(segment.index);
  else if (near.index >= 0) choose(near.index);
}

/** Offer other motions for segment `i` of the applied sequence alone, the others kept: its shadows. */
async function selectSegment(i) {
  const r = state.sequence;
  if (!r) return;
  // The stroke's camera, so the new shadows' pixels mean what the stroke's do.
  const result = await track(timed('segment', false, api.querySegment({ segments: r.segments, index: i, camera: r.camera })));
  if (state.sequence !== r) return; // changed meanwhile: this answer is about another design
  if (!result.sequences.length) {
    toast(`No other motion fits segment ${i + 1}.`);
    return;
  }
  state = { ...state, sequence: { ...r, matches: result.sequences, segment: i } };
  commit(`Other motions for segment ${i + 1}`);
}

/** Show the new state at once and record it as an undo step. */
function commit(label) {
  state = { ...state, camera_state: cameraState() };
  syncShadows();
  refreshMotion();
  track(design.step(label, state)).then((d) => {
    // A refused step leaves the server where it was: show that, not our guess.
    if (!d) applyState(design.design?.state ?? emptyState(state.mode), false);
  });
}

function hover(point) {
  const i = point && !session ? shadows.hit(point) : -1;
  if (i === ui.hovered) return;
  ui.hovered = i;
  refreshUi();
  const match = shadows.matches[i];
  if (!match || matchKey(match) === chosenKey(context())) {
    preview = null;
    showCharacter();
    return;
  }
  motions.get(choiceWith(state, context(), match)).then((m) => {
    if (ui.hovered !== i) return;
    preview = m;
    showCharacter();
  }, toastError);
}

// ---- design state in and out ----

function cameraState() {
  // A copy: the cameras in `ui` keep changing under a drag.
  return structuredClone({
    global: ui.globalCam, local: ui.localCam, stage: state.stage, limb: state.limb,
    target: ui.target, timeline: ui.timeline, interval: ui.interval,
  });
}

/** The view changed: `settled` for a switch (saved at once), not for each step of a drag. */
function viewChanged(settled = false) {
  design.saveCamera(cameraState(), settled ? 0 : undefined);
  refreshUi();
}

/** Show a state from the server; `restoreView` also takes its cameras, stage and limb. */
function applyState(next, restoreView) {
  const { stage, limb } = state;
  state = { ...emptyState(next.mode), ...next, limbs: next.limbs ?? {} };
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
  syncShadows();
  refreshMotion();
}

function designChanged(d, why) {
  // A design just created holds the default state until its first step lands.
  rememberDesign(d.id, why === 'created' ? state.mode : d.state.mode);
  if (why === 'open') restoreReference(d.id);
  if (why === 'open' || why === 'conflict') applyState(d.state, true);
  else if (why === 'undo' || why === 'redo') {
    applyState(d.state, false);
    toast(why === 'undo' ? 'Undone' : 'Redone');
  }
  refreshUi();
}

function newDesign(mode) {
  design.close();
  rememberDesign(null, mode);
  applyState(emptyState(mode), true);
  clearReference();
}

// ---- actions of the panels ----

function setStage(stage) {
  if (stage === state.stage) return;
  if (stage === 'local' && state.mode === 'one-stage') {
    toast('One-stage mode draws every stroke in the global view: choose a limb instead.');
    return;
  }
  if (stage === 'local' && !motion) {
    toast('Draw where the character should go first; then refine a limb here.');
    return;
  }
  state.stage = stage;
  syncShadows();
  showCharacter();
  viewChanged(true);
}

function setLimb(limb) {
  if (state.mode === 'one-stage') {
    ui.target = limb;
  } else if (limb === 'body') {
    setStage('global');
    return;
  } else {
    state.limb = limb;
    if (state.stage !== 'local') {
      setStage('local');
      return;
    }
  }
  syncShadows();
  showCharacter();
  viewChanged(true);
}

/** Save as BVH: a dialog offers the database's skeleton or one of the user's (a BVH file to retarget onto). */
function offerSave() {
  if (!design.id) toast('Nothing to save yet: draw where the character should go.');
  else $('save-dialog').showModal();
}

async function save(format = 'bvh', target = null) {
  if (!design.id) {
    toast('Nothing to save yet: draw where the character should go.');
    return;
  }
  await design.flushCamera();
  await design.queue;
  const response = await track(target ? api.exportOnto(design.id, target) : fetch(api.exportUrl(design.id, format)));
  if (!response.ok) {
    let message = `Export failed (${response.status})`;
    try { message = (await response.json()).detail; } catch { /* keep the status */ }
    throw new Error(message);
  }
  const name = /filename="([^"]+)"/.exec(response.headers.get('Content-Disposition') ?? '')?.[1] ?? `dualmotion.${format}`;
  const link = document.createElement('a');
  link.href = URL.createObjectURL(await response.blob());
  link.download = name;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(link.href), 10_000);
  toast(`Saved ${name}; the design stays in your list.`);
}

// ---- the reference motion, kept with the design ----

let referenceToken = 0; // a newer load, close or design wins over an answer still on its way

/** Where the reference stands: beside the character's start. */
function besideCharacter() {
  const [x, , z] = (state.global ?? state.sequence?.segments[0])?.placement.translation ?? [0, 0, 0];
  return [x + 1.5, 0, z];
}

function clearReference() {
  referenceToken += 1;
  reference.clear();
}

async function loadReference(file) {
  const token = ++referenceToken;
  const m = await design.setReference(file, state.mode); // null: refused, and already said so
  if (!m || token !== referenceToken) return;
  reference.load(m, besideCharacter());
  toast(`Reference: ${file.name}`);
}

function restoreReference(id) {
  clearReference();
  const token = referenceToken;
  track(api.getReference(id)).then((m) => {
    if (token === referenceToken) reference.load(m, besideCharacter());
  }, (e) => {
    if (e.status !== 404) toastError(e); // 404: the design has no reference
  });
}

function closeReference() {
  clearReference();
  design.removeReference();
}

const run = (action) => (...args) => Promise.resolve().then(() => action(...args)).catch(toastError);

bindToolbar(document, {
  undo: run(() => design.design?.can_undo && design.undo()),
  redo: run(() => design.design?.can_redo && design.redo()),
  load: run(() => showLoadDialog($('load-dialog'), design.id)),
  save: offerSave,
  saveGlb: run(() => save('glb')),
  tool: (tool) => { ui.tool = tool; refreshUi(); },
  stage: setStage,
  limb: setLimb,
  togglePlay: () => player.toggle(),
});

bindControls(document.querySelector('.controls'), {
  togglePlay: () => player.toggle(),
  seek: (f) => player.seek(f),
  timeline: (on) => { ui.timeline = on; showCharacter(); viewChanged(true); },
  interval: (k) => { ui.interval = k; showCharacter(); viewChanged(); },
  radius: (r) => { ui.localCam.distance = r; viewChanged(); },
});

bindSaveDialog($('save-dialog'), {
  database: run(() => save('bvh')),
  target: run((file) => save('bvh', file)),
});

bindLoadDialog($('load-dialog'), {
  openDesign: run((id) => design.open(id)),
  newDesign: run(newDesign),
  reference: run(loadReference),
});

$('reference-close').addEventListener('click', closeReference);
bindMannequinToggle($('mannequin'), (on) => character?.showMannequin(on));

new StrokeInput(canvas, {
  mode: () => ui.tool,
  strokeMove: (points) => {
    if (refused) return;
    if (!session) {
      session = startStroke(points[0]);
      refused = !session;
      if (refused) return;
      refreshUi();
    }
    session.points = points;
    session.live.update(points);
  },
  strokeEnd: (points) => {
    refused = false;
    endStroke(points.slice());
  },
  strokeCancel: () => {
    refused = false;
    if (!session) return;
    session.live.cancel();
    session = null;
    syncShadows();
  },
  tap,
  hover: (point) => hover(point),
  orbit: (dx, dy) => {
    if (state.stage === 'local') orbitLocal(ui.localCam, dx, dy);
    else orbitGlobal(ui.globalCam, dx, dy);
    viewChanged();
  },
  pan: (dx, dy) => {
    // The local camera looks at the centre of mass by definition: there a pan turns it around the body.
    if (state.stage === 'local') orbitLocal(ui.localCam, dx, dy);
    else panGlobal(ui.globalCam, dx, dy, view.camera.fov, view.size.height);
    viewChanged();
  },
  zoom: (factor) => {
    if (state.stage === 'local') zoomLocal(ui.localCam, factor);
    else zoomGlobal(ui.globalCam, factor);
    viewChanged();
  },
});

window.addEventListener('pagehide', () => design.flushCamera());
// Whatever slips past the handlers above still reaches the person, never only the console.
window.addEventListener('error', (e) => toastError(e.error ?? e.message));
window.addEventListener('unhandledrejection', (e) => toastError(e.reason));

// ---- drawing every frame ----

function hintText() {
  if (session) return '';
  const c = context();
  if (record(c)) return '';
  if (c.kind === 'global') return 'Draw where the character should go';
  if (!motion) return 'Choose Path and draw where the character should go first';
  if (c.kind === 'local' && state.sequence) return `Draw how the ${LIMB_NAMES[c.limb]} should move around the body, over the whole motion`;
  if (c.kind === 'local') return `Draw how the ${LIMB_NAMES[c.limb]} should move around the body`;
  return `Draw the ${LIMB_NAMES[c.limb]}'s path on the moving character`;
}

function refreshUi() {
  const c = context();
  renderToolbar(document, {
    tool: ui.tool, stage: state.stage, mode: state.mode,
    target: state.mode === 'one-stage' ? ui.target : state.limb,
    canUndo: !!design.design?.can_undo, canRedo: !!design.design?.can_redo,
    canSave: !!design.id && !!(state.global || state.sequence), canLocal: !!motion, overShadow: ui.hovered >= 0,
  });
  const hint = $('hint');
  hint.textContent = hintText();
  hint.hidden = !hint.textContent;
  const caption = $('candidate');
  caption.textContent = session ? '' : candidateText(shadows.matches, ui.hovered, chosenKey(c), fps);
  caption.hidden = !caption.textContent;
  const where = c.kind === 'global' ? 'Global stage' : c.kind === 'local' ? `Local stage · ${LIMB_NAMES[c.limb]}` : `One-stage · ${LIMB_NAMES[c.limb]}`;
  const saved = !design.id ? 'not saved yet' : ui.saving ? 'saving…' : 'saved';
  $('status').textContent = `${design.design?.name ?? 'New design'} · ${saved} · ${where}`;
}

let lastTime = performance.now();

function animate(now) {
  requestAnimationFrame(animate); // first: one failing frame must not stop the view
  const dt = Math.min(0.1, (now - lastTime) / 1000);
  lastTime = now;
  view.resize();
  player.tick(dt);
  const m = preview ?? motion;
  const f = player.frame;
  character?.setFrame(f);
  if (state.stage === 'local' && m) applyLocalCamera(ui.localCam, view.camera, m.com[f], m.heading[f]);
  else applyGlobalCamera(ui.globalCam, view.camera);
  limbPath.update(f);
  reference.update(dt, player.playing);
  view.render();
  if (reference.motion) view.renderInset(reference.rect(canvas), reference.camera);
  const c = context();
  const camera = contextCamera(c);
  const sequence = c.kind === 'global' && !preview ? sequenceMotion() : null;
  overlay.draw(view.size, view.renderer.getPixelRatio(), camera, {
    shadows, chosen: session ? null : chosenKey(c), hovered: ui.hovered, live: session?.points, stroke,
    marks: sequence && segmentMarks(state.sequence.segments, comOnScreen(sequence, camera), state.sequence.segment),
  });
  segmentBar.render(c.kind === 'global' ? state.sequence?.segments ?? null : null, state.sequence?.segment ?? null, f);
  renderControls(document.querySelector('.controls'), {
    playing: player.playing, frame: f, frames: player.frames, timeline: ui.timeline,
    interval: ui.interval, radius: ui.localCam.distance, stage: state.stage,
  });
}

// ---- the test hook (read-only) ----

window.dualmotion = Object.freeze({
  state: () => {
    const c = context();
    return structuredClone({
      mode: state.mode, stage: state.stage, limb: state.limb, target: ui.target, tool: ui.tool,
      context: c.kind, design: design.id, revision: design.design?.revision ?? null,
      canUndo: !!design.design?.can_undo, canRedo: !!design.design?.can_redo,
      shadows: shadows.count, shadowWindows: shadows.matches.map(matchKey),
      shadowKind: !shadows.count ? null : shadows.matches[0].segments ? 'sequence' : 'window',
      shadowPaths: shadows.screen, hovered: ui.hovered, limbPath: limbPath.onScreen(contextCamera(c)),
      previewing: preview && character?.motion === preview ? shadows.matches[ui.hovered]?.window ?? null : null,
      sequence: !state.sequence ? null : {
        segments: state.sequence.segments, segment: state.sequence.segment, junctions: junctionFrames(state.sequence.segments),
        key: appliedKey(state), path: sequenceMotion() && comOnScreen(sequenceMotion(), contextCamera(c)),
        limbs: Object.fromEntries(Object.entries(state.sequence.limbs ?? {}).map(([l, r]) => [l, r.pieces])),
      },
      queryTimes,
      chosen: { global: state.global?.window ?? null, limbs: Object.fromEntries(Object.entries(state.limbs).map(([l, r]) => [l, r.window])) },
      placement: state.global?.placement ?? null,
      frame: player.frame, frames: player.frames, playing: player.playing,
      character: !character ? null : character.motion === rest ? 'rest' : character.motion === preview ? 'preview' : 'motion',
      mannequin: !!character?.showingMannequin,
      timelineGhosts: timeline.count, timelineJunctions: timeline.junctionCount, reference: reference.motion ? reference.motion.frames : 0,
      pending: pending + design.busy + (design.cameraState ? 1 : 0), drawing: !!session, hint: $('hint').hidden ? '' : $('hint').textContent,
      camera: contextCamera(c), canvas: { width: view.size.width, height: view.size.height },
    });
  },
});

async function start() {
  const asked = requestedDesign();
  const mode = asked.mode === 'one-stage' ? 'one-stage' : 'two-stage';
  applyState(emptyState(mode), true);
  track(api.info()).then((i) => { fps = i.fps; refreshUi(); }, toastError);
  track(api.restPose()).then((m) => { rest = withGlb(m, () => track(api.restPoseGlb())); showCharacter(); }, toastError);
  if (asked.id && !(await design.open(asked.id))) newDesign(mode);
  if (!asked.id) rememberDesign(null, mode);
  refreshUi();
  requestAnimationFrame(animate);
}

start();
