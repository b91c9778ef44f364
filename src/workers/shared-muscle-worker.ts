// One muscle worker for the whole page: every MuscleClient (one per figure shown with muscles, in
// every player) talks to it over its own MessageChannel, so three players with muscles start one
// worker, not three (each worker costs a thread, its module and its own JIT warm-up). The worker
// keeps one evaluator per channel (muscle-worker.ts) and answers each on its own port. On 2 cores
// one worker is also the fastest: the main thread renders on the other.
//
// The channel looks like a Worker to the client (MuscleWorkerLike): terminate() closes only that
// channel; the worker itself ends once no channel is left. If the worker dies, every client hears
// its error and falls back to the main thread, and the next client starts a fresh worker. Works
// from a module on another origin too (see createWorker).

import muscleWorkerUrl from './muscle-worker.ts?worker&url';
import type { MuscleReply, MuscleRequest } from './muscle-protocol.ts';
import type { MuscleWorkerLike } from './muscle-client.ts';
import { DISCONNECT, type MuscleConnectMessage } from './muscle-channel.ts';


/** How long an unused worker stays up (a player switching views back and forth keeps it). */
const IDLE_MS = 10_000;

interface Shared {
  worker: Worker;
  channels: number;
  idleTimer: ReturnType<typeof setTimeout> | undefined;
  /** Error listeners of the clients, all told when the worker fails. */
  onError: Set<(event: Event) => void>;
}

let shared: Shared | null = null;

/**
 * The worker from its built URL. Browsers start workers only from the page's own origin; when
 * sinew-player.js is served from elsewhere (with CORS), a same-origin blob module imports it.
 */
function createWorker(): Worker {
  const url = new URL(muscleWorkerUrl, import.meta.url);
  const options: WorkerOptions = { type: 'module', name: 'sinew-muscles' };
  if (typeof location === 'undefined' || url.origin === location.origin) return new Worker(url, options);
  const bootstrap = new Blob([`import ${JSON.stringify(url.href)};`], { type: 'text/javascript' });
  return new Worker(URL.createObjectURL(bootstrap), options);
}

function startWorker(): Shared {
  const worker = createWorker();
  const state: Shared = { worker, channels: 0, idleTimer: undefined, onError: new Set() };
  worker.addEventListener('error', (event) => {
    if (shared === state) shared = null; // the next client starts a new one
    for (const listener of [...state.onError]) listener(event);
  });
  return state;
}

/** A channel to the page's muscle worker (started on first use), or null where Worker is missing. */
export function connectSharedMuscleWorker(): MuscleWorkerLike | null {
  if (typeof Worker === 'undefined' || typeof MessageChannel === 'undefined') return null;
  const state = (shared ??= startWorker());
  const { port1, port2 } = new MessageChannel();
  state.worker.postMessage({ type: 'connect', port: port2 } satisfies MuscleConnectMessage, [port2]);
  state.channels++;
  clearTimeout(state.idleTimer);
  const errorListeners: Array<(event: Event) => void> = [];
  let open = true;
  return {
    postMessage(message: MuscleRequest, transfer: Transferable[]) {
      port1.postMessage(message, transfer);
    },
    addEventListener(type: 'message' | 'error' | 'messageerror', listener: (event: never) => void) {
      if (type === 'error') {
        const l = listener as (event: Event) => void;
        errorListeners.push(l);
        state.onError.add(l);
      } else {
        port1.addEventListener(type, listener as (event: MessageEvent<MuscleReply>) => void);
        port1.start();
      }
    },
    terminate() {
      if (!open) return;
      open = false;
      for (const l of errorListeners) state.onError.delete(l);
      // The worker closes the channel when it reads this (closing here could drop the message).
      port1.postMessage({ type: DISCONNECT });
      state.channels--;
      if (state.channels === 0) {
        // Nobody left: give the thread back after a while (a later client then starts a new worker).
        state.idleTimer = setTimeout(() => {
          if (state.channels > 0) return;
          if (shared === state) shared = null;
          state.worker.terminate();
        }, IDLE_MS);
      }
    },
  } as MuscleWorkerLike;
}

/** Diagnostics for tests: channels open to the page's muscle worker (0: none running). */
export function sharedMuscleChannels(): number {
  return shared?.channels ?? 0;
}
