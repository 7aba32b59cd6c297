// The Save dialog: the animation as BVH on the database's skeleton, or on a
// skeleton of the user's own (a BVH file; the server retargets the design onto
// it, its rest pose or first frame being the rest).
//
//   bindSaveDialog(dialog, { database: () => {}, target: (file) => {} });
//   dialog.showModal();

export function bindSaveDialog(dialog, actions) {
  dialog.querySelector('[data-save="database"]').addEventListener('click', () => {
    dialog.close();
    actions.database();
  });
  const file = dialog.querySelector('input[type="file"]');
  file.addEventListener('change', () => {
    const [chosen] = file.files;
    file.value = '';
    dialog.close();
    if (chosen) actions.target(chosen);
  });
}
