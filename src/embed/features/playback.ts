// Playback feature: play/pause/seek/step, speed and loop, shown by wall-clock time at the clip's
// true rate (a 120 Hz take is sampled at the display's frame times by computePoseAtTime, never one
// frame per render tick).
// Attributes: `autoplay`, `loop`, `speed` (reflects playbackRate). Events: `play`, `pause`,
// `timeupdate`, `ended`, `ratechange`, `loopchange`.

import { PlaybackClock } from '../clock.ts';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base.ts';

export const MIN_RATE = 0.1;
export const MAX_RATE = 4;

export interface PlaybackApi {
  play(): void;
  pause(): void;
  togglePlay(): void;
  seek(seconds: number): void;
  stepFrame(frames: number): void;
  currentTime: number;
  readonly duration: number;
  readonly frameCount: number;
  readonly frameRate: number;
  readonly currentFrame: number;
  readonly paused: boolean;
  playbackRate: number;
  /** Same as playbackRate (the `speed` attribute's property). */
  speed: number;
  loop: boolean;
}

// eslint-disable-next-line max-lines-per-function -- a mixin: the rule measures the class; its methods are held to the limit
export function PlaybackFeature<T extends PlayerConstructor<SinewPlayerBase>>(Base: T) {
  abstract class Playback extends Base implements PlaybackApi {
    static override get observedAttributes(): string[] {
      return [...super.observedAttributes, 'loop', 'speed'];
    }

    private readonly clock = new PlaybackClock();
    /** Media time of the last drawn pose; -1 forces the next frame to pose. */
    private posedTime = -1;

    /** Seconds from the first frame to the last frame of the longest loaded clip. */
    get duration(): number {
      return this.clock.duration;
    }

    /** Frames of the first (reference) figure; 0 when nothing is loaded. */
    get frameCount(): number {
      return this.playerFigures[0]?.clip.amc.frameCount ?? 0;
    }

    /** Hz of the first figure (stepping and frame numbers use it). */
    get frameRate(): number {
      return this.playerFigures[0]?.clip.amc.frameRate ?? 0;
    }

    get currentTime(): number {
      return this.clock.timeAt(performance.now());
    }

    set currentTime(seconds: number) {
      this.seek(seconds);
    }

    /** 0-based index of the frame nearest to currentTime, in the first figure. */
    get currentFrame(): number {
      const rate = this.frameRate;
      if (!rate) return 0;
      return Math.min(this.frameCount - 1, Math.max(0, Math.round(this.currentTime * rate)));
    }

    get paused(): boolean {
      return !this.clock.playing;
    }

    get playbackRate(): number {
      return this.clock.rate;
    }

    set playbackRate(rate: number) {
      const r = Math.min(MAX_RATE, Math.max(MIN_RATE, Number(rate) || 1));
      if (r === this.clock.rate) return;
      this.clock.setRate(r, performance.now());
      if (this.getAttribute('speed') !== String(r)) this.setAttribute('speed', String(r));
      this.emit('ratechange');
      this.requestRender();
    }

    get speed(): number {
      return this.playbackRate;
    }

    set speed(rate: number) {
      this.playbackRate = rate;
    }

    get loop(): boolean {
      return this.hasAttribute('loop');
    }

    set loop(on: boolean) {
      this.toggleAttribute('loop', !!on);
    }

    play(): void {
      if (this.clock.playing || this.playerFigures.length === 0) return;
      this.clock.play(performance.now());
      this.emit('play');
      this.requestRender();
    }

    pause(): void {
      if (!this.clock.playing) return;
      this.clock.pause(performance.now());
      this.emit('pause');
      this.posedTime = -1;
      this.requestRender();
    }

    togglePlay(): void {
      if (this.clock.playing) this.pause();
      else this.play();
    }

    seek(seconds: number): void {
      this.clock.seek(seconds, performance.now());
      this.posedTime = -1;
      this.emit('timeupdate');
      this.requestRender();
    }

    /** Pause and move by whole frames of the first figure (negative = back). */
    stepFrame(frames: number): void {
      const rate = this.frameRate;
      if (!rate) return;
      this.pause();
      const frame = Math.min(this.frameCount - 1, Math.max(0, this.currentFrame + Math.trunc(frames)));
      this.seek(frame / rate);
    }

    override attributeChangedCallback(name: string, old: string | null, value: string | null): void {
      super.attributeChangedCallback(name, old, value);
      if (name === 'loop') {
        const on = value !== null;
        if (on !== this.clock.loop) {
          this.clock.setLoop(on, performance.now());
          this.emit('loopchange');
          this.requestRender();
        }
      } else if (name === 'speed' && value !== null) {
        this.playbackRate = Number(value);
      }
    }

    protected override figuresChanged(): void {
      super.figuresChanged();
      const now = performance.now();
      const t = this.clock.timeAt(now);
      let duration = 0;
      for (const f of this.playerFigures) duration = Math.max(duration, f.duration);
      this.clock.duration = duration;
      this.clock.seek(t, now);
      if (this.playerFigures.length === 0) this.pause();
      this.posedTime = -1;
    }

    protected override clipsLoaded(replaced: boolean): void {
      super.clipsLoaded(replaced);
      if (replaced) this.seek(0);
      if (replaced && this.hasAttribute('autoplay')) this.play();
    }

    protected override tick(now: number, dt: number): boolean {
      const more = super.tick(now, dt);
      if (this.playerFigures.length === 0) return more;
      const playing = this.clock.playing;
      const t = this.clock.timeAt(now);
      if (t !== this.posedTime) {
        this.poseAt(t);
        this.posedTime = t;
        if (playing) this.emit('timeupdate');
      }
      if (playing && this.clock.endedAt(now)) {
        this.clock.pause(now);
        this.emit('pause');
        this.emit('ended');
        return more;
      }
      return more || playing;
    }

    /** timeupdate fires every frame while playing: one Event object, re-dispatched (allowed once a
     * dispatch has finished), keeps the frame path allocation-free. */
    private readonly timeupdateEvent = new Event('timeupdate', { bubbles: true, composed: true });

    private emit(type: string): void {
      if (type === 'timeupdate') this.dispatchEvent(this.timeupdateEvent);
      else this.dispatchEvent(new Event(type, { bubbles: true, composed: true }));
    }
  }
  return Playback;
}
