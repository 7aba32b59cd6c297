// Which windows a design state has chosen (the API's DesignChoice, or a sequence design), and the
// motions they make, fetched once: the cache answers hovering back and forth
// over shadows, undo and redo without asking the server again.
//
//   const motions = new MotionCache((choice) => compose(choice));
//   const motion = await motions.get(choiceOf(state));
//   await motions.get(choiceWith(state, { kind: 'local', limb: 'left_hand' }, match));

import { sequenceLimbs, segmentFrames } from './sequence.js';

const SIZE = 24;

/** The state's sequence (or a new one) with other segments, its limbs kept where they still fit. */
export function sequenceWith(state, segments) {
  const frames = segmentFrames(segments).reduce((a, b) => a + b, 0);
  return { ...state.sequence, segments, limbs: sequenceLimbs(state, frames) };
}

/** The DesignChoice of a design state (a sequence design's {segments, limbs: {limb: pieces}}), or
 * null before the body's path is chosen. */
export function choiceOf(state) {
  const balance = state.balance === false ? { balance: false } : {}; // balanced unless turned off
  if (state.sequence) {
    const limbs = Object.fromEntries(Object.entries(state.sequence.limbs ?? {}).map(([limb, r]) => [limb, r.pieces]));
    return { segments: state.sequence.segments, limbs, ...balance };
  }
  if (!state.global) return null;
  const limbs = Object.fromEntries(Object.entries(state.limbs).map(([limb, r]) => [limb, r.window]));
  return { global: bodyOf(state.global), limbs, ...balance };
}

/** The body a global match or state names: its window, its placement, and the frames it keeps (a
 * timed stroke's match lasts what the pen drew; a design saved before that keeps them all). */
export const bodyOf = ({ window, placement, frames }) => ({ window, placement, frames }); // JSON leaves out frames: undefined

/** The state's choice with one candidate swapped in, for the body (`kind: 'global'`: a window or a
 * sequence) or a limb. */
export function choiceWith(state, context, match) {
  const choice = choiceOf(state);
  const balance = state.balance === false ? { balance: false } : {};
  if (match.limb) return { segments: match.segments, limbs: match.limbs, ...balance };
  if (match.segments) return choiceOf({ ...state, global: null, sequence: sequenceWith(state, match.segments) });
  if (context.kind === 'global') {
    return { global: bodyOf(match), limbs: choice?.limbs ?? {}, ...balance };
  }
  return { ...choice, limbs: { ...choice.limbs, [context.limb]: match.window } };
}

export class MotionCache {
  constructor(fetchMotion) {
    this.fetchMotion = fetchMotion;
    this.entries = new Map(); // JSON of a choice -> Promise<DisplayMotion>
  }

  get(choice) {
    const key = JSON.stringify(choice);
    if (!this.entries.has(key)) {
      const request = this.fetchMotion(choice);
      request.catch(() => this.entries.delete(key)); // a failure is not remembered
      this.entries.set(key, request);
      if (this.entries.size > SIZE) this.entries.delete(this.entries.keys().next().value);
    }
    return this.entries.get(key);
  }
}
