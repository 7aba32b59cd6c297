// The Balance toggle: whether the design's motion is balanced after grafting
// (the server shifts the pelvis and leans the trunk so that the character
// stands over its feet as its body did). It is the design's, not this
// browser's: the state's `balance` (absent: on), so turning it is an undo
// step, and the motion shown, the exports and the local queries' shadows all
// follow it (motions.js puts it in the design's choice).
//
//   bindBalance(page);   // once
//   showBalance(page);   // whenever the state may have changed (refreshUi)

import { commit } from './design_state.js';

const box = () => document.querySelector('[data-testid="balance"]');

export function bindBalance(page) {
  box().addEventListener('change', (e) => {
    const { balance, ...rest } = page.state;
    page.state = e.target.checked ? rest : { ...rest, balance: false };
    commit(page, e.target.checked ? 'Balance on' : 'Balance off');
  });
}

/** The toggle as the state says; only a design with a body has anything to balance. */
export function showBalance(page) {
  const input = box();
  input.checked = page.state.balance !== false;
  input.disabled = !(page.state.global || page.state.sequence);
}
