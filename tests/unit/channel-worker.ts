// Test helper: a Worker stand-in, a MessageChannel whose far end runs a worker's own message handler
// (so transfers detach buffers exactly as a Worker does), that a test can crash or hang.
import type { WorkerLike } from '../../src/workers/worker-protocol.ts';

export interface ChannelWorker<Req, Rep> extends WorkerLike<Req, Rep> {
  /** Messages the client posted. */
  posted: number;
  /** Fires the worker's error event (a crash). */
  crash(): void;
  /** Stop answering (a hang). */
  hang(): void;
}

/** `handlerFor(post)`: the worker's handler (e.g. createMuscleWorkerHandler), answering through post. */
export function channelWorker<Req, Rep>(
  handlerFor: (post: (message: Rep, transfer: Transferable[]) => void) => (message: Req) => void,
): ChannelWorker<Req, Rep> {
  const { port1, port2 } = new MessageChannel();
  let hung = false;
  const handle = handlerFor((m, t) => {
    if (!hung) port2.postMessage(m, t);
  });
  port2.onmessage = (ev: MessageEvent<Req>) => handle(ev.data);
  const target = new EventTarget();
  port1.onmessage = (ev: MessageEvent<Rep>) => target.dispatchEvent(new MessageEvent('message', { data: ev.data }));
  const w: ChannelWorker<Req, Rep> = {
    posted: 0,
    postMessage(m: Req, t: Transferable[]) {
      w.posted++;
      port1.postMessage(m, t);
    },
    addEventListener(type: string, fn: (e: never) => void) {
      target.addEventListener(type, fn as EventListener);
    },
    terminate() {
      port1.close();
      port2.close();
    },
    crash() {
      target.dispatchEvent(new Event('error'));
    },
    hang() {
      hung = true;
    },
  };
  return w;
}
