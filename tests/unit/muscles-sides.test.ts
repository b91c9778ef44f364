// Left and right: the chain from the ASF/AMC to the muscles (FK, body fit, body pose, wrapped paths) is
// mirror-symmetric, and the biceps follows the elbow on both sides once the shoulders stop moving.
//
// The mirror: x (CMU's lateral axis) -> -x. A rotation R about fixed axes becomes M R M (M = diag(-1, 1, 1)):
// about x unchanged, about y and z negated; so a bone's ASF `axis` (ax, ay, az) and its AMC channels
// (rx, ry, rz, tx, ty, tz) mirror to (ax, -ay, -az) and (rx, -ry, -rz, -tx, ty, tz), and a left bone
// takes its right twin's place. A skeleton whose left bones are the mirror images of its right ones
// (and whose midline bones lie in the mirror plane) plays a clip and its mirror image as mirror images.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

import { describe, expect, it } from 'vitest';

import { parseAmc, parseAsf } from '../../src/formats/index.ts';
import type { AmcData, AsfBone, AsfData, Dof } from '../../src/formats/types.ts';
import { buildSkeleton, computePose } from '../../src/kinematics/index.ts';
import { createMuscleFrame } from '../../src/muscles/evaluate.ts';
import { METRIC, METRIC_STRIDE } from '../../src/muscles/shape-layout.ts';
import {
  allClips,
  appendTo,
  boneAngle,
  CMU,
  correlation,
  loadMotion,
  median,
  muscleRig,
  muscleSubject,
  subjectOf,
} from './muscle-subject.ts';

const MIDLINE = new Set(['root', 'lowerback', 'upperback', 'thorax', 'lowerneck', 'upperneck', 'head']);
/** The bone's mirror twin: lhumerus <-> rhumerus; a midline bone is its own. */
const twin = (name: string): string =>
  MIDLINE.has(name) ? name : name[0] === 'l' ? `r${name.slice(1)}` : name[0] === 'r' ? `l${name.slice(1)}` : name;
/** Channels that change sign under the mirror. */
const FLIPS = new Set<Dof>(['ry', 'rz', 'tx']);

function mirrorBone(bone: AsfBone): Pick<AsfBone, 'direction' | 'axis' | 'limits'> {
  const [dx, dy, dz] = bone.direction;
  const [ax, ay, az] = bone.axis;
  return {
    direction: [-dx, dy, dz],
    axis: [ax, -ay, -az],
    limits: bone.limits.map(([lo, hi], i) => (FLIPS.has(bone.dof[i]) ? [-hi, -lo] : [lo, hi])),
  };
}

/** `asf` made mirror-symmetric: left bones the mirror images of their right twins, midline bones in the plane. */
function symmetricAsf(asf: AsfData): AsfData {
  const byName = new Map(asf.bones.map((b) => [b.name, b]));
  const bones = asf.bones.map((b): AsfBone => {
    if (MIDLINE.has(b.name)) {
      const [, dy, dz] = b.direction;
      const n = Math.hypot(dy, dz);
      return { ...b, direction: [0, dy / n, dz / n], axis: [b.axis[0], 0, 0] };
    }
    const right = byName.get(twin(b.name));
    if (b.name[0] !== 'l' || !right) return b;
    return { ...right, ...mirrorBone(right), id: b.id, name: b.name, parent: twin(right.parent), line: b.line };
  });
  const [, py, pz] = asf.root.position;
  const [ox] = asf.root.orientation;
  return { ...asf, bones, root: { ...asf.root, position: [0, py, pz], orientation: [ox, 0, 0] } };
}

/** The mirror image of a motion on a symmetric skeleton: each group's channels into its twin's, signs flipped. */
function mirrorMotion(motion: AmcData): AmcData {
  const data = new Float32Array(motion.data.length);
  const n = motion.channelCount;
  const group = new Map(motion.layout.map((g) => [g.bone, g]));
  for (const g of motion.layout) {
    const t = group.get(twin(g.bone))!;
    for (let f = 0; f < motion.frameCount; f++)
      g.dof.forEach(
        (d, i) => (data[f * n + t.offset + i] = (FLIPS.has(d) ? -1 : 1) * motion.data[f * n + g.offset + i]),
      );
  }
  return { ...motion, data };
}

/** The motion with these bones' channels held at their first frame's values. */
function holdBones(motion: AmcData, bones: readonly string[]): AmcData {
  const data = Float32Array.from(motion.data);
  const n = motion.channelCount;
  for (const g of motion.layout.filter((x) => bones.includes(x.bone)))
    for (let f = 1; f < motion.frameCount; f++)
      for (let i = 0; i < g.dof.length; i++) data[f * n + g.offset + i] = data[g.offset + i];
  return { ...motion, data };
}

const BICEPS = ['BIClong_r', 'BICshort_r', 'BRA_r'];

describe('left and right are mirror images', () => {
  it('14_04 and its mirror image on a symmetric subject 14: every arm muscle X_l of one is X_r of the other', () => {
    const asf = symmetricAsf(parseAsf(readFileSync(join(CMU, '14', '14.asf'), 'utf8'), '14.asf'));
    const motion = parseAmc(readFileSync(join(CMU, '14', '14_04.amc'), 'utf8'), asf, '14_04.amc');
    const mirrored = mirrorMotion(motion);
    const subject = subjectOf(buildSkeleton(asf), 'symmetric 14.asf');
    const { skeleton, fit, system } = subject;
    const { evaluator, pose, index } = muscleRig(subject);
    const frames = [createMuscleFrame(system), createMuscleFrame(system)];
    const world = [new Float32Array(system.inputLength), new Float32Array(system.inputLength)];
    // The shoulder girdle and the arm: every right muscle of the upper limb.
    const arm = system.elements.filter((e) => e.side === 'r' && e.region === 'upper');
    expect(arm.map((e) => e.name)).toEqual(expect.arrayContaining(['BIClong_r', 'BICshort_r', 'BRA_r', 'DELT1_r']));
    const names = fit.model.bodies.map((b) => b.name);
    const rightBodies = names
      .map((name, r) => [r, name.endsWith('_r') ? names.indexOf(name.replace(/_r$/, '_l')) : -1])
      .filter(([, l]) => l >= 0);
    let worstBody = 0;
    let worstLength = 0;
    let worstBiceps = 0;
    let where = '';
    for (let f = 0; f < motion.frameCount; f += 30) {
      [motion, mirrored].forEach((m, k) => {
        computePose(skeleton, m, f, pose);
        subject.place(pose, world[k]);
        evaluator.evaluate(world[k], frames[k]);
      });
      // Body b_r of the clip against b_l of the mirror: origins mirrored (x negated).
      for (const [r, l] of rightBodies)
        for (let c = 0; c < 3; c++)
          worstBody = Math.max(
            worstBody,
            Math.abs(world[0][16 * r + 12 + c] - (c === 0 ? -1 : 1) * world[1][16 * l + 12 + c]),
          );
      for (const e of arm) {
        const d = Math.abs(
          frames[0].metrics[index.get(e.name)! * METRIC_STRIDE + METRIC.length] -
            frames[1].metrics[index.get(e.name.replace(/_r$/, '_l'))! * METRIC_STRIDE + METRIC.length],
        );
        if (d > worstLength) [worstLength, where] = [d, `${e.name} frame ${f}`];
        if (BICEPS.includes(e.name)) worstBiceps = Math.max(worstBiceps, d);
      }
    }
    // Measured: body origins 0.14 mm (the model's own two clavicles differ by that); lengths 0.35 mm
    // for the latissimus (its origins on the trunk), 0.009 mm for the biceps heads and brachialis.
    expect(worstBody).toBeLessThan(0.5e-3);
    expect(worstLength, where).toBeLessThan(0.5e-3);
    expect(worstBiceps).toBeLessThan(0.02e-3);
  });
});

describe('the biceps follows the elbow on both sides once the shoulders stop moving', () => {
  // Over the shared clips the biceps heads' strain correlates with the elbow angle less on the left
  // (muscles-clips.test.ts): the biceps also crosses the shoulder, and these clips move the left
  // shoulder more. With both shoulders held (clavicles and humeri at their first frame's channels; the
  // elbow angle is the radius's own rotation and does not change), both sides follow the elbow alike.
  const HELD = ['lclavicle', 'rclavicle', 'lhumerus', 'rhumerus'];
  const rs = new Map<string, number[]>();
  it('elbow flexion shortens BIClong, BICshort and BRA with |r| >= 0.9 (median over the clips), left as right', () => {
    for (const [dir, asf, amc] of allClips()) {
      const subject = muscleSubject(dir, asf);
      const motion = holdBones(loadMotion(dir, asf, amc), HELD);
      const { skeleton } = subject;
      const { evaluator, frame, pose, world, index } = muscleRig(subject);
      const series = new Map<string, number[]>();
      const record = (key: string, v: number): void => appendTo(series, key, v);
      for (let f = 0; f < motion.frameCount; f += 30) {
        computePose(skeleton, motion, f, pose);
        evaluator.evaluate(subject.place(pose, world), frame);
        for (const side of ['l', 'r']) {
          record(side, boneAngle(pose, skeleton.indexOf(`${side}humerus`), skeleton.indexOf(`${side}radius`)));
          for (const m of ['BIClong', 'BICshort', 'BRA'])
            record(`${m}_${side}`, frame.metrics[index.get(`${m}_${side}`)! * METRIC_STRIDE + METRIC.strain]);
        }
      }
      for (const side of ['l', 'r']) {
        const elbow = series.get(side)!;
        if (Math.max(...elbow) - Math.min(...elbow) < 30) continue;
        for (const m of ['BIClong', 'BICshort', 'BRA']) {
          const key = `${m}_${side}`;
          (rs.get(key) ?? rs.set(key, []).get(key)!).push(correlation(elbow, series.get(key)!));
        }
      }
    }
    // Measured (every 15th frame): BIClong -0.962 / -0.969, BICshort -0.958 / -0.966, BRA -0.988 / -0.990
    // (right / left); the shoulders moving, BICshort -0.860 / -0.737.
    for (const side of ['l', 'r'])
      for (const m of ['BIClong', 'BICshort', 'BRA']) {
        expect(rs.get(`${m}_${side}`)!.length, `clips where the ${side} elbow moves`).toBeGreaterThanOrEqual(10);
        expect(median(rs.get(`${m}_${side}`)!), `${m}_${side}`).toBeLessThanOrEqual(-0.9);
      }
  });
});
