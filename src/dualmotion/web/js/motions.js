// Which windows a design state has chosen (the API's DesignChoice), and the
// motions they make, fetched once: the cache answers hovering back and forth
// over shadows, undo and redo without asking the server again.
//
//   const motions = new MotionCache((choice) => compose(choice));
//   const motion = await motions.get(choiceOf(state));
//   await motions.get(choiceWith(state, { kind: 'local', limb: 'left_hand' }, match));

const SIZE = 24;

/** The DesignChoice of a design state, or null before the body's path is chosen. */
export function choiceOf(state) {
  if (!state.global) return null;
  const limbs = Object.fromEntries(Object.entries(state.limbs).map(([limb, r]) => [limb, r.window]));
  return { global: { window: state.global.window, placement: state.global.placement }, limbs };
}

/** The state's choice with one candidate swapped in, for the body (`kind: 'global'`) or a limb. */
export function choiceWith(state, context, match) {
  const choice = choiceOf(state);
  if (context.kind === 'global') {
    return { global: { window: match.window, placement: match.placement }, limbs: choice?.limbs ?? {} };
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
