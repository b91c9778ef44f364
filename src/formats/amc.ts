// Acclaim AMC (motion) parser: a hand-written scanner over the string (charCodeAt and own number
// parsing; no regex or split on the hot path), writing straight into one Float32Array.
//
// Accepted: a header of `#` comments and `:` keywords (:FULLY-SPECIFIED, :DEGREES, :RADIANS; others
// are noted in a warning), then frames: a line holding the frame number, followed by one line per bone
// (`name v1 v2 ...`, values in the bone's ASF dof order). Lines may end in CRLF, use tabs, be blank or
// carry `#` comments; the last line may lack its newline.
// Recovered with a warning: a truncated last frame (dropped) and a bone missing from a frame (keeps
// its previous values; zeros, i.e. the rest pose, in the first frame).
// Everything else throws ParseError with line and column.

import { ParseError, type ParseErrorCode } from './errors.ts';
import * as scanModule from './scan.ts';
import type { AmcData, AsfData, ChannelGroup, ParseWarning } from './types.ts';

export interface AmcOptions {
  /** Frames per second; Acclaim files do not store it. Default 120 (CMU's capture rate). */
  frameRate?: number;
}

// Local copies of the scanner's exports: when a toolchain emits CommonJS (tsx does for Node scripts),
// every use of an imported binding becomes a property getter call, which dominated the profile.
const { scanNumber, scanned, isBlank } = scanModule;
const { SCAN_OK, SCAN_NONE, SCAN_MALFORMED, SCAN_OVERFLOW } = scanModule;
const CH_TAB = 9, CH_LF = 10, CH_CR = 13, CH_SPACE = 32, CH_HASH = 35, CH_MINUS = 45, CH_DOT = 46;
const CH_0 = 48, CH_9 = 57, CH_COLON = 58;
const POW10 = [1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15];

const DEG = Math.PI / 180;
const FLOAT32_MAX = 3.4028234663852886e38;
const ASF_KEYWORDS = new Set([':VERSION', ':NAME', ':UNITS', ':DOCUMENTATION', ':ROOT', ':BONEDATA', ':HIERARCHY', ':SKIN']);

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
export function parseAmc(text: string, asf: AsfData, fileName = 'motion.amc', options: AmcOptions = {}): AmcData {
  const frameRate = options.frameRate ?? 120;
  if (!(frameRate > 0 && frameRate < Infinity)) throw new RangeError(`parseAmc: frameRate must be a positive number, got ${frameRate}`);

  // Channel layout: root first, then bones in ASF order; bones without dofs take no columns.
  const layout: ChannelGroup[] = [{ bone: 'root', boneIndex: -1, dof: asf.root.order.slice(), offset: 0 }];
  let channelCount = asf.root.order.length;
  asf.bones.forEach((b, i) => {
    if (b.dof.length === 0) return;
    layout.push({ bone: b.name, boneIndex: i, dof: b.dof.slice(), offset: channelCount });
    channelCount += b.dof.length;
  });
  // Entries the scanner recognises: the layout groups, then dof-less bones (legal with no values).
  const groupCount = layout.length;
  const entryNames: string[] = layout.map((g) => g.bone);
  for (const b of asf.bones) if (b.dof.length === 0) entryNames.push(b.name);
  const entryCount = entryNames.length;
  const entryOffset = new Int32Array(entryCount);
  const entryDofs = new Int32Array(entryCount);
  layout.forEach((g, e) => {
    entryOffset[e] = g.offset;
    entryDofs[e] = g.dof.length;
  });
  const entryIndex = new Map<string, number>();
  entryNames.forEach((name, e) => entryIndex.set(name, e));
  const rotationChannel = new Uint8Array(channelCount);
  for (const g of layout) g.dof.forEach((d, k) => (rotationChannel[g.offset + k] = d.charCodeAt(0) === 114 /* r */ ? 1 : 0));

  const n = text.length;
  const warnings: ParseWarning[] = [];
  let pos = n > 0 && text.charCodeAt(0) === 0xfeff ? 1 : 0; // byte-order mark
  let line = 1;
  let lineStart = pos;

  // Failures are built by top-level helpers with explicit arguments: a closure over pos/line would
  // move those hot locals into a heap context and slow the scanner several times over.

  // ---- Header ----
  let degrees = asf.units.angle === 'deg';
  let sawAngleKeyword = false;
  let sawHeader = false;
  for (;;) {
    while (pos < n && isBlank(text.charCodeAt(pos))) pos++;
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
      sawHeader = true;
      continue;
    }
    if (c !== CH_COLON) break;
    const start = pos;
    while (pos < n && !isBlank(text.charCodeAt(pos)) && text.charCodeAt(pos) !== CH_LF) pos++;
    const keyword = text.slice(start, pos).toUpperCase();
    sawHeader = true;
    if (ASF_KEYWORDS.has(keyword)) {
      throw fail(fileName, line, lineStart, start, 'not-amc', `this looks like an ASF skeleton file, not an AMC motion (found '${text.slice(start, pos)}')`);
    }
    if (keyword === ':DEGREES' || keyword === ':RADIANS') {
      if (sawAngleKeyword) throw fail(fileName, line, lineStart, start, 'unexpected-token', 'the header gives the angle unit twice');
      sawAngleKeyword = true;
      degrees = keyword === ':DEGREES';
    } else if (keyword !== ':FULLY-SPECIFIED') {
      warnings.push({ file: fileName, line, code: 'unknown-keyword', message: `ignored header keyword '${text.slice(start, pos)}'` });
    }
    while (pos < n && isBlank(text.charCodeAt(pos))) pos++;
    if (pos < n && text.charCodeAt(pos) !== CH_LF && text.charCodeAt(pos) !== CH_HASH) {
      throw fail(fileName, line, lineStart, pos, 'unexpected-token', `unexpected '${tokenAt(text, pos)}' after '${keyword}'`);
    }
  }
  if (pos >= n) {
    if (!sawHeader) throw new ParseError(fileName, 1, 1, 'empty-file', 'the file is empty (no frames)');
    throw fail(fileName, line, lineStart, pos, 'missing-frames', 'the file has a header but no frames');
  }
  {
    const c = text.charCodeAt(pos);
    if (!(c >= CH_0 && c <= CH_9)) {
      const tok = tokenAt(text, pos);
      if (entryIndex.has(tok)) throw fail(fileName, line, lineStart, pos, 'bad-frame-number', `expected a frame number before the first bone line, found bone '${tok}'`);
      if (tok.toUpperCase() === 'HIERARCHY') throw fail(fileName, line, lineStart, pos, 'not-amc', 'this is a BVH file, not an AMC motion');
      throw fail(fileName, line, lineStart, pos, 'not-amc', `not an AMC motion: expected a frame number, found '${tok}'`);
    }
  }
  const angleScale = degrees ? DEG : 1;
  const channelScale = new Float64Array(channelCount);
  for (let k = 0; k < channelCount; k++) channelScale[k] = rotationChannel[k] ? angleScale : 1;

  // ---- Frames ----
  // Capacity guess from the text size (CMU: ~10 characters per value); grown by doubling if short.
  let capacity = Math.max(16, Math.ceil((n - pos) / Math.max(1, channelCount * 9)));
  let data = new Float32Array(capacity * channelCount);
  let frameNumbers = new Int32Array(capacity);
  const frameLines: number[] = [];
  let frame = -1; // index of the frame being filled
  let row = 0;
  const stamp = new Int32Array(entryCount).fill(-1);
  const missingCount = new Int32Array(groupCount);
  const missingFirst = new Int32Array(groupCount).fill(-1);
  let seenInFrame = 0;
  let seenInPrevFrame = 0;
  // The entry that followed each entry last time (files repeat one bone order), so most names are
  // matched in place by comparing characters, without slicing a string.
  const nextAfter = new Int32Array(entryCount + 1).fill(-1); // slot entryCount: first of a frame
  let previous = entryCount;
  let truncatedAt = -1; // line of a dropped truncated frame
  let truncationReason = '';

  try {
    for (;;) {
      let c = -1;
      while (pos < n) {
        c = text.charCodeAt(pos);
        if (c !== CH_SPACE && c !== CH_TAB && c !== CH_CR) break;
        pos++;
      }
      if (pos >= n) break;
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
        // A frame-number line, unless the token goes on with letters (a bone name such as `1hand`).
        let num = 0;
        let digits = 0;
        let p = pos;
        let d = c;
        while (d >= CH_0 && d <= CH_9) {
          if (digits < 10) num = num * 10 + (d - CH_0);
          digits++;
          p++;
          d = p < n ? text.charCodeAt(p) : -1;
        }
        if (d === -1 || d === CH_SPACE || d === CH_TAB || d === CH_CR || d === CH_LF || d === CH_HASH) {
          pos = p;
          while (pos < n && (text.charCodeAt(pos) === CH_SPACE || text.charCodeAt(pos) === CH_TAB || text.charCodeAt(pos) === CH_CR)) pos++;
          if (pos < n && text.charCodeAt(pos) !== CH_LF && text.charCodeAt(pos) !== CH_HASH) {
            throw new ScanFailure(
              fail(fileName, line, lineStart, tokenStart, 'bad-frame-number', `expected a frame number alone on its line, found '${text.slice(lineStart, lineEnd(text, lineStart)).trim()}'`),
              false,
              lineEnd(text, pos),
            );
          }
          if (digits > 9 || num > 2147483647) {
            throw new ScanFailure(fail(fileName, line, lineStart, tokenStart, 'bad-frame-number', `frame number '${text.slice(tokenStart, p)}' is too large`), false, lineEnd(text, pos));
          }
          if (frame >= 0 && num <= frameNumbers[frame]!) {
            throw new ScanFailure(
              fail(fileName, line, lineStart, tokenStart, 'bad-frame-number', `frame number ${num} does not follow frame ${frameNumbers[frame]} (frame numbers must increase)`),
              false,
              lineEnd(text, pos),
            );
          }
          if (frame >= 0) {
            fillMissing(data, row, frame, channelCount, groupCount, stamp, entryOffset, entryDofs, missingCount, missingFirst);
            seenInPrevFrame = seenInFrame;
          }
          frame++;
          if (frame === capacity) {
            capacity *= 2;
            const grown = new Float32Array(capacity * channelCount);
            grown.set(data);
            data = grown;
            const grownNumbers = new Int32Array(capacity);
            grownNumbers.set(frameNumbers);
            frameNumbers = grownNumbers;
          }
          row = frame * channelCount;
          frameNumbers[frame] = num;
          frameLines.push(line);
          seenInFrame = 0;
          previous = entryCount;
          continue;
        }
      }
      if (c === CH_COLON) {
        throw new ScanFailure(fail(fileName, line, lineStart, pos, 'unexpected-token', `header keyword '${tokenAt(text, pos)}' after the first frame`), false, lineEnd(text, pos));
      }

      // ---- A bone line ----
      let e = nextAfter[previous]!;
      if (e >= 0) {
        const name = entryNames[e]!;
        const len = name.length;
        const after = pos + len < n ? text.charCodeAt(pos + len) : -1;
        if ((after === CH_SPACE || after === CH_TAB || after === CH_CR || after === CH_LF || after === CH_HASH || after === -1) && text.startsWith(name, pos)) {
          pos += len;
        } else {
          e = -1;
        }
      }
      if (e < 0) {
        while (pos < n) {
          const d = text.charCodeAt(pos);
          if (d === CH_SPACE || d === CH_TAB || d === CH_CR || d === CH_LF || d === CH_HASH) break;
          pos++;
        }
        const name = text.slice(tokenStart, pos);
        const found = entryIndex.get(name);
        if (found === undefined) {
          const failLineEnd = lineEnd(text, pos);
          if (/^[-+.]?[0-9]/.test(name)) {
            // A number where a frame number or bone name belongs (e.g. a negative frame number).
            throw new ScanFailure(
              fail(fileName, line, lineStart, tokenStart, 'bad-frame-number', `expected a frame number or a bone name, found '${tokenAt(text, tokenStart)}'`),
              false,
              failLineEnd,
            );
          }
          // A name cut short at the very end of the file is a truncated frame, not a stranger.
          const cutShort = entryNames.some((nm) => nm.length > name.length && nm.startsWith(name));
          throw new ScanFailure(unknownBones(text, tokenStart, lineStart, line, entryIndex, asf, fileName), cutShort, failLineEnd);
        }
        e = found;
        if (frame < 0) {
          throw new ScanFailure(fail(fileName, line, lineStart, tokenStart, 'bad-frame-number', `bone '${name}' comes before the first frame number`), false, lineEnd(text, pos));
        }
      }
      if (stamp[e] === frame) {
        throw new ScanFailure(
          fail(fileName, line, lineStart, tokenStart, 'duplicate-bone', `bone '${entryNames[e]}' appears twice in frame ${frameNumbers[frame]}`),
          false,
          lineEnd(text, pos),
        );
      }
      stamp[e] = frame;
      seenInFrame++;
      nextAfter[previous] = e;
      previous = e;

      const count = entryDofs[e]!;
      const base = entryOffset[e]!;
      for (let k = 0; k < count; k++) {
        while (pos < n) {
          c = text.charCodeAt(pos);
          if (c !== CH_SPACE && c !== CH_TAB && c !== CH_CR) break;
          pos++;
        }
        if (pos >= n || c === CH_LF || c === CH_HASH) {
          throw new ScanFailure(
            fail(fileName, line, lineStart, tokenStart, 'value-count', `bone '${entryNames[e]}' has ${count} dofs but ${k} value${k === 1 ? '' : 's'}`),
            true,
            lineEnd(text, pos),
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
        // charCodeAt past the end is NaN, hence the d !== d test for "end of text".
        if (digits > 0 && digits <= 15 && (d === CH_SPACE || d === CH_TAB || d === CH_CR || d === CH_LF || d === CH_HASH || d !== d)) {
          v = fraction === 0 ? mantissa : mantissa / POW10[fraction]!;
          if (negative) v = -v;
        } else {
          v = scanNumber(text, pos);
          if (scanned.status !== SCAN_OK) {
            throw new ScanFailure(numberError(fileName, line, lineStart, text, pos, scanned.status, entryNames[e]!, k), true, lineEnd(text, pos));
          }
          p = scanned.end;
        }
        const scaled = v * channelScale[base + k]!;
        if (scaled > FLOAT32_MAX || scaled < -FLOAT32_MAX) {
          throw new ScanFailure(
            fail(fileName, line, lineStart, pos, 'bad-number', `value ${k + 1} of bone '${entryNames[e]}' (${text.slice(pos, p)}) is too large for motion data`),
            false,
            lineEnd(text, pos),
          );
        }
        data[row + base + k] = scaled;
        pos = p;
      }
      while (pos < n) {
        c = text.charCodeAt(pos);
        if (c !== CH_SPACE && c !== CH_TAB && c !== CH_CR) break;
        pos++;
      }
      if (pos < n && c !== CH_LF && c !== CH_HASH) {
        const extra = countValues(text, pos);
        throw new ScanFailure(
          extra > 0
            ? fail(fileName, line, lineStart, tokenStart, 'value-count', `bone '${entryNames[e]}' has ${count} dofs but ${count + extra} values`)
            : fail(fileName, line, lineStart, pos, 'unexpected-token', `unexpected '${tokenAt(text, pos)}' after the values of bone '${entryNames[e]}'`),
          false,
          lineEnd(text, pos),
        );
      }
    }
    // End of text: a last frame with fewer bones than the one before was cut off.
    if (frame > 0 && seenInFrame < seenInPrevFrame) {
      truncatedAt = frameLines[frame]!;
      truncationReason = `has ${seenInFrame} of ${seenInPrevFrame} bones`;
      frame--;
    } else if (frame >= 0) {
      fillMissing(data, row, frame, channelCount, groupCount, stamp, entryOffset, entryDofs, missingCount, missingFirst);
    }
  } catch (failure) {
    if (!(failure instanceof ScanFailure)) throw failure;
    if (!failure.truncatable || frame < 0 || !onlyCommentsFrom(text, failure.lineEnd)) throw failure.error;
    truncatedAt = frameLines[frame]!;
    truncationReason = failure.error.code === 'unknown-bone'
      ? 'ends in a partial bone name'
      : `is cut off (${failure.error.detail})`;
    frame--;
  }

  const frameCount = frame + 1;
  if (truncatedAt >= 0) {
    warnings.push({
      file: fileName,
      line: truncatedAt,
      code: 'truncated-frame',
      message: `dropped the last frame (line ${truncatedAt}): it ${truncationReason}`,
    });
  }
  if (frameCount === 0) {
    throw new ParseError(fileName, truncatedAt >= 0 ? truncatedAt : line, 1, 'missing-frames', 'the file has no complete frame');
  }
  for (let g = 0; g < groupCount; g++) {
    // A bone missing only from the dropped frame was not missing from any kept one.
    if (missingCount[g] === 0 || missingFirst[g]! >= frameCount) continue;
    const first = missingFirst[g]!;
    warnings.push({
      file: fileName,
      line: frameLines[first]!,
      code: 'missing-bone',
      message:
        `bone '${entryNames[g]}' is missing from ${missingCount[g]} frame${missingCount[g] === 1 ? '' : 's'} ` +
        `(first: frame ${frameNumbers[first]}, line ${frameLines[first]}); it keeps its previous values` +
        (first === 0 ? ' (the rest pose in the first frame)' : ''),
    });
  }
  return {
    fileName,
    frameCount,
    channelCount,
    data: capacity === frameCount ? data : data.slice(0, frameCount * channelCount),
    frameNumbers: capacity === frameCount ? frameNumbers : frameNumbers.slice(0, frameCount),
    layout,
    frameRate,
    warnings,
  };
}

/** Bones absent from frame `frame` carry the previous frame's values (zeros, the rest pose, in frame 0). */
function fillMissing(
  data: Float32Array,
  row: number,
  frame: number,
  channelCount: number,
  groupCount: number,
  stamp: Int32Array,
  entryOffset: Int32Array,
  entryDofs: Int32Array,
  missingCount: Int32Array,
  missingFirst: Int32Array,
): void {
  for (let g = 0; g < groupCount; g++) {
    if (stamp[g] === frame) continue;
    if (frame > 0) {
      const o = entryOffset[g]!;
      data.copyWithin(row + o, row - channelCount + o, row - channelCount + o + entryDofs[g]!);
    }
    if (missingCount[g]++ === 0) missingFirst[g] = frame;
  }
}

function fail(file: string, line: number, lineStart: number, at: number, code: ParseErrorCode, detail: string): ParseError {
  return new ParseError(file, line, at - lineStart + 1, code, detail);
}

/** Offset of the line feed ending the line that contains `p` (or the text length). */
function lineEnd(text: string, p: number): number {
  const e = text.indexOf('\n', p);
  return e < 0 ? text.length : e;
}

/** The whitespace-delimited token at `pos` (for messages). */
function tokenAt(text: string, pos: number): string {
  let end = pos;
  while (end < text.length && !isBlank(text.charCodeAt(end)) && text.charCodeAt(end) !== CH_LF) end++;
  const tok = text.slice(pos, end);
  return tok.length > 40 ? `${tok.slice(0, 40)}...` : tok;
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
    while (pos < n && (text.charCodeAt(pos) === CH_SPACE || text.charCodeAt(pos) === CH_TAB || text.charCodeAt(pos) === CH_CR)) pos++;
    if (pos >= n || text.charCodeAt(pos) === CH_LF || text.charCodeAt(pos) === CH_HASH) return count;
    scanNumber(text, pos);
    if (scanned.status !== SCAN_OK) return 0;
    count++;
    pos = scanned.end;
  }
}

function numberError(
  file: string,
  line: number,
  lineStart: number,
  text: string,
  pos: number,
  status: number,
  bone: string,
  k: number,
): ParseError {
  const tok = tokenAt(text, pos);
  const which = `value ${k + 1} of bone '${bone}'`;
  const error = (code: ParseErrorCode, detail: string, at: number): ParseError => fail(file, line, lineStart, at, code, detail);
  if (status === SCAN_OVERFLOW) return error('bad-number', `${which} (${tok}) is too large for a number`, pos);
  if (status === SCAN_NONE) {
    const lower = tok.toLowerCase().replace(/^[-+]/, '');
    if (lower.startsWith('nan') || lower.startsWith('inf')) return error('bad-number', `${which} is '${tok}', not a finite number`, pos);
    return error('expected-number', `expected ${which}, found '${tok}'`, pos);
  }
  if (status === SCAN_MALFORMED) {
    const lower = tok.toLowerCase().replace(/^[-+]/, '');
    if (lower.startsWith('nan') || lower.startsWith('inf')) return error('bad-number', `${which} is '${tok}', not a finite number`, pos);
  }
  return error('bad-number', `${which} is not a number: '${tok}'`, pos);
}

/**
 * Builds the error for bone names the skeleton lacks, naming every such bone in the file (scanning the
 * rest of it on this error path only) and where the first one is.
 */
function unknownBones(
  text: string,
  tokenStart: number,
  lineStart: number,
  line: number,
  known: Map<string, number>,
  asf: AsfData,
  fileName: string,
): ParseError {
  const strangers: string[] = [];
  const rest = text.slice(lineStart).split('\n');
  for (const l of rest) {
    const t = l.trim();
    if (t === '' || t[0] === '#' || t[0] === ':') continue;
    const name = t.split(/[\s#]/, 1)[0]!;
    if (/^[0-9]+$/.test(name) || known.has(name) || strangers.includes(name)) continue;
    strangers.push(name);
    if (strangers.length > 12) break;
  }
  const list = strangers.slice(0, 12).map((s) => `'${s}'`).join(', ') + (strangers.length > 12 ? ', ...' : '');
  const skel = `skeleton '${asf.name || asf.fileName}' (${asf.fileName})`;
  const detail = strangers.length === 1
    ? `bone ${list} is not in ${skel}`
    : `bones ${list} are not in ${skel}`;
  return new ParseError(fileName, line, tokenStart - lineStart + 1, 'unknown-bone', detail);
}
