// A character drawn from a DisplayMotion: a sphere per joint and a shaded
// cylinder per bone, as two instanced meshes (one draw call each, however
// many joints). Only rigid bones are drawn: a joint whose distance to its
// parent changes over the motion is attached by a translation (a static
// `joint_Root` at the origin, say), not by a bone.
//
//   const view = new SkeletonView(motion, { color: 0x4c5d7a });
//   scene.add(view.object);
//   view.setFrame(12);

import * as THREE from 'three';

const BONE_RADIUS = 0.028;
const JOINT_RADIUS = 0.038;
const HEAD_RADIUS = 0.085;
const RIGID_TOLERANCE = 0.01; // metres of bone-length change still called rigid

const cylinder = new THREE.CylinderGeometry(1, 1, 1, 10, 1).translate(0, 0.5, 0);
const sphere = new THREE.SphereGeometry(1, 14, 10);

const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

/** Indices of joints whose bone to their parent keeps its length (within 1 cm). */
function rigidBones(motion) {
  const { parents, positions } = motion;
  const bones = [];
  for (let j = 0; j < parents.length; j++) {
    const p = parents[j];
    if (p < 0) continue;
    const rest = distance(positions[0][j], positions[0][p]);
    if (rest < 1e-4) continue;
    let rigid = true;
    for (let f = 1; f < positions.length && rigid; f += Math.max(1, positions.length >> 4)) {
      rigid = Math.abs(distance(positions[f][j], positions[f][p]) - rest) < RIGID_TOLERANCE;
    }
    if (rigid) bones.push(j);
  }
  return bones;
}

/** Joints that carry at least one drawn bone (so a dummy root stays invisible). */
function drawnJoints(parents, bones) {
  const used = new Set();
  for (const j of bones) used.add(j).add(parents[j]);
  return [...used].sort((a, b) => a - b);
}

const headJoint = (names) => names.findLastIndex((n) => /(^|[_:])head$/i.test(n));

export class SkeletonView {
  constructor(motion, { color = 0x4c5d7a, jointColor = 0xf5f6f8, opacity = 1 } = {}) {
    this.motion = motion;
    this.bones = rigidBones(motion);
    this.joints = drawnJoints(motion.parents, this.bones);
    this.head = headJoint(motion.names);
    const transparent = opacity < 1;
    const boneMaterial = new THREE.MeshStandardMaterial({ color, roughness: 0.55, metalness: 0.05, transparent, opacity, depthWrite: !transparent });
    const jointMaterial = new THREE.MeshStandardMaterial({ color: jointColor, roughness: 0.4, transparent, opacity, depthWrite: !transparent });
    this.boneMesh = new THREE.InstancedMesh(cylinder, boneMaterial, Math.max(1, this.bones.length));
    this.jointMesh = new THREE.InstancedMesh(sphere, jointMaterial, Math.max(1, this.joints.length));
    for (const mesh of [this.boneMesh, this.jointMesh]) {
      mesh.frustumCulled = false; // instances move far from the mesh's origin
      mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    }
    this.object = new THREE.Group();
    this.object.add(this.boneMesh, this.jointMesh);
    this.frame = -1;
    this.setFrame(0);
  }

  setFrame(frame) {
    const f = Math.min(Math.max(0, frame | 0), this.motion.frames - 1);
    if (f === this.frame) return;
    this.frame = f;
    const pose = this.motion.positions[f];
    const m = new THREE.Matrix4();
    const q = new THREE.Quaternion();
    const a = new THREE.Vector3();
    const b = new THREE.Vector3();
    const up = new THREE.Vector3(0, 1, 0);
    const s = new THREE.Vector3();
    this.bones.forEach((j, i) => {
      a.fromArray(pose[this.motion.parents[j]]);
      b.fromArray(pose[j]).sub(a);
      const length = b.length();
      q.setFromUnitVectors(up, b.divideScalar(length));
      m.compose(a, q, s.set(BONE_RADIUS, length, BONE_RADIUS));
      this.boneMesh.setMatrixAt(i, m);
    });
    this.joints.forEach((j, i) => {
      const r = j === this.head ? HEAD_RADIUS : JOINT_RADIUS;
      m.makeScale(r, r, r).setPosition(a.fromArray(pose[j]));
      this.jointMesh.setMatrixAt(i, m);
    });
    this.boneMesh.count = this.bones.length;
    this.jointMesh.count = this.joints.length;
    this.boneMesh.instanceMatrix.needsUpdate = true;
    this.jointMesh.instanceMatrix.needsUpdate = true;
  }

  /** Draw it at `opacity` (a transparent view only; 0 hides it). */
  setOpacity(opacity) {
    this.boneMesh.material.opacity = opacity;
    this.jointMesh.material.opacity = opacity;
    this.object.visible = opacity > 0;
  }

  /** Distance from `point` (world, metres) to the nearest joint drawn on the current frame. */
  distanceTo(point) {
    const pose = this.motion.positions[this.frame];
    return Math.min(...this.joints.map((j) => distance(pose[j], point)));
  }

  dispose() {
    this.object.removeFromParent();
    this.boneMesh.material.dispose();
    this.jointMesh.material.dispose();
    this.boneMesh.dispose();
    this.jointMesh.dispose();
  }
}
