// Fetching a hosted ASF/AMC file for a share link, with progress and one clear message per failure.
//
// Every message is plain text meant for textContent: nothing from a URL or a response is ever put
// into the page as HTML. `fetch` is injected so the failure paths are testable in Node.

import { FETCH_STALL_MS, MAX_FILE_BYTES } from '../formats/limits.ts';
import { readWithin, STALLED } from '../formats/read-within.ts';

export type ClipFileKind = 'asf' | 'amc';

export type ClipFetchErrorKind =
  /** Not an absolute http(s) URL. */
  | 'bad-url'
  /** HTTP 404 or 410. */
  | 'not-found'
  /** Any other non-2xx status. */
  | 'http-status'
  /** fetch() failed for a cross-origin URL: CORS refused, or the host is unreachable (a page cannot tell which). */
  | 'not-allowed'
  /** fetch() failed for a same-origin URL: offline or the server is down. */
  | 'network'
  /** The response is a web page (e.g. a 200 fallback page or a viewer page), not the file. */
  | 'html'
  | 'not-asf'
  | 'not-amc'
  /** Over the size limit (by Content-Length or while streaming). */
  | 'too-large'
  /** No reply for FETCH_STALL_MS, or no body bytes for as long after it. */
  | 'stalled'
  | 'aborted';

const FILE_LABEL: Record<ClipFileKind, string> = { asf: 'skeleton file (ASF)', amc: 'motion file (AMC)' };

export class ClipFetchError extends Error {
  override readonly name = 'ClipFetchError';
  constructor(
    readonly kind: ClipFetchErrorKind,
    readonly url: string,
    readonly fileKind: ClipFileKind,
    message: string,
    readonly status?: number,
    options?: { cause?: unknown },
  ) {
    super(message, options);
  }
}

export function isClipFetchError(e: unknown): e is ClipFetchError {
  return e instanceof ClipFetchError;
}

/** The size limit of a fetched file: MAX_FILE_BYTES (src/formats/limits.ts gives the reason). */
export const MAX_CLIP_BYTES = MAX_FILE_BYTES;

export interface FetchProgress {
  url: string;
  /** Bytes received so far (decoded body bytes). */
  loaded: number;
  /** Expected bytes from Content-Length, or undefined when unknown (absent, or compressed transfer). */
  total: number | undefined;
}

export interface FetchClipOptions {
  fetch?: typeof globalThis.fetch;
  signal?: AbortSignal;
  onProgress?: (progress: FetchProgress) => void;
  maxBytes?: number;
  /** Cancel when no reply, or no body bytes, arrive for this long, ms (default FETCH_STALL_MS). */
  stallMs?: number;
  /** Origin of the page, to tell a CORS refusal from a network failure. Defaults to location.origin. */
  pageOrigin?: string;
}

export interface FetchedClipFile {
  /** Final URL (after redirects). */
  url: string;
  text: string;
  bytes: number;
}

function formatBytes(n: number): string {
  return n >= 1024 * 1024 ? `${(n / (1024 * 1024)).toFixed(1)} MB` : `${Math.ceil(n / 1024)} KB`;
}

function isAbort(e: unknown, signal: AbortSignal | undefined): boolean {
  return signal?.aborted === true || (e instanceof Error && e.name === 'AbortError');
}

/**
 * Why `text` (the start of a file, or all of it) is not the expected kind, or undefined when it
 * looks right. `complete` = the whole file is here (markers may come after the first chunk).
 */
export function sniffClipText(
  text: string,
  fileKind: ClipFileKind,
  complete: boolean,
): { kind: ClipFetchErrorKind; reason: string } | undefined {
  const head = text.replace(/^\uFEFF/, '').trimStart();
  if (head.startsWith('<')) {
    return {
      kind: 'html',
      reason: 'a web page (HTML) came back instead of the file; the link must point at the file itself',
    };
  }
  const notKind: ClipFetchErrorKind = fileKind === 'asf' ? 'not-asf' : 'not-amc';
  if (text.slice(0, 4096).includes('\u0000')) {
    return { kind: notKind, reason: 'it is a binary file (for example a zip archive), not text' };
  }
  if (/^HIERARCHY\b/.test(head))
    return { kind: notKind, reason: 'it is a BVH file; a share link needs an ASF skeleton and an AMC motion' };
  if (!complete) return undefined;
  const isAsf = /^\s*:(bonedata|root)\b/m.test(text);
  const isAmc = /^\s*:FULLY-SPECIFIED\b/im.test(text) || /^\s*\d+\s*$/m.test(text);
  if (fileKind === 'asf' && !isAsf) {
    return {
      kind: notKind,
      reason: isAmc
        ? 'it looks like an AMC motion file; the asf= link must point at the skeleton'
        : 'it has no ":root" or ":bonedata" section',
    };
  }
  if (fileKind === 'amc' && !isAmc) {
    return {
      kind: notKind,
      reason: isAsf
        ? 'it looks like an ASF skeleton file; the amc= link must point at the motion'
        : 'it has no ":FULLY-SPECIFIED" header and no frame lines',
    };
  }
  return undefined;
}

/** One file being fetched: what every step's error names. */
interface FetchJob {
  url: string;
  fileKind: ClipFileKind;
  label: string;
  options: FetchClipOptions;
  /** Throws the ClipFetchError of `kind` (returns never, for `return fail(...)`). */
  fail: (kind: ClipFetchErrorKind, message: string, status?: number, cause?: unknown) => never;
}

/** Fetch one ASF or AMC file as text. Rejects only with ClipFetchError. */
export async function fetchClipText(
  url: string,
  fileKind: ClipFileKind,
  options: FetchClipOptions = {},
): Promise<FetchedClipFile> {
  const job: FetchJob = {
    url,
    fileKind,
    label: FILE_LABEL[fileKind],
    options,
    fail(kind, message, status, cause) {
      throw new ClipFetchError(kind, url, fileKind, message, status, cause === undefined ? undefined : { cause });
    },
  };
  const parsed = httpUrl(job);
  if (options.signal?.aborted) return job.fail('aborted', `Loading the ${job.label} was cancelled.`);
  const response = await request(job, parsed);
  const total = checkResponse(job, response);
  const finalUrl = response.url || parsed.href;
  const { text, loaded } = await readBody(job, response, finalUrl, total);
  const problem = sniffClipText(text, fileKind, true);
  if (problem) {
    const message =
      text.trim() === ''
        ? `${url} is empty; expected an ${fileKind.toUpperCase()} file.`
        : `${url} is not an ${fileKind.toUpperCase()} file: ${problem.reason}.`;
    return job.fail(problem.kind, message, response.status);
  }
  return { url: finalUrl, text, bytes: loaded };
}

/** The job's URL, parsed; only http and https. */
function httpUrl({ url, label, fail }: FetchJob): URL {
  let parsed: URL;
  try {
    parsed = new URL(url);
  } catch {
    return fail('bad-url', `The ${label} link "${url}" is not a valid URL.`);
  }
  if (parsed.protocol !== 'http:' && parsed.protocol !== 'https:') {
    return fail(
      'bad-url',
      `The ${label} link ${url} uses ${parsed.protocol}; only http and https links can be opened.`,
    );
  }
  return parsed;
}

/** The response's headers (a failure to get them named: cancelled, refused by CORS, or the network). */
async function request({ url, label, options, fail }: FetchJob, parsed: URL): Promise<Response> {
  const fetchImpl = options.fetch ?? globalThis.fetch.bind(globalThis);
  const signal = options.signal;
  const stallMs = options.stallMs ?? FETCH_STALL_MS;
  // The reply is bounded like the body: a server that takes the request and never answers is given up on.
  const unanswered = new AbortController();
  const timer = setTimeout(() => unanswered.abort(), stallMs);
  try {
    // No cookies: a public file needs none, and `Access-Control-Allow-Origin: *` only works without them.
    return await fetchImpl(parsed.href, {
      signal: signal ? AbortSignal.any([signal, unanswered.signal]) : unanswered.signal,
      credentials: 'omit',
      mode: 'cors',
      redirect: 'follow',
    });
  } catch (e) {
    if (unanswered.signal.aborted && signal?.aborted !== true) {
      return fail(
        'stalled',
        `The ${label} at ${url} did not answer: no reply for ${stallMs / 1000} s, so the download was cancelled.`,
        undefined,
        e,
      );
    }
    if (isAbort(e, signal)) return fail('aborted', `Loading the ${label} was cancelled.`, undefined, e);
    const pageOrigin = options.pageOrigin ?? (globalThis as { location?: { origin?: string } }).location?.origin;
    if (pageOrigin !== undefined && parsed.origin !== pageOrigin) {
      return fail(
        'not-allowed',
        `The ${label} at ${url} could not be read: its host (${parsed.origin}) did not allow this page to load it, ` +
          `or could not be reached. To allow it, the host must send the header "Access-Control-Allow-Origin: *" ` +
          `(or "Access-Control-Allow-Origin: ${pageOrigin}") with the file.`,
        undefined,
        e,
      );
    }
    return fail(
      'network',
      `The ${label} at ${url} could not be loaded: the server could not be reached (network error).`,
      undefined,
      e,
    );
  } finally {
    clearTimeout(timer);
  }
}

/** Checks the status and the declared size; returns the size to show progress against (undefined: unknown). */
function checkResponse({ url, label, options, fail }: FetchJob, response: Response): number | undefined {
  const maxBytes = options.maxBytes ?? MAX_CLIP_BYTES;
  const cancelBody = (): void => {
    void response.body?.cancel().catch(() => undefined);
  };
  if (!response.ok) {
    cancelBody();
    if (response.status === 404 || response.status === 410) {
      return fail('not-found', `The ${label} was not found at ${url} (HTTP ${response.status}).`, response.status);
    }
    const statusText = response.statusText ? ` ${response.statusText}` : '';
    return fail(
      'http-status',
      `The server answered HTTP ${response.status}${statusText} for the ${label} at ${url}.`,
      response.status,
    );
  }
  const lengthHeader = response.headers.get('content-length');
  const declared = lengthHeader !== null && /^\d+$/.test(lengthHeader.trim()) ? Number(lengthHeader) : undefined;
  if (declared !== undefined && declared > maxBytes) {
    cancelBody();
    return fail(
      'too-large',
      `The ${label} at ${url} is ${formatBytes(declared)}; files up to ${formatBytes(maxBytes)} can be opened.`,
      response.status,
    );
  }
  // With Content-Encoding the header counts compressed bytes, but the stream yields decoded ones.
  return response.headers.get('content-encoding') ? undefined : declared;
}

/**
 * Reads the body as UTF-8 text, reporting progress; cancels it when it stalls for stallMs, grows past
 * maxBytes, or its first chunk is not the expected kind of file.
 */
async function readBody(
  job: FetchJob,
  response: Response,
  finalUrl: string,
  total: number | undefined,
): Promise<{ text: string; loaded: number }> {
  const { url, label, fileKind, options, fail } = job;
  const maxBytes = options.maxBytes ?? MAX_CLIP_BYTES;
  const stallMs = options.stallMs ?? FETCH_STALL_MS;
  const decoder = new TextDecoder('utf-8');
  const pieces: string[] = [];
  let loaded = 0;
  options.onProgress?.({ url: finalUrl, loaded, total });
  const body = response.body;
  if (body === null) return { text: decoder.decode(), loaded };
  const reader = body.getReader();
  const cancel = (kind: ClipFetchErrorKind, message: string): never => {
    void reader.cancel().catch(() => undefined);
    return fail(kind, message, response.status);
  };
  try {
    for (;;) {
      const chunk = await readWithin(reader, stallMs);
      if (chunk === STALLED) {
        return cancel(
          'stalled',
          `The ${label} at ${url} stopped arriving: no data for ${stallMs / 1000} s ` +
            `(after ${formatBytes(loaded)}), so the download was cancelled.`,
        );
      }
      const { done, value } = chunk;
      if (done) break;
      loaded += value.byteLength;
      if (loaded > maxBytes) {
        return cancel(
          'too-large',
          `The ${label} at ${url} is larger than ${formatBytes(maxBytes)}, the most that can be opened.`,
        );
      }
      pieces.push(decoder.decode(value, { stream: true }));
      // Reject a web page or a binary at the first chunk instead of downloading all of it.
      const problem = pieces.length === 1 ? sniffClipText(pieces[0], fileKind, false) : undefined;
      if (problem) return cancel(problem.kind, `${url} is not an ${fileKind.toUpperCase()} file: ${problem.reason}.`);
      if (total !== undefined && loaded > total) total = undefined; // the header lied; show indeterminate progress
      options.onProgress?.({ url: finalUrl, loaded, total });
    }
  } catch (e) {
    if (e instanceof ClipFetchError) throw e;
    if (isAbort(e, options.signal)) return fail('aborted', `Loading the ${label} was cancelled.`, undefined, e);
    return fail(
      'network',
      `The connection broke while loading the ${label} at ${url} (after ${formatBytes(loaded)}).`,
      response.status,
      e,
    );
  } finally {
    reader.releaseLock();
  }
  pieces.push(decoder.decode());
  return { text: pieces.join(''), loaded };
}

export interface PairProgress {
  /** Bytes of both files received so far. */
  loaded: number;
  /** Sum of both Content-Lengths once both are known, else undefined. */
  total: number | undefined;
}

/**
 * Reads a clip's skeleton and its motion in parallel, as one read: a failed skeleton aborts the
 * motion's read (through the signal `read` is given) and is the failure reported; a failed motion
 * lets the skeleton finish, so that when both fail the message names the ASF, not the faster of the
 * two. The 'aborted' a skeleton's failure causes in the motion is never what is reported.
 */
export async function readClipPair<T>(
  read: (kind: ClipFileKind, signal: AbortSignal) => Promise<T>,
  signal?: AbortSignal,
): Promise<{ asf: T; amc: T }> {
  const inner = new AbortController();
  const forward = (): void => inner.abort(signal?.reason);
  if (signal?.aborted) forward();
  else signal?.addEventListener('abort', forward, { once: true });
  try {
    const asfRead = read('asf', inner.signal).catch((e: unknown) => {
      inner.abort();
      throw e;
    });
    const [asf, amc] = await Promise.allSettled([asfRead, read('amc', inner.signal)]);
    if (asf.status === 'rejected') throw asf.reason;
    if (amc.status === 'rejected') throw amc.reason;
    return { asf: asf.value, amc: amc.value };
  } finally {
    signal?.removeEventListener('abort', forward);
  }
}

/** Fetch an ASF and its AMC in parallel (readClipPair's rule for failures) with combined progress. */
export async function fetchClipPair(
  source: { asf: string; amc: string },
  options: Omit<FetchClipOptions, 'onProgress'> & { onProgress?: (p: PairProgress) => void } = {},
): Promise<{ asf: FetchedClipFile; amc: FetchedClipFile }> {
  const parts: Record<ClipFileKind, FetchProgress | undefined> = { asf: undefined, amc: undefined };
  const report =
    (kind: ClipFileKind) =>
    (p: FetchProgress): void => {
      parts[kind] = p;
      const a = parts.asf;
      const m = parts.amc;
      const loaded = (a?.loaded ?? 0) + (m?.loaded ?? 0);
      const total = a?.total !== undefined && m?.total !== undefined ? a.total + m.total : undefined;
      options.onProgress?.({ loaded, total });
    };
  return readClipPair(
    (kind, signal) => fetchClipText(source[kind], kind, { ...options, signal, onProgress: report(kind) }),
    options.signal,
  );
}
