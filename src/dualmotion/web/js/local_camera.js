// The local stage's camera: on a sphere around the centre of mass, fixed in
// the character's body frame (origin at the centre of mass, facing +Z, left
// +X, up +Y), so the view turns and walks with the character and a limb's
// body-frame trajectory stays still on screen.
//
//   const cam = defaultLocalCamera();
//   const pose = localPose(cam);                     // camera pose in the body frame
//   applyLocalCamera(cam, threeCamera, com, yaw);    // world pose = T(com) R_y(yaw) pose
//   // the server gets projection × inverse(pose), ARCHITECTURE.md "Retrieval"

import * as THREE from 'three';

const ORBIT_SPEED = 0.008;

// In front of the character and a little to its left: hands and face visible.
export const defaultLocalCamera = () => ({ distance: 3, azimuth: 0.45, elevation: 0.18 });

const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));

/** Camera pose (camera-to-body matrix) in the body frame, looking at the centre of mass. */
export function localPose(cam) {
  const c = Math.cos(cam.elevation);
  const eye = new THREE.Vector3(c * Math.sin(cam.azimuth), Math.sin(cam.elevation), c * Math.cos(cam.azimuth)).multiplyScalar(cam.distance);
  const rotation = new THREE.Matrix4().lookAt(eye, new THREE.Vector3(), new THREE.Vector3(0, 1, 0));
  return rotation.setPosition(eye);
}

/** The body frame of one frame of a DisplayMotion: body-to-world matrix. */
export function bodyFrame(com, yaw) {
  return new THREE.Matrix4().makeRotationY(yaw).setPosition(com[0], com[1], com[2]);
}

export function applyLocalCamera(cam, camera, com, yaw) {
  camera.matrix.multiplyMatrices(bodyFrame(com, yaw), localPose(cam));
  camera.matrix.decompose(camera.position, camera.quaternion, camera.scale);
  camera.updateMatrixWorld(true);
}

export function orbitLocal(cam, dx, dy) {
  cam.azimuth -= dx * ORBIT_SPEED;
  cam.elevation = clamp(cam.elevation + dy * ORBIT_SPEED, -1.2, 1.4);
}

export function zoomLocal(cam, factor) {
  cam.distance = clamp(cam.distance * factor, 1, 8);
}

export function isLocalCamera(cam) {
  return cam != null && [cam.distance, cam.azimuth, cam.elevation].every(Number.isFinite);
}
