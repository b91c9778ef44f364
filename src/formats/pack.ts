// Self-contained share links: a range of a loaded clip (its ASF text + the AMC frames) packed into a
// short base64url string that lives in the URL fragment, so opening the link needs no network.
//
// Format code: no DOM, no three.js. Uses only CompressionStream / DecompressionStream, Blob and
// Response, which exist in browsers, workers and Node 20.
//
// ENVELOPE (the bytes that are base64url-encoded, no padding):
//   u8      format version (PACK_FORMAT_VERSION = 1)
//   u32 LE  CRC-32 (IEEE 802.3, as in zip/PNG) of the uncompressed payload; deflate-raw has no
//           checksum of its own, and a link damaged by a chat app must fail loudly, not decode
//           into a wrong motion
//   ...     deflate-raw(payload)
//
// PAYLOAD v1 (varint = unsigned LEB128; zigzag = signed n as 2n or -2n-1, then varint;
//             str = varint byte length + UTF-8 bytes; f64 = little-endian IEEE double):
//   str     ASF text, minified (comments, blank lines and whitespace runs removed; see minifyAsfText)
//   str     ASF file name
//   str     AMC file name
//   f64     frame rate of the packed frames (source rate / frameStride), Hz
//   varint  frameStride (1 = every source frame)
//   varint  index of the first packed frame in the source clip (informational)
//   varint  F = number of packed frames
//   varint  G = number of channel groups, then per group:
//             varint  ASF bone index + 1 (0 = root)
//             varint  number of dofs, then one byte per dof: 0 rx, 1 ry, 2 rz, 3 tx, 4 ty, 5 tz, 6 l
//   f64     rotation step, radians
//   f64     translation step, ASF file length units (also used for `l`)
//   F x zigzag   frame numbers: the first as is, then (difference - 1), so a run of consecutive
//                numbers is all zeros
//   per channel (groups in order, dofs in order), F x zigzag: the channel quantized to its step,
//                q[f] = round(value / step), as second-order residuals
//                r[f] = q[f] - (2 q[f-1] - q[f-2])  (first-order for f = 1, r[0] = q[0]).
//                Channel-major order keeps alike numbers together (deflate then does ~15% better
//                than frame-major), and mocap is smooth at 120 Hz, so r stays near 0.
//   nothing after the last channel.
//
// Decoding writes the AmcData the AMC parser would produce (the player plays it as it is, no AMC text
// in between), data[f * C + c] = q * step (float32): every value is within step/2 of the original
// (plus float32 rounding), so FK poses match within the effect of that step. Every count the header
// declares is checked against the limits of ./limits.ts and against the bytes left before anything
// of its size is allocated.

import { parseAsf } from './asf.ts';
import { FRAME_RATE_RANGE, isFrameRate, MAX_FRAMES, MAX_MOTION_VALUES, MAX_PACK_PAYLOAD_BYTES } from './limits.ts';
import type { AmcData, AsfData, ChannelGroup, Dof } from './types.ts';

export const PACK_FORMAT_VERSION = 1;

export interface PackOptions {
  /** Rotation quantization step, degrees. Default 0.01 (worst rounding 0.005 degrees). */
  rotationStepDeg?: number;
  /** Translation quantization step, millimetres. Default 0.1. */
  translationStepMm?: number;
  /** Keep every n-th frame (1 = all). 2 halves the link size of a 120 Hz clip at 60 Hz. */
  frameStride?: number;
}

export type PackErrorCode =
  /** Not base64url text at all. */
  | 'not-a-link'
  /** A version this build does not read. */
  | 'unsupported-version'
  /** Bytes missing (cut off in transit). */
  | 'truncated'
  /** Checksum mismatch, broken compression, or impossible contents. */
  | 'corrupt'
  /** More than a limit of src/formats/limits.ts (frames, frames x channels, expanded size); the message names it. */
  | 'too-large'
  /** The clip or range cannot be packed (bad range, non-finite values, ...). */
  | 'bad-input';

/**
 * Every failure to pack or unpack (never a bare exception). Like ParseError, `message` names the
 * source and says what was expected, and can be shown to people as is (plain text).
 */
export class PackError extends Error {
  override readonly name = 'PackError';
  constructor(
    readonly code: PackErrorCode,
    /** What was being read or written: 'shared link' or a file name. */
    readonly file: string,
    /** The reason alone. */
    readonly detail: string,
    options?: { cause?: unknown },
  ) {
    super(`${file}: ${detail}`, options);
  }
}

export function isPackError(e: unknown): e is PackError {
  return e instanceof PackError;
}

const LINK = 'shared link';
const DOF_CODES: readonly Dof[] = ['rx', 'ry', 'rz', 'tx', 'ty', 'tz', 'l'];
const DEFAULT_ROTATION_STEP_DEG = 0.01;
const DEFAULT_TRANSLATION_STEP_MM = 0.1;
/** |q| limit: keeps zigzag/varint arithmetic exact in doubles (2^53) even for second-order residuals. */
const MAX_QUANTUM = 2 ** 48;

/** The prediction that frame i's quantum is stored as a residual of (see the file comment). */
const predictQuantum = (i: number, q1: number, q2: number): number => (i === 0 ? 0 : i === 1 ? q1 : 2 * q1 - q2);

// ---------------------------------------------------------------------------------------------
// ASF minification

/**
 * The ASF text with `#` comments, trailing/leading blanks, blank lines and runs of spaces/tabs
 * removed (line structure kept: the parser is line-based). Parses to the same skeleton.
 */
export function minifyAsfText(text: string): string {
  const out: string[] = [];
  for (const raw of text.split(/\r\n|\r|\n/)) {
    const hash = raw.indexOf('#');
    const line = (hash < 0 ? raw : raw.slice(0, hash)).replace(/[ \t\f\v]+/g, ' ').trim();
    if (line !== '') out.push(line);
  }
  return out.join('\n');
}

// ---------------------------------------------------------------------------------------------
// Bytes

class ByteWriter {
  private buf = new Uint8Array(1 << 16);
  private len = 0;

  private ensure(extra: number): void {
    if (this.len + extra <= this.buf.length) return;
    let size = this.buf.length * 2;
    while (size < this.len + extra) size *= 2;
    const next = new Uint8Array(size);
    next.set(this.buf.subarray(0, this.len));
    this.buf = next;
  }

  u8(v: number): void {
    this.ensure(1);
    this.buf[this.len++] = v;
  }

  /** Unsigned LEB128; arithmetic (not bitwise) so values up to 2^53 stay exact. */
  varint(v: number): void {
    this.ensure(8);
    while (v >= 128) {
      this.buf[this.len++] = (v % 128) + 128;
      v = Math.floor(v / 128);
    }
    this.buf[this.len++] = v;
  }

  zigzag(v: number): void {
    this.varint(v >= 0 ? 2 * v : -2 * v - 1);
  }

  f64(v: number): void {
    this.ensure(8);
    new DataView(this.buf.buffer).setFloat64(this.len, v, true);
    this.len += 8;
  }

  bytes(b: Uint8Array): void {
    this.ensure(b.length);
    this.buf.set(b, this.len);
    this.len += b.length;
  }

  str(s: string): void {
    const b = new TextEncoder().encode(s);
    this.varint(b.length);
    this.bytes(b);
  }

  result(): Uint8Array {
    return this.buf.slice(0, this.len);
  }
}

class ByteReader {
  private at = 0;
  private readonly view: DataView;

  constructor(private readonly buf: Uint8Array) {
    this.view = new DataView(buf.buffer, buf.byteOffset, buf.byteLength);
  }

  get done(): boolean {
    return this.at >= this.buf.length;
  }

  private need(n: number, what: string): void {
    if (this.at + n > this.buf.length)
      throw new PackError('corrupt', LINK, `the clip data ends early (while reading ${what})`);
  }

  u8(what: string): number {
    this.need(1, what);
    return this.buf[this.at++];
  }

  varint(what: string): number {
    let v = 0;
    let scale = 1;
    for (let i = 0; i < 8; i++) {
      this.need(1, what);
      const b = this.buf[this.at++];
      v += (b & 127) * scale;
      if (b < 128) return v;
      scale *= 128;
    }
    throw new PackError('corrupt', LINK, `a number in the clip data is too long (while reading ${what})`);
  }

  zigzag(what: string): number {
    const z = this.varint(what);
    return z % 2 === 0 ? z / 2 : -(z + 1) / 2;
  }

  f64(what: string): number {
    this.need(8, what);
    const v = this.view.getFloat64(this.at, true);
    this.at += 8;
    return v;
  }

  str(what: string): string {
    const n = this.varint(what);
    this.need(n, what);
    const s = new TextDecoder('utf-8', { fatal: true }).decode(this.buf.subarray(this.at, this.at + n));
    this.at += n;
    return s;
  }
}

const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();

/** CRC-32 (IEEE), as zip and PNG compute it. */
export function crc32(bytes: Uint8Array): number {
  let c = 0xffffffff;
  for (let i = 0; i < bytes.length; i++) c = CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

const B64 = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';
const B64_INDEX = (() => {
  const t = new Int16Array(128).fill(-1);
  for (let i = 0; i < 64; i++) t[B64.charCodeAt(i)] = i;
  return t;
})();

/** base64url (RFC 4648 section 5) without padding. */
export function toBase64Url(bytes: Uint8Array): string {
  let out = '';
  let i = 0;
  for (; i + 2 < bytes.length; i += 3) {
    const n = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    out += B64[n >> 18] + B64[(n >> 12) & 63] + B64[(n >> 6) & 63] + B64[n & 63];
  }
  if (i < bytes.length) {
    const n = (bytes[i] << 16) | ((bytes[i + 1] ?? 0) << 8);
    out += B64[n >> 18] + B64[(n >> 12) & 63];
    if (i + 1 < bytes.length) out += B64[(n >> 6) & 63];
  }
  return out;
}

/** Strict inverse of toBase64Url; throws PackError('not-a-link') on any other text. */
export function fromBase64Url(text: string): Uint8Array {
  if (text.length % 4 === 1)
    throw new PackError(
      'truncated',
      LINK,
      'the link text has an impossible length; it was probably cut off when copied',
    );
  const out = new Uint8Array(Math.floor((text.length * 3) / 4));
  let o = 0;
  let acc = 0;
  let bits = 0;
  for (let i = 0; i < text.length; i++) {
    const code = text.charCodeAt(i);
    const v = code < 128 ? B64_INDEX[code] : -1;
    if (v < 0) {
      throw new PackError(
        'not-a-link',
        LINK,
        `character ${i + 1} ("${text[i]}") is not base64url text (A-Z a-z 0-9 - _); the link was changed after it was made`,
      );
    }
    acc = (acc << 6) | v;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out[o++] = (acc >> bits) & 0xff;
    }
  }
  return out.subarray(0, o);
}

async function deflateRaw(bytes: Uint8Array): Promise<Uint8Array> {
  const stream = new Blob([bytes as BlobPart]).stream().pipeThrough(new CompressionStream('deflate-raw'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

async function inflateRaw(bytes: Uint8Array): Promise<Uint8Array> {
  const stream = new Blob([bytes as BlobPart]).stream().pipeThrough(new DecompressionStream('deflate-raw'));
  const reader = stream.getReader();
  const chunks: Uint8Array[] = [];
  let total = 0;
  try {
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      total += value.byteLength;
      if (total > MAX_PACK_PAYLOAD_BYTES) {
        void reader.cancel().catch(() => undefined);
        throw new PackError(
          'too-large',
          LINK,
          `the clip data expands beyond ${MAX_PACK_PAYLOAD_BYTES >> 20} MB, the limit of a packed clip`,
        );
      }
      chunks.push(value);
    }
  } catch (e) {
    if (e instanceof PackError) throw e;
    // DecompressionStream rejects with a TypeError on invalid or cut-off deflate data.
    throw new PackError(
      'corrupt',
      LINK,
      'the compressed clip data is damaged (it does not decompress); the link was probably cut off or changed',
      { cause: e },
    );
  }
  const out = new Uint8Array(total);
  let o = 0;
  for (const c of chunks) {
    out.set(c, o);
    o += c.byteLength;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Pack

function isRotation(dof: Dof): boolean {
  return dof === 'rx' || dof === 'ry' || dof === 'rz';
}

/** Translation step in file units for a step in mm: 1 file unit = (1 / units.length) inch. */
function translationStepUnits(asf: AsfData, mm: number): number {
  const length = asf.units.length;
  if (!(length > 0) || !Number.isFinite(length)) {
    throw new PackError(
      'bad-input',
      asf.fileName,
      `the skeleton's ":units length" (${length}) is not a positive number`,
    );
  }
  return ((mm / 1000) * length) / 0.0254;
}

interface ResolvedOptions {
  rotationStep: number;
  translationStep: number;
  frameStride: number;
}

export function resolveOptions(asf: AsfData, opts: PackOptions): ResolvedOptions {
  const rotDeg = opts.rotationStepDeg ?? DEFAULT_ROTATION_STEP_DEG;
  const mm = opts.translationStepMm ?? DEFAULT_TRANSLATION_STEP_MM;
  const stride = opts.frameStride ?? 1;
  if (!(rotDeg > 0 && rotDeg <= 10))
    throw new PackError('bad-input', LINK, `rotation step ${rotDeg} degrees is outside (0, 10]`);
  if (!(mm > 0 && mm <= 100)) throw new PackError('bad-input', LINK, `translation step ${mm} mm is outside (0, 100]`);
  if (!Number.isInteger(stride) || stride < 1 || stride > 120)
    throw new PackError('bad-input', LINK, `frame stride ${stride} is not a whole number from 1 to 120`);
  return {
    rotationStep: (rotDeg * Math.PI) / 180,
    translationStep: translationStepUnits(asf, mm),
    frameStride: stride,
  };
}

export function checkRange(amc: AmcData, fromFrame: number, toFrame: number): void {
  if (
    !Number.isInteger(fromFrame) ||
    !Number.isInteger(toFrame) ||
    fromFrame < 0 ||
    toFrame > amc.frameCount ||
    toFrame <= fromFrame
  ) {
    throw new PackError(
      'bad-input',
      amc.fileName,
      `frame range ${fromFrame}..${toFrame} is not a non-empty range of whole frames within 0..${amc.frameCount} (end exclusive)`,
    );
  }
}

/** The payload bytes (before compression). Exposed to the size estimate below. */
function encodePayload(
  asfText: string,
  asf: AsfData,
  amc: AmcData,
  fromFrame: number,
  toFrame: number,
  o: ResolvedOptions,
): Uint8Array {
  checkRange(amc, fromFrame, toFrame);
  const frames: number[] = [];
  for (let f = fromFrame; f < toFrame; f += o.frameStride) frames.push(f);
  const w = new ByteWriter();
  w.str(minifyAsfText(asfText));
  w.str(asf.fileName);
  w.str(amc.fileName);
  w.f64(amc.frameRate / o.frameStride);
  w.varint(o.frameStride);
  w.varint(fromFrame);
  w.varint(frames.length);

  w.varint(amc.layout.length);
  const columns: number[] = [];
  const steps: number[] = [];
  for (const group of amc.layout) {
    if (
      group.boneIndex >= asf.bones.length ||
      group.boneIndex < -1 ||
      (group.boneIndex >= 0 && asf.bones[group.boneIndex].name !== group.bone)
    ) {
      throw new PackError(
        'bad-input',
        amc.fileName,
        `the motion's channel group "${group.bone}" does not match a bone of ${asf.fileName}`,
      );
    }
    w.varint(group.boneIndex + 1);
    w.varint(group.dof.length);
    group.dof.forEach((dof, k) => {
      w.u8(DOF_CODES.indexOf(dof));
      columns.push(group.offset + k);
      steps.push(isRotation(dof) ? o.rotationStep : o.translationStep);
    });
  }
  w.f64(o.rotationStep);
  w.f64(o.translationStep);

  let previous = 0;
  frames.forEach((f, i) => {
    const n = amc.frameNumbers[f];
    w.zigzag(i === 0 ? n : n - previous - 1);
    previous = n;
  });

  const C = amc.channelCount;
  const data = amc.data;
  for (let k = 0; k < columns.length; k++) {
    const column = columns[k];
    const step = steps[k];
    let q1 = 0; // q[f-1]
    let q2 = 0; // q[f-2]
    for (let i = 0; i < frames.length; i++) {
      const value = data[frames[i] * C + column];
      const q = Math.round(value / step);
      if (!Number.isFinite(value) || Math.abs(q) > MAX_QUANTUM) {
        throw new PackError(
          'bad-input',
          amc.fileName,
          `frame ${amc.frameNumbers[frames[i]]} has a value (${value}) that cannot be packed`,
        );
      }
      w.zigzag(q - predictQuantum(i, q1, q2));
      q2 = q1;
      q1 = q;
    }
  }
  return w.result();
}

/**
 * Pack frames [fromFrame, toFrame) (0-based indices, end exclusive) of a clip into base64url text
 * for the `data=` fragment key. `asfText` is the skeleton file as loaded (it travels in the link);
 * `asf` is its parse. Rejects only with PackError.
 */
export async function packClip(
  asfText: string,
  asf: AsfData,
  amc: AmcData,
  fromFrame: number,
  toFrame: number,
  opts: PackOptions = {},
): Promise<string> {
  const payload = encodePayload(asfText, asf, amc, fromFrame, toFrame, resolveOptions(asf, opts));
  const compressed = await deflateRaw(payload);
  const envelope = new Uint8Array(5 + compressed.length);
  envelope[0] = PACK_FORMAT_VERSION;
  new DataView(envelope.buffer).setUint32(1, crc32(payload), true);
  envelope.set(compressed, 5);
  return toBase64Url(envelope);
}

// ---------------------------------------------------------------------------------------------
// Unpack

export interface UnpackedClip {
  /** The minified ASF text (parses to the same skeleton as the original). */
  asfText: string;
  asf: AsfData;
  /** Ready for buildSkeleton/computePose: same layout as the source, frames of the packed range. */
  amc: AmcData;
  /** Where the range started in the source clip (frame index), and the stride used. */
  sourceFirstFrame: number;
  frameStride: number;
  /** Quantization steps: radians, and file units for translations. */
  rotationStep: number;
  translationStep: number;
}

/** Decode a `data=` value. Rejects only with PackError; a damaged link never yields a wrong motion. */
export async function unpackClip(text: string): Promise<UnpackedClip> {
  if (text.length === 0) throw new PackError('not-a-link', LINK, 'the clip data is empty');
  const envelope = fromBase64Url(text);
  if (envelope.length < 1) throw new PackError('truncated', LINK, 'the clip data is cut off');
  const version = envelope[0];
  if (version !== PACK_FORMAT_VERSION) {
    throw new PackError(
      'unsupported-version',
      LINK,
      `the clip data is format version ${version}, and this version of Sinew reads version ${PACK_FORMAT_VERSION}; the link was made by another version of Sinew, or damaged`,
    );
  }
  if (envelope.length < 6) throw new PackError('truncated', LINK, 'the clip data is cut off (it has no motion in it)');
  const expectedCrc = new DataView(envelope.buffer, envelope.byteOffset).getUint32(1, true);
  const payload = await inflateRaw(envelope.subarray(5));
  if (crc32(payload) !== expectedCrc) {
    throw new PackError(
      'corrupt',
      LINK,
      'the clip data fails its checksum; the link was cut off or changed after it was made',
    );
  }
  try {
    return decodePayload(payload);
  } catch (e) {
    if (e instanceof PackError) throw e;
    // The checksum matched, so the bytes are as packed; a failure here is a bug, still reported typed.
    throw new PackError(
      'corrupt',
      LINK,
      `the clip data could not be read: ${e instanceof Error ? e.message : String(e)}`,
      { cause: e },
    );
  }
}

function decodePayload(payload: Uint8Array): UnpackedClip {
  const r = new ByteReader(payload);
  const { asfText, asfName, amcName, frameRate, frameStride, sourceFirstFrame, frameCount } = readPackHeader(r);
  const asf = parseAsf(asfText, asfName);
  const { layout, rotations } = readChannelLayout(r, asf);
  const channelCount = rotations.length;
  const rotationStep = r.f64('the rotation step');
  const translationStep = r.f64('the translation step');
  if (!(rotationStep > 0 && rotationStep < 1) || !(translationStep > 0 && translationStep < 1e3)) {
    throw new PackError(
      'corrupt',
      LINK,
      `impossible quantization steps (${rotationStep} rad, ${translationStep} units)`,
    );
  }
  if (frameCount * channelCount > MAX_MOTION_VALUES) {
    throw new PackError(
      'too-large',
      LINK,
      `the clip has ${frameCount} frames of ${channelCount} channels, more than the limit of ${MAX_MOTION_VALUES} values`,
    );
  }
  // Each value takes at least one byte, so a frame count beyond the bytes left is corrupt; this
  // also bounds the allocation below by the (already capped) payload size.
  if (frameCount * (channelCount + 1) > payload.length) {
    throw new PackError(
      'corrupt',
      LINK,
      `the header promises ${frameCount} frames of ${channelCount} channels, more than the data holds`,
    );
  }
  const frameNumbers = readFrameNumbers(r, frameCount);
  const steps = rotations.map((isRot) => (isRot ? rotationStep : translationStep));
  const data = readMotion(r, frameCount, steps);
  if (!r.done) throw new PackError('corrupt', LINK, 'unexpected bytes after the motion');
  const amc: AmcData = {
    fileName: amcName,
    frameCount,
    channelCount,
    data,
    frameNumbers,
    layout,
    frameRate,
    warnings: [],
  };
  return { asfText, asf, amc, sourceFirstFrame, frameStride, rotationStep, translationStep };
}

/** The payload's header: the skeleton text, the file names, the timing and the frame count (checked). */
function readPackHeader(r: ByteReader) {
  const asfText = r.str('the skeleton');
  const asfName = r.str('the skeleton file name');
  const amcName = r.str('the motion file name');
  const frameRate = r.f64('the frame rate');
  const frameStride = r.varint('the frame stride');
  const sourceFirstFrame = r.varint('the first frame');
  const frameCount = r.varint('the frame count');
  if (!isFrameRate(frameRate) || frameStride < 1 || frameCount < 1) {
    throw new PackError(
      'corrupt',
      LINK,
      `impossible header (frame rate ${frameRate} Hz, outside ${FRAME_RATE_RANGE}, or stride ${frameStride}, or ${frameCount} frames)`,
    );
  }
  if (frameCount > MAX_FRAMES) {
    throw new PackError('too-large', LINK, `the clip has ${frameCount} frames, more than the limit of ${MAX_FRAMES}`);
  }
  return { asfText, asfName, amcName, frameRate, frameStride, sourceFirstFrame, frameCount };
}

/** The channel groups (bone and dofs) of `asf`, and per channel whether it is a rotation. */
function readChannelLayout(r: ByteReader, asf: AsfData): { layout: ChannelGroup[]; rotations: boolean[] } {
  const groupCount = r.varint('the channel groups');
  if (groupCount > asf.bones.length + 1)
    throw new PackError(
      'corrupt',
      LINK,
      `${groupCount} channel groups for a skeleton of ${asf.bones.length + 1} bones`,
    );
  const layout: ChannelGroup[] = [];
  let offset = 0;
  const rotations: boolean[] = [];
  for (let g = 0; g < groupCount; g++) {
    const boneIndex = r.varint('a channel group') - 1;
    if (boneIndex >= asf.bones.length)
      throw new PackError(
        'corrupt',
        LINK,
        `channel group ${g + 1} names bone ${boneIndex + 1}, but the skeleton has ${asf.bones.length}`,
      );
    const n = r.varint('a channel group');
    if (n < 1 || n > DOF_CODES.length) throw new PackError('corrupt', LINK, `channel group ${g + 1} has ${n} channels`);
    const dof: Dof[] = [];
    for (let k = 0; k < n; k++) {
      const code = r.u8('a channel');
      if (code >= DOF_CODES.length) throw new PackError('corrupt', LINK, `unknown channel code ${code}`);
      dof.push(DOF_CODES[code]);
      rotations.push(isRotation(DOF_CODES[code]));
    }
    layout.push({ bone: boneIndex < 0 ? 'root' : asf.bones[boneIndex].name, boneIndex, dof, offset });
    offset += n;
  }
  return { layout, rotations };
}

/** The source frame numbers: the first as is, then each as its gap to the one before, less one. */
function readFrameNumbers(r: ByteReader, frameCount: number): Int32Array {
  const frameNumbers = new Int32Array(frameCount);
  let previous = 0;
  for (let i = 0; i < frameCount; i++) {
    const v = r.zigzag('the frame numbers');
    previous = i === 0 ? v : previous + v + 1;
    frameNumbers[i] = previous;
  }
  return frameNumbers;
}

/** The motion, channel by channel: each quantum from its residual, times the channel's step. */
function readMotion(r: ByteReader, frameCount: number, steps: number[]): Float32Array {
  const channelCount = steps.length;
  const data = new Float32Array(frameCount * channelCount);
  for (let c = 0; c < channelCount; c++) {
    const step = steps[c];
    let q1 = 0;
    let q2 = 0;
    for (let i = 0; i < frameCount; i++) {
      const q = predictQuantum(i, q1, q2) + r.zigzag('the motion');
      if (Math.abs(q) > MAX_QUANTUM) throw new PackError('corrupt', LINK, 'a motion value is out of range');
      data[i * channelCount + c] = q * step;
      q2 = q1;
      q1 = q;
    }
  }
  return data;
}
