// Main-thread side of the skin-binding worker (messages and handler: skin-bind-protocol.ts): binds
// fitted skins (src/skin/bind.ts) off the main thread, one request per figure and body shape. The
// worker is the page's one skin-binding worker (start-worker.ts, connectShared); worker-client.ts
// watches it, replaces it once, then falls back. Without Worker, or after a fallback, `mode` is
// 'main' and bind() computes on this thread.
import { bindSkin, type SkinBinding, type SkinBindInput } from '../skin/bind.ts';
import type { SkinBindAnswer, SkinBindMessage, SkinBindReply } from './skin-bind-protocol.ts';
import skinBindWorkerUrl from './skin-bind-worker.ts?worker&url';
import { connectShared } from './start-worker.ts';
import { type WorkerChoice, WorkerClient } from './worker-client.ts';

export { skinBindWorkerUrl };

export interface SkinBindOptions {
  /** true (default): the page's worker when the platform has one; false: this thread; or a factory (tests). */
  worker?: WorkerChoice<SkinBindMessage, SkinBindAnswer>;
  /** A binding not back after this long means a dead worker (default 20 s: a loaded machine, a cold worker). */
  deadAfterMs?: number;
}

export class SkinBindClient {
  private readonly channel: WorkerClient<SkinBindMessage, SkinBindAnswer>;
  private nextId = 1;
  private readonly waiting = new Map<number, { input: SkinBindInput; resolve: (b: SkinBinding) => void }>();

  constructor(options: SkinBindOptions = {}) {
    this.channel = new WorkerClient<SkinBindMessage, SkinBindAnswer>({
      worker: options.worker,
      start: () => connectShared<SkinBindMessage, SkinBindAnswer>(skinBindWorkerUrl, 'sinew-skin-bind'),
      init: { type: 'init' },
      deadAfterMs: options.deadAfterMs ?? 20_000,
      onReply: (reply) => this.receive(reply as SkinBindReply),
      onLost: () => this.redo(),
    });
  }

  get mode(): 'worker' | 'main' {
    return this.channel.mode;
  }

  /** The binding of `input` (its arrays are copied to the worker, not transferred: the fit keeps them). */
  bind(input: SkinBindInput): Promise<SkinBinding> {
    if (this.channel.mode === 'main') return Promise.resolve(bindSkin(input));
    const id = this.nextId++;
    return new Promise((resolve) => {
      this.waiting.set(id, { input, resolve });
      this.channel.post({ type: 'bind', id, input }, []);
    });
  }

  dispose(): void {
    this.channel.dispose();
    this.waiting.clear();
  }

  private receive(reply: SkinBindReply): void {
    const w = this.waiting.get(reply.id);
    if (!w) return;
    this.waiting.delete(reply.id);
    w.resolve(reply.binding);
  }

  /** The worker went with the requests: ask again where `mode` now says. */
  private redo(): void {
    const lost = [...this.waiting.values()];
    this.waiting.clear();
    for (const w of lost) void this.bind(w.input).then(w.resolve);
  }
}
