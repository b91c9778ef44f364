// The anatomy assets' download (src/render/assets.ts) is bounded: a server that stops answering fails
// the layer waiting for it, so a recording or a picture waiting for that layer ends too.
import { afterEach, describe, expect, it, vi } from 'vitest';

import { FETCH_STALL_MS, MAX_FILE_BYTES } from '../../src/formats/limits.ts';
import { fetchAsset } from '../../src/render/assets.ts';
import { trickle } from './trickle-fetch.ts';

const URL_ = 'https://h.example/anatomy/bones.bin';

/** The rejection of `p` (fails the test if it resolves). */
async function failure(p: Promise<unknown>): Promise<Error> {
  return p.then(
    () => {
      throw new Error('expected the download to fail');
    },
    (e: unknown) => e as Error,
  );
}

afterEach(() => {
  vi.useRealTimers();
  vi.unstubAllGlobals();
});

describe('fetchAsset', () => {
  it('joins the chunks of a body that keeps coming', async () => {
    vi.useFakeTimers();
    const parts = [new Uint8Array([1, 2, 3]), new Uint8Array([4, 5])];
    let ended = false;
    vi.stubGlobal('fetch', async () => {
      let i = 0;
      return new Response(
        new ReadableStream<Uint8Array>({
          async pull(c) {
            await new Promise((r) => setTimeout(r, FETCH_STALL_MS - 1)); // just in time, every time
            if (i < parts.length) return c.enqueue(parts[i++]);
            ended = true;
            c.close();
          },
        }),
      );
    });
    const p = fetchAsset(URL_);
    await vi.advanceTimersByTimeAsync(3 * FETCH_STALL_MS);
    expect([...new Uint8Array(await p)]).toEqual([1, 2, 3, 4, 5]);
    expect(ended).toBe(true);
  });

  it('is cancelled FETCH_STALL_MS after the last chunk, naming the URL and the limit', async () => {
    vi.useFakeTimers();
    let cancelled = false;
    vi.stubGlobal(
      'fetch',
      trickle([new Uint8Array(10)], 1000, () => (cancelled = true)),
    );
    const p = failure(fetchAsset(URL_));
    await vi.advanceTimersByTimeAsync(1000 + FETCH_STALL_MS - 1);
    expect(cancelled).toBe(false);
    await vi.advanceTimersByTimeAsync(1);
    expect((await p).message).toBe(`${URL_}: no data for ${FETCH_STALL_MS / 1000} s, so the download was cancelled`);
    expect(cancelled).toBe(true);
  });

  it('is cancelled when the headers never come', async () => {
    vi.useFakeTimers();
    let aborted = false;
    vi.stubGlobal(
      'fetch',
      (_: unknown, init: RequestInit) =>
        new Promise((_resolve, reject) =>
          init.signal!.addEventListener('abort', () => {
            aborted = true;
            reject(init.signal!.reason as Error);
          }),
        ),
    );
    const p = failure(fetchAsset(URL_));
    await vi.advanceTimersByTimeAsync(FETCH_STALL_MS - 1);
    expect(aborted).toBe(false);
    await vi.advanceTimersByTimeAsync(1);
    expect((await p).message).toBe(`${URL_}: no data for ${FETCH_STALL_MS / 1000} s, so the download was cancelled`);
  });

  it('stops reading a body past MAX_FILE_BYTES', async () => {
    const chunk = new Uint8Array(1 << 20);
    let sent = 0;
    let cancelled = false;
    vi.stubGlobal(
      'fetch',
      async () =>
        new Response(
          new ReadableStream<Uint8Array>({
            pull(c) {
              sent += chunk.byteLength;
              c.enqueue(chunk);
            },
            cancel: () => void (cancelled = true),
          }),
        ),
    );
    const e = await failure(fetchAsset(URL_));
    expect(e.message).toBe(`${URL_}: larger than ${MAX_FILE_BYTES / 1048576} MB, the most an asset may be`);
    expect(cancelled).toBe(true);
    expect(sent).toBeLessThanOrEqual(MAX_FILE_BYTES + 3 * chunk.byteLength);
  });

  it('names the HTTP status of a refused download', async () => {
    vi.stubGlobal('fetch', async () => new Response('gone', { status: 404 }));
    expect((await failure(fetchAsset(URL_))).message).toBe(`${URL_}: HTTP 404`);
  });
});
