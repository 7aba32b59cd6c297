// What the search engine is doing, shown beside the stroke so a person never
// waits on a silent page: "Searching…" once an answer has taken longer than
// SLOW_MS, and "Starting the search engine…" while the server still warms
// up (its /api/info says ready: false; asked again every READY_POLL_MS
// until it is ready). With no stroke on screen it stands over the upper middle of the view.
//
//   const search = new SearchStatus(element);
//   const info = await search.watchReady(api.info);   // the first answer; later ones only update
//   search.track(request);                             // a query on its way; returns it
//   search.render(anchor, view.size);                  // every frame: anchor [x, y] CSS px, or null

const SLOW_MS = 300;
const READY_POLL_MS = 1000;
const GAP = 14; // CSS pixels between the stroke's end and the label
const MARGIN = 8;

export const STARTING = 'Starting the search engine…';
export const SEARCHING = 'Searching…';

export class SearchStatus {
  constructor(element) {
    this.element = element;
    this.label = element.querySelector('.label');
    this.waiting = new Set(); // start times (ms) of the queries on their way
    this.ready = true;
    this.shown = null;
  }

  /** Ask `info()` (/api/info) now, and again until the server says it is ready; resolves to the first answer. */
  async watchReady(info) {
    const first = await info();
    this.ready = first.ready !== false;
    const poll = () => setTimeout(() => info().then((i) => { this.ready = i.ready !== false; }, () => {})
      .finally(() => { if (!this.ready) poll(); }), READY_POLL_MS);
    if (!this.ready) poll();
    return first;
  }

  track(request) {
    const entry = { start: performance.now() };
    this.waiting.add(entry);
    return request.finally(() => this.waiting.delete(entry));
  }

  /** What to say now, or '' for nothing. */
  message(now = performance.now()) {
    if (!this.ready) return STARTING;
    for (const { start } of this.waiting) if (now - start > SLOW_MS) return SEARCHING;
    return '';
  }

  render(anchor, { width, height }) {
    const message = this.message();
    const key = message && `${message} ${anchor ? anchor.map(Math.round).join(',') : 'top'}`;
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
