// The page's words and buttons, written from its state: the tool and stage
// panels, the hint over the view, the caption naming a shadow (or saying
// what the teal lines are while a segment's alternatives show) and the
// status line (the design's name, whole in its tooltip; whether it is saved;
// the stage). Called whenever something they show may have changed.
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
    grafted: Object.keys((state.sequence ? state.sequence.limbs : state.limbs) ?? {}),
  });
  showWords(page);
  const hint = $('hint');
  hint.textContent = hintText(page);
  hint.hidden = !hint.textContent;
  const caption = $('candidate');
  caption.textContent = page.session ? '' : captionText(page, c);
  caption.hidden = !caption.textContent;
  renderFollow(page);
  const where = c.kind === 'global' ? 'Global stage' : c.kind === 'local' ? `Local stage · ${LIMB_NAMES[c.limb]}` : `One-stage · ${LIMB_NAMES[c.limb]}`;
  const saved = !design.id ? 'not saved yet' : ui.saving ? 'saving…' : 'saved';
  const name = $('design-name');
  name.textContent = design.design?.name ?? 'New design';
  name.title = name.textContent;
  $('save-state').textContent = `${saved} · ${where}`;
  showBalance(page);
}

/** The shadow hovered or chosen, how far Follow bent it; while other motions for a segment show,
 * what those teal lines are. */
function captionText(page, c) {
  const { state, ui, shadows } = page;
  const segment = state.sequence?.segment ?? null;
  const text = [candidateText(shadows.matches, ui.hovered, chosenKey(page, c), page.fps, segment),
    ui.hovered < 0 ? followNote(page) : ''].filter(Boolean).join(' · ');
  if (segment === null || c.kind !== 'global' || ui.hovered >= 0 || !shadows.count) return text;
  const teal = `Teal: other motions for segment ${segment + 1}, the rest kept; tap one to take it`;
  return text ? `${teal} · ${text}` : teal;
}
