// The caption naming a shadow: the one under the pointer, else the chosen one,
// by its window (clip@start) and its clip's description (a sequence by its
// segments' clips), so a person knows
// which motion a shadow is before taking it. Matches without a description
// ('' for clips that have none, absent in designs saved before matches carried
// one) are named by their window alone.
//
// It also says how long the motion lasts: a stroke says nothing of time, so a
// one-second dash can lie along the path of a three-second walk, and the
// length is how a person tells such shadows apart. A window's is its match's
// `frames`, a sequence's its segments' frames together, at the database's
// frame rate (`fps`, from /api/info); matches saved before they carried
// `frames`, or a rate not known yet, leave it out.
//
//   caption.textContent = candidateText(shadows.matches, hoveredIndex, chosenKey, fps);
//   // 'Candidate 2: 09_03@0 · run · 1.1 s'

import { matchKey, segmentFrames } from './sequence.js';

export function candidateText(matches, hovered, chosenKey, fps = null) {
  const i = hovered >= 0 ? hovered : matches.findIndex((m) => matchKey(m) === chosenKey);
  const match = matches[i];
  if (!match) return '';
  const seconds = lengthOf(match, fps);
  return `${hovered >= 0 ? `Candidate ${i + 1}` : 'Chosen'}: ${nameOf(match)}${seconds ? ` · ${seconds}` : ''}`;
}

function nameOf(match) {
  if (match.segments) return `${match.segments.length} segments · ${match.segments.map((s) => s.clip).join(' → ')}`;
  return match.description ? `${match.window} · ${match.description}` : match.window;
}

/** '1.1 s', or '' where the match or the page does not know it. */
export function lengthOf(match, fps) {
  const frames = match.segments ? segmentFrames(match.segments).reduce((a, b) => a + b, 0) : match.frames;
  if (!Number.isFinite(frames) || !(fps > 0)) return '';
  return `${(frames / fps).toFixed(1)} s`;
}
