// Messages and the worker's handler of the skin-binding worker (the client is skin-bind-client.ts,
// the worker entry skin-bind-worker.ts): a fitted skin's volume correction and muscle bulge
// (src/skin/bind.ts), a few hundred milliseconds of work once per figure and body shape, kept off the
// main thread. One request, one reply; the reply's typed arrays are transferred back.
import { bindSkin, type SkinBinding, type SkinBindInput } from '../skin/bind.ts';
import type { WorkerErrorReply } from './worker-protocol.ts';

export interface SkinBindRequest {
  type: 'bind';
  id: number;
  input: SkinBindInput;
}

export interface SkinBindReply {
  type: 'bound';
  id: number;
  binding: SkinBinding;
}

/** The worker needs no init; the client's WorkerClient sends this first. */
export interface SkinBindInit {
  type: 'init';
}

export type SkinBindMessage = SkinBindInit | SkinBindRequest;
export type SkinBindAnswer = SkinBindReply | WorkerErrorReply;

/** The typed arrays of a binding (their buffers), to transfer it. */
export function bindingTransfer(binding: SkinBinding): Transferable[] {
  const buffers = new Set<ArrayBufferLike>();
  for (const part of [binding.volume, binding.bulge])
    if (part) for (const value of Object.values(part)) if (ArrayBuffer.isView(value)) buffers.add(value.buffer);
  return [...buffers] as Transferable[];
}

/** The worker's side, as a plain function (Node tests drive it directly). */
export function createSkinBindHandler(
  post: (message: SkinBindAnswer, transfer: Transferable[]) => void,
): (message: SkinBindMessage) => void {
  return (message) => {
    if (message.type !== 'bind') return;
    const binding = bindSkin(message.input);
    post({ type: 'bound', id: message.id, binding }, bindingTransfer(binding));
  };
}
