// AMC parser: every shared clip, the recoveries (truncated last frame, missing bone), and each
// malformation with its error code and line.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';

import { describe, expect, it } from 'vitest';

import {
  type AsfData,
  isParseError,
  parseAmc,
  parseAsf,
  type ParseError,
  type ParseErrorCode,
} from '../../src/formats/index.ts';
import { fixturePath } from '../fixture-path.ts';
import { lineOf, replaceOnce } from './fixture-edits.ts';

const CMU = fixturePath('cmu');
const asf60 = parseAsf(readFileSync(join(CMU, '60', '60.asf'), 'utf8'), '60.asf');
// 60_01.amc is CRLF; edits below use \n and a few tests check CRLF on their own.
const raw = readFileSync(join(CMU, '60', '60_01.amc'), 'utf8');
const base = raw.replace(/\r\n/g, '\n');
const FIRST_LFEMUR = 'lfemur -5.27123 0.445746 -14.6181';

function parseError(text: string, asf: AsfData = asf60): ParseError {
  try {
    parseAmc(text, asf, 'bad.amc');
  } catch (e) {
    if (isParseError(e)) return e;
    throw new Error(`expected a ParseError, got ${String(e)}`, { cause: e });
  }
  throw new Error('expected a ParseError, but the text parsed');
}
function expectError(text: string, code: ParseErrorCode, line: number, detail?: RegExp, column?: number): ParseError {
  const e = parseError(text);
  expect(e.code, e.message).toBe(code);
  expect(e.line, e.message).toBe(line);
  expect(e.message.startsWith(`bad.amc, line ${line}: `)).toBe(true);
  if (detail) expect(e.detail).toMatch(detail);
  if (column !== undefined) expect(e.column, e.message).toBe(column);
  return e;
}
/** Frames counted independently: lines holding only an integer. */
const countFrames = (text: string): number => text.split(/\r?\n/).filter((l) => /^\s*\d+\s*$/.test(l)).length;

describe('parseAmc on every shared clip', () => {
  for (const d of readdirSync(CMU).filter((x) => !x.includes('.'))) {
    const files = readdirSync(join(CMU, d));
    const asfFile = files.find((f) => f.endsWith('.asf'))!;
    const asf = parseAsf(readFileSync(join(CMU, d, asfFile), 'utf8'), asfFile);
    for (const f of files.filter((x) => x.endsWith('.amc'))) {
      it(`${d}/${f}`, () => {
        const text = readFileSync(join(CMU, d, f), 'utf8');
        const m = parseAmc(text, asf, f);
        expect(m.frameCount).toBe(countFrames(text));
        expect(m.channelCount).toBe(62);
        expect(m.data).toHaveLength(m.frameCount * 62);
        expect(m.warnings).toEqual([]);
        expect(Array.from(m.frameNumbers.subarray(0, 3))).toEqual([1, 2, 3]);
        expect(m.frameNumbers[m.frameCount - 1]).toBe(m.frameCount);
        for (let k = 0; k < m.data.length; k++) if (!Number.isFinite(m.data[k])) throw new Error(`non-finite at ${k}`);
      });
    }
  }

  it('lays out channels root first, then bones with dofs in ASF order', () => {
    const m = parseAmc(base, asf60, '60_01.amc');
    expect(m.layout[0]).toEqual({ bone: 'root', boneIndex: -1, dof: ['tx', 'ty', 'tz', 'rx', 'ry', 'rz'], offset: 0 });
    expect(m.layout[1]).toEqual({ bone: 'lfemur', boneIndex: 1, dof: ['rx', 'ry', 'rz'], offset: 6 });
    expect(m.layout.map((g) => g.bone)).not.toContain('lhipjoint');
    expect(m.layout.at(-1)!.offset + m.layout.at(-1)!.dof.length).toBe(m.channelCount);
    expect(m.frameRate).toBe(120);
    expect(m.fileName).toBe('60_01.amc');
  });

  it('stores translations in file units and rotations in radians', () => {
    const m = parseAmc(base, asf60);
    // Frame 1: root -12.5512 17.49 -0.592794 -95.4829 86.4703 -103.168
    expect(m.data[0]).toBeCloseTo(-12.5512, 4);
    expect(m.data[2]).toBeCloseTo(-0.592794, 6);
    expect(m.data[3]).toBeCloseTo((-95.4829 * Math.PI) / 180, 6);
    const lfemur = m.layout.find((g) => g.bone === 'lfemur')!;
    expect(m.data[lfemur.offset + 2]).toBeCloseTo((-14.6181 * Math.PI) / 180, 6);
    // :RADIANS keeps values as written.
    const rad = parseAmc(base.replace(':DEGREES', ':RADIANS'), asf60);
    expect(rad.data[3]).toBeCloseTo(-95.4829, 3);
    expect(rad.data[0]).toBe(m.data[0]);
  });

  it('the same take with CRLF and LF line endings gives identical data', () => {
    const asf02 = parseAsf(readFileSync(join(CMU, '02', '02.asf'), 'utf8'));
    const lf = readFileSync(join(CMU, '02', '02_01.amc'), 'utf8');
    const crlf = readFileSync(join(CMU, '02', '02_01__v2.amc'), 'utf8');
    expect(lf).not.toContain('\r');
    expect(crlf).toContain('\r\n');
    expect(parseAmc(crlf, asf02).data).toEqual(parseAmc(lf, asf02).data);
  });

  it('tolerates tabs, blank lines, comments, a missing header and no final newline', () => {
    const clean = parseAmc(base, asf60);
    const messy = base
      .replace(/ /g, '\t')
      .replace(/\n(\d+)\n/g, '\n\n# frame $1\n$1   # frame number\n\n')
      .trimEnd();
    expect(parseAmc(messy, asf60).data).toEqual(clean.data);
    expect(parseAmc(`\ufeff${base}`, asf60).data).toEqual(clean.data);
    const headerless = base.slice(base.indexOf('\n1\n') + 1);
    expect(parseAmc(headerless, asf60).data).toEqual(clean.data);
  });

  it('takes the frame rate from options (Acclaim files do not store it)', () => {
    expect(parseAmc(base, asf60, 'x.amc', { frameRate: 60 }).frameRate).toBe(60);
    expect(() => parseAmc(base, asf60, 'x.amc', { frameRate: 0 })).toThrow(RangeError);
  });

  it('without :DEGREES or :RADIANS follows the ASF angle unit', () => {
    const radAsf: AsfData = { ...asf60, units: { ...asf60.units, angle: 'rad' } };
    const noKeyword = base.replace(':DEGREES\n', '');
    expect(parseAmc(noKeyword, radAsf).data[3]).toBeCloseTo(-95.4829, 3);
    expect(parseAmc(noKeyword, asf60).data[3]).toBeCloseTo((-95.4829 * Math.PI) / 180, 6);
  });
});

describe('parseAmc recoveries (with warnings)', () => {
  const full = parseAmc(base, asf60);
  const lastFrameLine = lineOf(base, '\n2242\n') + 1;

  it('drops a last frame cut off mid-line', () => {
    const cut = base.slice(0, base.length - 30);
    const m = parseAmc(cut, asf60, 'cut.amc');
    expect(m.frameCount).toBe(2241);
    expect(m.data).toEqual(full.data.subarray(0, 2241 * 62));
    expect(m.warnings).toHaveLength(1);
    expect(m.warnings[0]).toMatchObject({ file: 'cut.amc', line: lastFrameLine, code: 'truncated-frame' });
    expect(m.warnings[0].message).toMatch(/dropped the last frame/);
  });

  it('drops a last frame cut after its frame number, mid-name or with bones missing', () => {
    for (const cut of [base.indexOf('\n2242\n') + 6, base.length - 15, base.lastIndexOf('\nlfemur')]) {
      const m = parseAmc(base.slice(0, cut), asf60);
      expect(m.frameCount).toBe(2241);
      expect(m.warnings.map((w) => w.code)).toEqual(['truncated-frame']);
    }
  });

  it('keeps a bone missing from a frame at its previous values', () => {
    const frame2 = base.indexOf('\n2\n');
    const line = base.indexOf('\nlfemur', frame2);
    const end = base.indexOf('\n', line + 1);
    const text = base.slice(0, line) + base.slice(end);
    const m = parseAmc(text, asf60, 'gap.amc');
    expect(m.frameCount).toBe(2242);
    const g = m.layout.find((x) => x.bone === 'lfemur')!;
    expect(Array.from(m.data.subarray(62 + g.offset, 62 + g.offset + 3))).toEqual(
      Array.from(full.data.subarray(g.offset, g.offset + 3)),
    );
    // Other bones of that frame are untouched.
    expect(m.data.subarray(62, 62 + g.offset)).toEqual(full.data.subarray(62, 62 + g.offset));
    expect(m.warnings).toHaveLength(1);
    expect(m.warnings[0]).toMatchObject({ code: 'missing-bone', line: lineOf(text, '\n2\n') + 1 });
    expect(m.warnings[0].message).toMatch(/'lfemur' is missing from 1 frame .*frame 2/);
  });

  it('a bone missing from the first frame takes the rest pose (zeros)', () => {
    const text = replaceOnce(base, `${FIRST_LFEMUR}\n`, '');
    const m = parseAmc(text, asf60);
    const g = m.layout.find((x) => x.bone === 'lfemur')!;
    expect(Array.from(m.data.subarray(g.offset, g.offset + 3))).toEqual([0, 0, 0]);
    expect(m.warnings[0].message).toMatch(/rest pose/);
  });

  it('accepts a dof-less bone written with no values', () => {
    const m = parseAmc(replaceOnce(base, `${FIRST_LFEMUR}\n`, `${FIRST_LFEMUR}\nlhipjoint\n`), asf60);
    expect(m.data).toEqual(full.data);
  });
});

describe('parseAmc malformations', () => {
  const L = lineOf(base, FIRST_LFEMUR);

  it('empty-file, missing-frames, not-amc', () => {
    expectError('', 'empty-file', 1);
    expectError('#!OML:ASF x\n:FULLY-SPECIFIED\n:DEGREES\n', 'missing-frames', 4);
    expectError(readFileSync(join(CMU, '60', '60.asf'), 'utf8'), 'not-amc', 3, /ASF skeleton/);
    expectError(readFileSync(join(CMU, '131', '131_01.bvh'), 'utf8').slice(0, 3000), 'not-amc', 1, /BVH/);
    expectError('hello\n', 'not-amc', 1, /'hello'/);
    // Only a frame number and a cut-off bone: no complete frame.
    expect(parseError('1\nroot 1 2').code).toBe('missing-frames');
  });

  it('value-count: "bone \'lfemur\' has 3 dofs but 2 values"', () => {
    const e = expectError(
      replaceOnce(base, FIRST_LFEMUR, 'lfemur -5.27123 0.445746'),
      'value-count',
      L,
      /^bone 'lfemur' has 3 dofs but 2 values$/,
      1,
    );
    expect(e.message).toBe(`bad.amc, line ${L}: bone 'lfemur' has 3 dofs but 2 values`);
    expectError(replaceOnce(base, FIRST_LFEMUR, `${FIRST_LFEMUR} 7 8`), 'value-count', L, /3 dofs but 5 values/);
    expectError(replaceOnce(base, FIRST_LFEMUR, 'lfemur'), 'value-count', L, /3 dofs but 0 values/);
    expectError(
      replaceOnce(base, FIRST_LFEMUR, `${FIRST_LFEMUR}\nlhipjoint 1`),
      'value-count',
      L + 1,
      /0 dofs but 1 values/,
    );
    expectError(
      replaceOnce(base, FIRST_LFEMUR, 'lfemur -5.27123 # 0.445746 -14.6181'),
      'value-count',
      L,
      /3 dofs but 1 value$/,
    );
  });

  it('bad-number: NaN, Infinity, overflow, garbage (never stored as NaN)', () => {
    const col = 'lfemur -5.27123 '.length + 1;
    expectError(
      replaceOnce(base, FIRST_LFEMUR, 'lfemur -5.27123 NaN -14.6181'),
      'bad-number',
      L,
      /'NaN', not a finite number/,
      col,
    );
    expectError(
      replaceOnce(base, FIRST_LFEMUR, 'lfemur -5.27123 Infinity -14.6181'),
      'bad-number',
      L,
      /not a finite number/,
      col,
    );
    expectError(
      replaceOnce(base, FIRST_LFEMUR, 'lfemur -5.27123 -inf -14.6181'),
      'bad-number',
      L,
      /not a finite number/,
      col,
    );
    expectError(replaceOnce(base, FIRST_LFEMUR, 'lfemur -5.27123 1e400 -14.6181'), 'bad-number', L, /too large/, col);
    expectError(
      replaceOnce(base, FIRST_LFEMUR, 'lfemur -5.27123 0.4x5746 -14.6181'),
      'bad-number',
      L,
      /'0.4x5746'/,
      col,
    );
    expectError(replaceOnce(base, FIRST_LFEMUR, 'lfemur -5.27123 1.2.3 -14.6181'), 'bad-number', L, undefined, col);
    expectError(replaceOnce(base, FIRST_LFEMUR, 'lfemur -5.27123 5e -14.6181'), 'bad-number', L, undefined, col);
    // Finite in float64 but Infinity once stored as float32: refused too.
    const root = base.split('\n')[lineOf(base, 'root -12.5512') - 1];
    expectError(
      replaceOnce(base, root, root.replace('-12.5512', '1e39')),
      'bad-number',
      lineOf(base, 'root -12.5512'),
      /too large for motion data/,
      6,
    );
    expectError(replaceOnce(base, FIRST_LFEMUR, 'lfemur -5.27123 abc -14.6181'), 'expected-number', L, /'abc'/, col);
  });

  it('unknown-bone names every bone the skeleton lacks', () => {
    const text = base.replace(/\nlfemur /g, '\nleftfemur ').replace(/\nltibia /g, '\nlknee ');
    const e = expectError(
      text,
      'unknown-bone',
      lineOf(text, 'leftfemur'),
      /bones 'leftfemur', 'lknee' are not in skeleton 'VICON' \(60\.asf\)/,
      1,
    );
    expect(e.detail).not.toMatch(/'rfemur'/);
  });

  it('duplicate-bone within a frame', () => {
    expectError(
      replaceOnce(base, FIRST_LFEMUR, `${FIRST_LFEMUR}\n${FIRST_LFEMUR}`),
      'duplicate-bone',
      L + 1,
      /'lfemur' appears twice in frame 1/,
    );
  });

  it('bad-frame-number: bone before any frame, extra text, not increasing, too large', () => {
    const firstFrame = lineOf(base, '\n1\n') + 1;
    expectError(
      replaceOnce(base, '\n1\n', '\n'),
      'bad-frame-number',
      firstFrame,
      /before the first bone line, found bone 'root'/,
    );
    expectError(replaceOnce(base, '\n1\n', '\n1 2\n'), 'bad-frame-number', firstFrame, /alone on its line/);
    expectError(
      replaceOnce(base, '\n2\n', '\n1\n'),
      'bad-frame-number',
      lineOf(base, '\n2\n') + 1,
      /frame number 1 does not follow frame 1/,
    );
    expectError(
      replaceOnce(base, '\n2\n', '\n99999999999\n'),
      'bad-frame-number',
      lineOf(base, '\n2\n') + 1,
      /too large/,
    );
    expectError(replaceOnce(base, '\n2\n', '\n-2\n'), 'bad-frame-number', lineOf(base, '\n2\n') + 1, /found '-2'/);
    expectError(replaceOnce(base, '\n2\n', '\n2.5\n'), 'bad-frame-number', lineOf(base, '\n2\n') + 1, /found '2.5'/);
  });

  it('unexpected-token: header keyword after frames, junk after a keyword, angle unit twice', () => {
    expectError(
      replaceOnce(base, '\n2\n', '\n:DEGREES\n2\n'),
      'unexpected-token',
      lineOf(base, '\n2\n') + 1,
      /after the first frame/,
    );
    expectError(
      replaceOnce(base, ':DEGREES', ':DEGREES please'),
      'unexpected-token',
      lineOf(base, ':DEGREES'),
      /'please'/,
    );
    expectError(
      replaceOnce(base, ':DEGREES', ':DEGREES\n:RADIANS'),
      'unexpected-token',
      lineOf(base, ':DEGREES') + 1,
      /twice/,
    );
  });

  it('an unknown header keyword is a warning, not an error', () => {
    const m = parseAmc(replaceOnce(base, ':DEGREES', ':DEGREES\n:FORCE-ALL-JOINTS-BE-3DOF'), asf60);
    expect(m.warnings).toMatchObject([{ code: 'unknown-keyword', line: lineOf(base, ':DEGREES') + 1 }]);
  });

  it('reports CRLF files with correct line and column', () => {
    const text = replaceOnce(raw, FIRST_LFEMUR, 'lfemur -5.27123 NaN -14.6181');
    const e = parseError(text);
    expect(e.line).toBe(L);
    expect(e.column).toBe('lfemur -5.27123 '.length + 1);
  });
});
