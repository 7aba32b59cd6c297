// The timeline visualisation (paper Fig. 10, control panel): frames sampled
// from the motion every `interval` frames, overlaid in the main view as
// semi-transparent skeletons; the animated character itself is the
// highlighted frame.
//
//   const timeline = new Timeline(scene);
//   timeline.show(motion, 10);   // ghosts at frames 0, 10, 20, ...
//   timeline.hide();

import { SkeletonView } from './skeleton_view.js';

export class Timeline {
  constructor(parent) {
    this.parent = parent;
    this.ghosts = [];
    this.key = null;
  }

  show(motion, interval) {
    if (this.key && this.key.motion === motion && this.key.interval === interval) return;
    this.hide();
    this.key = { motion, interval };
    for (let f = 0; f < motion.frames; f += interval) {
      // Later frames a little stronger, so the direction of time reads at a glance.
      const opacity = 0.12 + 0.23 * (f / Math.max(1, motion.frames - 1));
      const ghost = new SkeletonView(motion, { color: 0x6b7a99, jointColor: 0x9aa6bf, opacity });
      ghost.setFrame(f);
      this.parent.add(ghost.object);
      this.ghosts.push(ghost);
    }
  }

  hide() {
    for (const ghost of this.ghosts) ghost.dispose();
    this.ghosts = [];
    this.key = null;
  }

  get count() {
    return this.ghosts.length;
  }
}
