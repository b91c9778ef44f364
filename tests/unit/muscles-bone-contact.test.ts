// The bones' distance fields (src/muscles/bone-field.ts) against the shipped meshes themselves, and the
// rule that lays a belly ring on them (src/muscles/bone-contact.ts): continuous as the ring moves
// onto and along a bone, area kept, inner edge on the surface, mirror images left and right.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

import { describe, expect, it } from 'vitest';

import { decodeAnatomyAsset } from '../../src/anatomy/asset.ts';
import { bodyPoint } from '../../src/anatomy/model-fk.ts';
import type { BonesHeader } from '../../src/anatomy/types.ts';
import {
  CONTACT_SLOTS,
  contactFrame,
  createBoneContact,
  createContactMemo,
  layOnBones,
  MAX_FLATNESS,
} from '../../src/muscles/bone-contact.ts';
import {
  BONE_FIELD_CELL,
  boneFieldOf,
  boneFieldOfAsync,
  SAMPLE_FLOATS,
  sampleBoneField,
} from '../../src/muscles/bone-field.ts';
import {
  BELLY_FIRST,
  BELLY_LAST,
  BELLY_RINGS,
  createShapeFrame,
  MUSCLE_STRIDE,
  RING,
  RING_STRIDE,
} from '../../src/muscles/shape-layout.ts';
import { boneAsset, muscleRig, muscleSubject } from './muscle-subject.ts';

const subject = muscleSubject('60', '60.asf');
const model = subject.fit.model;
const bones = boneAsset();
const field = boneFieldOf(model, bones);
const body = (name: string): number => model.bodies.findIndex((b) => b.name === name);
const io = new Float64Array(SAMPLE_FLOATS);
const sample = (grid: number, x: number, y: number, z: number): Float64Array => {
  io.set([x, y, z, Infinity]);
  sampleBoneField(field, grid, io, 0);
  return io;
};

describe('bone distance field', () => {
  it('is built the same one body per step, pausing between bodies, the build shared by callers', async () => {
    // A fresh copy of the asset: its own cache entry, so this build is not the one made above.
    const copy = decodeAnatomyAsset<BonesHeader>(
      readFileSync(join(import.meta.dirname, '../../public/anatomy/myosuite-bones.bin')),
    );
    let pauses = 0;
    const pause = (): Promise<void> => {
      pauses++;
      return Promise.resolve();
    };
    const [a, b] = await Promise.all([boneFieldOfAsync(model, copy, pause), boneFieldOfAsync(model, copy, pause)]);
    expect(b).toBe(a);
    const grids = field.dims.length / 4;
    expect(pauses).toBe(grids - 1);
    expect(a.gridOf).toEqual(field.gridOf);
    expect(a.dims).toEqual(field.dims);
    expect(a.origins).toEqual(field.origins);
    expect(Buffer.from(a.nodes.buffer).equals(Buffer.from(field.nodes.buffer))).toBe(true);
    expect(boneFieldOf(model, copy)).toBe(a);
  });

  it('is near 0 on the meshes, its gradient the outward normal, and the left field mirrors the right', () => {
    for (const name of ['femur_r', 'ulna_r', 'humerus_l']) {
      const mesh = bones.header.meshes.findIndex((m) => m.name === name);
      const g = bones.geometry(mesh);
      const grid = field.gridOf[body(bones.header.meshes[mesh].body)];
      let worst = 0;
      let mean = 0;
      let facing = 0;
      const n = g.positions.length / 3;
      for (let v = 0; v < n; v++) {
        const [x, y, z] = g.positions.subarray(3 * v, 3 * v + 3);
        const s = sample(grid, x, y, z);
        worst = Math.max(worst, Math.abs(s[0]));
        mean += Math.abs(s[0]) / (g.positions.length / 3);
        const dot = s[1] * g.normals[3 * v] + s[2] * g.normals[3 * v + 1] + s[3] * g.normals[3 * v + 2];
        if (dot > 0.5 * Math.hypot(s[1], s[2], s[3])) facing++;
      }
      // Trilinear over BONE_FIELD_CELL (1 cm): measured worst / mean |d| at the vertices femur 3.7 /
      // 1.2 mm, ulna 4.5 / 1.9 mm (thin crests, where the cell is coarser than the bone, are the
      // worst); the gradient faces out at 95 % (ulna) to 99.8 % (femur) of them.
      expect(worst, name).toBeLessThan(BONE_FIELD_CELL / 2);
      expect(mean, name).toBeLessThan(BONE_FIELD_CELL / 4);
      expect(facing / n, name).toBeGreaterThan(0.9);
    }
    const r = field.gridOf[body('radius_r')];
    const l = field.gridOf[body('radius_l')];
    for (let i = 0; i < 200; i++) {
      const x = 0.03 * Math.sin(i);
      const y = -0.24 * (i / 200);
      const z = 0.03 * Math.cos(3 * i);
      const right = Float64Array.from(sample(r, x, y, z));
      const left = sample(l, x, y, -z);
      expect(left[0]).toBeCloseTo(right[0], 6);
      expect(left[3]).toBeCloseTo(-right[3], 4);
    }
  });
});

describe('bellies on their bones', () => {
  const { evaluator, frame, world, index } = muscleRig(subject);
  const W = subject.place(subject.rest, world);
  evaluator.evaluate(W, frame);
  const contact = createBoneContact(model, subject.system.set, field);
  const slots = new Float64Array(CONTACT_SLOTS);
  /** Reference radii r_ref per muscle and belly ring (0: none, every ring its own reference). */
  const reference = new Float64Array(subject.system.elements.length * BELLY_RINGS);

  /**
   * A one-ring muscle: vastus lateralis' rings with ring k at c, round of radius r, laid on the bones
   * with reference radius ref (0: its own).
   */
  const layRing = (c: number[], r: number, t: number[], ref = 0): Float32Array => {
    const m = index.get('vaslat_r')!;
    reference.fill(ref, m * BELLY_RINGS, (m + 1) * BELLY_RINGS);
    const rings = createShapeFrame(subject.system.elements.length).rings;
    const tangents = new Float64Array(3 * 20);
    for (let k = BELLY_FIRST; k <= BELLY_LAST; k++) {
      const o = m * MUSCLE_STRIDE + k * RING_STRIDE;
      rings.set(c, o + RING.cx);
      rings[o + RING.a] = r;
      rings[o + RING.b] = r;
      // any u perpendicular to t
      const u = Math.abs(t[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
      const d = u[0] * t[0] + u[1] * t[1] + u[2] * t[2];
      const p = [u[0] - d * t[0], u[1] - d * t[1], u[2] - d * t[2]];
      const l = Math.hypot(...p);
      rings.set([p[0] / l, p[1] / l, p[2] / l], o + RING.ux);
      tangents.set(t, 3 * k);
    }
    // A fresh memo per ring: every pair sampled (the skip is checked against that below).
    const memo = createContactMemo(contact);
    contactFrame(contact, memo, W);
    layOnBones(contact, memo, slots, W, rings, tangents, m, reference);
    return rings.subarray(
      m * MUSCLE_STRIDE + BELLY_FIRST * RING_STRIDE,
      m * MUSCLE_STRIDE + (BELLY_FIRST + 1) * RING_STRIDE,
    );
  };

  /**
   * The femur's body-frame point (x, -0.2, z) in the world as p, the unit tangent along its body y
   * and the unit direction of its body +x.
   */
  const femurShaft = (x = 0, z = 0) => {
    const femur = body('femur_r');
    const p = new Float64Array(3);
    bodyPoint(W, femur, x, -0.2, z, p, 0);
    const q = new Float64Array(3);
    bodyPoint(W, femur, x, -0.1, z, q, 0);
    const t = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
    const tl = Math.hypot(...t);
    const out = new Float64Array(3);
    bodyPoint(W, femur, x + 1, -0.2, z, out, 0);
    const dir = [out[0] - p[0], out[1] - p[1], out[2] - p[2]];
    const dl = Math.hypot(...dir);
    return { p, tangent: t.map((x) => x / tl), dir: dir.map((x) => x / dl) };
  };

  it('moves a ring onto the femur continuously: round until it touches, area kept, inner edge on the bone', () => {
    // From the femur's mid-shaft outwards along +x of its body frame, path along the shaft.
    const { p, tangent, dir } = femurShaft();
    const r = 0.03;
    let last: number[] | null = null;
    let touched = 0;
    for (let i = 0; i <= 200; i++) {
      const s = (i / 200) * 0.08;
      const c = [p[0] + dir[0] * s, p[1] + dir[1] * s, p[2] + dir[2] * s];
      const ring = layRing(c, r, tangent);
      const a = ring[RING.a];
      const b = ring[RING.b];
      expect(a * b).toBeCloseTo(r * r, 8);
      expect(a / b).toBeLessThanOrEqual(MAX_FLATNESS * (1 + 1e-6));
      const now = [ring[RING.cx], ring[RING.cy], ring[RING.cz], a, b];
      if (last) for (let j = 0; j < 5; j++) expect(Math.abs(now[j] - last[j])).toBeLessThan(0.004);
      last = now;
      if (a > b * (1 + 1e-6)) touched++;
      else expect(ring[RING.cx]).toBeCloseTo(c[0], 6);
    }
    expect(touched).toBeGreaterThan(20);
    expect(touched).toBeLessThan(200);
  });

  it('swells a ring off the femur in the shape of its reference: b grows with r, area kept, continuous', () => {
    // Three places out along +x from the shaft's axis (body frame x 1.8 cm, z 3.2 cm: the field's
    // least there), for the reference ring r_ref = 2 cm: pressed to the flattest ellipse (surface
    // 6 mm off), flattened about its centre (14 mm), clear of the bone (27 mm); the ring itself 1.5 to
    // 3 cm (a belly shorter than at its reference length is fatter).
    const { p, tangent, dir } = femurShaft(0.018, 0.032);
    const ref = 0.02;
    const shapes: number[] = [];
    for (const s of [0.013, 0.022, 0.035]) {
      const c = [p[0] + dir[0] * s, p[1] + dir[1] * s, p[2] + dir[2] * s];
      const moved = (ring: Float32Array) =>
        Math.hypot(ring[RING.cx] - c[0], ring[RING.cy] - c[1], ring[RING.cz] - c[2]);
      const own = layRing(c, ref, tangent);
      shapes.push(own[RING.a] / own[RING.b]);
      let last: number[] | null = null;
      for (let i = 0; i <= 150; i++) {
        const r = 0.015 + (i / 150) * 0.015;
        const ring = layRing(c, r, tangent, ref);
        const a = ring[RING.a];
        const b = ring[RING.b];
        const at = `s ${s} r ${r}`;
        expect(a * b, at).toBeCloseTo(r * r, 8);
        expect(a / b, at).toBeGreaterThanOrEqual(1 - 1e-6);
        expect(a / b, at).toBeLessThanOrEqual(MAX_FLATNESS * (1 + 1e-6));
        // The same ring flattened at its own size (no reference) gives the surface's distance d.
        const alone = layRing(c, r, tangent);
        if (r < ref || !(alone[RING.a] > alone[RING.b] * (1 + 1e-6))) {
          // Longer than at the reference length, or clear of the bone: as without a reference.
          for (let j = 0; j < RING_STRIDE; j++) expect(ring[j], at).toBeCloseTo(alone[j], 7);
        } else {
          // b' = b_ref r / r_ref, b_ref = min(r_ref, max(d, r_ref / sqrt(MAX_FLATNESS))); the centre
          // out by b' - d, the inner edge on the bone.
          const d = alone[RING.b] - moved(alone);
          const bRef = Math.min(ref, Math.max(d, ref / Math.sqrt(MAX_FLATNESS)));
          expect(b / ((bRef * r) / ref), at).toBeCloseTo(1, 5);
          expect(moved(ring), at).toBeCloseTo(b - d, 6);
        }
        const now = [ring[RING.cx], ring[RING.cy], ring[RING.cz], a, b];
        if (last) for (let j = 0; j < 5; j++) expect(Math.abs(now[j] - last[j]), at).toBeLessThan(0.001);
        last = now;
      }
    }
    // The places are the three cases: the flattest ellipse, flattened, round.
    expect(shapes[0]).toBeCloseTo(MAX_FLATNESS, 4);
    expect(shapes[1]).toBeGreaterThan(1.1);
    expect(shapes[1]).toBeLessThan(MAX_FLATNESS - 0.1);
    expect(shapes[2]).toBeCloseTo(1, 6);
  });
});

describe("the bones a belly can meet (createBoneContact's bodies)", () => {
  const contact = createBoneContact(model, subject.system.set, field);
  const bodiesOf = (m: number): string[] =>
    Array.from(contact.bodies.subarray(contact.first[m], contact.first[m + 1]), (b) => model.bodies[b].name);
  const index = (name: string): number => subject.system.elements.findIndex((e) => e.name === name);

  it("hold the path's own bodies and those between them in the tree, for single muscles only", () => {
    subject.system.elements.forEach((e, m) => {
      const own = new Set<string>();
      for (const o of model.tendons[e.tendon].objects) {
        const b = o.kind === 'site' ? model.siteBody[o.site] : o.kind === 'geom' ? model.geoms[o.geom].body : -1;
        if (b >= 0 && field.gridOf[b] >= 0) own.add(model.bodies[b].name);
      }
      const mine = bodiesOf(m);
      if (e.model !== 'fusiform') expect(mine, e.name).toEqual([]);
      else for (const b of own) expect(mine, e.name).toContain(b);
    });
    // Sites on the sacrum and L4: L5 lies between; on L3, L1 and the torso: L2; the humerus, radius
    // and hand: the ulna (the radius's parent in the model).
    expect(bodiesOf(index('MF_m4.laminar_r'))).toEqual(['sacrum', 'lumbar5', 'lumbar4']);
    expect(bodiesOf(index('LTpT_T3_r'))).toContain('lumbar2');
    expect(bodiesOf(index('FCR_r'))).toContain('ulna_r');
    // Counted on the model: 1630 muscle-bone pairs (1076 of the paths' own bodies alone).
    expect(contact.bodies.length).toBe(1630);
  });
});
