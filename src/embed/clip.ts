// Turning what a caller hands to `load()` into a parsed, FK-ready clip, or a typed error.
// Sources may be file text, a File/Blob, or a URL. Nothing here touches the scene, so a failed load
// leaves whatever is playing untouched.

import { isParseError, parseAmc, parseAsf } from '../formats/index.ts';
import { excerpt, FRAME_RATE_RANGE, isFrameRate, MAX_FILE_BYTES, MAX_FRAMES } from '../formats/limits.ts';
import type { AmcData, AsfData } from '../formats/types.ts';
import { buildSkeleton } from '../kinematics/index.ts';
import type { Skeleton } from '../kinematics/types.ts';
import { type ClipFileKind, fetchClipText, isClipFetchError, readClipPair } from '../share/fetch-clip.ts';

/** File text with a name (for messages), a File/Blob, or a URL (string without a line break, or URL). */
export type SourceInput = string | URL | Blob | { name?: string; text: string };

/**
 * A motion already decoded into the AMC parser's data (a self-contained share link, unpackClip in
 * src/formats/pack.ts): used as it is, never printed as text and parsed again. It carries its own
 * frame rate; its channel groups must name bones of the clip's skeleton.
 */
export interface DecodedMotion {
  name?: string;
  motion: AmcData;
}

export interface ClipInput {
  asf: SourceInput;
  amc: SourceInput | DecodedMotion;
  /** Motion frame rate in Hz. Acclaim files do not store it; CMU captured at 120 Hz. */
  frameRate?: number;
}

export type SinewErrorType = 'parse' | 'mismatch' | 'fetch' | 'input';

/** The `detail` of the player's `error` event. */
export interface SinewErrorDetail {
  type: SinewErrorType;
  /** Human-readable, already names the file and line when there is one. Plain text (never HTML). */
  message: string;
  /** File name ('' when not about a file). */
  file: string;
  /** 1-based line, 0 when not known. */
  line: number;
  column: number;
  /** ParseError code, or a code of this module ('http-status', 'network', 'bad-input'). */
  code: string;
}

export class SinewLoadError extends Error {
  override readonly name = 'SinewLoadError';
  constructor(readonly detail: SinewErrorDetail) {
    super(detail.message);
  }
}

export interface LoadedClip {
  asf: AsfData;
  amc: AmcData;
  skeleton: Skeleton;
  asfFile: string;
  amcFile: string;
  /** The sources' text, kept so a later motion can reuse this skeleton (drop an .amc alone). */
  asfText: string;
}

export const DEFAULT_FRAME_RATE = 120;

/** Bytes read of one source so far; `total` is 0 when the server did not say (no Content-Length). */
export type SourceProgress = (loaded: number, total: number) => void;

interface NamedText {
  name: string;
  text: string;
}

/** Text sources are told apart from URLs by content: ASF/AMC text always spans several lines. */
function isInlineText(s: string): boolean {
  return /[\r\n]/.test(s);
}

function baseName(path: string): string {
  const clean = path.split(/[?#]/)[0];
  const name = clean.slice(clean.lastIndexOf('/') + 1);
  try {
    return decodeURIComponent(name);
  } catch {
    return name;
  }
}

/** The name of a source that has none (inline text, an unnamed Blob). */
const DEFAULT_NAME: Record<ClipFileKind, string> = { asf: 'skeleton.asf', amc: 'motion.amc' };

export async function readSource(
  source: SourceInput,
  kind: ClipFileKind,
  signal?: AbortSignal,
  onProgress?: SourceProgress,
): Promise<NamedText> {
  const fallbackName = DEFAULT_NAME[kind];
  if (typeof source === 'string' && isInlineText(source)) return { name: fallbackName, text: source };
  if (typeof source === 'string' || source instanceof URL) {
    return readUrl(new URL(String(source), document.baseURI), kind, signal, onProgress);
  }
  if (typeof Blob !== 'undefined' && source instanceof Blob) {
    const name = (source as File).name || fallbackName;
    if (source.size > MAX_FILE_BYTES) {
      throw loadError(
        'input',
        'too-large',
        name,
        `${name} is ${(source.size / 1048576).toFixed(0)} MB, over the limit of ${MAX_FILE_BYTES / 1048576} MB`,
      );
    }
    const text = await source.text();
    onProgress?.(source.size, source.size);
    return { name, text };
  }
  if (source && typeof source === 'object' && typeof (source as { text?: unknown }).text === 'string') {
    const s = source as { name?: string; text: string };
    return { name: s.name || fallbackName, text: s.text };
  }
  throw loadError('input', 'bad-input', '', `Not a file, URL or text: ${Object.prototype.toString.call(source)}`);
}

/**
 * A URL source through the app's one fetch path (src/share/fetch-clip.ts): size limit, HTML and
 * wrong-kind sniffing, stall timeout, no credentials. An aborted load rejects with an AbortError.
 */
async function readUrl(
  url: URL,
  kind: ClipFileKind,
  signal: AbortSignal | undefined,
  onProgress: SourceProgress | undefined,
): Promise<NamedText> {
  const name = baseName(url.pathname) || DEFAULT_NAME[kind];
  try {
    const file = await fetchClipText(url.href, kind, {
      signal,
      onProgress: onProgress && ((p) => onProgress(p.loaded, p.total ?? 0)),
    });
    onProgress?.(file.bytes, file.bytes);
    return { name, text: file.text };
  } catch (error) {
    if (!isClipFetchError(error)) throw error;
    if (error.kind === 'aborted') throw new DOMException(error.message, 'AbortError');
    throw loadError('fetch', error.kind, name, error.message);
  }
}

function loadError(
  type: SinewErrorType,
  code: string,
  file: string,
  message: string,
  line = 0,
  column = 0,
): SinewLoadError {
  return new SinewLoadError({ type, code, file, message, line, column });
}

/** Convert anything thrown while loading into the error event's detail. */
export function toErrorDetail(error: unknown, fallbackFile = ''): SinewErrorDetail {
  if (error instanceof SinewLoadError) return error.detail;
  if (isParseError(error)) {
    return {
      type: error.code === 'unknown-bone' ? 'mismatch' : 'parse',
      message: error.message,
      file: error.file,
      line: error.line,
      column: error.column,
      code: error.code,
    };
  }
  const message = error instanceof Error ? error.message : String(error);
  return {
    type: 'input',
    message: fallbackFile ? `${fallbackFile}: ${message}` : message,
    file: fallbackFile,
    line: 0,
    column: 0,
    code: 'bad-input',
  };
}

/** Parse a skeleton text. Throws ParseError. */
export function parseSkeleton(asf: NamedText): { asf: AsfData; skeleton: Skeleton } {
  const data = parseAsf(asf.text, asf.name);
  return { asf: data, skeleton: buildSkeleton(data) };
}

export function isDecodedMotion(source: SourceInput | DecodedMotion): source is DecodedMotion {
  return typeof source === 'object' && source !== null && 'motion' in source;
}

/**
 * A decoded motion checked against the skeleton it is for, so that it can be played as the parser's
 * own output is: every channel group names a bone of `asf` and lies inside a frame, the arrays
 * hold frameCount frames, the rate is within the limits. Throws SinewLoadError.
 */
function checkDecodedMotion(asf: AsfData, decoded: DecodedMotion): AmcData {
  const m = decoded.motion;
  const file = decoded.name ?? m.fileName;
  const fail = (what: string): never => {
    throw loadError('input', 'bad-input', file, `${file}: the decoded motion ${what}`);
  };
  if (!(m.frameCount >= 1)) fail('has no frames');
  if (m.frameCount > MAX_FRAMES) fail(`has ${m.frameCount} frames, more than the limit of ${MAX_FRAMES}`);
  if (!isFrameRate(m.frameRate)) fail(`has a frame rate outside ${FRAME_RATE_RANGE}`);
  if (!(m.data instanceof Float32Array) || m.data.length !== m.frameCount * m.channelCount)
    fail(`does not hold ${m.frameCount} frames of ${m.channelCount} values`);
  if (!(m.frameNumbers instanceof Int32Array) || m.frameNumbers.length !== m.frameCount)
    fail(`does not number its ${m.frameCount} frames`);
  for (const g of m.layout) {
    const bone = g.boneIndex < 0 ? 'root' : asf.bones[g.boneIndex]?.name;
    if (bone !== g.bone) fail(`drives "${excerpt(g.bone)}", which is not bone ${g.boneIndex + 1} of ${asf.fileName}`);
    if (g.offset < 0 || g.offset + g.dof.length > m.channelCount) fail(`puts "${g.bone}" outside its frames`);
  }
  return m;
}

/** Fetch/read both sources, parse them, build the skeleton. Throws SinewLoadError or ParseError. */
export async function loadClip(
  input: ClipInput,
  signal?: AbortSignal,
  onProgress?: (part: 'asf' | 'amc', loaded: number, total: number) => void,
): Promise<LoadedClip> {
  if (!input || typeof input !== 'object' || input.asf == null || input.amc == null) {
    throw loadError('input', 'bad-input', '', 'load() needs both a skeleton (asf) and a motion (amc)');
  }
  const read = (source: SourceInput, kind: ClipFileKind, signal?: AbortSignal): Promise<NamedText> =>
    readSource(source, kind, signal, onProgress && ((l, t) => onProgress(kind, l, t)));
  const amcInput = input.amc;
  if (isDecodedMotion(amcInput)) {
    const asfSource = await read(input.asf, 'asf', signal);
    const { asf, skeleton } = parseSkeleton(asfSource);
    const amc = checkDecodedMotion(asf, amcInput);
    const amcFile = amcInput.name ?? amc.fileName;
    return { asf, amc, skeleton, asfFile: asfSource.name, amcFile, asfText: asfSource.text };
  }
  const { asf: asfSource, amc: amcSource } = await readClipPair(
    (kind, inner) => read(kind === 'asf' ? input.asf : amcInput, kind, inner),
    signal,
  );
  const { asf, skeleton } = parseSkeleton(asfSource);
  const frameRate = input.frameRate ?? DEFAULT_FRAME_RATE;
  if (!isFrameRate(frameRate)) {
    throw loadError(
      'input',
      'bad-input',
      amcSource.name,
      `Frame rate must be ${FRAME_RATE_RANGE}, got ${excerpt(String(frameRate))}`,
    );
  }
  const amc = parseAmc(amcSource.text, asf, amcSource.name, { frameRate });
  if (amc.frameCount < 1) {
    throw loadError('parse', 'missing-frames', amcSource.name, `${amcSource.name}: the motion has no frames`);
  }
  return { asf, amc, skeleton, asfFile: asfSource.name, amcFile: amcSource.name, asfText: asfSource.text };
}
