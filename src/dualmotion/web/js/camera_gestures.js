// Camera gestures on the view (a drag in select, pan or zoom mode, right or
// middle drag, two fingers, the wheel) move the current stage's camera: the
// global stage's free orbit, or the local stage's sphere around the body.
// Reset view (R) takes the stage's camera back to where it starts.
//
//   new StrokeInput(canvas, { ...cameraGestures(page), ... });
//   resetView(page);

import { viewChanged } from './design_state.js';
import { defaultGlobalCamera, orbitGlobal, panGlobal, zoomGlobal } from './global_camera.js';
import { defaultLocalCamera, orbitLocal, zoomLocal } from './local_camera.js';

export function resetView(page) {
  if (page.state.stage === 'local') page.ui.localCam = defaultLocalCamera();
  else page.ui.globalCam = defaultGlobalCamera();
  viewChanged(page, true);
}

export function cameraGestures(page) {
  const { ui, view } = page;
  const local = () => page.state.stage === 'local';
  return {
    orbit: (dx, dy) => {
      if (local()) orbitLocal(ui.localCam, dx, dy);
      else orbitGlobal(ui.globalCam, dx, dy);
      viewChanged(page);
    },
    pan: (dx, dy) => {
      // The local camera looks at the centre of mass by definition: there a pan turns it around the body.
      if (local()) orbitLocal(ui.localCam, dx, dy);
      else panGlobal(ui.globalCam, dx, dy, view.camera.fov, view.size.height);
      viewChanged(page);
    },
    zoom: (factor) => {
      if (local()) zoomLocal(ui.localCam, factor);
      else zoomGlobal(ui.globalCam, factor);
      viewChanged(page);
    },
  };
}
