// The caption naming a shadow: the one under the pointer, else the chosen one,
// by its window (clip@start) and its clip's description (a sequence by its
// segments' clips), so a person knows
// which motion a shadow is before taking it. Matches without a description
// ('' for clips that have none, absent in designs saved before matches carried
// one) are named by their window alone.
//
//   caption.textContent = candidateText(shadows.matches, hoveredIndex, chosenKey);

import { matchKey } from './sequence.js';

export function candidateText(matches, hovered, chosenKey) {
  const i = hovered >= 0 ? hovered : matches.findIndex((m) => matchKey(m) === chosenKey);
  const match = matches[i];
  if (!match) return '';
  return `${hovered >= 0 ? `Candidate ${i + 1}` : 'Chosen'}: ${nameOf(match)}`;
}

function nameOf(match) {
  if (match.segments) return `${match.segments.length} segments · ${match.segments.map((s) => s.clip).join(' → ')}`;
  return match.description ? `${match.window} · ${match.description}` : match.window;
}
