// Follow stroke: the applied character bent onto the path as drawn (the
// server's compose.follow), and in the local stage each limb onto its own
// stroke. The choice is the design's (state.follow, an undo step, kept with
// the design and its exports); a design's first path takes the last choice
// made in this browser, on at first. Two-stage designs only: the one-stage
// baseline stays the paper's (its limbs are matched on the body unbent). The shadows still show each candidate's
// own path, and a hovered candidate moves as its shadow shows; the chosen
// one walks the drawn line, its centre of mass drawn on the ground, and the
// caption says when it was bent less than asked.
//
//   bindFollow(page);                          // the Follow stroke toggle
//   page.motions.get(followedChoice(state));   // what the server composes
//   followedPath(page, camera);                // the applied centre of mass on screen, or null

import { context } from './context.js';
import { commit } from './design_state.js';
import { choiceOf, choiceWith } from './motions.js';
import { $ } from './page.js';
import { anchorPath, projectPoint } from './screen_path.js';
import { remember, setting } from './settings.js';
import { refreshPanels } from './views.js';

const SETTING = 'follow';
const MOST_POINTS = 10_000; // a stroke the server takes (MAX_STROKE_POINTS)

/** Whether a design state follows its strokes. */
export const follows = (state) => state.follow === true && state.mode === 'two-stage';

/** The state's `follow` once a path is drawn: the design's own choice if it has a path already,
 * else this browser's last choice (the default for a new design). */
export const followFor = (state) => (state.global || state.sequence ? state.follow === true : setting(SETTING, true));

const drawn = (r) => (r && r.stroke?.length >= 2 ? { points: r.stroke, camera: r.camera } : null);

/** The limbs' strokes to follow of a state (drawn in the local camera). */
function limbStrokes(state) {
  const limbs = state.sequence ? state.sequence.limbs ?? {} : state.limbs;
  return Object.fromEntries(Object.entries(limbs).map(([limb, r]) => [limb, drawn(r)]).filter(([, s]) => s));
}

/** The choice the server composes for a state: choiceOf's, with the strokes it follows. */
export function followedChoice(state) {
  const choice = choiceOf(state);
  if (!choice || !follows(state)) return choice;
  const path = drawn(state.sequence ?? state.global);
  return { ...choice, ...(path ? { follow: path } : {}), limbs_follow: limbStrokes(state) };
}

/** A hovered candidate's choice: a path candidate unbent, as its shadow; a limb candidate on the
 * body as it is shown (bent, if it follows), its own limb as its shadow. */
export function previewChoice(state, c, match) {
  const choice = choiceWith(state, c, match);
  if (c.kind === 'global' || match.segments || !follows(state)) return choice;
  const { follow, limbs_follow: limbs } = followedChoice(state);
  const { [c.limb]: _, ...others } = limbs;
  return { ...choice, ...(follow ? { follow } : {}), limbs_follow: others };
}

/** A stroke that extends the path, `{ stroke, times }`: the path drawn before (moved onto the ground
 * and seen through the new stroke's camera) then the new one, so the whole motion follows all of it;
 * their times one after the other where both were timed (else none). */
export function extendedStroke(previous, points, times, camera) {
  const before = previous?.stroke?.length ? anchorPath(previous.stroke, previous.camera, { onGround: true }).lies : [];
  const seen = before.map((p) => projectPoint(camera, p));
  const stroke = [...seen.filter(Boolean), ...points];
  const timed = times && previous?.times?.length === seen.length && seen.every(Boolean);
  const last = timed && seen.length ? previous.times[seen.length - 1] : 0;
  const gap = times?.length > 1 ? times[1] - times[0] : 0.01;
  const all = timed ? [...previous.times, ...times.map((t) => last + gap + t - times[0])] : null;
  if (stroke.length <= MOST_POINTS) return { stroke, times: all ?? undefined };
  const pick = Array.from({ length: MOST_POINTS }, (_, i) => Math.round((i * (stroke.length - 1)) / (MOST_POINTS - 1)));
  return { stroke: pick.map((i) => stroke[i]), times: all ? pick.map((i) => all[i]) : undefined };
}

/** The applied motion's centre of mass on the ground, on screen, while it follows the path (global stage). */
export function followedPath(page, camera) {
  const m = page.motion;
  if (!m?.follow || page.preview || context(page).kind !== 'global') return null;
  return m.com.map(([x, , z]) => projectPoint(camera, [x, 0, z])).filter(Boolean);
}

/** The caption's note when the applied motion was bent less than its stroke asked ('' otherwise). */
export function followNote(page) {
  const bend = page.preview ? null : page.motion?.follow;
  if (!bend || bend.full) return '';
  const parts = [];
  if (bend.off > 0.03) parts.push(`up to ${bend.off.toFixed(2)} m off the stroke`);
  if (Math.abs(bend.stretch - bend.asked_stretch) > 1e-3) parts.push(`its path ${change(bend.stretch)} (the stroke asks ${change(bend.asked_stretch)})`);
  return `Bent less than asked: ${parts.join(', ') || 'it stays in place'}`;
}

const change = (ratio) => `${Math.round(Math.abs(ratio - 1) * 100)}% ${ratio >= 1 ? 'longer' : 'shorter'}`;

/** The Follow stroke toggle: shows the design's choice, and a change is an undo step (and the
 * choice for the next new design). */
export function bindFollow(page) {
  const toggle = $('follow');
  toggle.addEventListener('change', () => {
    remember(SETTING, toggle.checked);
    const { state } = page;
    if (!(state.global || state.sequence)) {
      refreshPanels(page);
      return;
    }
    page.state = { ...state, follow: toggle.checked };
    commit(page, toggle.checked ? 'Follow stroke' : 'Stop following the stroke');
  });
}

/** The toggle shows what the state holds (the next design's default before a path is drawn); not in
 * the one-stage baseline. */
export function renderFollow(page) {
  const toggle = $('follow');
  toggle.checked = followFor(page.state);
  toggle.closest('label').hidden = page.state.mode !== 'two-stage';
}
