import { readdirSync, readFileSync } from 'node:fs';

import fc from 'fast-check';
import { describe, expect, it } from 'vitest';

import { parseAmc, parseAsf } from '../../src/formats/index.ts';
import {
  crc32,
  fromBase64Url,
  minifyAsfText,
  PACK_FORMAT_VERSION,
  packClip,
  PackError,
  toBase64Url,
  unpackClip,
  type UnpackedClip,
} from '../../src/formats/pack.ts';
import type { AmcData, AsfData } from '../../src/formats/types.ts';
import { computePose, createPose } from '../../src/kinematics/fk.ts';
import { buildSkeleton } from '../../src/kinematics/skeleton.ts';
import { LINK_BUDGET_CHARS, maxFramesForLink, packClipForLink } from '../../src/share/link-budget.ts';
import { endErrorBound } from '../pack-bound.ts';

const CMU = new URL('../../tests/fixtures/cmu/', import.meta.url);

interface Clip {
  asfText: string;
  asf: AsfData;
  amc: AmcData;
}
const cache = new Map<string, Clip>();
function load(asfPath: string, amcPath: string): Clip {
  const key = `${asfPath}|${amcPath}`;
  let clip = cache.get(key);
  if (!clip) {
    const asfText = readFileSync(new URL(asfPath, CMU), 'utf8');
    const asf = parseAsf(asfText, asfPath.split('/').pop());
    const amc = parseAmc(readFileSync(new URL(amcPath, CMU), 'utf8'), asf, amcPath.split('/').pop(), {
      frameRate: 120,
    });
    clip = { asfText, asf, amc };
    cache.set(key, clip);
  }
  return clip;
}
const salsa = () => load('60/60.asf', '60/60_01.amc');

async function rejection(p: Promise<unknown>): Promise<PackError> {
  try {
    await p;
  } catch (e) {
    expect(e).toBeInstanceOf(PackError);
    return e as PackError;
  }
  throw new Error('expected a PackError');
}

/** Largest |end_orig - end_unpacked| per bone over all frames, file units. */
function maxEndErrors(clip: Clip, unpacked: UnpackedClip, fromFrame: number, stride = 1): Float64Array {
  const a = buildSkeleton(clip.asf);
  const b = buildSkeleton(unpacked.asf);
  expect(b.names).toEqual(a.names);
  const pa = createPose(a, 'file');
  const pb = createPose(b, 'file');
  const worst = new Float64Array(a.boneCount);
  for (let i = 0; i < unpacked.amc.frameCount; i++) {
    computePose(a, clip.amc, fromFrame + i * stride, pa);
    computePose(b, unpacked.amc, i, pb);
    for (let k = 0; k < a.boneCount; k++) {
      const d = Math.hypot(
        pa.ends[3 * k] - pb.ends[3 * k],
        pa.ends[3 * k + 1] - pb.ends[3 * k + 1],
        pa.ends[3 * k + 2] - pb.ends[3 * k + 2],
      );
      if (d > worst[k]) worst[k] = d;
    }
  }
  return worst;
}

describe('minifyAsfText', () => {
  it('every fixture ASF parses to the same skeleton after minification, and shrinks', () => {
    let count = 0;
    for (const dir of readdirSync(CMU)) {
      if (dir.endsWith('.md')) continue;
      for (const f of readdirSync(new URL(`${dir}/`, CMU)).filter((n) => n.endsWith('.asf'))) {
        const text = readFileSync(new URL(`${dir}/${f}`, CMU), 'utf8');
        const min = minifyAsfText(text);
        expect(min.length).toBeLessThan(text.length * 0.8);
        expect(min).not.toMatch(/#| {2}|\t|\n\n|^ | $/m);
        const strip = (a: AsfData) => ({ ...a, bones: a.bones.map((b) => ({ ...b, line: 0 })) });
        expect(strip(parseAsf(min, f))).toEqual(strip(parseAsf(text, f)));
        count++;
      }
    }
    expect(count).toBe(10);
  });

  it('handles CRLF, tabs and inline comments', () => {
    expect(minifyAsfText(':root\r\n\t order  TX\tTY # comment\r\n\r\n# only a comment\n  axis XYZ  ')).toBe(
      ':root\norder TX TY\naxis XYZ',
    );
  });
});

describe('byte helpers', () => {
  it('crc32 matches the standard check value', () => {
    expect(crc32(new TextEncoder().encode('123456789'))).toBe(0xcbf43926);
    expect(crc32(new Uint8Array(0))).toBe(0);
  });

  it('base64url round-trips any bytes and matches Buffer', () => {
    fc.assert(
      fc.property(fc.uint8Array({ maxLength: 200 }), (bytes) => {
        const text = toBase64Url(bytes);
        expect(text).toBe(Buffer.from(bytes).toString('base64url'));
        expect(Array.from(fromBase64Url(text))).toEqual(Array.from(bytes));
      }),
    );
  });
});

describe('packClip / unpackClip on real clips', () => {
  const cases: Array<[string, string, number, number]> = [
    ['60/60.asf', '60/60_01.amc', 0, 2242],
    ['02/02.asf', '02/02_01.amc', 100, 343],
    ['09/09-run.asf', '09/09_01.amc', 0, 148],
    ['131/131-dance.asf', '131/131_04.amc', 500, 900],
    ['49/49.asf', '49/49_08_cartwheel.amc', 0, 400],
  ];

  for (const [asfPath, amcPath, from, to] of cases) {
    it(`${amcPath} frames ${from}..${to}: values within step/2, FK within the step's bound`, async () => {
      const clip = load(asfPath, amcPath);
      const packed = await packClip(clip.asfText, clip.asf, clip.amc, from, to);
      expect(packed).toMatch(/^[A-Za-z0-9_-]+$/);
      const u = await unpackClip(packed);

      expect(u.asfText).toBe(minifyAsfText(clip.asfText));
      expect(u.asf.fileName).toBe(clip.asf.fileName);
      expect(u.asf.bones.map((b) => [b.name, b.dof])).toEqual(clip.asf.bones.map((b) => [b.name, b.dof]));
      expect(u.amc.fileName).toBe(clip.amc.fileName);
      expect(u.amc.frameCount).toBe(to - from);
      expect(u.amc.frameRate).toBe(120);
      expect(u.amc.channelCount).toBe(clip.amc.channelCount);
      expect(u.amc.layout).toEqual(clip.amc.layout);
      expect(Array.from(u.amc.frameNumbers)).toEqual(Array.from(clip.amc.frameNumbers.subarray(from, to)));
      expect(u.sourceFirstFrame).toBe(from);
      expect(u.rotationStep).toBeCloseTo((0.01 * Math.PI) / 180, 15);
      expect(u.translationStep).toBeCloseTo((0.0001 * 0.45) / 0.0254, 12); // 0.1 mm in CMU file units

      // Every value within half a step (+ float32 rounding of the stored numbers).
      const C = clip.amc.channelCount;
      const steps = clip.amc.layout.flatMap((g) =>
        g.dof.map((d) => (d[0] === 'r' ? u.rotationStep : u.translationStep)),
      );
      let worstRatio = 0;
      for (let f = 0; f < to - from; f++) {
        for (let c = 0; c < C; c++) {
          const orig = clip.amc.data[(from + f) * C + c];
          const err = Math.abs(u.amc.data[f * C + c] - orig);
          const allowed = steps[c] / 2 + 1.2e-7 * Math.max(1, Math.abs(orig));
          if (err > allowed) throw new Error(`frame ${f} channel ${c}: error ${err} > ${allowed}`);
          worstRatio = Math.max(worstRatio, err / (steps[c] / 2));
        }
      }
      expect(worstRatio).toBeGreaterThan(0.9); // the rounding really happens and reaches ~half a step

      // FK on both: every bone end within the bound the step implies.
      const skeleton = buildSkeleton(clip.asf);
      const bound = endErrorBound(skeleton, u.rotationStep / 2 + 1e-6, u.translationStep / 2 + 1e-5);
      const worst = maxEndErrors(clip, u, from);
      for (let k = 0; k < skeleton.boneCount; k++) {
        expect(worst[k], skeleton.names[k]).toBeLessThanOrEqual(bound[k] + 1e-4);
      }
      // The bound is tight enough to matter: a few millimetres at most (1 file unit = 56.4 mm).
      expect(Math.max(...bound)).toBeLessThan(0.06);
      expect(Math.max(...worst)).toBeGreaterThan(0);
    });
  }

  it('a coarse step produces errors the fine bound would reject (the FK check has teeth)', async () => {
    const clip = salsa();
    const u = await unpackClip(
      await packClip(clip.asfText, clip.asf, clip.amc, 0, 240, { rotationStepDeg: 1, translationStepMm: 10 }),
    );
    const skeleton = buildSkeleton(clip.asf);
    const worst = maxEndErrors(clip, u, 0);
    const fine = endErrorBound(skeleton, (0.01 * Math.PI) / 360 + 1e-6, 0.0018 / 2 + 1e-5);
    const coarse = endErrorBound(skeleton, u.rotationStep / 2 + 1e-6, u.translationStep / 2 + 1e-5);
    expect(worst.some((w, k) => w > fine[k] + 1e-4)).toBe(true);
    worst.forEach((w, k) => expect(w).toBeLessThanOrEqual(coarse[k] + 1e-4));
  });

  it('frameStride keeps every n-th frame at the reduced rate', async () => {
    const clip = load('02/02.asf', '02/02_01.amc');
    const u = await unpackClip(await packClip(clip.asfText, clip.asf, clip.amc, 10, 111, { frameStride: 2 }));
    expect(u.amc.frameCount).toBe(51);
    expect(u.amc.frameRate).toBe(60);
    expect(u.frameStride).toBe(2);
    expect(Array.from(u.amc.frameNumbers.slice(0, 3))).toEqual([11, 13, 15]);
    const worst = maxEndErrors(clip, u, 10, 2);
    const bound = endErrorBound(buildSkeleton(clip.asf), u.rotationStep / 2 + 1e-6, u.translationStep / 2 + 1e-5);
    worst.forEach((w, k) => expect(w).toBeLessThanOrEqual(bound[k] + 1e-4));
  });

  it('a single frame packs and unpacks', async () => {
    const clip = load('09/09-run.asf', '09/09_01.amc');
    const u = await unpackClip(await packClip(clip.asfText, clip.asf, clip.amc, 147, 148));
    expect(u.amc.frameCount).toBe(1);
    expect(u.amc.frameNumbers[0]).toBe(clip.amc.frameNumbers[147]);
  });

  it('is deterministic and much smaller than the AMC text', async () => {
    const clip = salsa();
    const a = await packClip(clip.asfText, clip.asf, clip.amc, 0, 600);
    const b = await packClip(clip.asfText, clip.asf, clip.amc, 0, 600);
    expect(a).toBe(b);
    const amcTextPerFrame = readFileSync(new URL('60/60_01.amc', CMU)).length / clip.amc.frameCount;
    expect(a.length).toBeLessThan((amcTextPerFrame * 600) / 5);
  });
});

describe('bad input to packClip', () => {
  it('rejects bad ranges, options and values with PackError', async () => {
    const clip = load('09/09-run.asf', '09/09_01.amc');
    for (const [from, to] of [
      [-1, 10],
      [0, 149],
      [10, 10],
      [20, 10],
      [0.5, 3],
    ]) {
      const e = await rejection(packClip(clip.asfText, clip.asf, clip.amc, from, to));
      expect(e.code).toBe('bad-input');
      expect(e.message).toContain('09_01.amc: frame range');
    }
    expect((await rejection(packClip(clip.asfText, clip.asf, clip.amc, 0, 5, { rotationStepDeg: 0 }))).code).toBe(
      'bad-input',
    );
    expect((await rejection(packClip(clip.asfText, clip.asf, clip.amc, 0, 5, { frameStride: 1.5 }))).code).toBe(
      'bad-input',
    );
    const data = clip.amc.data.slice();
    data[5 * clip.amc.channelCount + 7] = Number.NaN;
    const e = await rejection(packClip(clip.asfText, clip.asf, { ...clip.amc, data }, 0, 10));
    expect(e.message).toBe(`09_01.amc: frame ${clip.amc.frameNumbers[5]} has a value (NaN) that cannot be packed`);
  });
});

describe('damaged links give a clear PackError, never a crash or a wrong motion', () => {
  let good = '';
  const getGood = async () => {
    if (!good) {
      const clip = load('09/09-run.asf', '09/09_01.amc');
      good = await packClip(clip.asfText, clip.asf, clip.amc, 0, 60);
    }
    return good;
  };

  it('version byte: names both versions', async () => {
    const bytes = fromBase64Url(await getGood());
    expect(bytes[0]).toBe(PACK_FORMAT_VERSION);
    bytes[0] = 7;
    const e = await rejection(unpackClip(toBase64Url(bytes)));
    expect(e.code).toBe('unsupported-version');
    expect(e.message).toBe(
      'shared link: the clip data is format version 7, and this version of Sinew reads version 1; the link was made by another version of Sinew, or damaged',
    );
  });

  it('truncated at any length', async () => {
    const text = await getGood();
    for (const keep of [0, 1, 2, 5, 7, 8, 100, Math.floor(text.length / 2), text.length - 4, text.length - 1]) {
      const e = await rejection(unpackClip(text.slice(0, keep)));
      expect(['not-a-link', 'truncated', 'corrupt'], `${keep}: ${e.message}`).toContain(e.code);
      expect(e.message.startsWith('shared link: ')).toBe(true);
    }
  });

  it('one changed character anywhere is caught', async () => {
    const text = await getGood();
    for (const at of [1, 6, 7, 20, Math.floor(text.length / 3), text.length - 3]) {
      const c = text[at] === 'A' ? 'B' : 'A';
      const e = await rejection(unpackClip(text.slice(0, at) + c + text.slice(at + 1)));
      // Character 1 carries two bits of the version byte; every later one lands in the checksum or data.
      expect(at === 1 ? ['unsupported-version'] : ['corrupt', 'truncated']).toContain(e.code);
    }
  });

  it('characters a chat app might add', async () => {
    const text = await getGood();
    const e = await rejection(unpackClip(`${text.slice(0, 40)} ${text.slice(40)}`));
    expect(e.code).toBe('not-a-link');
    expect(e.message).toContain('character 41 (" ") is not base64url text');
    expect((await rejection(unpackClip(`${text}%20`))).code).toBe('not-a-link');
    expect((await rejection(unpackClip(''))).code).toBe('not-a-link');
  });

  it('random text never escapes as anything but PackError', async () => {
    await fc.assert(
      fc.asyncProperty(fc.uint8Array({ minLength: 1, maxLength: 300 }), fc.boolean(), async (bytes, asVersion1) => {
        if (asVersion1) bytes[0] = PACK_FORMAT_VERSION;
        await rejection(unpackClip(toBase64Url(bytes)));
      }),
      { numRuns: 200 },
    );
  });

  it('a valid envelope around a lying payload is rejected (checksum matches, contents impossible)', async () => {
    // Header that promises a billion frames: must not allocate, must say what is wrong.
    const payload: number[] = [];
    const str = (s: string) => {
      const b = new TextEncoder().encode(s);
      payload.push(b.length, ...b); // all short strings here: one-byte length
    };
    const clip = load('09/09-run.asf', '09/09_01.amc');
    const asfBytes = new TextEncoder().encode(minifyAsfText(clip.asfText));
    let n = asfBytes.length;
    while (n >= 128) {
      payload.push((n % 128) + 128);
      n = Math.floor(n / 128);
    }
    payload.push(n, ...asfBytes);
    str('a.asf');
    str('a.amc');
    payload.push(...new Uint8Array(new Float64Array([120]).buffer), 1, 0, 0x80, 0x94, 0xeb, 0xdc, 0x03, 0);
    const body = new Uint8Array(payload);
    const compressed = new Uint8Array(
      await new Response(new Blob([body]).stream().pipeThrough(new CompressionStream('deflate-raw'))).arrayBuffer(),
    );
    const env = new Uint8Array(5 + compressed.length);
    env[0] = 1;
    new DataView(env.buffer).setUint32(1, crc32(body), true);
    env.set(compressed, 5);
    const e = await rejection(unpackClip(toBase64Url(env)));
    // Refused by the frame limit, from the header alone.
    expect(e.code).toBe('too-large');
    expect(e.message).toMatch(/1000000000 frames, more than the limit of 1000000/);
  });
});

describe('how long a range fits in a link', () => {
  it('maxFramesForLink is exact: that many frames fit, one more does not', async () => {
    const clip = salsa();
    const fit = await maxFramesForLink(clip.asfText, clip.asf, clip.amc, 300, 12_000);
    expect(fit.frames).toBeGreaterThan(100);
    expect(fit.frames).toBeLessThan(2242 - 300);
    const exact = await packClip(clip.asfText, clip.asf, clip.amc, 300, 300 + fit.frames);
    expect(exact.length).toBe(fit.chars);
    expect(exact.length).toBeLessThanOrEqual(12_000);
    const over = await packClip(clip.asfText, clip.asf, clip.amc, 300, 300 + fit.frames + 1);
    expect(over.length).toBeGreaterThan(12_000);
    expect(fit.seconds).toBeCloseTo(fit.frames / 120, 12);
  });

  it('whole clip when it fits; zero when not even one frame fits', async () => {
    const clip = load('09/09-run.asf', '09/09_01.amc');
    const all = await maxFramesForLink(clip.asfText, clip.asf, clip.amc, 0, 1e6);
    expect(all.frames).toBe(148);
    expect(await maxFramesForLink(clip.asfText, clip.asf, clip.amc, 0, 100)).toEqual({
      frames: 0,
      seconds: 0,
      chars: 0,
    });
  });

  it('packClipForLink says when a range is too long and how long fits (60_01, default budget)', async () => {
    const clip = salsa();
    const tooLong = await packClipForLink(clip.asfText, clip.asf, clip.amc, 0, 2242);
    expect(tooLong.ok).toBe(false);
    if (tooLong.ok) return;
    expect(tooLong.budgetChars).toBe(LINK_BUDGET_CHARS);
    expect(tooLong.chars).toBeGreaterThan(LINK_BUDGET_CHARS);
    // Measured: about 3.7 s of the salsa clip at full precision (0.01 degree, 0.1 mm, 120 Hz).
    expect(tooLong.fit.seconds).toBeGreaterThan(3);
    const ok = await packClipForLink(clip.asfText, clip.asf, clip.amc, 0, tooLong.fit.frames);
    expect(ok).toEqual({ ok: true, data: expect.any(String), chars: tooLong.fit.chars });
  });
});
