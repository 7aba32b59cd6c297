// Readable messages over the view: errors stay until dismissed or replaced
// by a few newer ones, information fades by itself. The same message again
// while it shows collapses into it ("Undone ×3") and shows for longer.
// Nothing fails silently: every caught error of the page ends here.
//
//   toast('Saved');
//   toastError(error);   // an Error (its message) or a string
//   button.onclick = reporting(async () => {...});   // its failure a toast, never only the console

const MAX_TOASTS = 3;
const INFO_MS = 2600;
const ERROR_MS = 9000;

let container = null;

export function initToasts(element) {
  container = element;
}

function show(message, kind, ms) {
  const same = [...container.children].find((t) => t.dataset.message === message && t.dataset.kind === kind);
  const item = same ?? document.createElement('div');
  if (same) {
    clearTimeout(Number(same.dataset.timer));
    same.dataset.count = String(Number(same.dataset.count) + 1);
    same.textContent = `${message} ×${same.dataset.count}`;
  } else {
    item.className = `toast ${kind}`;
    item.dataset.testid = `toast-${kind}`;
    Object.assign(item.dataset, { message, kind, count: '1' });
    item.textContent = message;
    item.addEventListener('click', () => item.remove());
  }
  container.append(item); // the newest last, a repeated one too
  while (container.children.length > MAX_TOASTS) container.firstElementChild.remove();
  item.dataset.timer = String(setTimeout(() => item.remove(), ms));
}

export const toast = (message) => show(message, 'info', INFO_MS);

export function toastError(error) {
  const message = typeof error === 'string' ? error : error?.message || String(error);
  console.error(error);
  if (error?.status === 401) return; // the sign-in panel says it (sign_in.js)
  show(message, 'error', ERROR_MS);
}

/** `action` as a function whose failure (thrown or rejected) is shown as an error toast. */
export const reporting = (action) => (...args) => Promise.resolve().then(() => action(...args)).catch(toastError);
