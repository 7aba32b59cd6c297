// The top-5 candidates of a query as dashed "shadow" polylines (the paper's
// shadow guidance), ranked: the best drawn strongest. They are drawn in
// screen space from the polylines the server returns in the stroke's own
// pixels, so they line up with the stroke by construction; under another
// camera, from where they lie (the ground, or a limb's body-frame path).
//
//   const shadows = new Shadows();
//   shadows.set(matches, cameraJson, { onGround: true });  // or along3d: each match's 3-D path
//   shadows.layout(currentCameraJson);
//   const i = shadows.hit([x, y]);            // -1 when nothing is near
//   shadows.draw(ctx, { chosen: 'clip@40', hovered: i });  // chosen: the applied match's matchKey

import { anchorPath, distanceToPath, pathOnScreen } from './screen_path.js';
import { matchKey } from './sequence.js';

const HIT_TOLERANCE = 16; // CSS pixels: generous for fingers
const COLOR = [15, 118, 110]; // teal, apart from the ink of the stroke and the blue UI
const CHOSEN = [217, 72, 15];

const rgba = ([r, g, b], a) => `rgba(${r}, ${g}, ${b}, ${a})`;

export class Shadows {
  constructor() {
    this.matches = [];
    this.paths = [];
    this.screen = [];
  }

  get count() {
    return this.matches.length;
  }

  set(matches, camera, { onGround = false, along3d = false } = {}) {
    this.matches = matches;
    this.paths = matches.map((m) => anchorPath(m.polyline, camera, { onGround, space: along3d ? m.path : null }));
    this.screen = [];
  }

  clear() {
    this.set([], null);
  }

  layout(camera) {
    this.screen = this.paths.map((p) => pathOnScreen(p, camera));
  }

  hit(point) {
    return this.nearest(point).index;
  }

  /** The shadow nearest a pixel within reach of a finger, and how near: { index: -1 } if none. */
  nearest(point) {
    let index = -1;
    let distance = HIT_TOLERANCE;
    this.screen.forEach((points, i) => {
      if (!points || points.length === 0) return;
      const d = distanceToPath(points, point);
      if (d < distance) [index, distance] = [i, d];
    });
    return { index, distance };
  }

  draw(ctx, { chosen, hovered }) {
    ctx.save();
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    // Weakest first so the best lies on top.
    for (let i = this.screen.length - 1; i >= 0; i--) {
      const points = this.screen[i];
      if (!points || points.length < 2) continue;
      const isChosen = matchKey(this.matches[i]) === chosen;
      const strength = 1 - i * 0.16;
      ctx.lineWidth = (i === 0 ? 4 : 2.75) + (i === hovered ? 2 : 0);
      ctx.strokeStyle = rgba(isChosen ? CHOSEN : COLOR, i === hovered ? 1 : strength);
      ctx.setLineDash(isChosen ? [12, 5] : [9, 7]);
      ctx.beginPath();
      ctx.moveTo(points[0][0], points[0][1]);
      for (const [x, y] of points.slice(1)) ctx.lineTo(x, y);
      ctx.stroke();
      const [x, y] = points[points.length - 1];
      ctx.setLineDash([]);
      ctx.fillStyle = rgba(isChosen ? CHOSEN : COLOR, Math.max(strength, 0.6));
      ctx.beginPath();
      ctx.arc(x, y, 9, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillStyle = '#fff';
      ctx.font = '600 11px system-ui, sans-serif';
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText(String(i + 1), x, y + 0.5);
    }
    ctx.restore();
  }
}
