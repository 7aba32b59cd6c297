// The Load dialog: past designs to reopen (most recent first, each named from
// what it holds until renamed here, with the time of its last edit to the
// second), a new design (two-stage, or the paper's one-stage baseline), or a
// BVH file to show as a reference motion.
//
//   bindLoadDialog(dialog, { openDesign: (id) => {}, newDesign: (mode) => {}, reference: (file) => {},
//                            rename: async (id, name) => {} });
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
    const rename = e.target.closest('button[data-rename]');
    if (rename) {
      editName(dialog, rename.closest('li'), actions);
      return;
    }
    const button = e.target.closest('button[data-design]');
    if (!button) return;
    dialog.close();
    actions.openDesign(button.dataset.design);
  });
}

const when = (iso) => new Date(iso).toLocaleString(undefined, { dateStyle: 'medium', timeStyle: 'medium' });

/** Open the dialog with a fresh list of designs; rejects (for a toast) if the list cannot be read. */
export async function showLoadDialog(dialog, currentId) {
  dialog.dataset.current = currentId ?? '';
  dialog.querySelector('.design-list').replaceChildren();
  dialog.showModal();
  await fill(dialog);
}

async function fill(dialog) {
  const list = dialog.querySelector('.design-list');
  const designs = await listDesigns();
  list.replaceChildren();
  if (!designs.length) {
    const empty = document.createElement('li');
    empty.className = 'empty';
    empty.textContent = 'No saved designs yet: draw a stroke and it is saved as you go.';
    list.append(empty);
  }
  for (const d of designs) {
    const item = document.createElement('li');
    item.dataset.id = String(d.id);
    const open = document.createElement('button');
    open.type = 'button';
    open.className = 'open';
    open.dataset.design = String(d.id);
    open.dataset.testid = `design-${d.id}`;
    const name = document.createElement('span');
    name.className = String(d.id) === dialog.dataset.current ? 'name current' : 'name';
    name.textContent = d.name;
    name.title = d.name;
    const time = document.createElement('span');
    time.className = 'when';
    time.textContent = `edited ${when(d.updated)}`;
    open.append(name, time);
    const rename = document.createElement('button');
    rename.type = 'button';
    rename.className = 'rename';
    rename.dataset.rename = String(d.id);
    rename.dataset.testid = `rename-${d.id}`;
    rename.title = 'Rename';
    rename.ariaLabel = `Rename ${d.name}`;
    rename.innerHTML = '<svg><use href="#i-rename"/></svg>';
    item.append(open, rename);
    list.append(item);
  }
}

/** The design's name as a text box in its row: Enter (or leaving it) renames, Escape keeps the name. */
function editName(dialog, item, actions) {
  const open = item.querySelector('button.open');
  const before = open.querySelector('.name').textContent;
  const input = document.createElement('input');
  input.type = 'text';
  input.className = 'rename-input';
  input.dataset.testid = `rename-input-${item.dataset.id}`;
  input.value = before;
  input.maxLength = 200;
  input.ariaLabel = 'Design name';
  open.hidden = true;
  item.prepend(input);
  input.focus();
  input.select();
  let done = false;
  const finish = async (keep) => {
    if (done) return;
    done = true;
    const name = input.value.trim();
    if (!keep && name && name !== before) await actions.rename(item.dataset.id, name);
    await fill(dialog);
  };
  input.addEventListener('keydown', (e) => {
    if (e.key !== 'Enter' && e.key !== 'Escape') return;
    e.preventDefault(); // neither submit the dialog's form nor close the dialog
    e.stopPropagation();
    finish(e.key === 'Escape');
  });
  input.addEventListener('blur', () => finish(false));
}
