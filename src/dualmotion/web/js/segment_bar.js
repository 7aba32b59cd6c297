// The segments of a sequence design as a bar over the view: one button per
// segment, as wide as it is long, so the boundaries between buttons are where
// segments meet (the timeline's junction marks). The segment playing is
// marked, the one whose alternatives are shown is pressed; a button selects
// its segment. Rebuilt only when the segments change (render runs every frame).
//
//   const bar = new SegmentBar(element, (i) => selectSegment(i), stagePanel);
//   bar.render(state.sequence?.segments ?? null, state.sequence?.segment ?? null, player.frame);

import { segmentFrames, segmentOfFrame } from './sequence.js';

const GAP = 12; // px between the stage panel and the bar

export class SegmentBar {
  constructor(element, select, below) {
    this.element = element;
    // Just under the stage panel, however many rows it wraps to (on a phone the word box takes a row).
    new ResizeObserver(() => { element.style.top = `${below.offsetTop + below.offsetHeight + GAP}px`; }).observe(below);
    this.select = select;
    this.key = null;
    this.buttons = [];
  }

  render(segments, selected, frame) {
    const key = segments ? JSON.stringify(segments) : null;
    if (key !== this.key) this.build(segments, key);
    if (!segments) return;
    const playing = segmentOfFrame(segments, frame);
    this.buttons.forEach((b, i) => {
      b.setAttribute('aria-pressed', String(i === selected));
      b.classList.toggle('playing', i === playing);
    });
  }

  build(segments, key) {
    this.key = key;
    this.element.replaceChildren();
    this.element.hidden = !segments || segments.length < 2;
    this.buttons = (segments ?? []).map((s, i) => {
      const b = document.createElement('button');
      b.type = 'button';
      b.dataset.testid = `segment-${i}`;
      b.textContent = String(i + 1);
      b.title = `Segment ${i + 1}: ${s.clip} frames ${s.start}–${s.stop - 1}. Tap for other motions here, the rest kept`;
      b.style.flexGrow = String(segmentFrames(segments)[i]);
      b.addEventListener('click', () => this.select(i));
      return b;
    });
    this.element.append(...this.buttons);
  }
}
