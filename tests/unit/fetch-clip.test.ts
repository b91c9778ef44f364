import { readFileSync } from 'node:fs';
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';

import { afterAll, afterEach, beforeAll, describe, expect, it, vi } from 'vitest';

import { loadClip, SinewLoadError } from '../../src/embed/clip.ts';
import { FETCH_STALL_MS, MAX_FILE_BYTES } from '../../src/formats/limits.ts';
import {
  ClipFetchError,
  fetchClipPair,
  fetchClipText,
  type FetchProgress,
  MAX_CLIP_BYTES,
  sniffClipText,
} from '../../src/share/fetch-clip.ts';
import { trickle } from './trickle-fetch.ts';

/** The URL a fetch() call asked for, whichever of its three forms it came in. */
const urlOf = (input: RequestInfo | URL): string => (input instanceof Request ? input.url : input.toString());

const ASF = readFileSync(new URL('../../public/clips/09/09-run.asf', import.meta.url), 'utf8');
const AMC = readFileSync(new URL('../../public/clips/09/09_01.amc', import.meta.url), 'utf8');
const PAGE_ORIGIN = 'https://app.example.org';

/** A fetch that answers every request with the given body split into chunks. */
function fakeFetch(body: string | Uint8Array | null, init: ResponseInit = {}, chunk = 1000): typeof fetch {
  return async () => {
    if (body === null) return new Response(null, init);
    const bytes = typeof body === 'string' ? new TextEncoder().encode(body) : body;
    let at = 0;
    const stream = new ReadableStream<Uint8Array>({
      pull(controller) {
        if (at >= bytes.length) return controller.close();
        controller.enqueue(bytes.slice(at, at + chunk));
        at += chunk;
      },
    });
    return new Response(stream, init);
  };
}

async function failure(p: Promise<unknown>): Promise<ClipFetchError> {
  try {
    await p;
  } catch (e) {
    expect(e).toBeInstanceOf(ClipFetchError);
    return e as ClipFetchError;
  }
  throw new Error('expected a ClipFetchError');
}

describe('fetchClipText with an injected fetch', () => {
  it('returns the text and reports progress against Content-Length', async () => {
    const progress: FetchProgress[] = [];
    const bytes = new TextEncoder().encode(AMC).length;
    const r = await fetchClipText('https://h.example/09_01.amc', 'amc', {
      fetch: fakeFetch(AMC, { headers: { 'content-length': String(bytes) } }, 16384),
      onProgress: (p) => progress.push(p),
    });
    expect(r.text).toBe(AMC);
    expect(r.bytes).toBe(bytes);
    expect(progress[0]).toEqual({ url: 'https://h.example/09_01.amc', loaded: 0, total: bytes });
    expect(progress.at(-1)).toEqual({ url: 'https://h.example/09_01.amc', loaded: bytes, total: bytes });
    expect(progress.length).toBe(1 + Math.ceil(bytes / 16384));
    for (let i = 1; i < progress.length; i++) expect(progress[i].loaded).toBeGreaterThan(progress[i - 1].loaded);
  });

  it('progress is indeterminate without Content-Length, or when the body is encoded', async () => {
    const seen: Array<number | undefined> = [];
    await fetchClipText('https://h.example/a.asf', 'asf', {
      fetch: fakeFetch(ASF),
      onProgress: (p) => seen.push(p.total),
    });
    await fetchClipText('https://h.example/a.asf', 'asf', {
      fetch: fakeFetch(ASF, { headers: { 'content-length': '100', 'content-encoding': 'gzip' } }),
      onProgress: (p) => seen.push(p.total),
    });
    expect(new Set(seen)).toEqual(new Set([undefined]));
  });

  it('404 and 410 are "not found"; other statuses name the status', async () => {
    for (const status of [404, 410]) {
      const e = await failure(
        fetchClipText('https://h.example/x.amc', 'amc', { fetch: fakeFetch('nope', { status }) }),
      );
      expect(e.kind).toBe('not-found');
      expect(e.status).toBe(status);
      expect(e.message).toBe(`The motion file (AMC) was not found at https://h.example/x.amc (HTTP ${status}).`);
    }
    const e = await failure(
      fetchClipText('https://h.example/x.asf', 'asf', {
        fetch: fakeFetch('', { status: 503, statusText: 'Service Unavailable' }),
      }),
    );
    expect(e.kind).toBe('http-status');
    expect(e.message).toBe(
      'The server answered HTTP 503 Service Unavailable for the skeleton file (ASF) at https://h.example/x.asf.',
    );
  });

  it('a TypeError on a cross-origin URL names the CORS header the host must send', async () => {
    const rejecting: typeof fetch = async () => {
      throw new TypeError('Failed to fetch');
    };
    const e = await failure(
      fetchClipText('https://data.example.net/60.asf', 'asf', { fetch: rejecting, pageOrigin: PAGE_ORIGIN }),
    );
    expect(e.kind).toBe('not-allowed');
    expect(e.message).toContain('Access-Control-Allow-Origin: *');
    expect(e.message).toContain(`Access-Control-Allow-Origin: ${PAGE_ORIGIN}`);
    expect(e.message).toContain('https://data.example.net');
    expect(e.cause).toBeInstanceOf(TypeError);
    const same = await failure(
      fetchClipText(`${PAGE_ORIGIN}/60.asf`, 'asf', { fetch: rejecting, pageOrigin: PAGE_ORIGIN }),
    );
    expect(same.kind).toBe('network');
  });

  it('detects HTML (e.g. an SPA fallback page served with 200) at the first chunk and stops reading', async () => {
    let pulls = 0;
    const html = '\n  <!doctype html><html><body>' + 'x'.repeat(100_000);
    const bytes = new TextEncoder().encode(html);
    const f: typeof fetch = async () =>
      new Response(
        new ReadableStream<Uint8Array>({
          pull(c) {
            if (pulls * 1000 >= bytes.length) return c.close();
            c.enqueue(bytes.slice(pulls * 1000, ++pulls * 1000));
          },
        }),
      );
    const e = await failure(fetchClipText('https://h.example/60_01.amc', 'amc', { fetch: f }));
    expect(e.kind).toBe('html');
    expect(e.message).toContain('a web page (HTML) came back instead of the file');
    expect(pulls).toBeLessThan(5);
  });

  it('content sniffing: wrong kind, swapped files, binary, empty', async () => {
    const cases: Array<[string | Uint8Array, 'asf' | 'amc', string, string]> = [
      ['hello world\n', 'asf', 'not-asf', 'no ":root" or ":bonedata" section'],
      ['hello world\n', 'amc', 'not-amc', 'no ":FULLY-SPECIFIED" header and no frame lines'],
      [AMC, 'asf', 'not-asf', 'looks like an AMC motion file'],
      [ASF, 'amc', 'not-amc', 'looks like an ASF skeleton file'],
      [new Uint8Array([0x50, 0x4b, 3, 4, 0, 0, 0, 8]), 'amc', 'not-amc', 'binary file'],
      ['HIERARCHY\nROOT Hips\n', 'asf', 'not-asf', 'BVH'],
      ['   \n', 'amc', 'not-amc', 'is empty'],
    ];
    for (const [body, kind, expectedKind, text] of cases) {
      const e = await failure(fetchClipText(`https://h.example/f.${kind}`, kind, { fetch: fakeFetch(body) }));
      expect(e.kind).toBe(expectedKind);
      expect(e.message).toContain(text);
    }
    // AMC without the header but with frame lines is accepted (other writers omit it).
    expect(sniffClipText('1\nroot 0 0 0 0 0 0\n', 'amc', true)).toBeUndefined();
    expect(sniffClipText('\uFEFF:root\n order TX\n', 'asf', true)).toBeUndefined();
  });

  it('too large by Content-Length (before reading) and while streaming', async () => {
    const byHeader = await failure(
      fetchClipText('https://h.example/big.amc', 'amc', {
        fetch: fakeFetch(AMC, { headers: { 'content-length': String(80 * 1024 * 1024) } }),
      }),
    );
    expect(byHeader.kind).toBe('too-large');
    expect(byHeader.message).toBe(
      'The motion file (AMC) at https://h.example/big.amc is 80.0 MB; files up to 64.0 MB can be opened.',
    );
    expect(MAX_CLIP_BYTES).toBe(64 * 1024 * 1024);

    let cancelled = false;
    let sent = 0;
    const endless: typeof fetch = async () =>
      new Response(
        new ReadableStream<Uint8Array>({
          pull(c) {
            sent += 4096;
            c.enqueue(new TextEncoder().encode('1\n'.repeat(2048)));
          },
          cancel() {
            cancelled = true;
          },
        }),
      );
    const streaming = await failure(
      fetchClipText('https://h.example/endless.amc', 'amc', { fetch: endless, maxBytes: 100_000 }),
    );
    expect(streaming.kind).toBe('too-large');
    expect(streaming.message).toContain('larger than 98 KB');
    expect(cancelled).toBe(true);
    expect(sent).toBeLessThan(120_000);
  });

  it('bad URLs are refused before any request', async () => {
    let called = false;
    const f: typeof fetch = async () => {
      called = true;
      return new Response('');
    };
    expect((await failure(fetchClipText('javascript:alert(1)', 'asf', { fetch: f }))).kind).toBe('bad-url');
    expect((await failure(fetchClipText('relative/path.asf', 'asf', { fetch: f }))).kind).toBe('bad-url');
    expect(called).toBe(false);
  });

  it('abort before, and during, the download', async () => {
    const pre = new AbortController();
    pre.abort();
    expect(
      (await failure(fetchClipText('https://h.example/a.amc', 'amc', { fetch: fakeFetch(AMC), signal: pre.signal })))
        .kind,
    ).toBe('aborted');

    // A fetch that honours the signal the way browsers do: the body stream errors with AbortError.
    const during = new AbortController();
    const f: typeof fetch = async (_url, init) =>
      new Response(
        new ReadableStream<Uint8Array>({
          start(c) {
            c.enqueue(new TextEncoder().encode('#!OML:ASF\n:FULLY-SPECIFIED\n'));
            init?.signal?.addEventListener('abort', () => c.error(new DOMException('aborted', 'AbortError')));
          },
        }),
      );
    const p = fetchClipText('https://h.example/a.amc', 'amc', {
      fetch: f,
      signal: during.signal,
      onProgress: (pr) => {
        if (pr.loaded > 0) during.abort();
      },
    });
    const e = await failure(p);
    expect(e.kind).toBe('aborted');
    expect(e.message).toBe('Loading the motion file (AMC) was cancelled.');
  });
});

describe('a body that stops arriving after the headers', () => {
  afterEach(() => {
    vi.useRealTimers();
  });

  it('is cancelled FETCH_STALL_MS after the last byte, with a message naming the URL and the limit', async () => {
    vi.useFakeTimers();
    let cancelled = false;
    const p = failure(
      fetchClipText('https://h.example/stall.amc', 'amc', {
        fetch: trickle([':FULLY-SPECIFIED\n', '1\n'], 1000, () => (cancelled = true)),
      }),
    );
    await vi.advanceTimersByTimeAsync(2000 + FETCH_STALL_MS - 1);
    expect(cancelled).toBe(false);
    await vi.advanceTimersByTimeAsync(1);
    const e = await p;
    expect(e.kind).toBe('stalled');
    expect(e.message).toBe(
      `The motion file (AMC) at https://h.example/stall.amc stopped arriving: no data for ${FETCH_STALL_MS / 1000} s ` +
        '(after 1 KB), so the download was cancelled.',
    );
    expect(cancelled).toBe(true);
  });

  it('is cancelled FETCH_STALL_MS after the request when no reply comes', async () => {
    vi.useFakeTimers();
    let aborted = false;
    const silent: typeof fetch = (_, init) =>
      new Promise((_resolve, reject) =>
        init!.signal!.addEventListener('abort', () => {
          aborted = true;
          reject(new DOMException('aborted', 'AbortError'));
        }),
      );
    const p = failure(fetchClipText('https://h.example/silent.asf', 'asf', { fetch: silent }));
    await vi.advanceTimersByTimeAsync(FETCH_STALL_MS - 1);
    expect(aborted).toBe(false);
    await vi.advanceTimersByTimeAsync(1);
    const e = await p;
    expect(e.kind).toBe('stalled');
    expect(e.message).toBe(
      `The skeleton file (ASF) at https://h.example/silent.asf did not answer: no reply for ${FETCH_STALL_MS / 1000} s, ` +
        'so the download was cancelled.',
    );
  });

  it("the caller's cancel while waiting for the reply is a cancel, not a stall", async () => {
    const user = new AbortController();
    const silent: typeof fetch = (_, init) =>
      new Promise((_resolve, reject) =>
        init!.signal!.addEventListener('abort', () => reject(new DOMException('aborted', 'AbortError'))),
      );
    const p = failure(fetchClipText('https://h.example/silent.asf', 'asf', { fetch: silent, signal: user.signal }));
    user.abort();
    expect((await p).kind).toBe('aborted');
  });

  it('a slow body whose chunks each come within the limit is read to the end', async () => {
    vi.useFakeTimers();
    const lines = ['1\n', 'root 0 0 0 0 0 0\n', '2\n', 'root 1 1 1 1 1 1\n'];
    const f: typeof fetch = async () => {
      let i = 0;
      return new Response(
        new ReadableStream<Uint8Array>({
          async pull(c) {
            await new Promise((r) => setTimeout(r, 90)); // the network's gap (fake timers: no real wait)
            if (i >= lines.length) return c.close();
            c.enqueue(new TextEncoder().encode(lines[i++]));
          },
        }),
      );
    };
    // Each gap (90 ms) is under the 100 ms limit; the whole body (450 ms) is not.
    const p = fetchClipText('https://h.example/slow.amc', 'amc', { fetch: f, stallMs: 100 });
    await vi.advanceTimersByTimeAsync(500);
    expect((await p).text).toBe(lines.join(''));
  });
});

describe('fetchClipPair', () => {
  it('loads both with combined progress', async () => {
    const seen: Array<{ loaded: number; total: number | undefined }> = [];
    const lengths = { asf: new TextEncoder().encode(ASF).length, amc: new TextEncoder().encode(AMC).length };
    const f: typeof fetch = async (url) => {
      const isAsf = urlOf(url).endsWith('.asf');
      return fakeFetch(
        isAsf ? ASF : AMC,
        { headers: { 'content-length': String(isAsf ? lengths.asf : lengths.amc) } },
        8192,
      )(url);
    };
    const r = await fetchClipPair(
      { asf: 'https://h.example/09.asf', amc: 'https://h.example/09_01.amc' },
      { fetch: f, onProgress: (p) => seen.push(p) },
    );
    expect(r.asf.text).toBe(ASF);
    expect(r.amc.text).toBe(AMC);
    expect(seen.at(-1)).toEqual({ loaded: lengths.asf + lengths.amc, total: lengths.asf + lengths.amc });
  });

  it('reports the real failure, not the abort it caused in the other download', async () => {
    const f: typeof fetch = async (url, init) => {
      if (urlOf(url).endsWith('.asf')) return new Response('gone', { status: 404 });
      return new Response(
        new ReadableStream<Uint8Array>({
          start(c) {
            init?.signal?.addEventListener('abort', () => c.error(new DOMException('aborted', 'AbortError')));
          },
        }),
      );
    };
    const e = await failure(
      fetchClipPair({ asf: 'https://h.example/x.asf', amc: 'https://h.example/x.amc' }, { fetch: f }),
    );
    expect(e.kind).toBe('not-found');
    expect(e.fileKind).toBe('asf');
  });

  it('names the ASF when both fail, even when the AMC fails first', async () => {
    // The ASF's answer is held back until the AMC has failed (then it fails too): before, the AMC's
    // failure aborted the ASF's download and was the one reported.
    let amcFailed!: () => void;
    const afterAmc = new Promise<void>((resolve) => (amcFailed = resolve));
    const f: typeof fetch = async (url, init) => {
      if (urlOf(url).endsWith('.amc')) {
        queueMicrotask(amcFailed);
        return new Response('gone', { status: 404 });
      }
      await afterAmc;
      // One task later: every microtask of the AMC's failure (and any abort it causes) has run.
      await new Promise((resolve) => setTimeout(resolve, 0));
      if (init?.signal?.aborted) throw new DOMException('aborted', 'AbortError');
      return new Response('denied', { status: 403 });
    };
    const e = await failure(
      fetchClipPair({ asf: 'https://h.example/x.asf', amc: 'https://h.example/x.amc' }, { fetch: f }),
    );
    expect(e.fileKind).toBe('asf');
    expect(e.kind).not.toBe('aborted');
  });

  it("the widget's load() follows the same rule: a motion refused first, a skeleton refused after", async () => {
    // loadClip reads a URL against the page's address, through the global fetch; the ASF's answer
    // comes one task after the motion, a file over the size limit, has been refused.
    vi.stubGlobal('document', { baseURI: 'https://h.example/' });
    vi.stubGlobal('fetch', async () => {
      await new Promise((resolve) => setTimeout(resolve, 0));
      return new Response('denied', { status: 403 });
    });
    try {
      const big = new File(['x'], 'x.amc');
      Object.defineProperty(big, 'size', { value: MAX_FILE_BYTES + 1 });
      const e: unknown = await loadClip({ asf: 'x.asf', amc: big }).then(
        () => null,
        (error: unknown) => error,
      );
      expect(e).toBeInstanceOf(SinewLoadError);
      expect((e as SinewLoadError).detail).toMatchObject({ type: 'fetch', file: 'x.asf' });
    } finally {
      vi.unstubAllGlobals();
    }
  });
});

describe('with the real fetch against a local server', () => {
  let server: Server;
  let origin: string;
  beforeAll(async () => {
    server = createServer((req, res) => {
      if (req.url === '/09_01.amc') {
        res.writeHead(200, { 'content-type': 'text/plain', 'content-length': Buffer.byteLength(AMC) });
        res.end(AMC);
      } else if (req.url === '/big.amc') {
        res.writeHead(200, { 'content-type': 'text/plain' }); // chunked, no length
        const line = Buffer.from('1\nroot 0 0 0 0 0 0\n'.repeat(1000));
        const push = (): void => {
          while (res.write(line)) if (res.writableLength > 1e6) break;
        };
        res.on('drain', push);
        push();
        req.on('close', () => res.destroy());
      } else if (req.url === '/index.amc') {
        res.writeHead(200, { 'content-type': 'text/html' });
        res.end('<!DOCTYPE html><title>app</title>');
      } else {
        res.writeHead(404);
        res.end();
      }
    });
    await new Promise<void>((r) => server.listen(0, '127.0.0.1', r));
    origin = `http://127.0.0.1:${(server.address() as AddressInfo).port}`;
  });
  afterAll(async () => {
    server.closeAllConnections();
    await new Promise((r) => server.close(r));
  });

  it('streams a real AMC, and maps 404, HTML and an oversized chunked body', async () => {
    const ok = await fetchClipText(`${origin}/09_01.amc`, 'amc', { pageOrigin: origin });
    expect(ok.text).toBe(AMC);
    expect((await failure(fetchClipText(`${origin}/missing.amc`, 'amc', { pageOrigin: origin }))).kind).toBe(
      'not-found',
    );
    expect((await failure(fetchClipText(`${origin}/index.amc`, 'amc', { pageOrigin: origin }))).kind).toBe('html');
    const big = await failure(fetchClipText(`${origin}/big.amc`, 'amc', { pageOrigin: origin, maxBytes: 2_000_000 }));
    expect(big.kind).toBe('too-large');
  });

  it('an unreachable cross-origin host gives the CORS/network message', async () => {
    // Port 9 on 127.0.0.1 refuses the connection; to the page it is another origin.
    const e = await failure(fetchClipText('http://127.0.0.1:9/60.asf', 'asf', { pageOrigin: origin }));
    expect(e.kind).toBe('not-allowed');
    expect(e.message).toContain('Access-Control-Allow-Origin');
  });
});
