// The long-lived muscle worker: owns an evaluator for one muscle system and fills the frame sets the
// main thread sends it (see muscle-protocol.ts). Shared by the page (shared-muscle-worker.ts): each
// client connects with a MessagePort and gets its own evaluator on it; messages sent to the worker
// itself are still served as one client.
import { createMuscleWorkerHandler, type MuscleReply, type MuscleRequest } from './muscle-protocol.ts';
import { DISCONNECT, type MuscleConnectMessage } from './muscle-channel.ts';

const scope = self as unknown as {
  postMessage(message: MuscleReply, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<MuscleRequest>) => void): void;
};

const handle = createMuscleWorkerHandler((message, transfer) => scope.postMessage(message, transfer));
scope.addEventListener('message', (event) => {
  const data = event.data as MuscleRequest | MuscleConnectMessage;
  if (data.type === 'connect') serve(data.port);
  else handle(data);
});

/** One client of the page's shared worker (shared-muscle-worker.ts): its own evaluator, its own port. */
function serve(port: MessagePort): void {
  const handlePort = createMuscleWorkerHandler((message, transfer) => port.postMessage(message, transfer));
  port.addEventListener('message', (event: MessageEvent<MuscleRequest | { type: typeof DISCONNECT }>) => {
    if (event.data.type === DISCONNECT) port.close();
    else handlePort(event.data);
  });
  port.start();
}
