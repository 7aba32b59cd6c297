// The tool panel (undo, redo, load, save as BVH or glTF, draw, select, pan, zoom), the
// stage panel (global / local, and the limb: a limb with a graft of its own is marked) and
// Reset view, with their keyboard shortcuts. Buttons only call `actions`; `renderToolbar`
// shows the state it is given.
//
//   bindToolbar(document, { undo, redo, load, save, saveGlb, tool, stage, limb, togglePlay, resetView });
//   renderToolbar(document, { tool: 'draw', stage: 'global', target: 'body', mode: 'two-stage',
//                             canUndo: true, canRedo: false, canSave: true, canLocal: true, grafted: ['left_hand'] });

const LIMB_KEYS = { 1: 'head', 2: 'left_hand', 3: 'right_hand', 4: 'left_foot', 5: 'right_foot' };
const TOOL_KEYS = { d: 'draw', s: 'select', p: 'pan', z: 'zoom' };

export function bindToolbar(root, actions) {
  for (const button of root.querySelectorAll('[data-action]')) {
    button.addEventListener('click', () => actions[button.dataset.action]());
  }
  for (const button of root.querySelectorAll('[data-tool]')) {
    button.addEventListener('click', () => actions.tool(button.dataset.tool));
  }
  for (const button of root.querySelectorAll('[data-stage]')) {
    button.addEventListener('click', () => actions.stage(button.dataset.stage));
  }
  for (const button of root.querySelectorAll('[data-limb]')) {
    button.addEventListener('click', () => actions.limb(button.dataset.limb));
  }
  window.addEventListener('keydown', (e) => shortcut(e, actions));
}

function shortcut(e, actions) {
  if (e.target.closest?.('input:not([type="range"]):not([type="checkbox"]), textarea, dialog[open]') || e.altKey) return;
  const key = e.key.toLowerCase();
  const command = e.ctrlKey || e.metaKey;
  let run = null;
  if (command && key === 'z') run = e.shiftKey ? actions.redo : actions.undo;
  else if (command && key === 'y') run = actions.redo;
  else if (command) return;
  else if (key === 'g') run = () => actions.stage('global');
  else if (key === 'l') run = () => actions.stage('local');
  else if (key === 'r') run = actions.resetView;
  else if (TOOL_KEYS[key]) run = () => actions.tool(TOOL_KEYS[key]);
  else if (LIMB_KEYS[key]) run = () => actions.limb(LIMB_KEYS[key]);
  else if (key === ' ' && !['BUTTON', 'INPUT'].includes(e.target.tagName)) run = actions.togglePlay;
  if (!run) return;
  e.preventDefault();
  run();
}

const check = (button, on) => button.setAttribute(button.closest('[role="radiogroup"]') ? 'aria-checked' : 'aria-pressed', String(on));

export function renderToolbar(root, ui) {
  root.querySelector('[data-action="undo"]').disabled = !ui.canUndo;
  root.querySelector('[data-action="redo"]').disabled = !ui.canRedo;
  root.querySelector('[data-action="save"]').disabled = !ui.canSave;
  for (const b of root.querySelectorAll('[data-action="saveGlb"]')) b.disabled = !ui.canSave;
  for (const b of root.querySelectorAll('[data-tool]')) check(b, b.dataset.tool === ui.tool);
  for (const b of root.querySelectorAll('[data-stage]')) check(b, b.dataset.stage === ui.stage);
  const local = root.querySelector('[data-stage="local"]');
  local.hidden = ui.mode === 'one-stage';
  local.disabled = !ui.canLocal;
  local.title = ui.canLocal ? 'Local stage: what a limb does (L)' : 'Draw the path first, then refine a limb here (L)';
  // One-stage draws the path or a limb in the one global view; two-stage picks a limb only locally.
  const limbs = root.querySelector('[data-testid="limbs"]');
  limbs.hidden = ui.mode !== 'one-stage' && ui.stage !== 'local';
  root.querySelector('[data-limb="body"]').hidden = ui.mode !== 'one-stage';
  for (const b of root.querySelectorAll('[data-limb]')) {
    check(b, b.dataset.limb === ui.target);
    const grafted = ui.grafted.includes(b.dataset.limb);
    b.classList.toggle('grafted', grafted);
    if (grafted) b.setAttribute('aria-description', 'has a motion of its own'); else b.removeAttribute('aria-description');
  }
  root.querySelector('.stage-view').className = `stage-view tool-${ui.tool}${ui.overShadow ? ' over-shadow' : ''}`;
}
