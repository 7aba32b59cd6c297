// The timeline visualisation (paper Fig. 10, control panel): frames sampled
// from the motion every `interval` frames, overlaid in the main view as
// semi-transparent skeletons; the animated character itself is the
// highlighted frame. A sequence's junctions (the first frame of each segment
// after the first) get a ghost of their own, in the shadows' chosen colour.
// Ghosts fade out as the camera comes near them: the local stage's camera
// follows the body along the path, and the frames ahead and behind would
// pass right by it, large, and hide the body; there, a ghost fades as it
// comes nearer the camera than the body is.
//
//   const timeline = new Timeline(scene);
//   timeline.show(motion, 10);   // ghosts at frames 0, 10, 20, ...
//   timeline.show(motion, 10, [87, 187]);   // and at the junctions of a sequence
//   timeline.fade(camera.position);          // every frame (global stage)
//   timeline.fade(camera.position, 3);       // the local stage's camera, 3 m from the body
//   timeline.hide();

import { SkeletonView } from './skeleton_view.js';

const JUNCTION = { color: 0xd9480f, jointColor: 0xe8590c, opacity: 0.55 };
// Metres from the camera to a ghost's nearest joint: gone nearer than GONE, whole beyond WHOLE;
// with the body `focus` metres away, as shares of that.
const GONE = 0.7;
const WHOLE = 1.8;
const FOCUS_GONE = 0.55;
const FOCUS_WHOLE = 0.9;

export class Timeline {
  constructor(parent) {
    this.parent = parent;
    this.ghosts = [];
    this.marks = []; // the ghosts standing where two segments of a sequence meet
    this.key = null;
  }

  show(motion, interval, junctions = []) {
    const at = junctions.join();
    if (this.key && this.key.motion === motion && this.key.interval === interval && this.key.at === at) return;
    this.hide();
    this.key = { motion, interval, at };
    for (let f = 0; f < motion.frames; f += interval) {
      // Later frames a little stronger, so the direction of time reads at a glance.
      const opacity = 0.12 + 0.23 * (f / Math.max(1, motion.frames - 1));
      this.add(motion, f, { color: 0x6b7a99, jointColor: 0x9aa6bf, opacity });
    }
    for (const f of junctions) this.marks.push(this.add(motion, f, JUNCTION));
  }

  add(motion, frame, look) {
    const ghost = new SkeletonView(motion, look);
    ghost.setFrame(frame);
    ghost.opacity = look.opacity;
    this.parent.add(ghost.object);
    this.ghosts.push(ghost);
    return ghost;
  }

  /** Fade each ghost by how near the eye (a THREE.Vector3, world) is to it, or to it before the body
   * `focus` metres away. */
  fade(eye, focus = null) {
    const at = eye.toArray();
    const [gone, whole] = focus ? [FOCUS_GONE * focus, FOCUS_WHOLE * focus] : [GONE, WHOLE];
    for (const ghost of this.ghosts) {
      const t = Math.min(1, Math.max(0, (ghost.distanceTo(at) - gone) / (whole - gone)));
      ghost.setOpacity(ghost.opacity * t * t * (3 - 2 * t));
    }
  }

  hide() {
    for (const ghost of this.ghosts) ghost.dispose();
    this.ghosts = [];
    this.marks = [];
    this.key = null;
  }

  get count() {
    return this.ghosts.length - this.marks.length;
  }

  /** How many junction ghosts are shown. */
  get junctionCount() {
    return this.marks.length;
  }
}
