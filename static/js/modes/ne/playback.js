// Playing the Newton–Euler stepper: one step every few seconds until the last one, at a chosen speed.

/** Seconds per step while playing, by speed. */
export const SPEEDS = [
  ["0.5", 4],
  ["1", 2],
  ["2", 1],
  ["4", 0.5],
];

export class Playback {
  /**
   * @param canPlay()  whether there is anything to play (the step list is known)
   * @param atEnd()    whether the last step is shown
   * @param rewind()   go to the first step
   * @param advance()  go to the next step
   * @param onChange() the play/pause state changed (re-render the button)
   */
  constructor({ canPlay, atEnd, rewind, advance, onChange }) {
    Object.assign(this, { canPlay, atEnd, rewind, advance, onChange });
    this.playing = false;
    this.speed = "1";
    this.timer = null;
    this.stopped = false;
  }

  toggle() {
    if (this.playing) this.pause();
    else this.play();
  }

  play() {
    if (!this.canPlay()) return;
    if (this.atEnd()) this.rewind();
    this.playing = true;
    this.schedule();
    this.onChange();
  }

  pause() {
    this.playing = false;
    clearTimeout(this.timer);
    this.onChange();
  }

  setSpeed(speed) {
    this.speed = speed;
    if (this.playing) this.schedule();
  }

  schedule() {
    clearTimeout(this.timer);
    const seconds = (SPEEDS.find(([s]) => s === this.speed) || SPEEDS[1])[1];
    this.timer = setTimeout(() => {
      if (!this.playing || this.stopped) return;
      this.advance();
      if (this.atEnd()) this.pause();
      else this.schedule();
    }, seconds * 1000);
  }

  /** For good (the mode is left). */
  stop() {
    this.pause();
    this.stopped = true;
  }
}
