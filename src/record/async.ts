// Small async helpers for the recorders: cancellation, guard timers, yielding to the event loop, and
// progress bookkeeping.
import { RecordError, type RecordProgressListener } from './types.ts';

export function cancelled(): RecordError {
  return new RecordError('cancelled', 'Recording cancelled');
}

export function throwIfAborted(signal: AbortSignal | undefined): void {
  if (signal?.aborted) throw cancelled();
}

/**
 * Settles like `work`, but rejects at once with 'cancelled' when `signal` aborts and with 'timeout'
 * when `timeoutMs` passes first. The caller must then kill whatever `work` runs on (its promise may
 * never settle, e.g. a hung wasm exec).
 */
export function guarded<T>(work: Promise<T>, what: string, timeoutMs: number, signal?: AbortSignal): Promise<T> {
  return new Promise<T>((resolve, reject) => {
    if (signal?.aborted) {
      reject(cancelled());
      return;
    }
    const onAbort = () => {
      cleanup();
      reject(cancelled());
    };
    const timer = setTimeout(() => {
      cleanup();
      reject(new RecordError('timeout', `The encoder did not finish ${what} within ${Math.round(timeoutMs / 1000)} s`));
    }, timeoutMs);
    const cleanup = () => {
      clearTimeout(timer);
      signal?.removeEventListener('abort', onAbort);
    };
    signal?.addEventListener('abort', onAbort, { once: true });
    work.then(
      (v) => {
        cleanup();
        resolve(v);
      },
      (e: unknown) => {
        cleanup();
        reject(e);
      },
    );
  });
}

interface SchedulerWithYield {
  yield(): Promise<void>;
}

let channel: MessageChannel | null = null;
const waiting: Array<() => void> = [];

/**
 * Lets the page handle input and paint. A macrotask, not a microtask: awaiting a resolved promise would
 * not let the browser in. Not setTimeout (clamped to 4 ms when nested, 1 s in background tabs) and
 * not requestAnimationFrame (stops in background tabs): scheduler.yield or a MessageChannel.
 */
export function yieldToEventLoop(): Promise<void> {
  const scheduler = (globalThis as { scheduler?: Partial<SchedulerWithYield> }).scheduler;
  if (typeof scheduler?.yield === 'function') return scheduler.yield();
  if (!channel) {
    channel = new MessageChannel();
    channel.port1.onmessage = () => waiting.shift()?.();
  }
  return new Promise((resolve) => {
    waiting.push(resolve);
    channel!.port2.postMessage(0);
  });
}

/** Yields when more than `sliceMs` passed since the last yield, so fast sources are not slowed down. */
export class Yielder {
  private last = performance.now();
  constructor(private readonly sliceMs = 12) {}
  async maybeYield(): Promise<void> {
    const now = performance.now();
    if (now - this.last >= this.sliceMs) {
      await yieldToEventLoop();
      this.last = performance.now();
    }
  }
}

/** Turns "frames rendered / encoded" updates into RecordProgress events with speed and time left. */
export class ProgressMeter {
  private readonly startedAt = performance.now();
  private done = -1;
  private rendered = 0;
  private reported = -1;
  constructor(
    private readonly total: number,
    private readonly listener: RecordProgressListener,
  ) {}

  /** `n` frames have been rendered (handed to the encoder). */
  renderedUpTo(n: number): void {
    this.rendered = Math.min(this.total, Math.max(this.rendered, n));
    this.emit();
  }

  /** `done` frames have been encoded (clamped, monotonic). */
  report(done: number): void {
    this.done = Math.min(this.total, Math.max(this.done, Math.floor(done)));
    this.emit();
  }

  private emit(): void {
    const d = Math.max(0, this.done);
    // One event per change of either count.
    const key = d * (this.total + 1) + this.rendered;
    if (key === this.reported) return;
    this.reported = key;
    const seconds = (performance.now() - this.startedAt) / 1000;
    const fps = seconds > 0 ? d / seconds : 0;
    const etaSeconds = d >= this.total ? 0 : fps > 0 ? (this.total - d) / fps : Infinity;
    this.listener({ phase: 'record', done: d, total: this.total, rendered: this.rendered, fps, etaSeconds });
  }
}
