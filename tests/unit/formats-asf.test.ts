// ASF parser: every CMU skeleton, the Acclaim features CMU never uses, and each malformation with
// its error code and line.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';

import { describe, expect, it } from 'vitest';

import { isParseError, parseAsf, type ParseError, type ParseErrorCode } from '../../src/formats/index.ts';
import { fixturePath } from '../fixture-path.ts';
import { lineOf, replaceOnce } from './fixture-edits.ts';

const CMU = fixturePath('cmu');
// CMU writes CRLF; the edits below are written with \n (CRLF itself is tested separately).
const raw = readFileSync(join(CMU, '60', '60.asf'), 'utf8');
const base = raw.replace(/\r\n/g, '\n');

function parseError(text: string, file = 'bad.asf'): ParseError {
  try {
    parseAsf(text, file);
  } catch (e) {
    if (isParseError(e)) return e;
    throw new Error(`expected a ParseError, got ${String(e)}`, { cause: e });
  }
  throw new Error('expected a ParseError, but the text parsed');
}
function expectError(text: string, code: ParseErrorCode, line: number, message?: RegExp): ParseError {
  const e = parseError(text);
  expect(e.code, e.message).toBe(code);
  expect(e.line, e.message).toBe(line);
  expect(e.file).toBe('bad.asf');
  expect(e.column).toBeGreaterThanOrEqual(1);
  expect(e.message.startsWith(`bad.asf, line ${line}: `)).toBe(true);
  if (message) expect(e.detail).toMatch(message);
  return e;
}

describe('parseAsf on CMU skeletons', () => {
  const dirs = readdirSync(CMU).filter((d) => !d.includes('.'));
  for (const d of dirs) {
    const file = readdirSync(join(CMU, d)).find((f) => f.endsWith('.asf'))!;
    it(`${d}/${file}`, () => {
      const asf = parseAsf(readFileSync(join(CMU, d, file), 'utf8'), file);
      expect(asf.fileName).toBe(file);
      expect(asf.version).toBe('1.10');
      expect(asf.name).toBe('VICON');
      expect(asf.units).toEqual({ mass: 1, length: 0.45, angle: 'deg' });
      expect(asf.root.order).toEqual(['tx', 'ty', 'tz', 'rx', 'ry', 'rz']);
      expect(asf.root.axis).toBe('XYZ');
      expect(asf.bones).toHaveLength(30);
      expect(asf.warnings).toEqual([]);
      expect(asf.bones.map((b) => b.id)).toEqual(asf.bones.map((_, i) => i + 1));
      for (const b of asf.bones) {
        expect(Math.hypot(...b.direction)).toBeCloseTo(1, 4);
        expect(b.limits.length === 0 || b.limits.length === b.dof.length).toBe(true);
        expect(b.parent).not.toBe('');
      }
    });
  }

  it('reads 60.asf field by field (degrees converted to radians)', () => {
    const asf = parseAsf(base, '60.asf');
    const lfemur = asf.bones.find((b) => b.name === 'lfemur')!;
    expect(lfemur).toMatchObject({
      id: 2,
      direction: [0.34202, -0.939693, 0],
      length: 7.31159,
      axisOrder: 'XYZ',
      dof: ['rx', 'ry', 'rz'],
      parent: 'lhipjoint',
    });
    expect(lfemur.axis[2]).toBeCloseTo((20 * Math.PI) / 180, 12);
    expect(lfemur.limits[0][0]).toBeCloseTo((-160 * Math.PI) / 180, 12);
    expect(lfemur.line).toBe(lineOf(base, 'name lfemur') - 2);
    expect(asf.bones.find((b) => b.name === 'lhipjoint')!.parent).toBe('root');
    expect(asf.bones.find((b) => b.name === 'lthumb')!.parent).toBe('lwrist');
    expect(asf.documentation).toContain('VICON BodyBuilder');
  });

  it('tolerates CRLF, tabs, blank lines, comments and no final newline', () => {
    expect(raw).toContain('\r\n');
    const messy = base
      .replace(/\r?\n/g, '\r\n\r\n')
      .replace(/ {2,}/g, '\t')
      .replace(/:bonedata/, ':bonedata # the bones')
      .trimEnd();
    const a = parseAsf(messy);
    const b = parseAsf(base);
    expect(a.bones).toEqual(
      b.bones.map((bone) => ({ ...bone, line: a.bones.find((x) => x.name === bone.name)!.line })),
    );
    expect(a.root).toEqual(b.root);
  });

  it('accepts bone fields in any order, other axis tokens, dof orders, radians and translation dofs', () => {
    const text = [
      ':version 1.10',
      ':name test',
      ':units',
      '  mass 1.0',
      '  length 1.0',
      '  angle rad',
      ':root',
      '  orientation 0 0 0',
      '  position 0 0 0',
      '  axis YZX',
      '  order RY TX TZ RZ RX TY',
      ':bonedata',
      '  begin',
      '    dof rz rx ry tx ty tz l',
      '    axis 0.5 0 0 ZYX',
      '    length 2',
      '    direction 0 1 0',
      '    name a',
      '  end',
      '  begin',
      '    name b',
      '    direction 1 0 0',
      '    length 1',
      '    axis 0 0 1 YXZ',
      '  end',
      ':hierarchy',
      '  begin',
      '    root a',
      '    a b',
      '  end',
    ].join('\n');
    const asf = parseAsf(text);
    expect(asf.root.order).toEqual(['ry', 'tx', 'tz', 'rz', 'rx', 'ty']);
    expect(asf.root.axis).toBe('YZX');
    expect(asf.bones[0]).toMatchObject({
      name: 'a',
      dof: ['rz', 'rx', 'ry', 'tx', 'ty', 'tz', 'l'],
      axis: [0.5, 0, 0],
      axisOrder: 'ZYX',
      id: 1,
    });
    expect(asf.bones[1]).toMatchObject({ name: 'b', dof: [], axisOrder: 'YXZ', parent: 'a', id: 2 });
  });

  it('skips a byte-order mark', () => {
    expect(parseAsf(`\ufeff${base}`).bones).toHaveLength(30);
  });

  it('ignores :skin and other named units', () => {
    const text = base.replace(':units', ':skin model.obj\n:units\n  time 1.0');
    expect(parseAsf(text).bones).toHaveLength(30);
  });
});

describe('parseAsf malformations', () => {
  it('empty-file', () => {
    expectError('', 'empty-file', 1);
    expectError('# only a comment\n\n', 'empty-file', 1);
  });

  it('not-asf: an AMC or BVH handed over as a skeleton', () => {
    const amc = readFileSync(join(CMU, '60', '60_01.amc'), 'utf8').slice(0, 2000);
    expectError(amc, 'not-asf', 2, /AMC motion/);
    const bvh = readFileSync(join(CMU, '131', '131_01.bvh'), 'utf8').slice(0, 2000);
    expectError(bvh, 'not-asf', 1, /BVH/);
    expectError('hello world', 'not-asf', 1);
  });

  it('unknown-section and a repeated section', () => {
    expectError(
      replaceOnce(base, ':documentation', ':docs'),
      'unknown-section',
      lineOf(base, ':documentation'),
      /':docs'/,
    );
    expectError(base + '\n:name again', 'unexpected-token', base.split('\n').length + 1, /twice/);
  });

  it('bad-units', () => {
    expectError(replaceOnce(base, 'angle deg', 'angle grad'), 'bad-units', lineOf(base, 'angle deg'), /'grad'/);
    expectError(replaceOnce(base, 'length 0.45', 'length 0'), 'bad-units', lineOf(base, 'length 0.45'));
    expectError(replaceOnce(base, 'length 0.45', 'length -2'), 'bad-units', lineOf(base, 'length 0.45'));
  });

  it('expected-number and bad-number (never a NaN or Infinity)', () => {
    const dir = 'direction 0.34202 -0.939693 0  ';
    const line = lineOf(base, dir);
    const e = expectError(
      replaceOnce(base, dir, 'direction a -0.939693 0'),
      'expected-number',
      line,
      /direction x.*'a'/,
    );
    expect(e.column).toBe(base.split('\n')[line - 1].indexOf('direction') + 'direction '.length + 1);
    expectError(replaceOnce(base, dir, 'direction 0 NaN 0'), 'bad-number', line, /'NaN', not a finite number/);
    expectError(replaceOnce(base, dir, 'direction 0 Infinity 0'), 'bad-number', line, /not a finite number/);
    expectError(replaceOnce(base, dir, 'direction 0 -inf 0'), 'bad-number', line);
    expectError(replaceOnce(base, dir, 'direction 0 1.2.3 0'), 'bad-number', line, /'1.2.3'/);
    expectError(
      replaceOnce(base, 'length 7.31159', 'length 1e999'),
      'bad-number',
      lineOf(base, 'length 7.31159'),
      /too large/,
    );
    expectError(
      replaceOnce(base, 'length 7.31159', 'length -1'),
      'bad-number',
      lineOf(base, 'length 7.31159'),
      /negative/,
    );
    expectError(replaceOnce(base, '(-160.0 20.0)', '(-160.0 x)'), 'expected-number', lineOf(base, '(-160.0 20.0)'));
  });

  it('value-count: too few numbers on a line, limits that do not match the dofs', () => {
    const dir = 'direction 0.34202 -0.939693 0  ';
    expectError(replaceOnce(base, dir, 'direction 0.34202 -0.939693'), 'value-count', lineOf(base, dir), /direction z/);
    const limits = '    limits (-10.0 170.0)\n';
    expectError(
      replaceOnce(base, limits, '    limits (-10.0 170.0) (0 1)\n'),
      'value-count',
      lineOf(base, limits),
      /1 dofs but 2 limit pairs/,
    );
  });

  it('bad-axis-order', () => {
    expectError(
      replaceOnce(base, 'axis 0 0 20  XYZ', 'axis 0 0 20  XXY'),
      'bad-axis-order',
      lineOf(base, 'axis 0 0 20  XYZ'),
      /'XXY'/,
    );
    expectError(replaceOnce(base, '   axis XYZ', '   axis XY'), 'bad-axis-order', lineOf(base, '   axis XYZ'));
  });

  it('bad-dof', () => {
    const dof = '    dof rx ry rz\n    limits (-160.0 20.0)';
    expectError(
      replaceOnce(base, dof, '    dof rx rw rz\n    limits (-160.0 20.0)'),
      'bad-dof',
      lineOf(base, dof),
      /'rw'/,
    );
    expectError(
      replaceOnce(base, dof, '    dof rx rx rz\n    limits (-160.0 20.0)'),
      'bad-dof',
      lineOf(base, dof),
      /twice/,
    );
    expectError(
      replaceOnce(base, 'order TX TY TZ RX RY RZ', 'order TX TY TZ RX RY L'),
      'bad-dof',
      lineOf(base, 'order TX TY'),
    );
  });

  it('duplicate-bone: a name defined twice, a bone called root, two parents', () => {
    const e = expectError(
      replaceOnce(base, 'name rhipjoint', 'name lhipjoint'),
      'duplicate-bone',
      lineOf(base, 'name rhipjoint') - 2,
      /'lhipjoint' is defined twice/,
    );
    expect(e.detail).toContain(`line ${lineOf(base, 'name lhipjoint') - 2}`);
    expectError(replaceOnce(base, 'name rhipjoint', 'name root'), 'duplicate-bone', lineOf(base, 'name rhipjoint') - 2);
    expectError(
      replaceOnce(base, '    lhipjoint lfemur', '    lhipjoint lfemur ltibia'),
      'duplicate-bone',
      lineOf(base, '    lfemur ltibia'),
      /second parent/,
    );
  });

  it('unknown-parent and unknown-bone in :hierarchy', () => {
    expectError(
      replaceOnce(base, '    lhipjoint lfemur', '    lhip lfemur'),
      'unknown-parent',
      lineOf(base, '    lhipjoint lfemur'),
      /'lhip'/,
    );
    const e = expectError(
      replaceOnce(base, '    lhipjoint lfemur', '    lhipjoint lfemur lknee'),
      'unknown-bone',
      lineOf(base, '    lhipjoint lfemur'),
      /'lknee'/,
    );
    expect(e.column).toBe('    lhipjoint lfemur '.length + 1);
  });

  it('missing-field', () => {
    expectError(
      replaceOnce(base, '     name lfemur\n', ''),
      'missing-field',
      lineOf(base, 'name lfemur') - 2,
      /no 'name'/,
    );
    expectError(
      replaceOnce(base, '     length 7.31159  \n', ''),
      'missing-field',
      lineOf(base, 'name lfemur') - 2,
      /'lfemur' has no 'length'/,
    );
    expectError(
      replaceOnce(base, '     axis 0 0 20  XYZ\n', ''),
      'missing-field',
      lineOf(base, 'name lfemur') - 2,
      /no 'axis'/,
    );
    expectError(
      replaceOnce(base, '     direction 0.34202 -0.939693 0  \n', ''),
      'missing-field',
      lineOf(base, 'name lfemur') - 2,
      /no 'direction'/,
    );
    expectError(replaceOnce(base, '   order TX TY TZ RX RY RZ\n', ''), 'missing-field', lineOf(base, ':root'), /order/);
    const noHierarchy = base.slice(0, base.indexOf(':hierarchy'));
    expectError(noHierarchy, 'missing-field', noHierarchy.trimEnd().split('\n').length, /:hierarchy/);
    const orphan = replaceOnce(base, '    lfoot ltoes\n', '');
    expectError(orphan, 'missing-field', lineOf(orphan, ':hierarchy'), /'ltoes' has no parent/);
    const noRoot = base.replace(/:root[\s\S]*?(?=:bonedata)/, '');
    expect(parseError(noRoot).code).toBe('missing-field');
  });

  it('hierarchy-cycle', () => {
    const cyclic = replaceOnce(
      replaceOnce(base, '    lhipjoint lfemur\n', '    ltoes lfemur\n'),
      '    root lhipjoint rhipjoint lowerback',
      '    root rhipjoint lowerback\n    lfemur lhipjoint',
    );
    const e = parseError(cyclic);
    expect(e.code).toBe('hierarchy-cycle');
    expect(e.detail).toMatch(/lfemur -> ltoes -> lfoot -> ltibia -> lfemur/);
    expectError(
      replaceOnce(base, '    lhipjoint lfemur', '    lfemur lfemur'),
      'hierarchy-cycle',
      lineOf(base, '    lhipjoint lfemur'),
      /own child/,
    );
  });

  it('unexpected-token: unknown field, missing end, text after a field', () => {
    expectError(
      replaceOnce(base, '     length 7.31159  ', '     lenght 7.31159'),
      'unexpected-token',
      lineOf(base, 'length 7.31159'),
      /'lenght'/,
    );
    expectError(
      replaceOnce(base, '     length 7.31159  ', '     length 7.31159 cm'),
      'unexpected-token',
      lineOf(base, 'length 7.31159'),
      /'cm'/,
    );
    const noEnd = base.replace(/(dof rx\n {4}limits \(-10\.0 170\.0\)\n) {2}end\n/, '$1');
    expect(noEnd).not.toBe(base);
    expectError(
      noEnd,
      'unexpected-token',
      lineOf(noEnd, 'dof rx\n    limits (-10.0 170.0)') + 2,
      /no 'end' before 'begin'/,
    );
    expectError(
      replaceOnce(base, ':hierarchy\n  begin', ':hierarchy\n  begin x'),
      'unexpected-token',
      lineOf(base, ':hierarchy') + 1,
    );
  });

  it('never throws anything but ParseError for truncations of a real file', () => {
    for (let cut = 0; cut < base.length; cut += 97) {
      try {
        parseAsf(base.slice(0, cut));
      } catch (e) {
        expect(isParseError(e), String(e)).toBe(true);
      }
    }
  });
});
