// Main-thread side of the muscle worker, in the style of three-mesh-bvh's GenerateMeshBVHWorker:
// `generate(world)`, `running`, `dispose()`. A small pool of frame sets (ping-pong pair by default)
// travels to the worker and back as transferables; while the worker is busy the caller keeps showing
// the last finished frame (`latest`), and the newest request waits in a pending slot (older ones are
// dropped, so the muscles never lag behind by more than one frame).
//
// Fallback: when Worker is unavailable, when creating it fails, when it reports an error, or when it
// does not answer within `deadAfterMs` of event-loop time (a busy main thread is not a dead worker),
// the client runs the same evaluator on the main thread (synchronously inside generate()). `mode`
// says which path is in use.
import { createMuscleEvaluator, createMuscleFrame, type MuscleEvaluator } from '../muscles/evaluate.ts';
import type { MuscleFrame, MuscleSystem } from '../muscles/types.ts';
import { frameTransfer, type MuscleFrameMessage, type MuscleFrameSet, type MuscleReply, type MuscleRequest } from './muscle-protocol.ts';
import { connectSharedMuscleWorker } from './shared-muscle-worker.ts';

/** The part of the Worker interface the client uses (a MessagePort-backed stand-in works in tests). */
export interface MuscleWorkerLike {
  postMessage(message: MuscleRequest, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<MuscleReply>) => void): void;
  addEventListener(type: 'error' | 'messageerror', listener: (event: Event) => void): void;
  terminate(): void;
}

export interface MuscleClientOptions {
  /**
   * true (default): use a module Worker when the platform has one; false: main thread only;
   * a function: create this worker-like instead (tests).
   */
  worker?: boolean | (() => MuscleWorkerLike);
  /** Frame sets in the pool (2 = ping-pong; 3 lets the worker start the next frame while two are held). */
  sets?: number;
  /** Also measure every belly's mesh volume into metrics (one pass over the triangles). */
  measureVolume?: boolean;
  /** A worker that has not answered for this long is treated as dead (default 3000 ms). */
  deadAfterMs?: number;
  /** Called when the client falls back to the main thread, with the reason. */
  onFallback?: (reason: string) => void;
}

/** `tag`: the number given to the generate() call whose input produced this frame (e.g. its clip time). */
export type MuscleFrameListener = (frame: MuscleFrame, id: number, tag: number) => void;

type SlotState = 'free' | 'busy' | 'shown';

/** Patience for a new worker's first answer (module load and init included), ms. */
const FIRST_ANSWER_MS = 15_000;
/** A watchdog timer this late (ms) found the main thread busy, not the worker dead (see armWatchdog). */
const WATCHDOG_SLACK_MS = 100;

const now = (): number => (typeof performance !== 'undefined' ? performance.now() : Date.now());

export class MuscleClient {
  readonly system: MuscleSystem;
  /** Called whenever a frame finishes (the set stays valid until the next one finishes). */
  onframe: MuscleFrameListener | null = null;
  private readonly sets: MuscleFrameSet[] = [];
  private readonly state: SlotState[] = [];
  private readonly measureVolume: boolean;
  private readonly deadAfterMs: number;
  private readonly onFallback: ((reason: string) => void) | undefined;
  private worker: MuscleWorkerLike | null = null;
  private evaluator: MuscleEvaluator | null = null;
  private shown = -1;
  private inFlight = -1;
  private inFlightId = 0;
  private postedAt = 0;
  private nextId = 1;
  private readonly pending: Float32Array;
  private hasPending = false;
  /** Copy of the world last sent, to redo the frame on the main thread if the worker dies with it. */
  private readonly lastSent: Float32Array;
  private readonly transfer: Transferable[] = [];
  private readonly message: MuscleFrameMessage;
  private readonly evalOptions = { measureVolume: false };
  private disposed = false;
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
    this.deadAfterMs = options.deadAfterMs ?? 3000;
    this.onFallback = options.onFallback;
    const count = Math.max(2, options.sets ?? 2);
    for (let i = 0; i < count; i++) {
      this.sets.push(this.createSet());
      this.state.push('free');
    }
    this.pending = new Float32Array(system.landmarks.length * 3);
    this.lastSent = new Float32Array(system.landmarks.length * 3);
    this.message = { type: 'frame', id: 0, slot: 0, measureVolume: this.measureVolume, ...this.sets[0] };

    const want = options.worker ?? true;
    if (want !== false) {
      try {
        this.worker = typeof want === 'function' ? want() : createModuleWorker();
      } catch (e) {
        this.worker = null;
        this.fallback(`worker could not start: ${e instanceof Error ? e.message : String(e)}`);
      }
    }
    if (this.worker) {
      const w = this.worker;
      w.addEventListener('message', (event: MessageEvent<MuscleReply>) => this.receive(event.data));
      w.addEventListener('error', (event: Event) => this.die(`worker error: ${(event as ErrorEvent).message ?? 'unknown'}`));
      w.addEventListener('messageerror', () => this.die('worker message could not be read'));
      w.postMessage({ type: 'init', system }, []);
    } else if (!this.evaluator) {
      this.evaluator = createMuscleEvaluator(system);
    }
  }

  /** 'worker' while the worker path is in use, 'main' after a fallback or without Worker. */
  get mode(): 'worker' | 'main' {
    return this.worker ? 'worker' : 'main';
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
   * Asks for the muscles at `world` (3 floats per landmark, system order; copied, so the caller may
   * reuse its array at once). Returns true if the frame started (or, on the main thread, finished)
   * now, false if it was queued behind the frame in flight (only the newest queued frame is kept).
   * `tag` comes back with the frame (onframe's third argument).
   */
  generate(world: ArrayLike<number>, tag = 0): boolean {
    if (this.disposed) throw new Error('MuscleClient: generate() after dispose()');
    const n = this.pending.length;
    if (world.length < n) throw new RangeError(`MuscleClient: world has ${world.length} values, expected ${n} (3 per landmark)`);
    const request = ++this.requests;
    if (this.worker && this.inFlight >= 0) {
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
    if (this.watchdog !== null) clearTimeout(this.watchdog);
    this.watchdog = null;
    this.worker?.terminate();
    this.worker = null;
    this.evaluator = null;
    this.onframe = null;
    this.waiters = [];
  }

  private createSet(): MuscleFrameSet {
    const f = createMuscleFrame(this.system);
    return { world: new Float32Array(this.system.landmarks.length * 3), positions: f.positions, normals: f.normals, metrics: f.metrics };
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
    if (this.worker) {
      for (let i = 0; i < n; i++) this.lastSent[i] = set.world[i];
      this.state[slot] = 'busy';
      this.inFlight = slot;
      this.inFlightId = id;
      this.inFlightRequest = request;
      this.inFlightTag = tag;
      this.postedAt = now();
      // The first answer also waits for the worker to load and take the system: on a loaded machine
      // that alone can take seconds, and giving up then would put the work on the busier thread.
      this.armWatchdog(this.answered ? this.deadAfterMs : Math.max(this.deadAfterMs, FIRST_ANSWER_MS));
      const m = this.message;
      m.id = id;
      m.slot = slot;
      m.world = set.world;
      m.positions = set.positions;
      m.normals = set.normals;
      m.metrics = set.metrics;
      this.worker.postMessage(m, frameTransfer(set, this.transfer));
      return;
    }
    this.evaluator!.evaluate(set.world, set, this.evalOptions);
    this.finish(slot, id, request, tag);
  }

  /**
   * Declares the worker dead when a frame is not back within deadAfterMs of event-loop time. A
   * timer that fires late means the main thread itself was busy (shader compiles, a long load):
   * the reply may be queued right behind it, so give the loop a short turn before judging.
   */
  private armWatchdog(ms: number): void {
    if (this.watchdog !== null) clearTimeout(this.watchdog);
    const id = this.inFlightId;
    const due = now() + ms;
    this.watchdog = setTimeout(() => {
      this.watchdog = null;
      if (this.disposed || !this.worker || this.inFlight < 0 || this.inFlightId !== id) return;
      if (now() - due > WATCHDOG_SLACK_MS) this.armWatchdog(WATCHDOG_SLACK_MS);
      else this.die(`worker did not answer within ${this.deadAfterMs} ms`);
    }, ms);
  }
  private watchdog: ReturnType<typeof setTimeout> | null = null;
  /** Whether the worker has answered a frame yet. */
  private answered = false;

  private receive(reply: MuscleReply): void {
    if (this.disposed) return;
    if (reply.type === 'error') {
      this.die(`worker failed: ${reply.message}`);
      return;
    }
    this.answered = true;
    const slot = reply.slot;
    if (slot !== this.inFlight || reply.id !== this.inFlightId) return; // a stale reply after a fallback
    // Re-attach the buffers that came back (same sizes, new ArrayBuffers after the transfer).
    const set = this.sets[slot];
    set.world = reply.world;
    set.positions = reply.positions;
    set.normals = reply.normals;
    set.metrics = reply.metrics;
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

  private fallback(reason: string): void {
    if (!this.evaluator) this.evaluator = createMuscleEvaluator(this.system);
    this.onFallback?.(reason);
  }

  /** The worker is gone: continue on the main thread, redoing the frame it took with it. */
  private die(reason: string): void {
    if (!this.worker || this.disposed) return;
    try {
      this.worker.terminate();
    } catch {
      // already gone
    }
    this.worker = null;
    this.fallback(reason);
    const lost = this.inFlight;
    this.inFlight = -1;
    if (lost >= 0) {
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
}

/** The only place a muscle Worker is created (Vite bundles the worker from this exact expression). */
/** A channel to the page's one muscle worker (shared by every client: ./shared-muscle-worker.ts). */
function createModuleWorker(): MuscleWorkerLike | null {
  return connectSharedMuscleWorker();
}
