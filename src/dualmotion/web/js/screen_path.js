// A path in canvas pixels, remembered with the camera it was drawn or
// projected under. A path on the ground (the global stroke and its shadows)
// is lifted onto y = 0 through that camera, so it stays on the ground while
// the camera orbits; a path given with its 3-D points (a limb's shadow: its
// path in the frame the camera's matrix takes, the body frame for the local
// camera, the world for the one-stage view) is projected through the camera
// of the moment; any other path (a limb's stroke) is only shown while the
// camera is the one it was made with.
//
//   const path = anchorPath(points, cameraJson, { onGround: true });
//   const shadow = anchorPath(match.polyline, cameraJson, { space: match.path });
//   const onScreen = pathOnScreen(path, currentCameraJson); // null: not drawable now

import * as THREE from 'three';

const EPSILON = 1e-6;

/** Pixel of a point under a camera (null behind the eye). */
export function projectPoint(camera, p) {
  const m = camera.view_projection;
  const x = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
  const y = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
  const w = m[3] * p[0] + m[7] * p[1] + m[11] * p[2] + m[15];
  if (w <= EPSILON) return null;
  return [((x / w + 1) / 2) * camera.width, ((1 - y / w) / 2) * camera.height];
}

/** Where the ray through a pixel meets the ground y = 0 (null above the horizon). */
function groundPoint(camera, inverse, [px, py]) {
  const nx = (2 * px) / camera.width - 1;
  const ny = 1 - (2 * py) / camera.height;
  const near = new THREE.Vector3(nx, ny, -1).applyMatrix4(inverse);
  const far = new THREE.Vector3(nx, ny, 1).applyMatrix4(inverse);
  const dy = far.y - near.y;
  if (Math.abs(dy) < EPSILON) return null;
  const t = -near.y / dy;
  if (t < 0) return null;
  return [near.x + t * (far.x - near.x), 0, near.z + t * (far.z - near.z)];
}

function sameCamera(a, b) {
  if (!a || !b || a.width !== b.width || a.height !== b.height) return false;
  const scale = Math.max(...a.view_projection.map(Math.abs), 1);
  return a.view_projection.every((v, i) => Math.abs(v - b.view_projection[i]) <= 1e-6 * scale);
}

export function anchorPath(points, camera, { onGround = false, space = null } = {}) {
  let lies = space ?? null; // the 3-D points the path stands for, if any
  if (onGround) {
    const inverse = new THREE.Matrix4().fromArray(camera.view_projection).invert();
    lies = points.map((p) => groundPoint(camera, inverse, p)).filter(Boolean);
  }
  return { points, camera, lies };
}

export function pathOnScreen(path, camera) {
  if (sameCamera(path.camera, camera)) return path.points;
  if (!path.lies) return null;
  return path.lies.map((p) => projectPoint(camera, p)).filter(Boolean);
}

/** Chaikin corner cutting: a smoother line through the same points, for display only. */
export function smoothPath(points, rounds = 2) {
  let p = points;
  for (let r = 0; r < rounds && p.length > 2; r++) {
    const next = [p[0]];
    for (let i = 0; i < p.length - 1; i++) {
      const [a, b] = [p[i], p[i + 1]];
      next.push([0.75 * a[0] + 0.25 * b[0], 0.75 * a[1] + 0.25 * b[1]], [0.25 * a[0] + 0.75 * b[0], 0.25 * a[1] + 0.75 * b[1]]);
    }
    next.push(p[p.length - 1]);
    p = next;
  }
  return p;
}

/** Distance from a pixel to a polyline, in pixels. */
export function distanceToPath(points, [x, y]) {
  let best = Infinity;
  for (let i = 0; i < points.length; i++) {
    const a = points[i];
    const b = points[Math.min(i + 1, points.length - 1)];
    const dx = b[0] - a[0];
    const dy = b[1] - a[1];
    const len2 = dx * dx + dy * dy;
    const t = len2 > 0 ? Math.min(1, Math.max(0, ((x - a[0]) * dx + (y - a[1]) * dy) / len2)) : 0;
    best = Math.min(best, Math.hypot(x - a[0] - t * dx, y - a[1] - t * dy));
  }
  return best;
}
