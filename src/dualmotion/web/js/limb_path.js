// The current motion's path of the chosen limb (head, a hand or a foot), with a dot
// on the current frame. In the local stage it lives in the body frame (a
// group moved with the centre of mass and heading every frame), as its
// DisplayMotion.limbs values are; in the one-stage baseline it is the limb's
// world path on the moving character.
//
//   const path = new LimbPath(scene);
//   path.show(motion, 'left_hand', true);   // true: body frame
//   path.update(frame);
//   path.hide();

import * as THREE from 'three';

import { bodyFrame } from './local_camera.js';
import { projectPoint } from './screen_path.js';

const COLOR = 0xd9480f;

/** World positions of a limb's end over the motion (body-frame path moved by each frame's body frame). */
function worldLimbPath(motion, limb) {
  return motion.limbs[limb].map((p, f) => new THREE.Vector3().fromArray(p).applyMatrix4(bodyFrame(motion.com[f], motion.heading[f])));
}

export class LimbPath {
  constructor(parent) {
    this.group = new THREE.Group();
    this.group.matrixAutoUpdate = false;
    this.line = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: COLOR, transparent: true, opacity: 0.85, depthTest: false }));
    this.dot = new THREE.Mesh(new THREE.SphereGeometry(0.035, 12, 8), new THREE.MeshBasicMaterial({ color: COLOR, depthTest: false }));
    this.line.renderOrder = 2;
    this.dot.renderOrder = 3;
    this.group.add(this.line, this.dot);
    this.group.visible = false;
    parent.add(this.group);
    this.key = null;
    this.points = [];
  }

  show(motion, limb, inBodyFrame) {
    this.group.visible = true;
    if (this.key && this.key.motion === motion && this.key.limb === limb && this.key.inBodyFrame === inBodyFrame) return;
    this.key = { motion, limb, inBodyFrame };
    this.points = inBodyFrame ? motion.limbs[limb].map((p) => new THREE.Vector3().fromArray(p)) : worldLimbPath(motion, limb);
    this.line.geometry.dispose();
    this.line.geometry = new THREE.BufferGeometry().setFromPoints(this.points);
  }

  hide() {
    this.group.visible = false;
  }

  /** The path's pixels under a camera whose matrix takes the path's own frame (null when hidden). */
  onScreen(camera) {
    if (!this.group.visible) return null;
    return this.points.map((p) => projectPoint(camera, p.toArray())).filter(Boolean);
  }

  update(frame) {
    if (!this.group.visible) return;
    const { motion, inBodyFrame } = this.key;
    const f = Math.min(frame, this.points.length - 1);
    if (inBodyFrame) this.group.matrix.copy(bodyFrame(motion.com[f], motion.heading[f]));
    else this.group.matrix.identity();
    this.group.matrixWorldNeedsUpdate = true;
    this.dot.position.copy(this.points[f]);
  }
}
