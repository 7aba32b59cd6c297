// Which query a stroke asks, by its context: a limb's candidates are judged
// as they will move once grafted onto the current design; a path longer than
// one window covers, or drawn for longer than one lasts, is matched by
// sequences of segments (two-stage), a path
// drawn on from the character's last position by sequences going on from
// there. Each query carries the stroke's times and the stage's action words
// as the page's controls ask (pace_controls.js). Each answer's time (the
// engine's and the page's wait) is kept for the test hook, and a slow one is
// said beside the stroke.
//
//   const result = await query(page, context(page), points, times, camera, partial, signal, extending);
//   const result = await timed(page, 'segment', false, api.querySegment({...}));

import * as api from './api.js';
import { choiceOf } from './motions.js';
import { drawnHow } from './pace_controls.js';
import { ONE_WINDOW_METRES, groundLength } from './sequence.js';

const QUERY_TIMES = 200; // the latest queries' times kept for the test hook

export function query(page, c, points, times, camera, partial, signal, extending) {
  const { state } = page;
  const stroke = { points, camera, partial, signal, ...drawnHow(c, times) };
  if (c.kind === 'global') {
    if (extending) return timed(page, 'extend', partial, api.queryExtend({ segments: extending, ...stroke }));
    if (state.mode === 'two-stage' && (groundLength(points, camera) > ONE_WINDOW_METRES || lasts(stroke) > page.windowSeconds)) {
      return timed(page, 'sequence', partial, api.querySequence(stroke));
    }
    return timed(page, 'global', partial, api.queryGlobal(stroke));
  }
  const design = choiceOf(state);
  if (c.kind === 'local' && state.sequence) {
    // A limb over a sequence is matched once the stroke is whole (the engine has no partial match).
    if (partial) return Promise.resolve(null);
    return timed(page, 'limb-sequence', false, api.queryLimbSequence({ limb: c.limb, design, ...stroke }));
  }
  if (c.kind === 'local') return timed(page, 'local', partial, api.queryLocal({ limb: c.limb, design, ...stroke }));
  return timed(page, 'one-stage-limb', partial, api.queryOneStageLimb({ limb: c.limb, design, ...stroke }));
}

/** How long a timed stroke's motion lasts (seconds: its times scaled), 0 untimed. */
const lasts = ({ times, time_scale: scale }) => (times ? (times[times.length - 1] - times[0]) * scale : 0);

/** Keep how long a query took, on the server and for the page, for the test hook; while it is on
 * its way, the page says so when it is slow (search_status.js). */
export function timed(page, kind, partial, request) {
  const start = performance.now();
  return page.search.track(request).then((result) => {
    page.queryTimes.push({ kind, partial, server: result.elapsed_ms, total: performance.now() - start });
    if (page.queryTimes.length > QUERY_TIMES) page.queryTimes.shift();
    return result;
  });
}
