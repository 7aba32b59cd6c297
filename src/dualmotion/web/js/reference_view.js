// A reference motion (a BVH the user loads, as the paper's study showed
// participants) standing beside the character, with its own small camera
// drawn into an inset viewport of the main canvas. The inset's element sits
// over that viewport, so strokes never start on it; dragging it orbits the
// reference camera.
//
//   const ref = new ReferenceView(scene, insetElement);
//   ref.load(displayMotion, besidePoint);
//   ref.update(dt, playing);          // its own clock, looping over its frames
//   view.renderInset(ref.rect(canvas), ref.camera);

import * as THREE from 'three';

import { SkeletonView } from './skeleton_view.js';

export class ReferenceView {
  constructor(parent, element) {
    this.parent = parent;
    this.element = element;
    this.view = null;
    this.time = 0;
    this.azimuth = 0.5;
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.05, 100);
    let last = null;
    element.addEventListener('pointerdown', (e) => {
      if (e.target.closest('button')) return; // the close button keeps its click
      last = e.clientX;
      element.setPointerCapture(e.pointerId);
    });
    element.addEventListener('pointermove', (e) => {
      if (last === null) return;
      this.azimuth -= (e.clientX - last) * 0.01;
      last = e.clientX;
    });
    element.addEventListener('pointerup', () => { last = null; });
    element.addEventListener('pointercancel', () => { last = null; });
  }

  get motion() {
    return this.view?.motion ?? null;
  }

  /** Show `motion` with its first centre of mass moved (on the ground) to `beside`. */
  load(motion, beside) {
    this.clear();
    this.view = new SkeletonView(motion, { color: 0x8a6d3b, jointColor: 0xf7efe2 });
    const [x, , z] = motion.com[0];
    this.view.object.position.set(beside[0] - x, 0, beside[2] - z);
    this.parent.add(this.view.object);
    this.time = 0;
    this.element.hidden = false;
  }

  clear() {
    this.view?.dispose();
    this.view = null;
    this.element.hidden = true;
  }

  update(dt, playing) {
    if (!this.view) return;
    const { frames, fps, com } = this.view.motion;
    if (playing) this.time = (this.time + dt) % (frames / fps);
    const f = Math.min(frames - 1, Math.floor(this.time * fps));
    this.view.setFrame(f);
    const target = new THREE.Vector3().fromArray(com[f]).add(this.view.object.position);
    const { width, height } = this.rect(this.element.offsetParent);
    this.camera.aspect = width / Math.max(1, height);
    this.camera.updateProjectionMatrix();
    this.camera.position.set(target.x + 3.6 * Math.sin(this.azimuth), target.y + 0.9, target.z + 3.6 * Math.cos(this.azimuth));
    this.camera.lookAt(target);
    this.camera.updateMatrixWorld(true);
  }

  /** The inset's rectangle under its title bar, in CSS pixels relative to `view` (the canvas, or the box it fills). */
  rect(view) {
    const c = view.getBoundingClientRect();
    const r = this.element.getBoundingClientRect();
    const bar = this.element.firstElementChild.getBoundingClientRect().height;
    return { left: r.left - c.left, top: r.top - c.top + bar, width: r.width, height: r.height - bar };
  }
}
