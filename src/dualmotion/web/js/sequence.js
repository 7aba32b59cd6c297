// A design that is a sequence of clip segments (ARCHITECTURE.md, "HTTP API":
// state.sequence), as plain data: when a stroke asks for one, where its
// segments meet, which segment a frame or a point of the path belongs to,
// and how a match is told apart from another.
//
//   if (groundLength(points, camera) > ONE_WINDOW_METRES) querySequence(...);
//   junctionFrames(segments);              // [87, 187]: first frames of segments 2, 3, ...
//   segmentOfFrame(segments, 120);         // 1
//   matchKey(match);                       // its window, or its segments for a sequence
//   designSegments(state, 100);           // a one-window design as one segment, to extend it
//   sequenceLimbs(state, 460);            // its limbs as pieces over a sequence of 460 frames

import { anchorPath, distanceToPath, projectPoint } from './screen_path.js';

// Metres of stroke on the ground one window can cover: the default database's longest windows
// walk about this far (99 % of them under 4 m). A stroke up to this long is one window, as it
// always was; a longer one becomes a sequence (the server cuts it into parts of at most 4 m).
export const ONE_WINDOW_METRES = 6;
// CSS pixels from the character's last position within which a stroke goes on from there.
export const EXTEND_TOLERANCE = 28;
// CSS pixels from the path within which a tap selects one of its segments.
const PATH_TOLERANCE = 16;

/** Metres the stroke covers on the ground (its pixels through the camera it was drawn with). */
export function groundLength(points, camera) {
  const ground = anchorPath(points, camera, { onGround: true }).lies;
  let length = 0;
  for (let i = 1; i < ground.length; i++) length += Math.hypot(ground[i][0] - ground[i - 1][0], ground[i][2] - ground[i - 1][2]);
  return length;
}

export const segmentFrames = (segments) => segments.map((s) => s.stop - s.start);

/** The frame where each segment after the first begins: where two segments meet. */
export function junctionFrames(segments) {
  const starts = [];
  let frame = 0;
  for (const n of segmentFrames(segments).slice(0, -1)) starts.push((frame += n));
  return starts;
}

export function segmentOfFrame(segments, frame) {
  return junctionFrames(segments).filter((j) => j <= frame).length;
}

/** What tells one match from another: a window's id, a sequence's segments, or the pieces of a
 * limb over a sequence. */
export const matchKey = (match) => match.window ?? JSON.stringify(match.limb ? match.limbs[match.limb] : match.segments);

/** The key of what a design state has applied to the body (null before its first stroke). */
export function appliedKey(state) {
  if (state.sequence) return JSON.stringify(state.sequence.segments);
  return state.global?.window ?? null;
}

/** The limbs over a design that becomes a sequence of `frames`: a sequence's own, or a window
 * design's limbs as one piece each from its first frame; pieces starting past the end left out. */
export function sequenceLimbs(state, frames) {
  const limbs = state.sequence?.limbs ?? Object.fromEntries(Object.entries(state.limbs).map(([limb, r]) => [
    limb, { pieces: [{ window: r.window, at: 0 }], stroke: r.stroke, camera: r.camera, matches: [] }]));
  const kept = Object.entries(limbs).map(([limb, r]) => [limb, { ...r, pieces: r.pieces.filter((p) => p.at < frames) }]);
  return Object.fromEntries(kept.filter(([, r]) => r.pieces.length));
}

/** The segments a design goes on from: its sequence's, or its one window as one segment of `frames`. */
export function designSegments(state, frames) {
  if (state.sequence) return state.sequence.segments;
  if (!state.global) return null;
  const at = state.global.window.lastIndexOf('@');
  const start = Number(state.global.window.slice(at + 1));
  return [{ clip: state.global.window.slice(0, at), start, stop: start + frames, placement: state.global.placement }];
}

/** The motion's centre of mass on the ground, in a camera's pixels (null where behind the eye), per frame. */
export function comOnScreen(motion, camera) {
  return motion.com.map(([x, , z]) => projectPoint(camera, [x, 0, z]));
}

/** Whether a stroke starting at `point` goes on from the motion's last position. */
export function startsAtEnd(screenPath, point) {
  const end = screenPath[screenPath.length - 1];
  return !!end && Math.hypot(end[0] - point[0], end[1] - point[1]) <= EXTEND_TOLERANCE;
}

/** The segment whose stretch of the on-screen path passes nearest `point` and how near, or null. */
export function segmentAtPoint(segments, screenPath, point) {
  let best = null;
  const starts = [0, ...junctionFrames(segments), screenPath.length];
  for (let i = 0; i < segments.length; i++) {
    const stretch = screenPath.slice(starts[i], starts[i + 1] + 1).filter(Boolean);
    if (stretch.length === 0) continue;
    const distance = distanceToPath(stretch, point);
    if (distance <= PATH_TOLERANCE && (!best || distance < best.distance)) best = { index: i, distance };
  }
  return best;
}

/** The on-screen stretch of segment `index`, and the points where segments meet, for drawing. */
export function segmentMarks(segments, screenPath, index) {
  const starts = [0, ...junctionFrames(segments), screenPath.length];
  const stretch = index === null ? null : screenPath.slice(starts[index], starts[index + 1] + 1).filter(Boolean);
  return { stretch, junctions: junctionFrames(segments).map((f) => screenPath[f]).filter(Boolean) };
}
