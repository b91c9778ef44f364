// The two messages of the page's shared muscle worker beyond the muscle protocol (muscle-protocol.ts):
// a client connects with its own MessagePort, and says goodbye on it before it goes. Kept apart from
// shared-muscle-worker.ts, which starts the worker, so the worker's own bundle does not import it.

/** Sent to the worker: serve the muscle protocol for one client on `port`. */
export interface MuscleConnectMessage {
  type: 'connect';
  port: MessagePort;
}

/** Sent on a port before the client goes, so the worker drops that client's evaluator. */
export const DISCONNECT = 'disconnect';
