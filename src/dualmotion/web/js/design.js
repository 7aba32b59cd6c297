// The design being edited, kept on the server as it happens: every step is
// POSTed (and committed) before the page moves on, camera moves are PUT a
// moment after they stop, undo and redo run on the server's history; a
// reference motion is kept with the design. Calls run one at a time in
// order, so revisions never race. The design is created on its first step
// (or reference), so opening the page does not litter the list.
//
//   const design = new DesignStore({ changed: (d, why) => {}, error: (e) => {} });
//   await design.open(id);
//   await design.step('Global stroke', state);
//   design.saveCamera(cameraState);
//   await design.undo();
//   await design.rename('walk then wave');   // the server names it from its content until then
//   const shown = await design.setReference(file, 'two-stage');  // its DisplayMotion, or null (error reported)

import * as api from './api.js';

const CAMERA_DELAY = 400; // ms after the last camera move
const STORAGE_KEY = 'dualmotion.design';

export const emptyState = (mode = 'two-stage') => ({
  mode, stage: 'global', limb: 'left_hand', global: null, limbs: {}, sequence: null, camera_state: {},
});

/**
 * The design id and mode the URL asks for. Without either, the last design of
 * this browser; a mode without a design asks for a new design in that mode.
 */
export function requestedDesign() {
  const params = new URLSearchParams(location.search);
  const id = params.get('design') ?? (params.has('mode') ? null : localStorage.getItem(STORAGE_KEY));
  return { id: id && /^[\w-]+$/.test(id) ? id : null, mode: params.get('mode') };
}

/** Put the design (or none) and the mode in the URL and remember it. */
export function rememberDesign(id, mode) {
  const params = new URLSearchParams(location.search);
  if (id) params.set('design', id); else params.delete('design');
  if (mode === 'one-stage') params.set('mode', 'one-stage'); else params.delete('mode');
  const query = params.toString();
  history.replaceState(null, '', `${location.pathname}${query ? `?${query}` : ''}`);
  if (id) localStorage.setItem(STORAGE_KEY, id); else localStorage.removeItem(STORAGE_KEY);
}

export class DesignStore {
  constructor({ changed, error, saving }) {
    this.changed = changed;
    this.error = error;
    this.saving = saving;
    this.design = null;
    this.queue = Promise.resolve();
    this.cameraTimer = 0;
    this.cameraState = null;
    this.busy = 0;
  }

  get id() {
    return this.design?.id ?? null;
  }

  // Run `task` after everything queued before it. A failure is reported (the
  // caller gets null) and the queue carries on.
  enqueue(task) {
    this.busy += 1;
    this.saving(true);
    const run = this.queue.then(task).finally(() => {
      this.busy -= 1;
      this.saving(this.busy > 0);
    });
    this.queue = run.catch(() => {});
    return run.catch((e) => this.failed(e));
  }

  async failed(e) {
    this.error(e);
    if (e.status === 409 && this.design) {
      // Edited elsewhere (another tab): show what the server has now.
      try {
        this.accept(await api.getDesign(this.design.id), 'conflict');
      } catch (again) {
        this.error(again);
      }
    }
    return null;
  }

  accept(design, why) {
    this.design = design;
    this.changed(design, why);
    return design;
  }

  /** Open a saved design (its state is applied by the `changed` callback). */
  open(id) {
    return this.enqueue(async () => this.accept(await api.getDesign(id), 'open'));
  }

  /** Leave the current design: the next step starts a new one. */
  close() {
    clearTimeout(this.cameraTimer);
    this.design = null;
  }

  /** A new undo step; `state` carries the camera too, so a pending camera save is dropped. */
  step(label, state) {
    clearTimeout(this.cameraTimer);
    this.cameraState = null;
    return this.enqueue(async () => {
      await this.created(state.mode);
      const body = { base_revision: this.design.revision, label, state };
      return this.accept(await api.addStep(this.design.id, body), 'step');
    });
  }

  /** Keep `file` (a BVH) as the design's reference motion (creating a design in `mode` if need be);
   * resolves to the motion to show. */
  setReference(file, mode) {
    return this.enqueue(async () => {
      // A file that cannot be read must not leave an empty design in the list: check it first.
      if (!this.design) await api.uploadReference(file);
      await this.created(mode);
      return api.putReference(this.design.id, file);
    });
  }

  /** Forget the design's reference motion. */
  removeReference() {
    if (!this.design) return Promise.resolve(null);
    const { id } = this.design;
    return this.enqueue(() => api.deleteReference(id));
  }

  // Inside a queued task: the design the edit goes to, created on the first edit in the
  // page's mode, so that the design's first state (before any step, and after undoing them all) has
  // it; without a name, so the server names it from its content.
  async created(mode) {
    if (!this.design) this.accept(await api.createDesign('', mode), 'created');
  }

  /** Call the design `name` (not an undo step). */
  rename(name) {
    if (!this.design) return Promise.resolve(null);
    return this.enqueue(async () => this.accept(await api.renameDesign(this.design.id, name), 'renamed'));
  }

  /** Save the view soon: `delay` ms after the last call (drags call this on every move). */
  saveCamera(cameraState, delay = CAMERA_DELAY) {
    if (!this.design) return;
    this.cameraState = cameraState;
    clearTimeout(this.cameraTimer);
    this.cameraTimer = setTimeout(() => this.flushCamera(), delay);
  }

  /** Send a pending camera state now (before a step, say, or when the page hides). */
  flushCamera() {
    clearTimeout(this.cameraTimer);
    const cameraState = this.cameraState;
    this.cameraState = null;
    if (!cameraState || !this.design) return this.queue;
    return this.enqueue(async () => {
      const body = { base_revision: this.design.revision, camera_state: cameraState };
      this.design = await api.putCamera(this.design.id, body);
      return this.design;
    });
  }

  undo() {
    return this.history(api.undo, 'undo');
  }

  redo() {
    return this.history(api.redo, 'redo');
  }

  history(call, why) {
    if (!this.design) return Promise.resolve(null);
    this.flushCamera();
    return this.enqueue(async () => this.accept(await call(this.design.id), why));
  }
}
