// What the page holds while a person works, in one object every module of
// the page takes: the design state (ARCHITECTURE.md, "HTTP API"), the single
// source of truth for what was drawn and chosen; `ui`, the view (tool,
// cameras, timeline), saved as the design's camera_state; the motions on
// show; the stroke being drawn; and the parts of the view main.js made.
//
//   const page = createPage({ canvas, view, overlay, player, shadows, timeline, limbPath, reference, segmentBar, search });
//   track(page, api.info());   // counted in page.pending until it settles
//   $('status').textContent = '…';

import { emptyState } from './design.js';
import { defaultGlobalCamera } from './global_camera.js';
import { defaultLocalCamera } from './local_camera.js';

/** The element of a `data-testid`: the page's names for its parts. */
export const $ = (id) => document.querySelector(`[data-testid="${id}"]`);

export function createPage(parts) {
  return {
    ...parts,
    design: null, // the DesignStore (design.js), made by main.js with its callbacks
    motions: null, // the MotionCache of composed motions (character.js)
    state: emptyState(),
    ui: {
      tool: 'draw',
      globalCam: defaultGlobalCamera(),
      localCam: defaultLocalCamera(),
      target: 'body', // one-stage mode: the path or a limb, all drawn in the global view
      timeline: false,
      interval: 10,
      hovered: -1,
      saving: false,
    },
    motion: null, // DisplayMotion of the design's current choice
    rest: null, // DisplayMotion of one standing frame: the character before the first stroke
    preview: null, // DisplayMotion of a hovered candidate
    character: null, // the CharacterView drawn: preview, motion or rest
    stroke: null, // the drawn stroke of the current context, anchored (see screen_path.js)
    session: null, // the stroke being drawn: { context, camera, points, live, extending }
    refused: false, // the stroke being drawn cannot be matched here (said once, then ignored)
    pending: 0, // requests on their way
    fps: null, // the database's frame rate (/api/info), for the caption's seconds
    windowSeconds: Infinity, // how long a window lasts (/api/info): a stroke drawn for longer asks for a sequence
    queryTimes: [], // { kind, partial, server, total } in ms: the engine's time and the page's wait
  };
}

/** Count `promise` in `page.pending` until it settles; returns it. */
export function track(page, promise) {
  page.pending += 1;
  return promise.finally(() => { page.pending -= 1; });
}
