// The muscle bulge (src/skin/bulge.ts): the skin over a muscle follows its belly. Measured on a real
// CMU frame pair: salsa 60_01, the right elbow at about 23 degrees (frame 1656) and 124 degrees (frame
// 1686, a quarter second later): the anterior upper arm grows, the plain skinning alone does not.

import { readFileSync } from 'node:fs';

import { describe, expect, it } from 'vitest';

import { closedMeshVolume } from '../../src/anatomy/closed-mesh.ts';
import { computePose, createPose, type Pose, restPose } from '../../src/kinematics/index.ts';
import {
  bindSkinBulge,
  BULGE_INFLUENCES,
  BULGE_LIMIT,
  createSkinMuscles,
  createSkinPose,
  decodeSkinAsset,
  fitSkin,
  InsideTest,
  setBulge,
  skinBulgeAtRest,
  type SkinFit,
  updateSkinPose,
  vertexPush,
} from '../../src/skin/index.ts';
import { bodyModel, loadMotion, muscleSubject } from './muscle-subject.ts';
import { sectionAround } from './skin-measure.ts';

const asset = decodeSkinAsset(readFileSync('public/anatomy/sinew-skin.bin'));
const { skeleton } = muscleSubject('60', '60.asf');
const motion = loadMotion('60', '60.asf', '60_01.amc');
const fitted = fitSkin(skeleton, asset);
if (!fitted.supported) throw new Error(fitted.reason);
const fit: SkinFit = fitted;
const muscles = createSkinMuscles(skeleton, bodyModel())!;
const rest = restPose(skeleton, createPose(skeleton));
const restRings = Float32Array.from(muscles.evaluate(rest).rings);
const bulge = skinBulgeAtRest(fit, restRings, muscles.system.elements.length);
const humerus = skeleton.indexOf('rhumerus');
const radius = skeleton.indexOf('rradius');
/** Where along the humerus the biceps belly is thickest (shoulder 0, elbow 1). */
const AT = 0.45;

function elbowFlexion(pose: Pose): number {
  const d = (b: number) => [0, 1, 2].map((i) => pose.ends[3 * b + i] - pose.starts[3 * b + i]);
  const u = d(humerus),
    v = d(radius);
  const c = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / Math.hypot(...u) / Math.hypot(...v);
  return (Math.acos(Math.min(1, Math.max(-1, c))) * 180) / Math.PI;
}

/** The right upper arm's cross-section at frame f, with and without the bulge (mm), and the volumes. */
function measure(f: number) {
  const pose = computePose(skeleton, motion, f, createPose(skeleton));
  const skin = createSkinPose(fit);
  setBulge(bulge, muscles.evaluate(pose).rings);
  updateSkinPose(fit, pose, skin, bulge);
  const bulged = sectionAround(pose, humerus, AT, skin.positions, fit.triangles);
  const bulgedVolume = closedMeshVolume(skin.positions, fit.triangles);
  updateSkinPose(fit, pose, skin);
  const plain = sectionAround(pose, humerus, AT, skin.positions, fit.triangles);
  return {
    flexion: elbowFlexion(pose),
    bulged,
    plain,
    bulgedVolume,
    plainVolume: closedMeshVolume(skin.positions, fit.triangles),
  };
}

const mm = (x: number) => (x * 1000).toFixed(1);

describe('skin muscle bulge', () => {
  it('grows the anterior upper arm with elbow flexion (60_01, frames 1656 and 1686)', () => {
    const small = measure(1656);
    const large = measure(1686);
    console.log(
      `right upper arm at ${AT} of the humerus, elbow ${small.flexion.toFixed(0)} -> ${large.flexion.toFixed(0)} deg: ` +
        `anterior radius ${mm(small.plain.anterior)} -> ${mm(large.plain.anterior)} mm without the bulge, ` +
        `${mm(small.bulged.anterior)} -> ${mm(large.bulged.anterior)} mm with it; girth ${mm(small.plain.girth)} -> ` +
        `${mm(large.plain.girth)} mm without, ${mm(small.bulged.girth)} -> ${mm(large.bulged.girth)} mm with`,
    );
    expect(small.flexion).toBeLessThan(30);
    expect(large.flexion).toBeGreaterThan(115);
    // Measured: +0.4 mm anterior, -1.1 mm girth with the bulge; +0.1 mm and -1.5 mm without. (The
    // bellies span their aponeuroses, src/muscles/muscle-set.ts: the biceps' long head is 31 cm of
    // belly, so the same shortening is a smaller share of it and it swells less than a short one.)
    const grew = (s: typeof small) => s.bulged.anterior - s.plain.anterior;
    expect(grew(large) - grew(small)).toBeGreaterThan(0.0002);
    expect(large.bulged.girth - small.bulged.girth - (large.plain.girth - small.plain.girth)).toBeGreaterThan(0.0002);
    expect(Math.abs(large.plain.anterior - small.plain.anterior)).toBeLessThan(0.001);
    expect(large.plain.girth - small.plain.girth).toBeLessThan(0.002);
  });

  it('moves volume about without adding any, and never pushes a vertex further than its limit', () => {
    for (const f of [0, 1656, 1686]) {
      const m = measure(f);
      expect(Math.abs(m.bulgedVolume / m.plainVolume - 1), `frame ${f}`).toBeLessThan(0.002);
      let most = 0;
      for (let v = 0; v < fit.vertexCount; v++) most = Math.max(most, Math.abs(vertexPush(bulge, v)));
      expect(most, `frame ${f}`).toBeGreaterThan(0.002);
      // The limit, plus the share every push gives back so that the volume stays (about a millimetre).
      expect(most, `frame ${f}`).toBeLessThan(BULGE_LIMIT + 0.003);
    }
  });

  it('keeps the FK joint centres inside the lifted skin (60_01, five frames)', () => {
    const joints = ['lfemur', 'rfemur', 'ltibia', 'rtibia', 'lclavicle', 'rclavicle', 'lhumerus', 'rhumerus'];
    const outside: string[] = [];
    const skin = createSkinPose(fit);
    for (const f of [0, 780, 1656, 1686, motion.frameCount - 1]) {
      const pose = computePose(skeleton, motion, f, createPose(skeleton));
      setBulge(bulge, muscles.evaluate(pose).rings);
      updateSkinPose(fit, pose, skin, bulge);
      const inside = new InsideTest(skin.positions, fit.triangles);
      for (const name of [...joints, 'lwrist', 'rwrist', 'thorax']) {
        const b = skeleton.indexOf(name);
        if (!inside.contains(pose.ends[3 * b], pose.ends[3 * b + 1], pose.ends[3 * b + 2]))
          outside.push(`${f} ${name}`);
      }
    }
    expect(outside).toEqual([]);
  });

  it('binds deterministically, to the superficial muscles, and rests where the plain skin rests', () => {
    const again = skinBulgeAtRest(fit, restRings, muscles.system.elements.length);
    expect(again.slots).toEqual(bulge.slots);
    expect(again.weights).toEqual(bulge.weights);
    // The skin area following each muscle: the superficial ones get tens to hundreds of cm^2, deep
    // ones under them (vastus intermedius under the quadriceps, subscapularis under the scapula) a few.
    const area = (name: string) => {
      const s = Array.from(bulge.muscles).indexOf(muscles.system.elements.findIndex((e) => e.name === name));
      return s < 0 ? 0 : bulge.area[s];
    };
    // (Measured: biceps long head 27 cm^2, deltoid middle 17, triceps long head 107, gastrocnemius 124,
    // vastus lateralis 209.)
    for (const name of ['BIClong_r', 'TRIlong_r', 'DELT2_r', 'vaslat_l', 'gasmed_r'])
      expect(area(name), name).toBeGreaterThan(15e-4);
    for (const name of ['vasint_r', 'SUBSC_r']) expect(area(name), name).toBeLessThan(5e-4);
    let sum = 0;
    for (let i = 0; i < bulge.weights.length; i += BULGE_INFLUENCES) {
      let w = 0;
      for (let k = 0; k < BULGE_INFLUENCES; k++) w += bulge.weights[i + k];
      expect(w).toBeLessThanOrEqual(1 + 1e-6);
      sum += w > 0 ? 1 : 0;
    }
    expect(sum / fit.vertexCount).toBeGreaterThan(0.25);
    // At rest the muscles are as bound: nothing moves.
    setBulge(bulge, restRings);
    const a = updateSkinPose(fit, rest, createSkinPose(fit), bulge).positions;
    const b = updateSkinPose(fit, rest, createSkinPose(fit)).positions;
    let worst = 0;
    for (let i = 0; i < a.length; i++) worst = Math.max(worst, Math.abs(a[i] - b[i]));
    expect(worst).toBeLessThan(1e-6);
    // No muscle within reach: an empty binding.
    const far = new Float32Array(3 * fit.vertexCount).fill(100);
    expect(bindSkinBulge(fit, far, restRings, muscles.system.elements.length).muscles).toHaveLength(0);
  });
});
