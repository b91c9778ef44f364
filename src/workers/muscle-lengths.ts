// Muscle path lengths for many frames at once, in a worker: the whole-clip track behind the plot
// panel and the exact velocities (src/render/muscle-series.ts). One message carries a batch of frames
// (3 floats per landmark per frame in, one length per element per frame out) and both buffers travel
// as transferables and come back, so a clip costs a few dozen round trips rather than one per frame:
// while the page renders (software WebGL can hold the main thread for a whole frame) each reply waits
// for the main thread, and per-frame trips would crawl.
//
// The same evaluator as the live muscles (src/muscles/evaluate.ts), so the lengths are the very
// numbers the view shows. Without Worker, or if the worker fails, `mode` is 'main' and measure()
// evaluates on the calling thread (the caller slices its work).
import { createMuscleEvaluator, createMuscleFrame, type MuscleEvaluator } from '../muscles/evaluate.ts';
import { METRIC_STRIDE, MX, type MuscleFrame, type MuscleSystem } from '../muscles/types.ts';

export interface MuscleLengthsInit {
  type: 'init';
  system: MuscleSystem;
}

export interface MuscleLengthsBatch {
  type: 'batch';
  id: number;
  /** `frames` x landmarks x 3 floats (system landmark order), metres. */
  worlds: Float32Array;
  frames: number;
  /** Out: `frames` x elements path lengths, metres (lengths[f * elements + e]). */
  lengths: Float32Array;
}

export interface MuscleLengthsError {
  type: 'error';
  id: number;
  message: string;
}

export type MuscleLengthsRequest = MuscleLengthsInit | MuscleLengthsBatch;
export type MuscleLengthsReply = MuscleLengthsBatch | MuscleLengthsError;

/** Evaluates `frames` frames of `worlds` into `lengths` (path length per element); `world` is scratch for one frame. */
export function measureLengths(evaluator: MuscleEvaluator, scratch: MuscleFrame, world: Float32Array, worlds: Float32Array, frames: number, lengths: Float32Array): void {
  const { system } = evaluator;
  const stride = system.landmarks.length * 3;
  const n = system.elements.length;
  for (let f = 0; f < frames; f++) {
    for (let i = 0; i < stride; i++) world[i] = worlds[f * stride + i];
    evaluator.evaluate(world, scratch);
    const m = scratch.metrics;
    for (let e = 0; e < n; e++) lengths[f * n + e] = m[e * METRIC_STRIDE + MX.pathLength];
  }
}

/** The worker's side, as a plain function (Node tests drive it through a MessageChannel). */
export function createMuscleLengthsHandler(post: (message: MuscleLengthsReply, transfer: Transferable[]) => void): (message: MuscleLengthsRequest) => void {
  let evaluator: MuscleEvaluator | null = null;
  let scratch: MuscleFrame | null = null;
  let world = new Float32Array(0);
  return (message) => {
    if (message.type === 'init') {
      evaluator = createMuscleEvaluator(message.system);
      scratch = createMuscleFrame(message.system);
      world = new Float32Array(message.system.landmarks.length * 3);
      return;
    }
    try {
      if (!evaluator || !scratch) throw new Error('muscle lengths worker: batch before init');
      measureLengths(evaluator, scratch, world, message.worlds, message.frames, message.lengths);
      post(message, [message.worlds.buffer, message.lengths.buffer]);
    } catch (e) {
      post({ type: 'error', id: message.id, message: e instanceof Error ? e.message : String(e) }, []);
    }
  };
}

/** The part of the Worker interface used (a MessagePort stand-in works in tests). */
export interface MuscleLengthsWorkerLike {
  postMessage(message: MuscleLengthsRequest, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<MuscleLengthsReply>) => void): void;
  addEventListener(type: 'error' | 'messageerror', listener: (event: Event) => void): void;
  terminate(): void;
}

export interface MuscleLengthsOptions {
  /** true (default): a module Worker when the platform has one; false: this thread; or a factory (tests). */
  worker?: boolean | (() => MuscleLengthsWorkerLike);
}

export interface MeasuredBatch {
  /** The buffers, back from the worker (the ones passed in are detached after a transfer). */
  worlds: Float32Array;
  lengths: Float32Array;
}

export class MuscleLengthsClient {
  private worker: MuscleLengthsWorkerLike | null = null;
  private evaluator: MuscleEvaluator | null = null;
  private scratch: MuscleFrame | null = null;
  private world: Float32Array | null = null;
  private nextId = 1;
  private readonly waiting = new Map<number, { resolve: (b: MeasuredBatch) => void; reject: (e: Error) => void }>();
  /** Why the worker path was left, if it was. */
  fallbackReason: string | null = null;

  constructor(
    readonly system: MuscleSystem,
    options: MuscleLengthsOptions = {},
  ) {
    const want = options.worker ?? true;
    if (want !== false) {
      try {
        this.worker = typeof want === 'function' ? want() : createLengthsWorker();
      } catch (e) {
        this.worker = null;
        this.fallbackReason = `worker could not start: ${e instanceof Error ? e.message : String(e)}`;
      }
    }
    if (this.worker) {
      const w = this.worker;
      w.addEventListener('message', (event: MessageEvent<MuscleLengthsReply>) => this.receive(event.data));
      w.addEventListener('error', (event: Event) => this.fail(`worker error: ${(event as ErrorEvent).message ?? 'unknown'}`));
      w.addEventListener('messageerror', () => this.fail('worker message could not be read'));
      w.postMessage({ type: 'init', system }, []);
    }
  }

  get mode(): 'worker' | 'main' {
    return this.worker ? 'worker' : 'main';
  }

  /**
   * Lengths of `frames` frames. Worker: the buffers are transferred and come back in the result
   * (rejects if the worker fails; `mode` is then 'main'). Main thread: computed now.
   */
  measure(worlds: Float32Array, frames: number, lengths: Float32Array): Promise<MeasuredBatch> {
    if (!this.worker) {
      this.evaluator ??= createMuscleEvaluator(this.system);
      this.scratch ??= createMuscleFrame(this.system);
      this.world ??= new Float32Array(this.system.landmarks.length * 3);
      measureLengths(this.evaluator, this.scratch, this.world, worlds, frames, lengths);
      return Promise.resolve({ worlds, lengths });
    }
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.waiting.set(id, { resolve, reject });
      this.worker!.postMessage({ type: 'batch', id, worlds, frames, lengths }, [worlds.buffer, lengths.buffer]);
    });
  }

  dispose(): void {
    this.worker?.terminate();
    this.worker = null;
    for (const w of this.waiting.values()) w.reject(new Error('muscle lengths client disposed'));
    this.waiting.clear();
  }

  private receive(reply: MuscleLengthsReply): void {
    if (reply.type === 'error') {
      this.fail(`worker failed: ${reply.message}`);
      return;
    }
    const w = this.waiting.get(reply.id);
    if (!w) return;
    this.waiting.delete(reply.id);
    w.resolve({ worlds: reply.worlds, lengths: reply.lengths });
  }

  private fail(reason: string): void {
    if (!this.worker) return;
    try {
      this.worker.terminate();
    } catch {
      // already gone
    }
    this.worker = null;
    this.fallbackReason = reason;
    const error = new Error(reason);
    for (const w of this.waiting.values()) w.reject(error);
    this.waiting.clear();
  }
}

/** The only place a lengths Worker is created (Vite bundles the worker from this exact expression). */
function createLengthsWorker(): MuscleLengthsWorkerLike | null {
  if (typeof Worker === 'undefined') return null;
  return new Worker(new URL('./muscle-lengths-worker.ts', import.meta.url), { type: 'module', name: 'sinew-muscle-lengths' }) as unknown as MuscleLengthsWorkerLike;
}
