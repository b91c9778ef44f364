// Main-thread side of the muscle worker, in the style of three-mesh-bvh's GenerateMeshBVHWorker:
// `generate(world)`, `running`, `dispose()`. A small pool of frame sets (ping-pong pair by default)
// travels to the worker and back as transferables; while the worker is busy the caller keeps showing
// the last finished frame (`latest`), and the newest request waits in a pending slot (older ones are
// dropped, so the muscles never lag behind by more than one frame).
//
// Starting, watching, replacing the worker and falling back are worker-client.ts's (the same for
// every worker): when Worker is unavailable, when creating it fails, when it reports an error or stops
// answering (and a replacement fails too), the client runs the same evaluator on the main thread
// (synchronously inside generate()), redoing the frame the worker took with it. `mode` says which
// path is in use. The worker is the page's one muscle worker (start-worker.ts, connectShared).
import {
  createMuscleEvaluator,
  createMuscleFrame,
  type MuscleEvaluator,
  type MuscleFrame,
} from '../muscles/evaluate.ts';
import type { MuscleSystem } from '../muscles/muscle-system.ts';
import {
  frameTransfer,
  type MuscleFrameMessage,
  type MuscleFrameSet,
  type MuscleReply,
  type MuscleRequest,
} from './muscle-protocol.ts';
import muscleWorkerUrl from './muscle-worker.ts?worker&url';
import { connectShared } from './start-worker.ts';
import { type WorkerChoice, WorkerClient } from './worker-client.ts';
import type { WorkerLike } from './worker-protocol.ts';

/** The muscle worker as the client sees it (a MessagePort-backed stand-in works in tests). */
export type MuscleWorkerLike = WorkerLike<MuscleRequest, MuscleReply>;

export interface MuscleClientOptions {
  /**
   * true (default): the page's muscle worker when the platform has one; false: main thread only;
   * a function: create this worker-like instead (tests).
   */
  worker?: WorkerChoice<MuscleRequest, MuscleReply>;
  /** Frame sets in the pool (2 = ping-pong; 3 lets the worker start the next frame while two are held). */
  sets?: number;
  /** Also measure every belly's mesh volume into metrics (one pass over the triangles). */
  measureVolume?: boolean;
  /** A worker that has not answered for this long is treated as dead (default 3000 ms). */
  deadAfterMs?: number;
  /** Replacement workers before falling back to the main thread (default 1). */
  restarts?: number;
  /** Called when the client falls back to the main thread, with the reason. */
  onFallback?: (reason: string) => void;
}

/** A channel to the page's muscle worker (null where Worker is missing). */
export function connectMuscleWorker(): MuscleWorkerLike | null {
  return connectShared<MuscleRequest, MuscleReply>(muscleWorkerUrl, 'sinew-muscles');
}

/** The built muscle worker's URL (tests count its channels with sharedChannels). */
export { muscleWorkerUrl };

/** `tag`: the number given to the generate() call whose input produced this frame (e.g. its clip time). */
export type MuscleFrameListener = (frame: MuscleFrame, id: number, tag: number) => void;

type SlotState = 'free' | 'busy' | 'shown';

export class MuscleClient {
  readonly system: MuscleSystem;
  /** Called whenever a frame finishes (the set stays valid until the next one finishes). */
  onframe: MuscleFrameListener | null = null;
  private readonly sets: MuscleFrameSet[] = [];
  private readonly state: SlotState[] = [];
  private readonly measureVolume: boolean;
  private readonly channel: WorkerClient<MuscleRequest, MuscleReply>;
  private evaluator: MuscleEvaluator | null = null;
  private shown = -1;
  private inFlight = -1;
  private inFlightId = 0;
  private nextId = 1;
  private readonly pending: Float32Array;
  private hasPending = false;
  /** Copy of the world last sent, to redo the frame if the worker dies with it. */
  private readonly lastSent: Float32Array;
  private readonly transfer: Transferable[] = [];
  private readonly message: MuscleFrameMessage;
  private readonly evalOptions = { measureVolume: false };
  private disposed = false;
  private lastEvaluateMs = Number.NaN;
  /** generate() calls so far; a frame answers every request up to the one its input came from. */
  private requests = 0;
  private pendingRequest = 0;
  private inFlightRequest = 0;
  private pendingTag = 0;
  private inFlightTag = 0;
  private waiters: Array<{ request: number; resolve: (frame: MuscleFrame) => void }> = [];

  constructor(system: MuscleSystem, options: MuscleClientOptions = {}) {
    this.system = system;
    this.measureVolume = options.measureVolume ?? false;
    this.evalOptions.measureVolume = this.measureVolume;
    const count = Math.max(2, options.sets ?? 2);
    for (let i = 0; i < count; i++) {
      this.sets.push(this.createSet());
      this.state.push('free');
    }
    this.pending = new Float32Array(system.inputLength);
    this.lastSent = new Float32Array(system.inputLength);
    this.message = {
      type: 'frame',
      id: 0,
      slot: 0,
      measureVolume: this.measureVolume,
      evaluateMs: Number.NaN,
      ...this.sets[0],
    };
    this.channel = new WorkerClient<MuscleRequest, MuscleReply>({
      worker: options.worker,
      start: connectMuscleWorker,
      init: { type: 'init', system },
      deadAfterMs: options.deadAfterMs ?? 3000,
      restarts: options.restarts,
      onReply: (reply) => this.receive(reply),
      onLost: () => this.redoLost(),
      onFallback: options.onFallback,
    });
  }

  /** 'worker' while the worker path is in use, 'main' after a fallback or without Worker. */
  get mode(): 'worker' | 'main' {
    return this.channel.mode;
  }

  /**
   * Milliseconds the worker spent evaluating the last frame it returned (NaN before the first, and on
   * the main thread): the evaluation alone, without the messages' way there and back.
   */
  get workerEvaluateMs(): number {
    return this.lastEvaluateMs;
  }

  /** True while a frame is being computed in the worker. */
  get running(): boolean {
    return this.inFlight >= 0;
  }

  /** The last finished frame (null before the first). Valid until the next frame finishes. */
  get latest(): MuscleFrame | null {
    return this.shown >= 0 ? this.sets[this.shown] : null;
  }

  /**
   * Asks for the muscles at `world` (the body pose matrices, system.inputLength floats; copied, so the caller may
   * reuse its array at once). Returns true if the frame started (or, on the main thread, finished)
   * now, false if it was queued behind the frame in flight (only the newest queued frame is kept).
   * `tag` comes back with the frame (onframe's third argument).
   */
  generate(world: ArrayLike<number>, tag = 0): boolean {
    if (this.disposed) throw new Error('MuscleClient: generate() after dispose()');
    const n = this.pending.length;
    if (world.length < n)
      throw new RangeError(`MuscleClient: world has ${world.length} values, expected ${n} (the body pose matrices)`);
    const request = ++this.requests;
    if (this.channel.mode === 'worker' && this.inFlight >= 0) {
      for (let i = 0; i < n; i++) this.pending[i] = world[i];
      this.hasPending = true;
      this.pendingRequest = request;
      this.pendingTag = tag;
      return false;
    }
    this.start(world, request, tag);
    return true;
  }

  /**
   * Convenience for one-off use (tests, tools): resolves with the frame for `world`. Allocates a
   * promise, so keep it out of per-frame code; there, use generate() and onframe.
   */
  generateAsync(world: ArrayLike<number>): Promise<MuscleFrame> {
    return new Promise((resolve) => {
      this.waiters.push({ request: this.requests + 1, resolve });
      this.generate(world);
    });
  }

  /** Stops the worker and drops the buffers. */
  dispose(): void {
    this.disposed = true;
    this.channel.dispose();
    this.evaluator = null;
    this.onframe = null;
    this.waiters = [];
  }

  private createSet(): MuscleFrameSet {
    const f = createMuscleFrame(this.system);
    return { world: new Float32Array(this.system.inputLength), rings: f.rings, metrics: f.metrics };
  }

  private freeSlot(): number {
    for (let i = 0; i < this.state.length; i++) if (this.state[i] === 'free') return i;
    return -1;
  }

  private start(world: ArrayLike<number>, request: number, tag: number): void {
    const slot = this.freeSlot();
    // With at least two sets, one shown and none in flight, a free one always exists.
    if (slot < 0) throw new Error('MuscleClient: no free frame set');
    const set = this.sets[slot];
    const n = this.pending.length;
    for (let i = 0; i < n; i++) set.world[i] = world[i];
    const id = this.nextId++;
    if (this.channel.mode === 'worker') {
      for (let i = 0; i < n; i++) this.lastSent[i] = set.world[i];
      this.state[slot] = 'busy';
      this.inFlight = slot;
      this.inFlightId = id;
      this.inFlightRequest = request;
      this.inFlightTag = tag;
      const m = this.message;
      m.id = id;
      m.slot = slot;
      m.world = set.world;
      m.rings = set.rings;
      m.metrics = set.metrics;
      this.channel.post(m, frameTransfer(set, this.transfer));
      return;
    }
    this.evaluator ??= createMuscleEvaluator(this.system);
    this.evaluator.evaluate(set.world, set, this.evalOptions);
    this.finish(slot, id, request, tag);
  }

  private receive(reply: MuscleReply): void {
    if (this.disposed || reply.type !== 'frame') return;
    const slot = reply.slot;
    if (slot !== this.inFlight || reply.id !== this.inFlightId) return; // a stale reply
    // Re-attach the buffers that came back (same sizes, new ArrayBuffers after the transfer).
    const set = this.sets[slot];
    set.world = reply.world;
    set.rings = reply.rings;
    set.metrics = reply.metrics;
    this.lastEvaluateMs = reply.evaluateMs;
    this.inFlight = -1;
    this.finish(slot, reply.id, this.inFlightRequest, this.inFlightTag);
    if (this.hasPending && !this.disposed) {
      this.hasPending = false;
      this.start(this.pending, this.pendingRequest, this.pendingTag);
    }
  }

  private finish(slot: number, id: number, request: number, tag: number): void {
    if (this.shown >= 0) this.state[this.shown] = 'free';
    this.state[slot] = 'shown';
    this.shown = slot;
    const frame = this.sets[slot];
    this.onframe?.(frame, id, tag);
    if (this.waiters.length > 0) {
      const ready = this.waiters.filter((w) => w.request <= request);
      if (ready.length > 0) {
        this.waiters = this.waiters.filter((w) => w.request > request);
        for (const w of ready) w.resolve(frame);
      }
    }
  }

  /** The worker went with the frame in flight: redo it (newest queued input first) where mode says. */
  private redoLost(): void {
    if (this.disposed) return;
    const lost = this.inFlight;
    this.inFlight = -1;
    if (lost < 0) return;
    // Its buffers were transferred away with the worker: replace them once (not a per-frame cost).
    this.sets[lost] = this.createSet();
    this.state[lost] = 'free';
    const redo = this.hasPending ? this.pending : this.lastSent;
    const request = this.hasPending ? this.pendingRequest : this.inFlightRequest;
    const tag = this.hasPending ? this.pendingTag : this.inFlightTag;
    this.hasPending = false;
    this.start(redo, request, tag);
  }
}
