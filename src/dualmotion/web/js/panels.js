// The page's words and buttons, written from its state: the tool and stage
// panels, the hint over the view, the caption naming a shadow and the status
// line. Called whenever something they show may have changed.
//
//   refreshUi(page);

import { showBalance } from './balance_toggle.js';
import { candidateText } from './candidate_label.js';
import { LIMB_NAMES, chosenKey, context, record } from './context.js';
import { showWords } from './pace_controls.js';
import { followNote, renderFollow } from './follow.js';
import { $ } from './page.js';
import { renderToolbar } from './toolbar.js';

/** What to draw next, before the context's first stroke ('' once there is one, or while drawing). */
export function hintText(page) {
  if (page.session) return '';
  const c = context(page);
  if (record(page, c)) return '';
  if (c.kind === 'global') return 'Draw where the character should go';
  if (!page.motion) return 'Choose Path and draw where the character should go first';
  if (c.kind === 'local' && page.state.sequence) return `Draw how the ${LIMB_NAMES[c.limb]} should move around the body, over the whole motion`;
  if (c.kind === 'local') return `Draw how the ${LIMB_NAMES[c.limb]} should move around the body`;
  return `Draw the ${LIMB_NAMES[c.limb]}'s path on the moving character`;
}

export function refreshUi(page) {
  const { state, ui, design } = page;
  const c = context(page);
  renderToolbar(document, {
    tool: ui.tool, stage: state.stage, mode: state.mode,
    target: state.mode === 'one-stage' ? ui.target : state.limb,
    canUndo: !!design.design?.can_undo, canRedo: !!design.design?.can_redo,
    canSave: !!design.id && !!(state.global || state.sequence), canLocal: !!page.motion, overShadow: ui.hovered >= 0,
  });
  showWords(page);
  const hint = $('hint');
  hint.textContent = hintText(page);
  hint.hidden = !hint.textContent;
  const caption = $('candidate');
  caption.textContent = page.session ? '' : [candidateText(page.shadows.matches, ui.hovered, chosenKey(page, c), page.fps,
    state.sequence?.segment ?? null), ui.hovered < 0 ? followNote(page) : ''].filter(Boolean).join(' · ');
  caption.hidden = !caption.textContent;
  renderFollow(page);
  const where = c.kind === 'global' ? 'Global stage' : c.kind === 'local' ? `Local stage · ${LIMB_NAMES[c.limb]}` : `One-stage · ${LIMB_NAMES[c.limb]}`;
  const saved = !design.id ? 'not saved yet' : ui.saving ? 'saving…' : 'saved';
  $('status').textContent = `${design.design?.name ?? 'New design'} · ${saved} · ${where}`;
  showBalance(page);
}
