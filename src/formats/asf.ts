// Acclaim ASF (skeleton) parser.
//
// Follows the Acclaim definition, not only the subset CMU writes: sections :version, :name, :units,
// :documentation, :root, :bonedata, :hierarchy (and :skin, which is recorded nowhere and ignored);
// bone fields in any order; any axis-order token; dof lists in any order with translations and `l`;
// degrees or radians. CRLF, tabs, blank lines, `#` comments and a missing final newline are fine.
// Anything else that is wrong throws a ParseError naming the line and column.
//
// An ASF is a few kilobytes, so this parser tokenizes line by line; the AMC scanner is the hot path.

import { ParseError, type ParseErrorCode } from './errors.ts';
import { excerpt, MAX_BONES, MAX_SKELETON_CHARS, MAX_WORD_CHARS } from './limits.ts';
import { BOM, prepareText, SCAN_OK, SCAN_OVERFLOW, scanned, scanNumber } from './scan.ts';
import type { AsfBone, AsfData, AsfRoot, AsfUnits, AxisOrder, Dof, ParseWarning, Vec3 } from './types.ts';

const AXIS_ORDERS: readonly AxisOrder[] = ['XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX'];
const DOFS: readonly Dof[] = ['rx', 'ry', 'rz', 'tx', 'ty', 'tz', 'l'];
const DEG = Math.PI / 180;

/** One non-empty line, split into tokens; `(` and `)` are tokens of their own (for `limits`). */
interface Line {
  no: number;
  tokens: string[];
  /** 1-based column of each token. */
  cols: number[];
  /** The line's text without its comment and line ending (for :documentation). */
  text: string;
}

function tokenize(text: string, fileName: string): Line[] {
  const lines: Line[] = [];
  const n = text.length;
  let pos = n > 0 && text.charCodeAt(0) === BOM ? 1 : 0;
  let no = 0;
  while (pos <= n) {
    no++;
    let end = text.indexOf('\n', pos);
    if (end < 0) end = n;
    const tokens: string[] = [];
    const cols: number[] = [];
    let i = pos;
    let contentEnd = pos;
    while (i < end) {
      const c = text.charCodeAt(i);
      if (c === 35 /* # */) break;
      if (c === 32 || c === 9 || c === 13 || c === 11 || c === 12) {
        i++;
        continue;
      }
      if (c === 40 || c === 41) {
        tokens.push(c === 40 ? '(' : ')');
        cols.push(i - pos + 1);
        i++;
        contentEnd = i;
        continue;
      }
      const s = i;
      while (i < end) {
        const d = text.charCodeAt(i);
        if (d === 32 || d === 9 || d === 13 || d === 11 || d === 12 || d === 35 || d === 40 || d === 41) break;
        i++;
      }
      if (i - s > MAX_WORD_CHARS) {
        throw new ParseError(
          fileName,
          no,
          s - pos + 1,
          'too-large',
          `a word of ${i - s} characters ('${excerpt(text.slice(s, i))}'), longer than the limit of ${MAX_WORD_CHARS}`,
        );
      }
      tokens.push(text.slice(s, i));
      cols.push(s - pos + 1);
      contentEnd = i;
    }
    if (tokens.length > 0) lines.push({ no, tokens, cols, text: text.slice(pos, contentEnd).trim() });
    pos = end + 1;
  }
  return lines;
}

/** Reads tokens in order across lines, so a field's values may continue on the next line. */
class Cursor {
  li = 0;
  ti = 0;
  /** When non-zero, word() and number() must find their token on this line (one field per line). */
  field = 0;
  constructor(
    readonly lines: Line[],
    readonly file: string,
  ) {}

  get line(): Line | undefined {
    return this.lines[this.li];
  }
  atLineStart(): boolean {
    return this.ti === 0;
  }
  /** Moves to the start of the next line (dropping the rest of this one). */
  nextLine(): void {
    this.li++;
    this.ti = 0;
  }
  /** The current token, or undefined at the end of the file. */
  peek(): string | undefined {
    const l = this.lines[this.li];
    return l ? l.tokens[this.ti] : undefined;
  }
  restOfLineEmpty(): boolean {
    const l = this.lines[this.li];
    return !l || this.ti >= l.tokens.length;
  }
  advance(): void {
    const l = this.lines[this.li];
    if (!l) return;
    this.ti++;
    if (this.ti >= l.tokens.length) this.nextLine();
  }
  /** Where the current token is (or the end of the last line, at EOF). */
  here(): [number, number] {
    const l = this.lines[this.li];
    if (l) return [l.no, l.cols[this.ti] ?? 1];
    const last = this.lines[this.lines.length - 1];
    return last
      ? [last.no, (last.cols[last.cols.length - 1] ?? 0) + (last.tokens[last.tokens.length - 1]?.length ?? 0)]
      : [1, 1];
  }
  fail(code: ParseErrorCode, detail: string, at: [number, number] = this.here()): never {
    throw new ParseError(this.file, at[0], at[1], code, detail);
  }
  /** Fails unless the current token is on the line of the field being read. */
  private sameLine(what: string): void {
    if (this.field === 0) return;
    const l = this.lines[this.li];
    if (l && l.no === this.field) return;
    const prev = this.lines[this.li - 1];
    const at: [number, number] =
      prev && prev.no === this.field
        ? [prev.no, prev.cols[prev.cols.length - 1] + prev.tokens[prev.tokens.length - 1].length]
        : this.here();
    this.fail('value-count', `expected ${what} on line ${this.field}, found the end of the line`, at);
  }
  /** Consumes one token. */
  word(what: string): string {
    this.sameLine(what);
    const t = this.peek();
    if (t === undefined) this.fail('unexpected-token', `expected ${what}, found the end of the file`);
    this.advance();
    return t;
  }
  number(what: string, allowInfinity = false): number {
    this.sameLine(what);
    const at = this.here();
    const t = this.peek();
    if (t === undefined) this.fail('expected-number', `expected ${what}, found the end of the file`, at);
    if (allowInfinity) {
      const lower = t.toLowerCase();
      if (lower === 'inf' || lower === '+inf') {
        this.advance();
        return Infinity;
      }
      if (lower === '-inf') {
        this.advance();
        return -Infinity;
      }
    }
    const v = scanNumber(t, 0);
    if (scanned.status !== SCAN_OK || scanned.end !== t.length) {
      if (scanned.status === SCAN_OVERFLOW) this.fail('bad-number', `${what}: '${t}' is too large for a number`, at);
      if (/^[-+]?(nan|inf(inity)?)$/i.test(t)) this.fail('bad-number', `${what} is '${t}', not a finite number`, at);
      const looksNumeric = /^[-+]?[0-9.]/.test(t);
      this.fail(looksNumeric ? 'bad-number' : 'expected-number', `expected ${what}, found '${t}'`, at);
    }
    this.advance();
    return v;
  }
}

function isSection(t: string | undefined): boolean {
  return t !== undefined && t.charCodeAt(0) === 58; /* : */
}

const AMC_KEYWORDS = new Set([':fully-specified', ':degrees', ':radians', ':force-all-joints-be-3dof']);

/** Parses an ASF skeleton. Throws ParseError on any malformation. */
export function parseAsf(text: string, fileName = 'skeleton.asf'): AsfData {
  const lines = tokenize(prepareText(text, fileName, MAX_SKELETON_CHARS, 'skeleton'), fileName);
  const cur: Cursor = new Cursor(lines, fileName);
  if (lines.length === 0) {
    throw new ParseError(fileName, 1, 1, 'empty-file', 'the file is empty (no ASF sections)');
  }
  const warnings: ParseWarning[] = [];
  let version = '';
  let name = '';
  let units: AsfUnits | undefined;
  let documentation = '';
  let root: AsfRoot | undefined;
  let bones: AsfBone[] | undefined;
  let hierarchy: HierarchyEntry[] | undefined;
  let hierarchyLine = 0;
  const seenSections = new Map<string, number>();

  while (cur.line) {
    const first = cur.peek()!;
    if (!cur.atLineStart() || !isSection(first)) {
      if (seenSections.size === 0) {
        const looksBvh = first.toUpperCase() === 'HIERARCHY';
        cur.fail(
          'not-asf',
          looksBvh
            ? `this is a BVH file, not an ASF skeleton (found '${first}')`
            : `not an ASF skeleton: expected a section such as ':version' or ':bonedata', found '${first}'`,
        );
      }
      cur.fail('unexpected-token', `unexpected '${first}' outside any section field`);
    }
    const keyword = first.toLowerCase();
    const at = cur.here();
    if (seenSections.has(keyword) && keyword !== ':skin') {
      cur.fail('unexpected-token', `section '${first}' appears twice (first at line ${seenSections.get(keyword)})`);
    }
    seenSections.set(keyword, at[0]);
    cur.advance();
    switch (keyword) {
      case ':version':
        version = excerpt(restOfLine(cur), MAX_WORD_CHARS);
        break;
      case ':name':
        name = excerpt(restOfLine(cur), MAX_WORD_CHARS);
        break;
      case ':units':
        units = parseUnits(cur);
        break;
      case ':documentation':
        documentation = parseDocumentation(cur, at[0]);
        break;
      case ':root':
        root = parseRoot(cur, units, at);
        break;
      case ':bonedata':
        bones = parseBonedata(cur, units);
        break;
      case ':hierarchy':
        hierarchyLine = at[0];
        hierarchy = parseHierarchy(cur);
        break;
      case ':skin':
        restOfLine(cur);
        break;
      default:
        if (AMC_KEYWORDS.has(keyword)) {
          cur.fail('not-asf', `this looks like an AMC motion file, not an ASF skeleton (found '${first}')`, at);
        }
        cur.fail(
          'unknown-section',
          `unknown section '${first}' (expected :version, :name, :units, :documentation, :root, :bonedata, :hierarchy or :skin)`,
          at,
        );
    }
  }

  const endAt = cur.here();
  if (!root) cur.fail('missing-field', 'the skeleton has no :root section', endAt);
  if (!bones) cur.fail('missing-field', 'the skeleton has no :bonedata section', endAt);
  if (bones.length > 0 && !hierarchy) cur.fail('missing-field', 'the skeleton has no :hierarchy section', endAt);
  if (!units) units = { mass: 1, length: 1, angle: 'deg' };
  linkHierarchy(fileName, bones, hierarchy ?? [], hierarchyLine);

  return { fileName, version, name, units, documentation, root, bones, warnings };
}

function restOfLine(cur: Cursor): string {
  const l = cur.line;
  if (!l || cur.atLineStart()) return '';
  const words = l.tokens.slice(cur.ti).join(' ');
  cur.nextLine();
  return words;
}

function parseUnits(cur: Cursor): AsfUnits {
  const units: AsfUnits = { mass: 1, length: 1, angle: 'deg' };
  while (cur.line && !isSection(cur.peek())) {
    const at = cur.here();
    cur.field = 0;
    const key = cur.word('a unit name').toLowerCase();
    cur.field = at[0];
    switch (key) {
      case 'mass':
        units.mass = cur.number('the mass unit');
        break;
      case 'length': {
        const lenAt = cur.here();
        units.length = cur.number('the length unit');
        if (!(units.length > 0))
          cur.fail('bad-units', `the length unit must be positive, found ${units.length}`, lenAt);
        break;
      }
      case 'angle': {
        const angAt = cur.here();
        const a = cur.word("'deg' or 'rad'").toLowerCase();
        if (a === 'deg' || a === 'degree' || a === 'degrees') units.angle = 'deg';
        else if (a === 'rad' || a === 'radian' || a === 'radians') units.angle = 'rad';
        else cur.fail('bad-units', `angle unit must be 'deg' or 'rad', found '${a}'`, angAt);
        break;
      }
      default:
        // Acclaim allows other named units (e.g. time); they do not affect the skeleton.
        if (cur.restOfLineEmpty() || cur.atLineStart()) cur.fail('bad-units', `unit '${key}' has no value`, at);
        cur.word('a unit value');
    }
  }
  cur.field = 0;
  return units;
}

function parseDocumentation(cur: Cursor, headerLine: number): string {
  const parts: string[] = [];
  const l = cur.line;
  if (l && l.no === headerLine && !cur.atLineStart()) {
    parts.push(l.tokens.slice(cur.ti).join(' '));
    cur.nextLine();
  }
  while (cur.line && !isSection(cur.peek())) {
    parts.push(cur.line.text);
    cur.nextLine();
  }
  return parts.join('\n');
}

function axisOrder(cur: Cursor): AxisOrder {
  const at = cur.here();
  const t = cur.word('an axis order such as XYZ').toUpperCase();
  if (!(AXIS_ORDERS as readonly string[]).includes(t)) {
    cur.fail('bad-axis-order', `'${t}' is not an axis order (expected one of ${AXIS_ORDERS.join(', ')})`, at);
  }
  return t as AxisOrder;
}

function vec3(cur: Cursor, what: string): Vec3 {
  return [cur.number(`${what} x`), cur.number(`${what} y`), cur.number(`${what} z`)];
}

function angleScale(units: AsfUnits | undefined): number {
  return units && units.angle === 'rad' ? 1 : DEG;
}

function parseRoot(cur: Cursor, units: AsfUnits | undefined, headerAt: [number, number]): AsfRoot {
  const k = angleScale(units);
  let order: Dof[] | undefined;
  let axis: AxisOrder = 'XYZ';
  let position: Vec3 = [0, 0, 0];
  let orientation: Vec3 = [0, 0, 0];
  while (cur.line && !isSection(cur.peek())) {
    const at = cur.here();
    cur.field = 0;
    const key = cur.word('a root field').toLowerCase();
    cur.field = at[0];
    switch (key) {
      case 'order': {
        const lineNo = at[0];
        order = [];
        while (cur.line && cur.line.no === lineNo) {
          const dAt = cur.here();
          const d = cur.word('a channel').toLowerCase() as Dof;
          if (d === 'l' || !DOFS.includes(d)) {
            cur.fail('bad-dof', `root channel '${d}' is not one of TX TY TZ RX RY RZ`, dAt);
          }
          if (order.includes(d)) cur.fail('bad-dof', `root channel '${d}' is listed twice`, dAt);
          order.push(d);
        }
        break;
      }
      case 'axis':
        axis = axisOrder(cur);
        break;
      case 'position':
        position = vec3(cur, 'root position');
        break;
      case 'orientation': {
        const o = vec3(cur, 'root orientation');
        orientation = [o[0] * k, o[1] * k, o[2] * k];
        break;
      }
      default:
        cur.fail('unexpected-token', `unknown root field '${key}' (expected order, axis, position or orientation)`, at);
    }
    if (!cur.atLineStart()) {
      cur.fail('unexpected-token', `unexpected '${cur.peek()}' after the root field '${key}'`);
    }
  }
  cur.field = 0;
  if (!order) {
    cur.fail('missing-field', "the :root section has no 'order' line", headerAt);
  }
  return { order, axis, position, orientation };
}

function parseBonedata(cur: Cursor, units: AsfUnits | undefined): AsfBone[] {
  const bones: AsfBone[] = [];
  const byName = new Map<string, number>();
  while (cur.line && !isSection(cur.peek())) {
    const at = cur.here();
    const t = cur.word("'begin'");
    if (t.toLowerCase() !== 'begin') cur.fail('unexpected-token', `expected 'begin' of a bone block, found '${t}'`, at);
    if (!cur.atLineStart()) cur.fail('unexpected-token', `unexpected '${cur.peek()}' after 'begin'`);
    if (bones.length === MAX_BONES)
      cur.fail('too-many-bones', `the skeleton has more than ${MAX_BONES} bones, the limit of a skeleton`, at);
    const bone = parseBone(cur, units, at[0], bones.length);
    const prev = byName.get(bone.name);
    if (prev !== undefined) {
      cur.fail('duplicate-bone', `bone '${bone.name}' is defined twice (first at line ${bones[prev].line})`, [
        bone.line,
        1,
      ]);
    }
    if (bone.name.toLowerCase() === 'root') {
      cur.fail('duplicate-bone', "a bone may not be called 'root' (that name is the :root segment)", [bone.line, 1]);
    }
    byName.set(bone.name, bones.length);
    bones.push(bone);
  }
  return bones;
}

/** A bone block's fields as read, before the required ones are checked. */
interface BoneFields {
  id?: number;
  name?: string;
  direction?: Vec3;
  length?: number;
  /** In radians (the file's angle unit already applied). */
  axis?: Vec3;
  axisOrd: AxisOrder;
  dof: Dof[];
  /** As written, in the file's angle unit; where the `limits` field starts. */
  limitsRaw?: Array<[number, number]>;
  limitsAt: [number, number];
  bodymass?: number;
  cofmass?: number;
}

function parseBone(cur: Cursor, units: AsfUnits | undefined, beginLine: number, index: number): AsfBone {
  const k = angleScale(units);
  const fields: BoneFields = { axisOrd: 'XYZ', dof: [], limitsAt: [beginLine, 1] };
  const seen = new Set<string>();
  const label = (): string => (fields.name ? `bone '${fields.name}'` : `the bone block at line ${beginLine}`);

  for (;;) {
    if (!cur.line) cur.fail('unexpected-token', `${label()} has no 'end'`);
    const at = cur.here();
    cur.field = 0;
    const key = cur.word('a bone field').toLowerCase();
    cur.field = key === 'limits' ? 0 : at[0];
    if (isSection(key) || key === 'begin') {
      cur.fail('unexpected-token', `${label()} has no 'end' before '${key}'`, at);
    }
    if (key === 'end') {
      if (!cur.atLineStart()) cur.fail('unexpected-token', `unexpected '${cur.peek()}' after 'end'`);
      break;
    }
    if (seen.has(key)) cur.fail('unexpected-token', `${label()} has '${key}' twice`, at);
    seen.add(key);
    readBoneField(cur, key, at, k, fields);
    if (!cur.atLineStart() && key !== 'limits') {
      cur.fail('unexpected-token', `unexpected '${cur.peek()}' after the bone field '${key}'`);
    }
  }
  cur.field = 0;
  return assembleBone(cur, fields, k, beginLine, index);
}

/** The value of the bone field `key` (its name just read, at `at`) into `fields`; k: the angle scale. */
function readBoneField(cur: Cursor, key: string, at: [number, number], k: number, fields: BoneFields): void {
  switch (key) {
    case 'id':
      fields.id = cur.number('the bone id');
      break;
    case 'name':
      fields.name = cur.word('the bone name');
      break;
    case 'direction':
      fields.direction = vec3(cur, 'direction');
      break;
    case 'length': {
      const lAt = cur.here();
      const length = cur.number('the bone length');
      if (length < 0) cur.fail('bad-number', `the bone length must not be negative, found ${length}`, lAt);
      fields.length = length;
      break;
    }
    case 'axis': {
      const a = vec3(cur, 'axis');
      fields.axis = [a[0] * k, a[1] * k, a[2] * k];
      fields.axisOrd = axisOrder(cur);
      break;
    }
    case 'dof':
      parseDofs(cur, at[0], fields.dof);
      break;
    case 'limits':
      fields.limitsAt = at;
      fields.limitsRaw = parseLimitPairs(cur);
      break;
    case 'bodymass':
      fields.bodymass = cur.number('the body mass');
      break;
    case 'cofmass':
      fields.cofmass = cur.number('the centre-of-mass position');
      break;
    default:
      cur.fail(
        'unexpected-token',
        `unknown bone field '${key}' (expected id, name, direction, length, axis, dof, limits, bodymass, cofmass or end)`,
        at,
      );
  }
}

/** The bone from its block's fields, once the required ones are there and the limits match the dofs. */
function assembleBone(cur: Cursor, fields: BoneFields, k: number, beginLine: number, index: number): AsfBone {
  const { id, name, direction, length, axis, dof, limitsRaw, bodymass, cofmass } = fields;
  const where: [number, number] = [beginLine, 1];
  if (name === undefined) cur.fail('missing-field', `the bone block at line ${beginLine} has no 'name'`, where);
  if (direction === undefined) cur.fail('missing-field', `bone '${name}' has no 'direction'`, where);
  if (length === undefined) cur.fail('missing-field', `bone '${name}' has no 'length'`, where);
  if (axis === undefined) cur.fail('missing-field', `bone '${name}' has no 'axis'`, where);
  if (limitsRaw && limitsRaw.length !== dof.length) {
    cur.fail(
      'value-count',
      `bone '${name}' has ${dof.length} dofs but ${limitsRaw.length} limit pairs`,
      fields.limitsAt,
    );
  }
  // Rotation limits are in the file's angle unit; translation and length limits as they are.
  const limits = (limitsRaw ?? []).map(([lo, hi], i): [number, number] => {
    const s = dof[i].charCodeAt(0) === 114 /* r */ ? k : 1;
    return [lo * s, hi * s];
  });
  const bone: AsfBone = {
    id: id ?? index + 1,
    name,
    direction,
    length,
    axis,
    axisOrder: fields.axisOrd,
    dof,
    limits,
    parent: '',
    line: beginLine,
  };
  if (bodymass !== undefined) bone.bodymass = bodymass;
  if (cofmass !== undefined) bone.cofmass = cofmass;
  return bone;
}

/** The dofs on line lineNo, appended to `dof` (each a known dof, none twice). */
function parseDofs(cur: Cursor, lineNo: number, dof: Dof[]): void {
  while (cur.line && cur.line.no === lineNo) {
    const dAt = cur.here();
    const d = cur.word('a dof').toLowerCase() as Dof;
    if (!DOFS.includes(d)) cur.fail('bad-dof', `'${d}' is not a dof (expected rx ry rz tx ty tz l)`, dAt);
    if (dof.includes(d)) cur.fail('bad-dof', `dof '${d}' is listed twice`, dAt);
    dof.push(d);
  }
}

/** One `(min max)` per dof, as written; the pairs usually continue on the following lines. */
function parseLimitPairs(cur: Cursor): Array<[number, number]> {
  const pairs: Array<[number, number]> = [];
  while (cur.peek() === '(') {
    cur.advance();
    const lo = cur.number('a lower limit', true);
    const hi = cur.number('an upper limit', true);
    const closeAt = cur.here();
    if (cur.peek() !== ')')
      cur.fail(
        'unexpected-token',
        `expected ')' after a limit pair, found '${cur.peek() ?? 'the end of the file'}'`,
        closeAt,
      );
    cur.advance();
    pairs.push([lo, hi]);
  }
  if (pairs.length === 0) cur.fail('unexpected-token', "expected '(' to start a limit pair", cur.here());
  return pairs;
}

interface HierarchyEntry {
  parent: string;
  children: string[];
  line: number;
  cols: number[];
}

function parseHierarchy(cur: Cursor): HierarchyEntry[] {
  const entries: HierarchyEntry[] = [];
  // Acclaim wraps the list in begin/end; tolerate files that omit them.
  let wrapped = false;
  if (cur.peek()?.toLowerCase() === 'begin') {
    wrapped = true;
    cur.advance();
    if (!cur.atLineStart()) cur.fail('unexpected-token', `unexpected '${cur.peek()}' after 'begin'`);
  }
  while (cur.line && !isSection(cur.peek())) {
    const l = cur.line;
    if (l.tokens[0].toLowerCase() === 'end') {
      if (!wrapped) cur.fail('unexpected-token', "'end' without 'begin' in :hierarchy");
      if (l.tokens.length > 1)
        cur.fail('unexpected-token', `unexpected '${l.tokens[1]}' after 'end'`, [l.no, l.cols[1]]);
      cur.nextLine();
      wrapped = false;
      break;
    }
    if (l.tokens.length < 2) {
      cur.fail('unexpected-token', `hierarchy line names '${l.tokens[0]}' but no children`);
    }
    entries.push({ parent: l.tokens[0], children: l.tokens.slice(1), line: l.no, cols: l.cols });
    cur.nextLine();
  }
  if (wrapped) cur.fail('unexpected-token', ":hierarchy has no 'end'");
  return entries;
}

/** Fills bone.parent from :hierarchy and checks that the bones form one tree under the root. */
function linkHierarchy(file: string, bones: AsfBone[], entries: HierarchyEntry[], sectionLine: number): void {
  const index = new Map<string, number>();
  bones.forEach((b, i) => index.set(b.name, i));
  const parentLine = new Map<string, number>();
  for (const e of entries) {
    if (e.parent !== 'root' && !index.has(e.parent)) {
      throw new ParseError(
        file,
        e.line,
        e.cols[0],
        'unknown-parent',
        `hierarchy names parent '${e.parent}', which is not a bone of this skeleton`,
      );
    }
    e.children.forEach((child, ci) => {
      const col = e.cols[ci + 1];
      const bi = index.get(child);
      if (bi === undefined) {
        const detail =
          child === 'root'
            ? 'the root cannot be a child in :hierarchy'
            : `hierarchy names child '${child}', which is not a bone of this skeleton`;
        throw new ParseError(file, e.line, col, 'unknown-bone', detail);
      }
      const bone = bones[bi];
      if (bone.parent !== '') {
        throw new ParseError(
          file,
          e.line,
          col,
          'duplicate-bone',
          `bone '${child}' is given a second parent '${e.parent}' (already a child of '${bone.parent}' at line ${parentLine.get(child)})`,
        );
      }
      if (child === e.parent) {
        throw new ParseError(file, e.line, col, 'hierarchy-cycle', `bone '${child}' is listed as its own child`);
      }
      bone.parent = e.parent;
      parentLine.set(child, e.line);
    });
  }
  for (const b of bones) {
    if (b.parent === '') {
      throw new ParseError(
        file,
        sectionLine || b.line,
        1,
        'missing-field',
        `bone '${b.name}' has no parent in :hierarchy`,
      );
    }
  }
  // Every bone has exactly one parent, so a bone that cannot reach the root sits on a cycle.
  const state = new Uint8Array(bones.length); // 0 unknown, 1 visiting, 2 reaches root
  for (let i = 0; i < bones.length; i++) {
    const path: number[] = [];
    let j = i;
    while (j >= 0 && state[j] !== 2) {
      if (state[j] === 1) {
        const cycle = path.slice(path.indexOf(j)).map((k) => bones[k].name);
        throw new ParseError(
          file,
          parentLine.get(bones[j].name) ?? sectionLine,
          1,
          'hierarchy-cycle',
          `the hierarchy has a cycle not connected to the root (child -> parent): ${[...cycle, cycle[0]].join(' -> ')}`,
        );
      }
      state[j] = 1;
      path.push(j);
      const p = bones[j].parent;
      j = p === 'root' ? -1 : index.get(p)!;
    }
    for (const k of path) state[k] = 2;
  }
}
