// Assets the layers fetch: once per URL and page, shared by every layer and player that asks.

import { loadBodyModel } from '../anatomy/body-model-io.ts';
import { FETCH_STALL_MS, MAX_FILE_BYTES } from '../formats/limits.ts';
import { readWithin, STALLED } from '../formats/read-within.ts';

// The shipped assets, served from public/anatomy/: the defaults of the layers that load them (each
// takes its own URL as an option). Resolved against this module, not the page: Vite rewrites the
// public path relative to the built chunk, so the app under any base path, embed.html and
// dist/sinew-player.js imported by a page elsewhere all find them next to themselves.
/** MyoSuite's bone meshes (built by `npm run build:anatomy`). */
export const DEFAULT_BONES_URL = new URL('/anatomy/myosuite-bones.bin', import.meta.url).href;
/** The body model: bodies, joints, muscles and their paths. */
export const DEFAULT_BODY_MODEL_URL = new URL('/anatomy/myofullbody.json', import.meta.url).href;
/** The MakeHuman skin and its binding (built by `npm run build:skin`). */
export const DEFAULT_SKIN_URL = new URL('/anatomy/sinew-skin.bin', import.meta.url).href;

/** Fetch-once caches per URL (a failed fetch may be retried later), with the decoded values kept for synchronous use. */
export function fetchOnce<T>(decode: (bytes: ArrayBuffer, url: string) => T): {
  load(url: string): Promise<T>;
  loaded(url: string): T | null;
} {
  const pending = new Map<string, Promise<T>>();
  const done = new Map<string, T>();
  return {
    load(url) {
      let p = pending.get(url);
      if (!p) {
        p = fetchAsset(url).then((b) => {
          const value = decode(b, url);
          done.set(url, value);
          return value;
        });
        pending.set(url, p);
        p.catch(() => pending.delete(url));
      }
      return p;
    },
    loaded: (url) => done.get(url) ?? null,
  };
}

/**
 * An asset's bytes. Bounded, so that a layer waiting for it (and a recording or picture waiting for
 * the layer) always ends: cancelled when nothing arrives for FETCH_STALL_MS, before the headers or
 * between chunks, or when the body passes MAX_FILE_BYTES (the shipped assets are about 1 MB).
 */
export async function fetchAsset(url: string, stallMs = FETCH_STALL_MS): Promise<ArrayBuffer> {
  const stalled = () => new Error(`${url}: no data for ${stallMs / 1000} s, so the download was cancelled`);
  const abort = new AbortController();
  const headers = setTimeout(() => abort.abort(stalled()), stallMs);
  let response: Response;
  try {
    response = await fetch(url, { signal: abort.signal });
  } finally {
    clearTimeout(headers);
  }
  if (!response.ok || !response.body) {
    void response.body?.cancel().catch(() => undefined);
    throw new Error(`${url}: HTTP ${response.status}`);
  }
  const reader = response.body.getReader();
  const chunks: Uint8Array<ArrayBuffer>[] = [];
  let size = 0;
  try {
    for (;;) {
      const chunk = await readWithin(reader, stallMs);
      if (chunk === STALLED) throw stalled();
      if (chunk.done) break;
      size += chunk.value.byteLength;
      if (size > MAX_FILE_BYTES)
        throw new Error(`${url}: larger than ${MAX_FILE_BYTES / 1048576} MB, the most an asset may be`);
      chunks.push(chunk.value);
    }
  } catch (e) {
    void reader.cancel().catch(() => undefined);
    throw e;
  } finally {
    reader.releaseLock();
  }
  return new Blob(chunks).arrayBuffer();
}

/** The body model (myofullbody.json): the bone, muscle and skin layers share one fetch and parse. */
export const bodyModelAssets = fetchOnce((b, url) => loadBodyModel(new TextDecoder().decode(b), url));
