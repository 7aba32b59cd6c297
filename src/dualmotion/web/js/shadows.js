// The top-5 candidates of a query as dashed "shadow" polylines (the paper's
// shadow guidance), ranked: the best drawn strongest. They are drawn in
// screen space from the polylines the server returns in the stroke's own
// pixels, so they line up with the stroke by construction; under another
// camera, from where they lie (the ground, or a limb's body-frame path).
// Each ends in its rank's number, moved aside where another covers it.
//
//   const shadows = new Shadows();
//   shadows.set(matches, cameraJson, { onGround: true });  // or along3d: each match's 3-D path
//   shadows.layout(currentCameraJson);
//   const i = shadows.hit([x, y]);            // -1 when nothing is near
//   shadows.draw(ctx, { chosen: 'clip@40', hovered: i });  // chosen: the applied match's matchKey

import { spreadMarkers } from './end_markers.js';
import { anchorPath, distanceToPath, pathOnScreen } from './screen_path.js';
import { matchKey } from './sequence.js';

const HIT_TOLERANCE = 16; // CSS pixels: generous for fingers
const MARKER_RADIUS = 9;
const COLOR = [15, 118, 110]; // teal, apart from the ink of the stroke and the blue UI
const CHOSEN = [217, 72, 15];

const rgba = ([r, g, b], a) => `rgba(${r}, ${g}, ${b}, ${a})`;

export class Shadows {
  constructor() {
    this.matches = [];
    this.paths = [];
    this.screen = [];
    this.markers = []; // where each shadow's number was drawn last (CSS pixels), or null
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
    const styles = this.screen.map((points, i) => {
      const isChosen = matchKey(this.matches[i]) === chosen;
      return { color: isChosen ? CHOSEN : COLOR, strength: 1 - i * 0.16, dash: isChosen ? [12, 5] : [9, 7] };
    });
    // Weakest first so the best lies on top.
    for (let i = this.screen.length - 1; i >= 0; i--) {
      const points = this.screen[i];
      if (!points || points.length < 2) continue;
      const { color, strength, dash } = styles[i];
      ctx.lineWidth = (i === 0 ? 4 : 2.75) + (i === hovered ? 2 : 0);
      ctx.strokeStyle = rgba(color, i === hovered ? 1 : strength);
      ctx.setLineDash(dash);
      ctx.beginPath();
      ctx.moveTo(points[0][0], points[0][1]);
      for (const [x, y] of points.slice(1)) ctx.lineTo(x, y);
      ctx.stroke();
    }
    // The numbers over every line, each where it can be read (end_markers.js), a thin lead to its end.
    this.markers = spreadMarkers(this.screen.map((p) => (p && p.length > 1 ? p[p.length - 1] : null)), MARKER_RADIUS);
    ctx.setLineDash([]);
    for (let i = this.screen.length - 1; i >= 0; i--) {
      const spot = this.markers[i];
      if (!spot) continue;
      const { color, strength } = styles[i];
      const [ex, ey] = this.screen[i][this.screen[i].length - 1];
      const fill = rgba(color, Math.max(strength, 0.6));
      if (spot[0] !== ex || spot[1] !== ey) {
        ctx.lineWidth = 1.5;
        ctx.strokeStyle = fill;
        ctx.beginPath();
        ctx.moveTo(ex, ey);
        ctx.lineTo(spot[0], spot[1]);
        ctx.stroke();
      }
      ctx.fillStyle = fill;
      ctx.beginPath();
      ctx.arc(spot[0], spot[1], MARKER_RADIUS, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillStyle = '#fff';
      ctx.font = '600 11px system-ui, sans-serif';
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText(String(i + 1), spot[0], spot[1] + 0.5);
    }
    ctx.restore();
  }
}
