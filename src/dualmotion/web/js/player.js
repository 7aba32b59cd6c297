// Playback time as data: a looping frame clock for a motion of `frames`
// frames at `fps`. The view reads `player.frame` every animation frame; the
// scrubber and play button write it.
//
//   const player = new Player();
//   player.load(120, 30);
//   player.tick(dtSeconds);  // advances when playing
//   player.seek(40);         // pauses on frame 40

export class Player {
  constructor() {
    this.frames = 0;
    this.fps = 30;
    this.time = 0; // seconds into the loop
    this.playing = true;
  }

  get frame() {
    return this.frames ? Math.min(this.frames - 1, Math.floor(this.time * this.fps)) : 0;
  }

  load(frames, fps) {
    this.frames = frames;
    this.fps = fps;
    if (this.frame >= frames) this.time = 0;
  }

  tick(dt) {
    if (!this.playing || this.frames < 2) return;
    this.time = (this.time + dt) % (this.frames / this.fps);
  }

  seek(frame) {
    this.playing = false;
    this.time = (Math.max(0, Math.min(this.frames - 1, frame)) + 0.5) / this.fps;
  }

  toggle() {
    if (this.frames) this.playing = !this.playing; // no motion: nothing to pause, and it plays when one comes
  }
}
