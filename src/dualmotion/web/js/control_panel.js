// The control panel: play/pause, the frame slider (the highlighted frame of
// the timeline and the playback position), the timeline toggle, its frame
// interval, and the local camera's distance. Inputs call `actions`;
// `renderControls` writes what the page shows, touching the DOM only where
// something changed (it runs every animation frame).
//
//   bindControls(footer, { togglePlay, seek, timeline, interval, radius });
//   renderControls(footer, { playing, frame, frames, timeline, interval, radius, stage });

export function bindControls(root, actions) {
  const input = (id) => root.querySelector(`[data-testid="${id}"]`);
  root.querySelector('[data-testid="play"]').addEventListener('click', () => actions.togglePlay());
  input('frame').addEventListener('input', (e) => actions.seek(Number(e.target.value)));
  input('timeline').addEventListener('change', (e) => actions.timeline(e.target.checked));
  input('interval').addEventListener('input', (e) => actions.interval(Number(e.target.value)));
  input('radius').addEventListener('input', (e) => actions.radius(Number(e.target.value)));
}

const shown = new WeakMap(); // element -> last value written

function write(element, property, value) {
  const last = shown.get(element) ?? {};
  if (last[property] === value) return false;
  last[property] = value;
  shown.set(element, last);
  element[property] = value;
  return true;
}

export function renderControls(root, ui) {
  const get = (id) => root.querySelector(`[data-testid="${id}"]`);
  // Before the first motion (the standing character) there is nothing to play or scrub.
  const empty = ui.frames === 0;
  const play = get('play');
  write(play, 'disabled', empty);
  const label = empty ? 'Nothing to play yet' : ui.playing ? 'Pause' : 'Play';
  if (write(play, 'ariaLabel', label)) {
    play.querySelector('use').setAttribute('href', label === 'Pause' ? '#i-pause' : '#i-play');
  }
  const frame = get('frame');
  write(frame, 'disabled', empty);
  write(frame, 'max', String(Math.max(0, ui.frames - 1)));
  if (document.activeElement !== frame || ui.playing) write(frame, 'value', String(ui.frame));
  write(get('frame-label'), 'textContent', empty ? '–' : `${ui.frame + 1} / ${ui.frames}`);
  write(get('timeline'), 'checked', ui.timeline);
  write(get('interval'), 'value', String(ui.interval));
  write(get('interval-label'), 'textContent', String(ui.interval));
  write(get('interval').closest('label'), 'hidden', !ui.timeline);
  write(get('radius'), 'value', String(ui.radius));
  write(get('radius-label'), 'textContent', `${ui.radius.toFixed(1)} m`);
  write(get('radius').closest('label'), 'hidden', ui.stage !== 'local');
}
