// Messages between the muscle client (main thread) and the muscle worker, and the worker's message
// handler as a plain function, so the exact code the worker runs can also be driven from a
// MessageChannel in Node tests.
//
// Buffers travel as transferables and come back (ping-pong): the main thread sends a frame set
// (the body pose's matrices in, rings / metrics out), the worker fills it and transfers it back.
// Nothing is copied and nothing is allocated per frame but the message envelope itself.
import { createMuscleEvaluator, type MuscleEvaluator } from '../muscles/evaluate.ts';
import type { MuscleSystem } from '../muscles/muscle-system.ts';
import type { WorkerErrorReply } from './worker-protocol.ts';

export interface MuscleInitMessage {
  type: 'init';
  system: MuscleSystem;
}

/** One frame set: `world` is the input (the body pose matrices), the rest are outputs. */
export interface MuscleFrameSet {
  world: Float32Array;
  rings: Float32Array;
  metrics: Float32Array;
}

export interface MuscleFrameMessage extends MuscleFrameSet {
  type: 'frame';
  /** Sequence number chosen by the client; echoed back. */
  id: number;
  /** Slot of the set in the client's pool; echoed back. */
  slot: number;
  measureVolume: boolean;
  /** Set by the worker: milliseconds its evaluation of this frame took (performance.now()), for the bench. */
  evaluateMs: number;
}

export type MuscleErrorMessage = WorkerErrorReply;

export type MuscleRequest = MuscleInitMessage | MuscleFrameMessage;
export type MuscleReply = MuscleFrameMessage | MuscleErrorMessage;

/** Transfer list of a frame set (the four underlying buffers). */
export function frameTransfer(set: MuscleFrameSet, list: Transferable[]): Transferable[] {
  list.length = 0;
  list.push(set.world.buffer, set.rings.buffer, set.metrics.buffer);
  return list;
}

/**
 * The worker's side: give it a `post` (self.postMessage in the worker) and feed it every incoming
 * message. Evaluates each frame into the buffers it came with and sends them back. An init that
 * throws is answered by serve-worker.ts (an error reply to this client only).
 */
export function createMuscleWorkerHandler(
  post: (message: MuscleReply, transfer: Transferable[]) => void,
): (message: MuscleRequest) => void {
  let evaluator: MuscleEvaluator | null = null;
  const transfer: Transferable[] = [];
  const options = { measureVolume: false };
  return (message) => {
    if (message.type === 'init') {
      evaluator = createMuscleEvaluator(message.system);
      return;
    }
    if (message.type === 'frame') {
      try {
        if (!evaluator) throw new Error('muscle worker: frame before init');
        options.measureVolume = message.measureVolume;
        const t0 = performance.now();
        evaluator.evaluate(message.world, message, options);
        message.evaluateMs = performance.now() - t0;
        post(message, frameTransfer(message, transfer));
      } catch (e) {
        // The buffers stay here; the client treats an error reply like a dead worker.
        post({ type: 'error', id: message.id, message: e instanceof Error ? e.message : String(e) }, []);
      }
    }
  };
}
