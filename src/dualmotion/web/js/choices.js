// Choosing among the shadows: a tap on another shadow takes it, a tap on the
// applied sequence's path selects that segment (and asks for other motions
// for it alone), hovering a shadow previews its motion on the character.
//
//   new StrokeInput(canvas, { tap: (p) => tap(page, p), hover: (p) => hover(page, p), ... });
//   await selectSegment(page, 2);

import * as api from './api.js';
import { sequenceMotion, showCharacter } from './character.js';
import { LIMB_NAMES, chosenKey, context, contextCamera, record } from './context.js';
import { commit } from './design_state.js';
import { previewChoice } from './follow.js';
import { bodyOf, sequenceWith } from './motions.js';
import { track } from './page.js';
import { refreshUi } from './panels.js';
import { timed } from './queries.js';
import { comOnScreen, matchKey, segmentAtPoint } from './sequence.js';
import { reporting, toast, toastError } from './toast.js';
import { wordsFor } from './pace_controls.js';

export function choose(page, i) {
  const c = context(page);
  const r = record(page, c);
  const match = page.shadows.matches[i];
  if (!r || !match || matchKey(match) === chosenKey(page, c)) return;
  const { state } = page;
  if (match.limb) page.state = { ...state, sequence: { ...state.sequence, limbs: { ...state.sequence.limbs, [c.limb]: { ...r, pieces: match.limbs[c.limb] } } } };
  else if (match.segments) page.state = { ...state, sequence: sequenceWith(state, match.segments) };
  else if (c.kind === 'global') page.state = { ...state, global: { ...r, ...bodyOf(match) } };
  else page.state = { ...state, limbs: { ...state.limbs, [c.limb]: { ...r, window: match.window } } };
  commit(page, `Choose ${c.kind === 'global' ? 'path' : LIMB_NAMES[c.limb]} candidate ${i + 1}`);
}

/** The segment of the applied sequence a tap on its path selects, and how near it passed, or null. */
function segmentTapped(page, point) {
  const m = sequenceMotion(page);
  if (!m || context(page).kind !== 'global') return null;
  return segmentAtPoint(page.state.sequence.segments, comOnScreen(m, contextCamera(page, context(page))), point);
}

/** A tap: on another shadow, take it; on the applied sequence's path (or its own shadow), select that segment. */
export function tap(page, point) {
  const { shadows } = page;
  const near = shadows.nearest(point);
  const segment = segmentTapped(page, point);
  const onApplied = near.index >= 0 && matchKey(shadows.matches[near.index]) === chosenKey(page, context(page));
  if (segment && (near.index < 0 || onApplied || segment.distance <= near.distance)) reporting(selectSegment)(page, segment.index);
  else if (near.index >= 0) choose(page, near.index);
}

/** Offer other motions for segment `i` of the applied sequence alone, the others kept: its shadows. */
export async function selectSegment(page, i) {
  const r = page.state.sequence;
  if (!r) return;
  // The stroke's camera, so the new shadows' pixels mean what the stroke's do.
  const result = await track(page, timed(page, 'segment', false, api.querySegment({ segments: r.segments, index: i, camera: r.camera, words: wordsFor('global') })));
  if (page.state.sequence !== r) return; // changed meanwhile: this answer is about another design
  if (!result.sequences.length) {
    toast(`No other motion fits segment ${i + 1}.`);
    return;
  }
  page.state = { ...page.state, sequence: { ...r, matches: result.sequences, segment: i } };
  commit(page, `Other motions for segment ${i + 1}`);
}

export function hover(page, point) {
  const { ui, shadows } = page;
  const i = point && !page.session ? shadows.hit(point) : -1;
  if (i === ui.hovered) return;
  ui.hovered = i;
  refreshUi(page);
  const match = shadows.matches[i];
  if (!match || matchKey(match) === chosenKey(page, context(page))) {
    page.preview = null;
    showCharacter(page);
    return;
  }
  page.motions.get(previewChoice(page.state, context(page), match)).then((m) => {
    if (ui.hovered !== i) return;
    page.preview = m;
    showCharacter(page);
  }, toastError);
}
