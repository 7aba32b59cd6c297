// The Load dialog: past designs to reopen (most recent first), a new design
// (two-stage, or the paper's one-stage baseline), or a BVH file to show as
// a reference motion.
//
//   bindLoadDialog(dialog, { openDesign: (id) => {}, newDesign: (mode) => {}, reference: (file) => {} });
//   await showLoadDialog(dialog, currentId);

import { listDesigns } from './api.js';

export function bindLoadDialog(dialog, actions) {
  for (const button of dialog.querySelectorAll('[data-new]')) {
    button.addEventListener('click', () => {
      dialog.close();
      actions.newDesign(button.dataset.new);
    });
  }
  const file = dialog.querySelector('input[type="file"]');
  file.addEventListener('change', () => {
    const [chosen] = file.files;
    file.value = '';
    dialog.close();
    if (chosen) actions.reference(chosen);
  });
  dialog.querySelector('.design-list').addEventListener('click', (e) => {
    const button = e.target.closest('button[data-design]');
    if (!button) return;
    dialog.close();
    actions.openDesign(button.dataset.design);
  });
}

const when = (iso) => new Date(iso).toLocaleString(undefined, { dateStyle: 'medium', timeStyle: 'short' });

/** Open the dialog with a fresh list of designs; rejects (for a toast) if the list cannot be read. */
export async function showLoadDialog(dialog, currentId) {
  const list = dialog.querySelector('.design-list');
  list.replaceChildren();
  dialog.showModal();
  const designs = await listDesigns();
  if (!designs.length) {
    const empty = document.createElement('li');
    empty.className = 'empty';
    empty.textContent = 'No saved designs yet: draw a stroke and it is saved as you go.';
    list.append(empty);
  }
  for (const d of designs) {
    const item = document.createElement('li');
    const button = document.createElement('button');
    button.type = 'button';
    button.dataset.design = String(d.id);
    button.dataset.testid = `design-${d.id}`;
    const name = document.createElement('span');
    name.textContent = d.name;
    if (String(d.id) === String(currentId)) name.className = 'current';
    const time = document.createElement('span');
    time.className = 'when';
    time.textContent = `edited ${when(d.updated)}`;
    button.append(name, time);
    item.append(button);
    list.append(item);
  }
}
