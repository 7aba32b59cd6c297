// The reference motion kept with the design (a BVH of the user's, shown in
// its own inset beside the character): loaded, restored when a design opens,
// closed. A newer load, close or design wins over an answer still on its way.
//
//   await loadReference(page, file);
//   restoreReference(page, design);   // a design just opened (asks only if it has one)
//   closeReference(page);

import * as api from './api.js';
import { track } from './page.js';
import { toast, toastError } from './toast.js';

let referenceToken = 0;

/** Where the reference stands: beside the character's start. */
function besideCharacter({ state }) {
  const [x, , z] = (state.global ?? state.sequence?.segments[0])?.placement.translation ?? [0, 0, 0];
  return [x + 1.5, 0, z];
}

export function clearReference(page) {
  referenceToken += 1;
  page.reference.clear();
}

export async function loadReference(page, file) {
  const token = ++referenceToken;
  const m = await page.design.setReference(file, page.state.mode); // null: refused, and already said so
  if (!m || token !== referenceToken) return;
  page.reference.load(m, besideCharacter(page));
  toast(`Reference: ${file.name}`);
}

export function restoreReference(page, design) {
  clearReference(page);
  if (!design.has_reference) return; // asking would only get a 404, an error in the console
  const token = referenceToken;
  track(page, api.getReference(design.id)).then((m) => {
    if (token === referenceToken) page.reference.load(m, besideCharacter(page));
  }, toastError);
}

export function closeReference(page) {
  clearReference(page);
  page.design.removeReference();
}
