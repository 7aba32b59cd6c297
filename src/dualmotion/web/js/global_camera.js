// The global stage's free camera as plain data: it orbits a target point on
// the ground, pans the target, zooms the distance. The state is what the
// design stores (camera_state.global), so a reload restores the exact view.
//
//   const cam = defaultGlobalCamera();
//   orbitGlobal(cam, dxPixels, dyPixels);
//   applyGlobalCamera(cam, threeCamera);   // sets matrixWorld (+ inverse)

import * as THREE from 'three';

const MIN_ELEVATION = 0.08; // radians: keep the eye above the ground
const MAX_ELEVATION = 1.5;
const ORBIT_SPEED = 0.008; // radians per CSS pixel

export const defaultGlobalCamera = () => ({ target: [0, 0.5, 1], distance: 7.5, azimuth: 0.55, elevation: 0.7 });

const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));

function globalEye(cam) {
  const c = Math.cos(cam.elevation);
  return [
    cam.target[0] + cam.distance * c * Math.sin(cam.azimuth),
    cam.target[1] + cam.distance * Math.sin(cam.elevation),
    cam.target[2] + cam.distance * c * Math.cos(cam.azimuth),
  ];
}

export function orbitGlobal(cam, dx, dy) {
  cam.azimuth -= dx * ORBIT_SPEED;
  cam.elevation = clamp(cam.elevation + dy * ORBIT_SPEED, MIN_ELEVATION, MAX_ELEVATION);
}

/** Move the target so the ground under the pointer follows it (`height` = canvas CSS height). */
export function panGlobal(cam, dx, dy, fovDeg, height) {
  const metresPerPixel = (2 * cam.distance * Math.tan((fovDeg * Math.PI) / 360)) / height;
  const right = [Math.cos(cam.azimuth), 0, -Math.sin(cam.azimuth)];
  const forward = [-Math.sin(cam.azimuth), 0, -Math.cos(cam.azimuth)];
  // Dragging down moves the ground toward the viewer, i.e. the target away.
  const u = -dx * metresPerPixel;
  const v = dy * metresPerPixel / Math.max(0.3, Math.sin(cam.elevation));
  cam.target[0] += u * right[0] + v * forward[0];
  cam.target[2] += u * right[2] + v * forward[2];
}

export function zoomGlobal(cam, factor) {
  cam.distance = clamp(cam.distance * factor, 1.2, 40);
}

export function applyGlobalCamera(cam, camera) {
  camera.position.fromArray(globalEye(cam));
  camera.up.set(0, 1, 0);
  camera.lookAt(new THREE.Vector3().fromArray(cam.target));
  camera.updateMatrix();
  camera.updateMatrixWorld(true);
}

/** Is the state usable (restored from a saved design, it may be anything)? */
export function isGlobalCamera(cam) {
  return cam != null && Array.isArray(cam.target) && cam.target.length === 3
    && [cam.distance, cam.azimuth, cam.elevation, ...cam.target].every(Number.isFinite);
}
