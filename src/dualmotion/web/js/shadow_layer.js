// The 2-D layer over the view, for the current context: its stroke (the one
// being drawn, or the one recorded), its shadows, the path the character
// walks when it follows the stroke (follow.js), a sequence's junctions, and
// what the search engine is doing beside the stroke (search_status.js).
// Drawn every animation frame, and at once whenever the shadows change, so
// that a limb switched away from never leaves its shadows on screen until
// the next frame of a slow 3-D view.
//
//   syncShadows(page);   // show the context's recorded stroke and shadows (none before its first stroke)
//   drawOverlay(page);   // draw the layer as things stand

import { sequenceMotion } from './character.js';
import { anchoring, chosenKey, context, contextCamera, record } from './context.js';
import { followedPath } from './follow.js';
import { anchorPath, pathOnScreen } from './screen_path.js';
import { comOnScreen, segmentMarks } from './sequence.js';

export function syncShadows(page) {
  const c = context(page);
  const r = record(page, c);
  page.ui.hovered = -1;
  page.preview = null;
  if (r) {
    page.shadows.set(r.matches, r.camera, anchoring(c));
    page.stroke = anchorPath(r.stroke, r.camera, { onGround: anchoring(c).onGround });
  } else {
    page.shadows.clear();
    page.stroke = null;
  }
  drawOverlay(page);
}

export function drawOverlay(page) {
  const { view, state } = page;
  const c = context(page);
  const camera = contextCamera(page, c);
  const sequence = c.kind === 'global' && !page.preview ? sequenceMotion(page) : null;
  page.overlay.draw(view.size, view.renderer.getPixelRatio(), camera, {
    shadows: page.shadows, chosen: page.session ? null : chosenKey(page, c), hovered: page.ui.hovered,
    live: page.session?.points, stroke: page.stroke, walked: followedPath(page, camera),
    marks: sequence && segmentMarks(state.sequence.segments, comOnScreen(sequence, camera), state.sequence.segment),
  });
  page.search.render(strokeEnd(page, camera), view.size);
}

/** Where the stroke on screen ends (the one being drawn, else the recorded one), or null. */
function strokeEnd(page, camera) {
  const points = page.session?.points ?? (page.stroke && pathOnScreen(page.stroke, camera));
  return points?.length ? points[points.length - 1] : null;
}
