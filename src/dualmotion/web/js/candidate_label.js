// The caption naming a shadow: the one under the pointer, else the chosen one,
// by its window (clip@start) and its clip's description, so a person knows
// which motion a shadow is before taking it. Matches without a description
// ('' for clips that have none, absent in designs saved before matches carried
// one) are named by their window alone.
//
//   caption.textContent = candidateText(shadows.matches, hoveredIndex, chosenWindow);

export function candidateText(matches, hovered, chosenWindow) {
  const i = hovered >= 0 ? hovered : matches.findIndex((m) => m.window === chosenWindow);
  const match = matches[i];
  if (!match) return '';
  const name = match.description ? `${match.window} · ${match.description}` : match.window;
  return `${hovered >= 0 ? `Candidate ${i + 1}` : 'Chosen'}: ${name}`;
}
