// Switching stage (global / local) and limb, from the stage panel or a key.
// Two-stage designs pick a limb in the local stage only; one-stage designs
// draw the path or any limb in the one global view.
//
//   setStage(page, 'local');
//   setLimb(page, 'left_hand');   // 'body' for the path

import { showCharacter } from './character.js';
import { viewChanged } from './design_state.js';
import { syncShadows } from './shadow_layer.js';
import { toast } from './toast.js';

export function setStage(page, stage) {
  const { state } = page;
  if (stage === state.stage) return;
  if (stage === 'local' && state.mode === 'one-stage') {
    toast('One-stage mode draws every stroke in the global view: choose a limb instead.');
    return;
  }
  if (stage === 'local' && !page.motion) {
    toast('Draw where the character should go first; then refine a limb here.');
    return;
  }
  state.stage = stage;
  syncShadows(page);
  showCharacter(page);
  viewChanged(page, true);
}

export function setLimb(page, limb) {
  const { state } = page;
  if (state.mode === 'one-stage') {
    page.ui.target = limb;
  } else if (limb === 'body') {
    setStage(page, 'global');
    return;
  } else {
    state.limb = limb;
    if (state.stage !== 'local') {
      setStage(page, 'local');
      return;
    }
  }
  syncShadows(page);
  showCharacter(page);
  viewChanged(page, true);
}
