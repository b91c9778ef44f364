// Worker entry of the batch muscle-lengths client (muscle-lengths.ts): the whole-clip track. Created
// only by muscle-lengths.ts.
import { createMuscleLengthsHandler, type MuscleLengthsReply, type MuscleLengthsRequest } from './muscle-lengths.ts';

const scope = self as unknown as {
  postMessage(message: MuscleLengthsReply, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<MuscleLengthsRequest>) => void): void;
};

const handle = createMuscleLengthsHandler((message, transfer) => scope.postMessage(message, transfer));
scope.addEventListener('message', (event) => handle(event.data));
