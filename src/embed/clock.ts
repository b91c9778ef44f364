// Playback time from the wall clock. Media time is derived, never accumulated, so it cannot drift:
//   time = anchorTime + (now - anchorWall) * rate        (then wrapped or clamped to the clip)
// Every change of rate, position or loop mode re-anchors at the current time. `now` is in
// milliseconds (performance.now() or a requestAnimationFrame timestamp, which share a time origin).
// Pure and DOM-free, so it is unit tested in Node.

export class PlaybackClock {
  private anchorWall = 0;
  private anchorTime = 0;
  private playingFlag = false;
  private rateValue = 1;
  duration = 0;
  loop = false;

  get playing(): boolean {
    return this.playingFlag;
  }

  get rate(): number {
    return this.rateValue;
  }

  /** Media time in seconds at wall time `now` (ms), wrapped (loop) or clamped into [0, duration]. */
  timeAt(now: number): number {
    if (!this.playingFlag) return this.clamp(this.anchorTime);
    // A requestAnimationFrame timestamp can precede the performance.now() taken at play(): never
    // let that run time backwards.
    const elapsed = Math.max(0, now - this.anchorWall) / 1000;
    const raw = this.anchorTime + elapsed * this.rateValue;
    if (this.loop && this.duration > 0) return raw % this.duration;
    return this.clamp(raw);
  }

  /** True once a non-looping clip has played to its end (the caller then pauses). */
  endedAt(now: number): boolean {
    if (!this.playingFlag || this.loop) return false;
    const elapsed = Math.max(0, now - this.anchorWall) / 1000;
    return this.anchorTime + elapsed * this.rateValue >= this.duration;
  }

  play(now: number): void {
    if (this.playingFlag) return;
    // Playing from the end restarts, as media elements do.
    if (!this.loop && this.anchorTime >= this.duration) this.anchorTime = 0;
    this.anchorWall = now;
    this.playingFlag = true;
  }

  pause(now: number): void {
    if (!this.playingFlag) return;
    this.anchorTime = this.timeAt(now);
    this.playingFlag = false;
  }

  seek(seconds: number, now: number): void {
    this.anchorTime = this.clamp(Number.isFinite(seconds) ? seconds : 0);
    this.anchorWall = now;
  }

  setRate(rate: number, now: number): void {
    this.anchorTime = this.timeAt(now);
    this.anchorWall = now;
    this.rateValue = rate;
  }

  setLoop(loop: boolean, now: number): void {
    this.anchorTime = this.timeAt(now);
    this.anchorWall = now;
    this.loop = loop;
  }

  private clamp(t: number): number {
    return Math.min(Math.max(t, 0), this.duration);
  }
}
