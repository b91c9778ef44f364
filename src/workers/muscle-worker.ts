// The long-lived muscle worker: owns an evaluator for one muscle system and fills the frame sets the
// main thread sends it (see muscle-protocol.ts). Created only by muscle-client.ts.
import { createMuscleWorkerHandler, type MuscleReply, type MuscleRequest } from './muscle-protocol.ts';

const scope = self as unknown as {
  postMessage(message: MuscleReply, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<MuscleRequest>) => void): void;
};

const handle = createMuscleWorkerHandler((message, transfer) => scope.postMessage(message, transfer));
scope.addEventListener('message', (event) => handle(event.data));
