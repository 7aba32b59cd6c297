// A stroke from pen-down to pen-up: partial queries while it is drawn (the
// shadows follow the pen), the full query when it ends, and the best match
// applied as a new undo step: the body's path (a window or a sequence of
// segments), a limb's window, or a limb's pieces over a sequence. Each query
// carries the points' times and the stage's words as the Timing control and
// the word box say (pace_controls.js), and the step keeps the times.
//
//   new StrokeInput(canvas, { ...strokeHandlers(page), ... });

import { LIMB_NAMES, anchoring, context, contextCamera, found } from './context.js';
import { commit } from './design_state.js';
import { extendedStroke, followFor } from './follow.js';
import { LiveQuery } from './live_query.js';
import { bodyOf, sequenceWith } from './motions.js';
import { track } from './page.js';
import { strokeTimes } from './pace_controls.js';
import { query } from './queries.js';
import { refreshUi } from './panels.js';
import { anchorPath } from './screen_path.js';
import { comOnScreen, designSegments, startsAtEnd } from './sequence.js';
import { syncShadows } from './shadow_layer.js';
import { toast, toastError } from './toast.js';

/** The StrokeInput callbacks for drawing. */
export function strokeHandlers(page) {
  return {
    strokeMove: (points, times) => {
      if (page.refused) return;
      if (!page.session) {
        page.session = startStroke(page, points[0]);
        page.refused = !page.session;
        if (page.refused) return;
        refreshUi(page);
      }
      page.session.points = points;
      page.session.times = times;
      page.session.live.update(points);
    },
    strokeEnd: (points, times) => {
      page.refused = false;
      if (page.session) page.session.times = times.slice();
      endStroke(page, points.slice());
    },
    strokeCancel: () => {
      page.refused = false;
      if (!page.session) return;
      page.session.live.cancel();
      page.session = null;
      syncShadows(page);
    },
  };
}

function startStroke(page, first) {
  const c = context(page);
  if (c.kind !== 'global' && !page.motion) {
    toast('Draw where the character should go first.');
    return null;
  }
  const camera = contextCamera(page, c);
  const extending = extendable(page, c, camera, first);
  const session = { context: c, camera, points: [], times: [], extending };
  // The points sent are a prefix of the stroke's: their times are the first as many.
  const send = (points, partial, signal) => track(page, query(page, c, points, session.times.slice(0, points.length),
    camera, partial, signal, extending));
  session.live = new LiveQuery(send, {
    partial: (result) => result && page.shadows.set(found(result), camera, anchoring(c)),
    error: toastError,
  });
  page.ui.hovered = -1;
  page.preview = null;
  page.shadows.clear();
  page.stroke = null;
  return session;
}

/** The segments a path stroke starting at `first` goes on from (it starts at the character's
 * last position), or null for a new path. */
function extendable(page, c, camera, first) {
  const { state, motion } = page;
  if (c.kind !== 'global' || state.mode !== 'two-stage' || !motion || page.preview) return null;
  if (!startsAtEnd(comOnScreen(motion, camera), first)) return null;
  return designSegments(state, motion.frames);
}

async function endStroke(page, points) {
  const s = page.session;
  page.session = null;
  if (!s) return;
  // The stroke stays on screen while its answer is on its way ("Searching…" beside it when slow).
  page.stroke = anchorPath(points, s.camera, { onGround: anchoring(s.context).onGround });
  let result;
  try {
    result = await s.live.finish(points);
  } catch (e) {
    toastError(e);
    syncShadows(page);
    return;
  }
  if (!result) return;
  const matches = found(result);
  if (!matches.length) {
    toast('No motion matches that stroke. Try a longer, simpler one.');
    syncShadows(page);
    return;
  }
  const { state } = page;
  const best = matches[0];
  const times = strokeTimes(s.times);
  if (best.limb) {
    const limb = { pieces: best.limbs[best.limb], stroke: points, ...times, camera: s.camera, matches };
    page.state = { ...state, sequence: { ...state.sequence, limbs: { ...state.sequence.limbs, [best.limb]: limb } } };
    commit(page, `${LIMB_NAMES[best.limb]} stroke`);
    return;
  }
  if (best.segments) {
    // Limbs stay on: a window design's as a piece each from the first frame.
    const path = s.extending ? extendedStroke(state.sequence ?? state.global, points, times.times, s.camera)
      : { stroke: points, times: times.times };
    const sequence = { ...sequenceWith(state, best.segments), ...path, camera: s.camera, matches, segment: null };
    page.state = { ...state, global: null, limbs: {}, sequence, follow: followFor(state) };
    commit(page, s.extending ? 'Extend the path' : 'Path stroke');
    const kept = Object.keys(sequence.limbs);
    if (kept.length) toast(`Kept the ${kept.map((l) => LIMB_NAMES[l]).join(' and ')} on the new path.`);
    return;
  }
  const entry = { window: best.window, stroke: points, ...times, camera: s.camera, matches };
  if (s.context.kind === 'global' && Object.keys(state.sequence?.limbs ?? {}).length) {
    toast('The limbs over the long path were left out: a path of one window takes limbs of one window.');
  }
  if (s.context.kind === 'global') {
    page.state = { ...state, sequence: null, global: { ...entry, ...bodyOf(best) }, follow: followFor(state) };
  }
  else page.state = { ...state, limbs: { ...state.limbs, [s.context.limb]: entry } };
  commit(page, s.context.kind === 'global' ? 'Path stroke' : `${LIMB_NAMES[s.context.limb]} stroke`);
}
