// A figure's muscle lengths over its whole clip (for the plot panel and for exact shortening
// velocities): every frame of the motion through the same evaluator the live view uses, computed in
// the background so the page never freezes.
//
//   const job = computeMuscleTrack({ system, place, skeleton, motion });
//   job.track.lengthAt(e, seconds)   // metres, as far as computed (job.track.framesDone)
//   await job.done                   // the whole clip
//
// Where it runs: a MuscleClient of its own (src/workers: a module Worker; without one, the same
// evaluator on the main thread). In a worker the main thread only does FK and places the landmarks
// per frame (~0.02 ms), one frame in flight at a time (the client keeps only the newest queued
// request). On the main thread frames run in slices of at most SLICE_MS, each slice a task of its
// own, so input and rendering get their turn.
//
// Units: lengths in metres (the player's), time in seconds of clip time, frame f at f / frameRate.
import type { AmcData } from '../formats/types';
import { computePose, createPose } from '../kinematics';
import type { Pose, Skeleton } from '../kinematics/types';
import { EF, ELEMENT_FLOAT_STRIDE, METRIC_STRIDE, MX, type MuscleSystem } from '../muscles/types';
import { MuscleClient, type MuscleClientOptions } from '../workers/muscle-client';

/** Main-thread fallback: longest run of frames per task, ms. */
const SLICE_MS = 8;
/**
 * Half-width of the centred difference for velocities, seconds: mocap markers jitter, and a span of
 * about 1/30 s on each side keeps that noise out of the velocity without blurring a punch.
 */
const VELOCITY_HALF_SPAN_S = 1 / 30;

export class MuscleTrack {
  readonly elementCount: number;
  readonly frameCount: number;
  /** Frames per second of the motion. */
  readonly frameRate: number;
  /** Path length per frame and element, metres: lengths[frame * elementCount + element]. */
  readonly lengths: Float32Array;
  /** Rest path length per element, metres. */
  readonly restLengths: Float64Array;
  /** Frames [0, framesDone) are computed. */
  framesDone = 0;
  /** Per element, over the computed frames: shortest and longest path length (metres). */
  readonly minLength: Float32Array;
  readonly maxLength: Float32Array;
  private readonly halfSpan: number;

  constructor(system: MuscleSystem, frameCount: number, frameRate: number) {
    const n = system.elements.length;
    this.elementCount = n;
    this.frameCount = frameCount;
    this.frameRate = frameRate;
    this.lengths = new Float32Array(frameCount * n);
    this.restLengths = new Float64Array(n);
    for (let e = 0; e < n; e++) this.restLengths[e] = system.elementFloats[e * ELEMENT_FLOAT_STRIDE + EF.restLength];
    this.minLength = new Float32Array(n).fill(Infinity);
    this.maxLength = new Float32Array(n).fill(-Infinity);
    this.halfSpan = Math.max(1, Math.round(VELOCITY_HALF_SPAN_S * frameRate));
  }

  get complete(): boolean {
    return this.framesDone >= this.frameCount;
  }

  /** Clip length, seconds: (frameCount - 1) / frameRate. */
  get duration(): number {
    return Math.max(0, this.frameCount - 1) / this.frameRate;
  }

  /** True when the frames around `seconds` (held at the clip's ends) are computed. */
  covers(seconds: number): boolean {
    if (this.frameCount === 0) return false;
    const f = Math.min(this.frameCount - 1, Math.max(0, Math.ceil(seconds * this.frameRate)));
    return Math.min(this.frameCount - 1, f + this.halfSpan) < this.framesDone;
  }

  /** Records frame f's metrics (METRIC_STRIDE floats per element). */
  store(frame: number, metrics: Float32Array): void {
    const n = this.elementCount;
    const o = frame * n;
    for (let e = 0; e < n; e++) {
      const L = metrics[e * METRIC_STRIDE + MX.pathLength];
      this.lengths[o + e] = L;
      if (L < this.minLength[e]) this.minLength[e] = L;
      if (L > this.maxLength[e]) this.maxLength[e] = L;
    }
  }

  /** Path length of element e at clip time `seconds` (linear between frames, held at the ends), metres. */
  lengthAt(element: number, seconds: number): number {
    const last = this.frameCount - 1;
    const x = Math.min(last, Math.max(0, seconds * this.frameRate));
    const f = Math.floor(x);
    const g = Math.min(last, f + 1);
    const a = this.lengths[f * this.elementCount + element];
    const b = this.lengths[g * this.elementCount + element];
    return a + (b - a) * (x - f);
  }

  /** Strain L / L_rest - 1 of element e at `seconds`. */
  strainAt(element: number, seconds: number): number {
    return this.lengthAt(element, seconds) / this.restLengths[element] - 1;
  }

  /**
   * Shortening velocity of element e at `seconds`, rest lengths per second (positive = shortening,
   * concentric): a centred difference over +-VELOCITY_HALF_SPAN_S (one-sided at the clip's ends).
   */
  velocityAt(element: number, seconds: number): number {
    const last = this.frameCount - 1;
    if (last < 1) return 0;
    const f = Math.min(last, Math.max(0, Math.round(seconds * this.frameRate)));
    const a = Math.max(0, f - this.halfSpan);
    const b = Math.min(last, f + this.halfSpan);
    const n = this.elementCount;
    const dL = this.lengths[b * n + element] - this.lengths[a * n + element];
    return -(dL * this.frameRate) / ((b - a) * this.restLengths[element]);
  }
}

export interface MuscleTrackSource {
  system: MuscleSystem;
  /** World landmarks of a pose (the muscle layer's placeLandmarks). */
  place(pose: Pose, out: Float32Array): unknown;
  skeleton: Skeleton;
  motion: AmcData;
  /** Worker options for the track's own client (default: a module Worker, main-thread fallback). */
  client?: MuscleClientOptions;
  /** Called after every computed batch (for a progress display or a redraw). */
  onprogress?: (track: MuscleTrack) => void;
}

export interface MuscleTrackJob {
  readonly track: MuscleTrack;
  /** Resolves with the track once every frame is in; rejects if cancelled first. */
  readonly done: Promise<MuscleTrack>;
  /** 'worker' or 'main': where the frames are evaluated (after the job: where the last one was). */
  readonly mode: 'worker' | 'main';
  /** Stops the job and frees its worker (a finished job just frees it). */
  cancel(): void;
}

export function computeMuscleTrack(source: MuscleTrackSource): MuscleTrackJob {
  const { system, skeleton, motion } = source;
  const track = new MuscleTrack(system, motion.frameCount, motion.frameRate);
  let timer: ReturnType<typeof setTimeout> | null = null;
  let cancelled = false;
  let finished = false;
  const client = new MuscleClient(system, {
    ...source.client,
    onFallback: (reason) => {
      source.client?.onFallback?.(reason);
      // The worker died mid-clip: carry on here (the client redoes the frame in flight itself).
      if (!timer && !finished && !cancelled) timer = setTimeout(slice, 0);
    },
  });
  const pose: Pose = createPose(skeleton, 'meters');
  const world = new Float32Array(system.landmarks.length * 3);
  let resolveDone!: (t: MuscleTrack) => void;
  let rejectDone!: (e: Error) => void;
  const done = new Promise<MuscleTrack>((resolve, reject) => {
    resolveDone = resolve;
    rejectDone = reject;
  });
  done.catch(() => {}); // a cancelled job is not an unhandled rejection

  /** Where the latest frame was evaluated (the client says 'main' once disposed). */
  let usedMode: 'worker' | 'main' = client.mode;
  const finish = (): void => {
    finished = true;
    usedMode = client.mode;
    client.dispose();
    source.onprogress?.(track);
    resolveDone(track);
  };
  const request = (f: number): void => {
    computePose(skeleton, motion, f, pose);
    source.place(pose, world);
    client.generate(world, f);
  };

  // Each finished frame (worker: asynchronously; main thread: inside generate()).
  client.onframe = (frame, _id, tag) => {
    if (cancelled || finished) return;
    if (tag !== track.framesDone) return; // the client's rest frame or a stale one
    track.store(tag, frame.metrics);
    track.framesDone = tag + 1;
    if (client.mode === 'worker') {
      if (track.complete) finish();
      else {
        if (track.framesDone % 64 === 0) source.onprogress?.(track);
        request(track.framesDone);
      }
    }
  };

  // Main thread (no worker, or the worker died): slices of frames, one task each.
  function slice(): void {
    timer = null;
    if (cancelled || finished) return;
    const t0 = performance.now();
    while (!track.complete && performance.now() - t0 < SLICE_MS) request(track.framesDone);
    if (track.complete) finish();
    else {
      source.onprogress?.(track);
      timer = setTimeout(slice, 0);
    }
  }

  if (track.frameCount === 0) finish();
  else if (client.mode === 'worker') request(0);
  else timer = setTimeout(slice, 0);

  return {
    track,
    done,
    get mode() {
      return finished || cancelled ? usedMode : client.mode;
    },
    cancel() {
      if (cancelled || finished) return;
      cancelled = true;
      usedMode = client.mode;
      if (timer) clearTimeout(timer);
      client.dispose();
      rejectDone(new Error('muscle track cancelled'));
    },
  };
}
