// All 416 muscles on every shared CMU clip, through the app's whole chain (parsers, FK, the MyoSuite
// body fit and pose, wrapped paths, shapes): the drawn belly volume within 1 % of the muscle's volume
// on every checked frame, nothing NaN; and the physiology: in every clip where a joint moves (FK
// angle range of at least MIN_RANGE_DEG), the muscles that cross it follow it the right way: the
// correlation of their strain with the FK angle, per clip (each subject's fit has its own rest
// offsets, so clips are not pooled), median over those clips, both sides.
import { describe, expect, it } from 'vitest';

import { computePose } from '../../src/kinematics/index.ts';
import type { Pose, Skeleton } from '../../src/kinematics/types.ts';
import { PARAM, PARAM_STRIDE } from '../../src/muscles/muscle-set.ts';
import { METRIC, METRIC_STRIDE } from '../../src/muscles/shape-layout.ts';
import {
  allClips,
  appendTo,
  boneAngle,
  correlation,
  loadMotion,
  median,
  muscleRig,
  muscleSubject,
} from './muscle-subject.ts';

/** Every CHECK_EVERY-th frame of every clip is evaluated. */
const CHECK_EVERY = 15;
/** A clip counts for a joint when the joint's FK angle spans at least this, degrees. */
const MIN_RANGE_DEG = 30;

/** The joint angles of one side: elbow and knee flexion, and the shank-foot angle (smaller = dorsiflexed). */
function sideAngles(skeleton: Skeleton, pose: Pose, side: 'l' | 'r'): { elbow: number; knee: number; ankle: number } {
  const b = (name: string): number => skeleton.indexOf(`${side}${name}`);
  return {
    elbow: boneAngle(pose, b('humerus'), b('radius')),
    knee: boneAngle(pose, b('femur'), b('tibia')),
    // from the shank's upward direction to the foot: 90+ degrees standing, smaller when dorsiflexed
    ankle: boneAngle(pose, b('tibia'), b('foot'), true),
  };
}

const MUSCLES = ['BIClong', 'BICshort', 'BRA', 'TRIlat', 'TRImed', 'vaslat', 'vasmed', 'vasint', 'soleus', 'tibant'];
/** Per clip: its series of angles and strains, by key ('elbow_r', 'BIClong_r', ...). */
const clips: Array<Map<string, number[]>> = [];
let series = new Map<string, number[]>();
const record = (key: string, v: number): void => appendTo(series, key, v);
const volume = { worst: 0, where: '', frames: 0, finite: true };

describe('all muscles on every shared CMU clip', () => {
  for (const [dir, asf, amc] of allClips()) {
    it(`${amc}: belly volumes within 1 % on every ${CHECK_EVERY}th frame, all finite`, () => {
      const subject = muscleSubject(dir, asf);
      const motion = loadMotion(dir, asf, amc);
      const { system, skeleton } = subject;
      const { evaluator, frame, pose, world, index } = muscleRig(subject);
      const n = system.elements.length;
      expect(n).toBe(416);
      series = new Map();
      clips.push(series);
      for (let f = 0; f < motion.frameCount; f += CHECK_EVERY) {
        computePose(skeleton, motion, f, pose);
        evaluator.evaluate(subject.place(pose, world), frame, { measureVolume: true });
        for (let m = 0; m < n; m++) {
          const k = system.scale[m];
          const V = system.set.params[m * PARAM_STRIDE + PARAM.volume] * k * k * k;
          const err = Math.abs(frame.metrics[m * METRIC_STRIDE + METRIC.volume] / V - 1);
          if (!(err <= volume.worst)) {
            volume.worst = Number.isNaN(err) ? Infinity : err;
            volume.where = `${amc} frame ${f} ${system.elements[m].name}`;
          }
        }
        if (!frame.rings.every(Number.isFinite) || !frame.metrics.every(Number.isFinite)) volume.finite = false;
        volume.frames++;
        for (const side of ['l', 'r'] as const) {
          const a = sideAngles(skeleton, pose, side);
          record(`elbow_${side}`, a.elbow);
          record(`knee_${side}`, a.knee);
          record(`ankle_${side}`, a.ankle);
          for (const name of MUSCLES)
            record(`${name}_${side}`, frame.metrics[index.get(`${name}_${side}`)! * METRIC_STRIDE + METRIC.strain]);
        }
      }
      expect(volume.worst, volume.where).toBeLessThan(0.01);
      expect(volume.finite).toBe(true);
    });
  }
});

describe('physiology over the shared clips (strain against the FK joint angles, both sides)', () => {
  /** Median over the clips where the joint moves of the per-clip correlation of strain with its angle. */
  const r = (muscle: string, angle: string, side: string): number => {
    const rs: number[] = [];
    for (const c of clips) {
      const a = c.get(`${angle}_${side}`)!;
      if (Math.max(...a) - Math.min(...a) < MIN_RANGE_DEG) continue;
      rs.push(correlation(a, c.get(`${muscle}_${side}`)!));
    }
    expect(rs.length, `clips where ${angle}_${side} moves`).toBeGreaterThanOrEqual(5);
    return median(rs);
  };
  for (const side of ['r', 'l']) {
    it(`elbow flexion shortens BIClong, BICshort, BRA and lengthens TRIlat, TRImed (${side})`, () => {
      expect(volume.frames).toBeGreaterThan(1000);
      expect(r('BRA', 'elbow', side), 'BRA').toBeLessThanOrEqual(-0.85);
      // The biceps also crosses the shoulder, so its length follows the shoulder's flexion too (per
      // clip from -0.11, a cartwheel with the shoulder swinging 150 degrees, to -1.00). The girdle once
      // scaled with the CMU shoulder width (1.3 to 1.6 x for subjects 60 and 61), carrying the biceps
      // origins on the scapula along (medians -0.65 to -0.84); the scapula now keeps its size
      // (body-fit.ts, the chains). Measured: BIClong -0.878, BICshort -0.860 (right); BIClong -0.845,
      // BICshort -0.737 (left). Not a left-right fault: the chain plays a clip and its mirror image as
      // mirror images (muscles-sides.test.ts, the biceps within 0.01 mm), and with both shoulders held
      // both sides follow the elbow alike (BICshort -0.958 right, -0.966 left, asserted there at 0.9).
      // The left lags because these clips move the left shoulder more: e.g. 14_04 left elbow 36 deg
      // under 100 deg of shoulder elevation (right: 87 under 24), 05_02 left elevation 115 deg (r -0.11);
      // the partial correlation with the thorax-humerus angle held is -0.856 left, -0.900 right. So 0.7
      // is what is asserted for the two heads over the clips as they are.
      for (const m of ['BIClong', 'BICshort']) expect(r(m, 'elbow', side), m).toBeLessThanOrEqual(-0.7);
      for (const m of ['TRIlat', 'TRImed']) expect(r(m, 'elbow', side), m).toBeGreaterThanOrEqual(0.85);
    });
    it(`knee flexion lengthens the vasti (${side})`, () => {
      for (const m of ['vaslat', 'vasmed', 'vasint']) expect(r(m, 'knee', side), m).toBeGreaterThanOrEqual(0.85);
    });
    it(`ankle dorsiflexion lengthens soleus and shortens tibialis anterior (${side})`, () => {
      // `ankle` is the shank-foot angle: it falls as the ankle dorsiflexes.
      expect(r('soleus', 'ankle', side)).toBeLessThanOrEqual(-0.85);
      expect(r('tibant', 'ankle', side)).toBeGreaterThanOrEqual(0.85);
    });
  }
});
