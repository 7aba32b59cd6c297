// The character on show: the design's motion, a hovered candidate's
// (preview) or, before the first stroke, the rest pose; with the timeline's
// ghosts and the limb's path that go with it. Motions are composed by the
// server once per choice (MotionCache) and played by the page's player.
//
//   page.motions = motionCache(page);
//   await refreshMotion(page);   // fetch the design's motion, then show it
//   showCharacter(page);         // show what page.preview / page.motion / page.rest say

import * as api from './api.js';
import { context } from './context.js';
import { followedChoice } from './follow.js';
import { CharacterView, withGlb } from './mannequin_view.js';
import { MotionCache } from './motions.js';
import { track } from './page.js';
import { junctionFrames } from './sequence.js';
import { setting } from './settings.js';
import { toastError } from './toast.js';
import { refreshPanels } from './views.js';

/** Composed motions (a window design's or a sequence's), each with where its .glb comes from. */
export function motionCache(page) {
  return new MotionCache((choice) => (choice.segments
    ? track(page, api.composeSequence(choice)).then((m) => withGlb(m, () => track(page, api.exportSequenceGlb(choice))))
    : track(page, api.compose(choice)).then((m) => withGlb(m, () => track(page, api.exportGlb(choice))))));
}

/** The design's motion when it is the applied sequence's (not one still being replaced), else null. */
export function sequenceMotion({ state, motion }) {
  const segments = state.sequence?.segments;
  if (!segments || !motion) return null;
  return motion.frames === segments.reduce((n, s) => n + s.stop - s.start, 0) ? motion : null;
}

let motionToken = 0; // a newer choice wins over a motion still on its way

export function refreshMotion(page) {
  const choice = followedChoice(page.state);
  const token = ++motionToken;
  if (!choice) {
    page.motion = null;
    showCharacter(page);
    return Promise.resolve();
  }
  return page.motions.get(choice).then((m) => {
    if (token !== motionToken) return;
    page.motion = m;
    showCharacter(page);
  }, toastError);
}

export function showCharacter(page) {
  const { ui, player, timeline, limbPath } = page;
  const m = page.preview ?? page.motion;
  const shown = m ?? page.rest; // standing still where the first stroke should start
  if (page.character?.motion !== shown) {
    page.character?.dispose();
    page.character = null;
    if (shown) {
      page.character = new CharacterView(shown, { color: page.preview ? 0x7b8bb0 : 0x4c5d7a, mannequin: setting('mannequin'), error: toastError });
      page.view.scene.add(page.character.object);
    }
  }
  if (m) player.load(m.frames, m.fps);
  else player.load(0, 30);
  // A sequence's junctions: the shown candidate's, or the design's.
  const segments = m === page.preview ? page.shadows.matches[ui.hovered]?.segments : page.state.sequence?.segments;
  if (m && ui.timeline) timeline.show(m, ui.interval, segments ? junctionFrames(segments) : []);
  else timeline.hide();
  const c = context(page);
  if (m && c.kind !== 'global') limbPath.show(m, c.limb, c.kind === 'local');
  else limbPath.hide();
  // No stage change here: the stage follows the design (applyState), and a motion
  // still loading (the rest pose can arrive first) must not throw the local stage away.
  refreshPanels(page);
}
