// Queries while the pen moves: partial strokes are sent at most every
// `interval` ms, one request at a time, and only the latest points count
// (an answer for points that have since grown is still shown, being the
// newest we have, but is never followed by an older one). The full query at
// the end of the stroke aborts any partial one and supersedes it.
//
//   const live = new LiveQuery((points, partial, signal) => queryGlobal({...}), {
//     partial: (result) => showShadows(result.matches),
//     error: (e) => toast(e.message),
//   });
//   live.update(points);                 // on every pointer move
//   const result = await live.finish(points);   // null if superseded

const MIN_PARTIAL_POINTS = 4;

export class LiveQuery {
  constructor(send, { partial, error }, interval = 90) {
    this.send = send;
    this.onPartial = partial;
    this.onError = error;
    this.interval = interval;
    this.generation = 0;
    this.inFlight = null; // AbortController of the partial request being answered
    this.pending = null; // latest points not yet sent
    this.timer = 0;
    this.lastSent = -Infinity;
  }

  update(points) {
    if (points.length < MIN_PARTIAL_POINTS) return;
    this.pending = points.slice();
    this.pump();
  }

  pump() {
    if (this.inFlight || !this.pending || this.timer) return;
    const wait = this.lastSent + this.interval - performance.now();
    if (wait > 0) {
      this.timer = setTimeout(() => { this.timer = 0; this.pump(); }, wait);
      return;
    }
    const points = this.pending;
    const generation = this.generation;
    const controller = new AbortController();
    this.pending = null;
    this.inFlight = controller;
    this.lastSent = performance.now();
    this.send(points, true, controller.signal)
      .then((result) => { if (generation === this.generation) this.onPartial(result); })
      .catch((e) => { if (e.name !== 'AbortError' && generation === this.generation) this.onError(e); })
      .finally(() => {
        if (this.inFlight === controller) this.inFlight = null;
        if (generation === this.generation) this.pump();
      });
  }

  /** Stop partial queries (the stroke was cancelled or is being finished). */
  cancel() {
    this.generation += 1;
    clearTimeout(this.timer);
    this.timer = 0;
    this.pending = null;
    this.inFlight?.abort();
    this.inFlight = null;
  }

  /** The full query; resolves to null when another stroke or a cancel came first. */
  async finish(points) {
    this.cancel();
    const generation = this.generation;
    const result = await this.send(points, false, undefined);
    return generation === this.generation ? result : null;
  }
}
