// Acclaim AMC (motion) parser: a hand-written scanner over the string (charCodeAt and own number
// parsing; no regex or split on the hot path), writing straight into one Float32Array.
//
// Accepted: a header of `#` comments and `:` keywords (:FULLY-SPECIFIED, :DEGREES, :RADIANS; others
// are noted in a warning), then frames: a line holding the frame number, followed by one line per bone
// (`name v1 v2 ...`, values in the bone's ASF dof order). Lines may end in LF, CRLF or CR alone, use
// tabs, be blank or carry `#` comments; the last line may lack its newline.
// Recovered with a warning: a truncated last frame (dropped) and a bone missing from a frame (keeps
// its previous values; zeros, i.e. the rest pose, in the first frame).
// Bounded (src/formats/limits.ts): the text's size, the frames, and frames x channels, checked
// before the frame buffer grows.
// Everything else throws ParseError with line and column.
//
// The sections below follow the file: channel layout (from the skeleton), header, frames (a
// frame-number line, a bone line and its values), then the warnings about what was recovered.

import { ParseError, type ParseErrorCode } from './errors.ts';
import {
  excerpt,
  FRAME_RATE_RANGE,
  isFrameRate,
  MAX_FILE_BYTES,
  MAX_FRAMES,
  MAX_MOTION_VALUES,
  MAX_QUOTE_CHARS,
} from './limits.ts';
import * as scanModule from './scan.ts';
import type { AmcData, AsfData, ChannelGroup, ParseWarning } from './types.ts';

export interface AmcOptions {
  /** Frames per second; Acclaim files do not store it. Default 120 (CMU's capture rate). */
  frameRate?: number;
}

// Local copies of the scanner's exports: when a toolchain emits CommonJS (tsx does for Node scripts),
// every use of an imported binding becomes a property getter call, which dominated the profile.
const { scanNumber, scanned, isBlank, isTokenEnd, skipBlanks, prepareText } = scanModule;
const { SCAN_OK, SCAN_NONE, SCAN_MALFORMED, SCAN_OVERFLOW, BOM } = scanModule;
const CH_LF = 10,
  CH_HASH = 35,
  CH_MINUS = 45,
  CH_DOT = 46,
  CH_0 = 48,
  CH_9 = 57,
  CH_COLON = 58;
const POW10 = [1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15];

const DEG = Math.PI / 180;
const FLOAT32_MAX = 3.4028234663852886e38;
const ASF_KEYWORDS = new Set([
  ':VERSION',
  ':NAME',
  ':UNITS',
  ':DOCUMENTATION',
  ':ROOT',
  ':BONEDATA',
  ':HIERARCHY',
  ':SKIN',
]);

/** Thrown inside the scanner; carries whether the failure could be a file cut off mid-frame. */
class ScanFailure {
  constructor(
    readonly error: ParseError,
    /** True for failures a truncated last line produces (too few values, a half-written number or name). */
    readonly truncatable: boolean,
    /** Offset of the end of the failing line. */
    readonly lineEnd: number,
  ) {}
}

/**
 * Parses an AMC motion for the skeleton `asf`. Rotations are stored in radians (converted from degrees
 * unless the file says :RADIANS, or, without either keyword, the ASF's angle unit is radians);
 * translations in file units.
 */
export function parseAmc(source: string, asf: AsfData, fileName = 'motion.amc', options: AmcOptions = {}): AmcData {
  const frameRate = options.frameRate ?? 120;
  if (!isFrameRate(frameRate))
    throw new RangeError(`parseAmc: the frame rate must be ${FRAME_RATE_RANGE}, got ${frameRate}`);
  const text = prepareText(source, fileName, MAX_FILE_BYTES, 'motion');
  const channels = channelLayout(asf);
  const warnings: ParseWarning[] = [];
  const start = text.length > 0 && text.charCodeAt(0) === BOM ? 1 : 0;
  const cursor: Cursor = { pos: start, line: 1, lineStart: start };
  const degrees = readHeader(text, cursor, asf, channels, fileName, warnings);
  const frames = new FrameBuffer(channels, text.length - cursor.pos);
  readFrames(text, cursor, channels, frames, degrees ? DEG : 1, fileName);
  return frames.result(fileName, cursor.line, frameRate, channels, warnings);
}

// ---- Channel layout ----

/** The channels of a motion for one skeleton, and the names its bone lines may carry. */
interface Channels {
  /** Root first, then bones in ASF order; bones without dofs take no columns. */
  layout: ChannelGroup[];
  channelCount: number;
  /** Entries the scanner recognises: the layout groups (groupCount of them), then dof-less bones. */
  entryNames: string[];
  entryIndex: Map<string, number>;
  entryOffset: Int32Array;
  entryDofs: Int32Array;
  groupCount: number;
  /** 1 for a rotation channel (scaled by the angle unit), 0 for a translation. */
  rotationChannel: Uint8Array;
  /** The skeleton as messages name it. */
  skeleton: string;
}

function channelLayout(asf: AsfData): Channels {
  const layout: ChannelGroup[] = [{ bone: 'root', boneIndex: -1, dof: asf.root.order.slice(), offset: 0 }];
  let channelCount = asf.root.order.length;
  asf.bones.forEach((b, i) => {
    if (b.dof.length === 0) return;
    layout.push({ bone: b.name, boneIndex: i, dof: b.dof.slice(), offset: channelCount });
    channelCount += b.dof.length;
  });
  const entryNames: string[] = layout.map((g) => g.bone);
  for (const b of asf.bones) if (b.dof.length === 0) entryNames.push(b.name);
  const entryOffset = new Int32Array(entryNames.length);
  const entryDofs = new Int32Array(entryNames.length);
  const rotationChannel = new Uint8Array(channelCount);
  layout.forEach((g, e) => {
    entryOffset[e] = g.offset;
    entryDofs[e] = g.dof.length;
    g.dof.forEach((d, k) => (rotationChannel[g.offset + k] = d.charCodeAt(0) === 114 /* r */ ? 1 : 0));
  });
  const entryIndex = new Map<string, number>();
  entryNames.forEach((name, e) => entryIndex.set(name, e));
  const skeleton = `skeleton '${excerpt(asf.name || asf.fileName)}' (${excerpt(asf.fileName)})`;
  return {
    layout,
    channelCount,
    entryNames,
    entryIndex,
    entryOffset,
    entryDofs,
    groupCount: layout.length,
    rotationChannel,
    skeleton,
  };
}

// ---- Header ----

/** Where the section readers are. The per-value loop keeps its own locals (see readFrames). */
interface Cursor {
  pos: number;
  line: number;
  lineStart: number;
}

/** Reads `#` comments and `:` keywords up to the first frame number; true when angles are degrees. */
function readHeader(
  text: string,
  cur: Cursor,
  asf: AsfData,
  ch: Channels,
  fileName: string,
  warnings: ParseWarning[],
): boolean {
  const n = text.length;
  let degrees = asf.units.angle === 'deg';
  let sawAngleKeyword = false;
  let sawHeader = false;
  for (;;) {
    cur.pos = skipBlanks(text, cur.pos);
    if (cur.pos >= n) break;
    const c = text.charCodeAt(cur.pos);
    if (c === CH_LF) {
      newLine(cur, cur.pos + 1);
      continue;
    }
    if (c === CH_HASH) {
      cur.pos = lineEnd(text, cur.pos);
      sawHeader = true;
      continue;
    }
    if (c !== CH_COLON) break;
    const start = cur.pos;
    cur.pos = tokenEnd(text, start);
    const written = text.slice(start, cur.pos);
    const keyword = written.toUpperCase();
    sawHeader = true;
    if (ASF_KEYWORDS.has(keyword)) {
      throw failAt(
        fileName,
        cur,
        start,
        'not-amc',
        `this looks like an ASF skeleton file, not an AMC motion (found '${excerpt(written)}')`,
      );
    }
    if (keyword === ':DEGREES' || keyword === ':RADIANS') {
      if (sawAngleKeyword)
        throw failAt(fileName, cur, start, 'unexpected-token', 'the header gives the angle unit twice');
      sawAngleKeyword = true;
      degrees = keyword === ':DEGREES';
    } else if (keyword !== ':FULLY-SPECIFIED') {
      warnings.push({
        file: fileName,
        line: cur.line,
        code: 'unknown-keyword',
        message: `ignored header keyword '${excerpt(written)}'`,
      });
    }
    cur.pos = skipBlanks(text, cur.pos);
    if (cur.pos < n && text.charCodeAt(cur.pos) !== CH_LF && text.charCodeAt(cur.pos) !== CH_HASH) {
      throw failAt(
        fileName,
        cur,
        cur.pos,
        'unexpected-token',
        `unexpected '${tokenAt(text, cur.pos)}' after '${excerpt(keyword)}'`,
      );
    }
  }
  if (cur.pos >= n) {
    if (!sawHeader) throw new ParseError(fileName, 1, 1, 'empty-file', 'the file is empty (no frames)');
    throw failAt(fileName, cur, cur.pos, 'missing-frames', 'the file has a header but no frames');
  }
  const c = text.charCodeAt(cur.pos);
  if (!(c >= CH_0 && c <= CH_9)) {
    const tok = tokenAt(text, cur.pos);
    if (ch.entryIndex.has(tok))
      throw failAt(
        fileName,
        cur,
        cur.pos,
        'bad-frame-number',
        `expected a frame number before the first bone line, found bone '${tok}'`,
      );
    if (tok.toUpperCase() === 'HIERARCHY')
      throw failAt(fileName, cur, cur.pos, 'not-amc', 'this is a BVH file, not an AMC motion');
    throw failAt(fileName, cur, cur.pos, 'not-amc', `not an AMC motion: expected a frame number, found '${tok}'`);
  }
  return degrees;
}

function newLine(cur: Cursor, pos: number): void {
  cur.pos = pos;
  cur.line++;
  cur.lineStart = pos;
}

// ---- Frames ----

/** The frames read so far, grown by doubling up to the limits, and what each bone missed. */
class FrameBuffer {
  data: Float32Array;
  numbers: Int32Array;
  /** Line of each frame's number. */
  readonly lines: number[] = [];
  /** Index of the frame being filled; -1 before the first. */
  frame = -1;
  /** Offset of that frame's first value in data. */
  row = 0;
  private capacity: number;
  /** Most frames this motion may have: MAX_FRAMES, and MAX_MOTION_VALUES over its channels. */
  readonly maxFrames: number;
  /** The frame in which each entry was last seen (a bone twice in a frame is an error). */
  readonly stamp: Int32Array;
  readonly missingCount: Int32Array;
  readonly missingFirst: Int32Array;
  seenInFrame = 0;
  seenInPrevFrame = 0;
  /** Line of a dropped truncated last frame (-1: none) and why it was dropped. */
  truncatedAt = -1;
  truncationReason = '';

  constructor(
    readonly ch: Channels,
    textChars: number,
  ) {
    this.maxFrames = Math.min(MAX_FRAMES, Math.floor(MAX_MOTION_VALUES / Math.max(1, ch.channelCount)));
    // Capacity guess from the text size (CMU: ~10 characters per value).
    this.capacity = Math.min(this.maxFrames, Math.max(16, Math.ceil(textChars / Math.max(1, ch.channelCount * 9))));
    this.data = new Float32Array(this.capacity * ch.channelCount);
    this.numbers = new Int32Array(this.capacity);
    this.stamp = new Int32Array(ch.entryNames.length).fill(-1);
    this.missingCount = new Int32Array(ch.groupCount);
    this.missingFirst = new Int32Array(ch.groupCount).fill(-1);
  }

  /** Ends the frame being filled (its missing bones keep their previous values) and starts frame `num`. */
  start(num: number, line: number): void {
    if (this.frame >= 0) {
      this.fillMissing();
      this.seenInPrevFrame = this.seenInFrame;
    }
    this.frame++;
    if (this.frame === this.capacity) this.grow();
    this.row = this.frame * this.ch.channelCount;
    this.numbers[this.frame] = num;
    this.lines.push(line);
    this.seenInFrame = 0;
  }

  private grow(): void {
    this.capacity = Math.min(this.maxFrames, this.capacity * 2);
    const data = new Float32Array(this.capacity * this.ch.channelCount);
    data.set(this.data);
    this.data = data;
    const numbers = new Int32Array(this.capacity);
    numbers.set(this.numbers);
    this.numbers = numbers;
  }

  /** Bones absent from the current frame carry the previous frame's values (zeros, the rest pose, in frame 0). */
  fillMissing(): void {
    const { channelCount, groupCount, entryOffset, entryDofs } = this.ch;
    const row = this.row;
    // A frame without bone lines repeats the previous one: one copy instead of one per bone.
    const whole = this.seenInFrame === 0 && this.frame > 0;
    if (whole) this.data.copyWithin(row, row - channelCount, row);
    for (let g = 0; g < groupCount; g++) {
      if (this.stamp[g] === this.frame) continue;
      if (this.frame > 0 && !whole) {
        const o = entryOffset[g];
        this.data.copyWithin(row + o, row - channelCount + o, row - channelCount + o + entryDofs[g]);
      }
      if (this.missingCount[g]++ === 0) this.missingFirst[g] = this.frame;
    }
  }

  /** Drops the frame being filled, which the file cut off. */
  dropLast(reason: string): void {
    this.truncatedAt = this.lines[this.frame]!;
    this.truncationReason = reason;
    this.frame--;
  }

  result(fileName: string, lastLine: number, frameRate: number, ch: Channels, warnings: ParseWarning[]): AmcData {
    const frameCount = this.frame + 1;
    recoveryWarnings(this, ch, fileName, warnings);
    if (frameCount === 0) {
      throw new ParseError(
        fileName,
        this.truncatedAt >= 0 ? this.truncatedAt : lastLine,
        1,
        'missing-frames',
        'the file has no complete frame',
      );
    }
    const exact = this.capacity === frameCount;
    return {
      fileName,
      frameCount,
      channelCount: ch.channelCount,
      data: exact ? this.data : this.data.slice(0, frameCount * ch.channelCount),
      frameNumbers: exact ? this.numbers : this.numbers.slice(0, frameCount),
      layout: ch.layout,
      frameRate,
      warnings,
    };
  }
}

/**
 * What the frame readers share: the text and its file, the channel layout, the frames so far, each
 * channel's scale to radians, and the line being read (set by at() before each call that may fail).
 */
interface Scan {
  readonly text: string;
  readonly fileName: string;
  readonly ch: Channels;
  readonly frames: FrameBuffer;
  readonly channelScale: Float64Array;
  line: number;
  lineStart: number;
}

/** The scan, now on `line` (starting at offset `lineStart`): readFrames keeps both in locals. */
function at(s: Scan, line: number, lineStart: number): Scan {
  s.line = line;
  s.lineStart = lineStart;
  return s;
}

/** Reads every frame into `frames`; a frame cut off at the end of the file is dropped (noted in frames). */
function readFrames(
  text: string,
  cur: Cursor,
  ch: Channels,
  frames: FrameBuffer,
  angleScale: number,
  fileName: string,
): void {
  const n = text.length;
  const channelScale = new Float64Array(ch.channelCount);
  for (let k = 0; k < ch.channelCount; k++) channelScale[k] = ch.rotationChannel[k] ? angleScale : 1;
  const scan: Scan = { text, fileName, ch, frames, channelScale, line: cur.line, lineStart: cur.lineStart };
  const entryCount = ch.entryNames.length;
  // The entry that followed each entry last time (files repeat one bone order), so most names are
  // matched in place by comparing characters, without slicing a string.
  const nextAfter = new Int32Array(entryCount + 1).fill(-1); // slot entryCount: first of a frame
  let previous = entryCount;
  // Hot locals: a closure or an object field here would move them out of registers.
  let pos = cur.pos;
  let line = cur.line;
  let lineStart = cur.lineStart;
  try {
    for (;;) {
      pos = skipBlanks(text, pos);
      if (pos >= n) break;
      const c = text.charCodeAt(pos);
      if (c === CH_LF) {
        pos++;
        line++;
        lineStart = pos;
        continue;
      }
      if (c === CH_HASH) {
        pos = lineEnd(text, pos);
        continue;
      }
      const tokenStart = pos;
      if (c >= CH_0 && c <= CH_9) {
        const end = digitsEnd(text, pos);
        // A frame-number line, unless the token goes on with letters (a bone name such as `1hand`).
        if (isTokenEnd(charAt(text, end))) {
          pos = frameNumberLine(at(scan, line, lineStart), tokenStart, end);
          previous = entryCount;
          continue;
        }
      }
      if (c === CH_COLON) {
        throw scanFailure(
          at(scan, line, lineStart),
          pos,
          'unexpected-token',
          `header keyword '${tokenAt(text, pos)}' after the first frame`,
        );
      }
      const e = boneEntry(at(scan, line, lineStart), tokenStart, nextAfter[previous]);
      nextAfter[previous] = e;
      previous = e;
      pos = tokenStart + ch.entryNames[e].length;
      pos = boneValues(scan, pos, e, tokenStart);
      lineRest(scan, pos, e, tokenStart);
    }
    cur.line = line;
    // End of text: a last frame with fewer bones than the one before was cut off.
    if (frames.frame > 0 && frames.seenInFrame < frames.seenInPrevFrame) {
      frames.dropLast(`has ${frames.seenInFrame} of ${frames.seenInPrevFrame} bones`);
    } else if (frames.frame >= 0) {
      frames.fillMissing();
    }
  } catch (failure) {
    if (!(failure instanceof ScanFailure)) throw failure;
    if (!failure.truncatable || frames.frame < 0 || !onlyCommentsFrom(text, failure.lineEnd)) throw failure.error;
    cur.line = line;
    frames.dropLast(
      failure.error.code === 'unknown-bone' ? 'ends in a partial bone name' : `is cut off (${failure.error.detail})`,
    );
  }
}

/** A frame-number line whose digits span tokenStart..end: checks it and starts the frame; returns its end. */
function frameNumberLine(s: Scan, tokenStart: number, end: number): number {
  const { text, frames, lineStart } = s;
  const pos = skipBlanks(text, end);
  let problem = '';
  let code: ParseErrorCode = 'bad-frame-number';
  const f = frames.frame;
  if (pos < text.length && text.charCodeAt(pos) !== CH_LF && text.charCodeAt(pos) !== CH_HASH) {
    problem = `expected a frame number alone on its line, found '${excerpt(text.slice(lineStart, lineEnd(text, lineStart)).trim())}'`;
  } else if (end - tokenStart > 9) {
    // Nine digits always fit an Int32 frame number.
    problem = `frame number '${excerpt(text.slice(tokenStart, end))}' is too large`;
  } else if (f + 1 >= frames.maxFrames) {
    code = 'too-many-frames';
    problem =
      `the motion has more than ${frames.maxFrames} frames, the limit for a skeleton of ${frames.ch.channelCount} channels ` +
      `(at most ${MAX_FRAMES} frames and ${MAX_MOTION_VALUES} values per motion)`;
  }
  const num = problem === '' ? Number(text.slice(tokenStart, end)) : 0;
  if (problem === '' && f >= 0 && num <= frames.numbers[f]) {
    problem = `frame number ${num} does not follow frame ${frames.numbers[f]} (frame numbers must increase)`;
  }
  if (problem !== '') throw scanFailure(s, tokenStart, code, problem, false, pos);
  frames.start(num, s.line);
  return pos;
}

/** The entry a bone line names (checking `guess`, the entry that followed last time, in place first). */
function boneEntry(s: Scan, tokenStart: number, guess: number): number {
  const { text, ch, frames } = s;
  let e = guess;
  if (e >= 0) {
    const name = ch.entryNames[e];
    if (!(isTokenEnd(charAt(text, tokenStart + name.length)) && text.startsWith(name, tokenStart))) e = -1;
  }
  if (e < 0) {
    const end = tokenEnd(text, tokenStart);
    const name = text.slice(tokenStart, end);
    const found = ch.entryIndex.get(name);
    if (found === undefined) {
      const failLineEnd = lineEnd(text, end);
      if (/^[-+.]?[0-9]/.test(name)) {
        // A number where a frame number or bone name belongs (e.g. a negative frame number).
        throw scanFailure(
          s,
          tokenStart,
          'bad-frame-number',
          `expected a frame number or a bone name, found '${tokenAt(text, tokenStart)}'`,
          false,
          end,
        );
      }
      // A name cut short at the very end of the file is a truncated frame, not a stranger.
      const cutShort = ch.entryNames.some((nm) => nm.length > name.length && nm.startsWith(name));
      throw new ScanFailure(unknownBones(s, tokenStart), cutShort, failLineEnd);
    }
    e = found;
    if (frames.frame < 0) {
      throw scanFailure(
        s,
        tokenStart,
        'bad-frame-number',
        `bone '${name}' comes before the first frame number`,
        false,
        end,
      );
    }
  }
  if (frames.stamp[e] === frames.frame) {
    throw scanFailure(
      s,
      tokenStart,
      'duplicate-bone',
      `bone '${ch.entryNames[e]}' appears twice in frame ${frames.numbers[frames.frame]}`,
    );
  }
  frames.stamp[e] = frames.frame;
  frames.seenInFrame++;
  return e;
}

/** Reads entry e's values from `pos` into the current frame; returns the offset after the last. */
function boneValues(s: Scan, pos: number, e: number, tokenStart: number): number {
  const { text, ch, frames, channelScale } = s;
  const n = text.length;
  const count = ch.entryDofs[e];
  const base = ch.entryOffset[e];
  const data = frames.data;
  const row = frames.row;
  for (let k = 0; k < count; k++) {
    pos = skipBlanks(text, pos);
    const c = pos < n ? text.charCodeAt(pos) : -1;
    if (c === -1 || c === CH_LF || c === CH_HASH) {
      throw scanFailure(
        s,
        tokenStart,
        'value-count',
        `bone '${ch.entryNames[e]}' has ${count} dofs but ${k} value${k === 1 ? '' : 's'}`,
        true,
        pos,
      );
    }
    // Fast path for what mocap files write: [-]digits[.digits], at most 15 digits, no exponent.
    // The digits form an exact integer and one division by an exact power of ten rounds
    // correctly. Anything else (exponents, long mantissas, junk) goes to scanNumber.
    let p = pos;
    let d = c;
    const negative = d === CH_MINUS;
    if (negative) d = text.charCodeAt(++p);
    let mantissa = 0;
    let digits = 0;
    let fraction = 0;
    while (d >= CH_0 && d <= CH_9) {
      mantissa = mantissa * 10 + (d - CH_0);
      digits++;
      d = text.charCodeAt(++p);
    }
    if (d === CH_DOT) {
      d = text.charCodeAt(++p);
      while (d >= CH_0 && d <= CH_9) {
        mantissa = mantissa * 10 + (d - CH_0);
        digits++;
        fraction++;
        d = text.charCodeAt(++p);
      }
    }
    let v: number;
    if (digits > 0 && digits <= 15 && isTokenEnd(d)) {
      v = fraction === 0 ? mantissa : mantissa / POW10[fraction];
      if (negative) v = -v;
    } else {
      v = scanNumber(text, pos);
      if (scanned.status !== SCAN_OK) {
        throw new ScanFailure(numberError(s, pos, scanned.status, ch.entryNames[e], k), true, lineEnd(text, pos));
      }
      p = scanned.end;
    }
    const scaled = v * channelScale[base + k];
    if (scaled > FLOAT32_MAX || scaled < -FLOAT32_MAX) {
      throw scanFailure(
        s,
        pos,
        'bad-number',
        `value ${k + 1} of bone '${ch.entryNames[e]}' (${excerpt(text.slice(pos, p))}) is too large for motion data`,
      );
    }
    data[row + base + k] = scaled;
    pos = p;
  }
  return pos;
}

/** After entry e's values nothing but blanks or a comment may follow on the line. */
function lineRest(s: Scan, pos: number, e: number, tokenStart: number): void {
  const { text, ch } = s;
  pos = skipBlanks(text, pos);
  if (pos >= text.length) return;
  const c = text.charCodeAt(pos);
  if (c === CH_LF || c === CH_HASH) return;
  const count = ch.entryDofs[e];
  const extra = countValues(text, pos);
  if (extra > 0) {
    const detail = `bone '${ch.entryNames[e]}' has ${count} dofs but ${count + extra} values`;
    throw scanFailure(s, tokenStart, 'value-count', detail, false, pos);
  }
  const detail = `unexpected '${tokenAt(text, pos)}' after the values of bone '${ch.entryNames[e]}'`;
  throw scanFailure(s, pos, 'unexpected-token', detail);
}

// ---- Warnings about what was recovered ----

function recoveryWarnings(frames: FrameBuffer, ch: Channels, fileName: string, warnings: ParseWarning[]): void {
  const frameCount = frames.frame + 1;
  if (frames.truncatedAt >= 0) {
    warnings.push({
      file: fileName,
      line: frames.truncatedAt,
      code: 'truncated-frame',
      message: `dropped the last frame (line ${frames.truncatedAt}): it ${frames.truncationReason}`,
    });
  }
  for (let g = 0; g < ch.groupCount; g++) {
    const missing = frames.missingCount[g];
    const first = frames.missingFirst[g];
    // A bone missing only from the dropped frame was not missing from any kept one.
    if (missing === 0 || first >= frameCount) continue;
    warnings.push({
      file: fileName,
      line: frames.lines[first],
      code: 'missing-bone',
      message:
        `bone '${ch.entryNames[g]}' is missing from ${missing} frame${missing === 1 ? '' : 's'} ` +
        `(first: frame ${frames.numbers[first]}, line ${frames.lines[first]}); it keeps its previous values` +
        (first === 0 ? ' (the rest pose in the first frame)' : ''),
    });
  }
}

// ---- Text helpers ----

/** The character code at p, -1 past the end. */
function charAt(text: string, p: number): number {
  return p < text.length ? text.charCodeAt(p) : -1;
}

/** The offset just past a run of digits starting at p. */
function digitsEnd(text: string, p: number): number {
  let c = charAt(text, p);
  while (c >= CH_0 && c <= CH_9) c = charAt(text, ++p);
  return p;
}

/** The offset where the token starting at p ends (a blank, a line end, `#`, the end of the text). */
function tokenEnd(text: string, p: number): number {
  while (!isTokenEnd(charAt(text, p))) p++;
  return p;
}

/**
 * A ScanFailure for `detail` at offset `at` of the scan's current line; `truncatable` as ScanFailure
 * says, and the failing line is the one holding `endFrom` (default `at`).
 */
function scanFailure(
  s: Scan,
  at: number,
  code: ParseErrorCode,
  detail: string,
  truncatable = false,
  endFrom = at,
): ScanFailure {
  return new ScanFailure(
    fail(s.fileName, s.line, s.lineStart, at, code, detail),
    truncatable,
    lineEnd(s.text, endFrom),
  );
}

function fail(
  file: string,
  line: number,
  lineStart: number,
  at: number,
  code: ParseErrorCode,
  detail: string,
): ParseError {
  return new ParseError(file, line, at - lineStart + 1, code, detail);
}

function failAt(file: string, cur: Cursor, at: number, code: ParseErrorCode, detail: string): ParseError {
  return fail(file, cur.line, cur.lineStart, at, code, detail);
}

/** Offset of the line feed ending the line that contains `p` (or the text length). */
function lineEnd(text: string, p: number): number {
  const e = text.indexOf('\n', p);
  return e < 0 ? text.length : e;
}

/** The whitespace-delimited token at `pos`, cut to a short excerpt (for messages; reads no further). */
function tokenAt(text: string, pos: number): string {
  let end = pos;
  const stop = Math.min(text.length, pos + MAX_QUOTE_CHARS + 1);
  while (end < stop && !isBlank(text.charCodeAt(end)) && text.charCodeAt(end) !== CH_LF) end++;
  return excerpt(text.slice(pos, end));
}

/** True when nothing but blanks and comments follows offset `p`. */
function onlyCommentsFrom(text: string, p: number): boolean {
  const n = text.length;
  while (p < n) {
    const c = text.charCodeAt(p);
    if (c === CH_HASH) {
      const e = text.indexOf('\n', p);
      if (e < 0) return true;
      p = e + 1;
    } else if (isBlank(c) || c === CH_LF) {
      p++;
    } else {
      return false;
    }
  }
  return true;
}

/** How many well-formed numbers follow on this line (to say "N dofs but M values"). */
function countValues(text: string, pos: number): number {
  let count = 0;
  const n = text.length;
  for (;;) {
    pos = skipBlanks(text, pos);
    if (pos >= n || text.charCodeAt(pos) === CH_LF || text.charCodeAt(pos) === CH_HASH) return count;
    scanNumber(text, pos);
    if (scanned.status !== SCAN_OK) return 0;
    count++;
    pos = scanned.end;
  }
}

function numberError(s: Scan, pos: number, status: number, bone: string, k: number): ParseError {
  const tok = tokenAt(s.text, pos);
  const which = `value ${k + 1} of bone '${bone}'`;
  const error = (code: ParseErrorCode, detail: string, at: number): ParseError =>
    fail(s.fileName, s.line, s.lineStart, at, code, detail);
  if (status === SCAN_OVERFLOW) return error('bad-number', `${which} (${tok}) is too large for a number`, pos);
  const lower = tok.toLowerCase().replace(/^[-+]/, '');
  const nonFinite = lower.startsWith('nan') || lower.startsWith('inf');
  if (nonFinite && (status === SCAN_NONE || status === SCAN_MALFORMED))
    return error('bad-number', `${which} is '${tok}', not a finite number`, pos);
  if (status === SCAN_NONE) return error('expected-number', `expected ${which}, found '${tok}'`, pos);
  return error('bad-number', `${which} is not a number: '${tok}'`, pos);
}

/**
 * Builds the error for bone names the skeleton lacks, naming every such bone in the file (scanning the
 * rest of it on this error path only, up to 13 names) and where the first one is.
 */
function unknownBones(s: Scan, tokenStart: number): ParseError {
  const { text, ch, lineStart } = s;
  const strangers: string[] = [];
  for (let p = lineStart; p < text.length && strangers.length <= 12; p = lineEnd(text, p) + 1) {
    const start = skipBlanks(text, p);
    const c = charAt(text, start);
    if (c === -1 || c === CH_LF || c === CH_HASH || c === CH_COLON) continue;
    const name = text.slice(start, tokenEnd(text, start));
    if (/^[0-9]+$/.test(name) || ch.entryIndex.has(name) || strangers.includes(name)) continue;
    strangers.push(name);
  }
  const list =
    strangers
      .slice(0, 12)
      .map((s) => `'${excerpt(s)}'`)
      .join(', ') + (strangers.length > 12 ? ', ...' : '');
  const detail =
    strangers.length === 1 ? `bone ${list} is not in ${ch.skeleton}` : `bones ${list} are not in ${ch.skeleton}`;
  return new ParseError(s.fileName, s.line, tokenStart - lineStart + 1, 'unknown-bone', detail);
}
