// Worker entry of the skin-binding client (skin-bind-client.ts). Shared by the page (start-worker.ts,
// connectShared): every client has its own handler on its own port.
import { serveWorker } from './serve-worker.ts';
import { createSkinBindHandler, type SkinBindAnswer, type SkinBindMessage } from './skin-bind-protocol.ts';

serveWorker<SkinBindMessage, SkinBindAnswer>(
  self as unknown as Parameters<typeof serveWorker>[0],
  createSkinBindHandler,
);
