// "Searching…" beside the stroke once an answer has taken longer than
// SLOW_MS, so a person never waits on a silent page; with no stroke on
// screen (other motions for a segment, say) it stands over the upper middle
// of the view.
//
//   const search = new SearchStatus(element);
//   search.track(request);                 // a query on its way; returns it
//   search.render(anchor, view.size);      // every frame: anchor [x, y] CSS px, or null

const SLOW_MS = 300;
const GAP = 14; // CSS pixels between the stroke's end and the label
const MARGIN = 8;

export const SEARCHING = 'Searching…';

export class SearchStatus {
  constructor(element) {
    this.element = element;
    this.label = element.querySelector('.label');
    this.waiting = new Set(); // { start } (ms) of the queries on their way
    this.shown = null;
  }

  track(request) {
    const entry = { start: performance.now() };
    this.waiting.add(entry);
    return request.finally(() => this.waiting.delete(entry));
  }

  /** What to say now, or '' for nothing. */
  message(now = performance.now()) {
    for (const { start } of this.waiting) if (now - start > SLOW_MS) return SEARCHING;
    return '';
  }

  render(anchor, { width, height }) {
    const message = this.message();
    const key = message && `${message} ${anchor ? anchor.map(Math.round).join(',') : 'middle'}`;
    if (key === this.shown) return;
    this.shown = key;
    this.element.hidden = !message;
    if (!message) return;
    this.label.textContent = message;
    const box = this.element.getBoundingClientRect();
    let left = (width - box.width) / 2;
    let top = 0.3 * height; // clear of the stage panel, the segment bar and the toasts
    if (anchor) {
      // To the right of the stroke's end and a little above it, kept inside the view.
      left = anchor[0] + GAP + box.width <= width - MARGIN ? anchor[0] + GAP : anchor[0] - GAP - box.width;
      top = anchor[1] - GAP - box.height;
    }
    this.element.style.left = `${Math.round(Math.min(Math.max(MARGIN, left), width - box.width - MARGIN))}px`;
    this.element.style.top = `${Math.round(Math.min(Math.max(MARGIN, top), height - box.height - MARGIN))}px`;
  }
}
