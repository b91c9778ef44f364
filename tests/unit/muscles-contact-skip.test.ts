// The bone contact's skipped samples (src/muscles/bone-contact.ts, the header's skip; the bounds in
// src/muscles/bone-field-bounds.ts) change nothing: an evaluator that has seen other frames, in and
// out of order, gives the very floats of a fresh one, which samples every muscle-body pair and ring.
import { describe, expect, it } from 'vitest';

import { computePose } from '../../src/kinematics/index.ts';
import { createBoneContact } from '../../src/muscles/bone-contact.ts';
import { SAMPLE_FLOATS, sampleBoneField } from '../../src/muscles/bone-field.ts';
import { BLOCK_STRIDE, sampleBlock } from '../../src/muscles/bone-field-bounds.ts';
import { createMuscleEvaluator, createMuscleFrame } from '../../src/muscles/evaluate.ts';
import { loadMotion, muscleRig, muscleSubject } from './muscle-subject.ts';

const subject = muscleSubject('60', '60.asf');
const motion = loadMotion('60', '60.asf', '60_01.amc');

/** Playback, the bench's stride, a jump back, the same frame twice, a jump to the clip's end. */
const FRAMES = [
  ...Array.from({ length: 12 }, (_, i) => 400 + i),
  ...Array.from({ length: 12 }, (_, i) => 600 + 10 * i),
  150,
  151,
  151,
  900,
  0,
  motion.frameCount - 1,
  420,
];

describe('bone contact skip', () => {
  it('gives what sampling every pair and ring gives, frame by frame in any order', () => {
    const { system } = subject;
    const { pose, world } = muscleRig(subject);
    const kept = createMuscleEvaluator(system);
    const frame = createMuscleFrame(system);
    const fresh = createMuscleFrame(system);
    let differing = 0;
    for (const f of FRAMES) {
      computePose(subject.skeleton, motion, f, pose);
      subject.place(pose, world);
      kept.evaluate(world, frame);
      const once = createMuscleEvaluator(system);
      once.evaluate(world, fresh);
      expect(once.contactCounts![1], 'a fresh evaluator samples everything').toBe(0);
      for (let i = 0; i < frame.rings.length; i++) if (!Object.is(frame.rings[i], fresh.rings[i])) differing++;
      for (let i = 0; i < frame.metrics.length; i++) if (!Object.is(frame.metrics[i], fresh.metrics[i])) differing++;
    }
    expect(differing).toBe(0);
    // The skip did happen: most samples of the frames after the first.
    const [taken, skipped] = kept.contactCounts!;
    expect(skipped / (taken + skipped)).toBeGreaterThan(0.5);
  });

  it('bounds the field by its blocks: F(p) >= F(p0) + floor - K |p - p0|, the block K near, the grid K beyond', () => {
    const contact = subject.system.bones!;
    const { field, bounds } = contact;
    const again = createBoneContact(subject.system.model, subject.system.set, field);
    expect(again.bounds.blocks).toEqual(bounds.blocks);
    // A fixed linear congruential sequence: the same points every run.
    let seed = 12345;
    const random = (): number => (seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648;
    const io = new Float64Array(SAMPLE_FLOATS);
    const sample = (g: number, x: number, y: number, z: number): number => {
      io.set([x, y, z, Infinity]);
      sampleBoneField(field, g, io, 0);
      return io[0];
    };
    const grids = field.dims.length / 4;
    // The steepest descent seen against each bound (at most 1 where the bound holds).
    let near = 0;
    let far = 0;
    let below = 0;
    for (let n = 0; n < 40000; n++) {
      const g = Math.floor(random() * grids);
      // p0 anywhere in the grid or up to 3 cells beyond it; p within the radius of it, q up to 5 radii.
      const p0 = [0, 1, 2].map(
        (a) => field.origins[3 * g + a] + (random() * (field.dims[4 * g + a] + 5) - 3) * field.cell,
      );
      const at0 = sample(g, p0[0], p0[1], p0[2]);
      const block = sampleBlock(bounds, g, io, 0) * BLOCK_STRIDE;
      const floor = bounds.blocks[block + 1];
      const d = [random() - 0.5, random() - 0.5, random() - 0.5];
      const l = Math.hypot(...d);
      const step = random() * bounds.radius;
      const p = p0.map((v, a) => v + (d[a] / l) * step);
      const q = p0.map((v, a) => v + (d[a] / l) * 5 * step);
      const atP = sample(g, p[0], p[1], p[2]);
      const atQ = sample(g, q[0], q[1], q[2]);
      if (atP < at0 + floor - bounds.blocks[block] * step - 1e-9) below++;
      if (atQ < at0 + floor - bounds.slopes[g] * 5 * step - 1e-9) below++;
      if (step < 0.1 * bounds.radius) continue;
      near = Math.max(near, (at0 - atP) / (step * bounds.blocks[block]));
      far = Math.max(far, (at0 - atQ) / (5 * step * bounds.slopes[g]));
    }
    expect(below).toBe(0);
    // Not loose: the field comes down nearly as steeply as the block's K allows (0.96 of it), and
    // over five radii to 0.73 of the grid's.
    expect(near).toBeGreaterThan(0.9);
    expect(far).toBeGreaterThan(0.6);
  });
});
