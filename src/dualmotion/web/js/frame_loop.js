// Drawing every animation frame: the player's clock, the character at its
// frame, the stage's camera (the local one follows the body), the 3-D view
// and the reference inset, then the 2-D overlay (stroke, shadows, a
// sequence's junctions), the segment bar and the control panel.
//
//   startFrameLoop(page);

import { context } from './context.js';
import { renderControls } from './control_panel.js';
import { applyGlobalCamera } from './global_camera.js';
import { applyLocalCamera } from './local_camera.js';
import { drawOverlay } from './shadow_layer.js';

export function startFrameLoop(page) {
  let lastTime = performance.now();
  const controls = document.querySelector('.controls');

  function animate(now) {
    requestAnimationFrame(animate); // first: one failing frame must not stop the view
    const { view, player, state, ui } = page;
    const dt = Math.min(0.1, (now - lastTime) / 1000);
    lastTime = now;
    view.resize();
    player.tick(dt);
    const m = page.preview ?? page.motion;
    const f = player.frame;
    page.character?.setFrame(f);
    const local = state.stage === 'local' && m;
    if (local) applyLocalCamera(ui.localCam, view.camera, m.com[f], m.heading[f]);
    else applyGlobalCamera(ui.globalCam, view.camera);
    page.timeline.fade(view.camera.position, local ? ui.localCam.distance : null);
    page.limbPath.update(f);
    page.reference.update(dt, player.playing);
    view.render();
    if (page.reference.motion) view.renderInset(page.reference.rect(page.canvas), page.reference.camera);
    drawOverlay(page);
    const c = context(page);
    page.segmentBar.render(c.kind === 'global' ? state.sequence?.segments ?? null : null, state.sequence?.segment ?? null, f);
    renderControls(controls, {
      playing: player.playing, frame: f, frames: player.frames, timeline: ui.timeline,
      interval: ui.interval, radius: ui.localCam.distance, stage: state.stage,
    });
  }

  requestAnimationFrame(animate);
}
