// The muscle bulge (src/skin/bulge.ts): the skin over a muscle follows its belly. Measured on a real
// CMU frame pair: salsa 60_01, the right elbow at about 23 degrees (frame 1656) and 124 degrees (frame
// 1686, a quarter second later), with the muscles the app draws (on their bones): the anterior upper
// arm grows by about what the biceps' outer surface rises, its girth grows though the triceps thins
// behind, and the plain skinning alone changes neither.

import { readFileSync } from 'node:fs';

import { describe, expect, it } from 'vitest';

import { closedMeshVolume } from '../../src/anatomy/closed-mesh.ts';
import { computePose, createPose, type Pose, restPose } from '../../src/kinematics/index.ts';
import { METRIC, METRIC_STRIDE } from '../../src/muscles/shape-layout.ts';
import {
  bellyThickness,
  bindSkinBulge,
  BULGE_INFLUENCES,
  createSkinMuscles,
  createSkinPose,
  decodeSkinAsset,
  fitSkin,
  InsideTest,
  keepFrame,
  setBulge,
  skinBulgeAtRest,
  type SkinFit,
  updateSkinPose,
  vertexAreas,
  vertexPush,
} from '../../src/skin/index.ts';
import { allClips, bodyModel, boneAsset, loadMotion, muscleSubject } from './muscle-subject.ts';
import { sectionAround } from './skin-measure.ts';

const asset = decodeSkinAsset(readFileSync('public/anatomy/sinew-skin.bin'));
const { skeleton } = muscleSubject('60', '60.asf');
const motion = loadMotion('60', '60.asf', '60_01.amc');
const fitted = fitSkin(skeleton, asset);
if (!fitted.supported) throw new Error(fitted.reason);
const fit: SkinFit = fitted;
const muscles = createSkinMuscles(skeleton, bodyModel(), boneAsset())!;
const rest = restPose(skeleton, createPose(skeleton));
const restFrame = keepFrame(muscles.evaluate(rest));
const bulge = skinBulgeAtRest(fit, restFrame, muscles.system.elements.length);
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
function measure(f: number, chain = muscles, bound = bulge) {
  const pose = computePose(skeleton, motion, f, createPose(skeleton));
  const skin = createSkinPose(fit);
  const { rings, metrics } = chain.evaluate(pose);
  setBulge(bound, metrics);
  updateSkinPose(fit, pose, skin, bound);
  const bulged = sectionAround(pose, humerus, AT, skin.positions, fit.triangles);
  const bulgedVolume = closedMeshVolume(skin.positions, fit.triangles);
  updateSkinPose(fit, pose, skin);
  const plain = sectionAround(pose, humerus, AT, skin.positions, fit.triangles);
  return {
    flexion: elbowFlexion(pose),
    /** The biceps' two heads' peak belly thickness b (the muscle layer's own rings), mean of both. */
    biceps: bicepsMean((m) => bellyThickness(rings, m)),
    /** And their outer height (METRIC.outer: b and the centre's shift off the humerus), what the skin follows. */
    bicepsOuter: bicepsMean((m) => metrics[m * METRIC_STRIDE + METRIC.outer]),
    bulged,
    plain,
    bulgedVolume,
    plainVolume: closedMeshVolume(skin.positions, fit.triangles),
  };
}

function bicepsMean(of: (m: number) => number): number {
  return (of(muscleIndex('BIClong_r')) + of(muscleIndex('BICshort_r'))) / 2;
}

function muscleIndex(name: string): number {
  const m = muscles.system.elements.findIndex((e) => e.name === name);
  if (m < 0) throw new Error(`no muscle ${name}`);
  return m;
}

const mm = (x: number) => (x * 1000).toFixed(1);

/** Every shared subject fitted, with its muscles, its bulge bound at rest and 6 evenly spaced frames of each clip. */
function sharedSubjects() {
  const byDir = new Map<string, Array<[string, string]>>();
  for (const [dir, asf, amc] of allClips()) byDir.set(dir, [...(byDir.get(dir) ?? []), [asf, amc]]);
  return [...byDir].map(([dir, clips]) => {
    const { skeleton } = muscleSubject(dir, clips[0][0]);
    const f = fitSkin(skeleton, asset);
    if (!f.supported) throw new Error(f.reason);
    const chain = createSkinMuscles(skeleton, bodyModel(), boneAsset())!;
    const rest = restPose(skeleton, createPose(skeleton));
    const frame = keepFrame(chain.evaluate(rest));
    const poses = clips.flatMap(([asf, amc]) => {
      const clip = loadMotion(dir, asf, amc);
      return Array.from({ length: 6 }, (_, k) =>
        computePose(skeleton, clip, Math.round((k * (clip.frameCount - 1)) / 5), createPose(skeleton)),
      );
    });
    return { fit: f, muscles: chain, rest, poses, bulge: skinBulgeAtRest(f, frame, chain.system.elements.length) };
  });
}

describe('skin muscle bulge', () => {
  it('grows the anterior upper arm with elbow flexion (60_01, frames 1656 and 1686)', () => {
    const small = measure(1656);
    const large = measure(1686);
    const lift = large.bulged.anterior - small.bulged.anterior - (large.plain.anterior - small.plain.anterior);
    const swell = large.biceps - small.biceps;
    const rise = large.bicepsOuter - small.bicepsOuter;
    console.log(
      `right upper arm at ${AT} of the humerus, elbow ${small.flexion.toFixed(0)} -> ${large.flexion.toFixed(0)} deg: ` +
        `biceps belly thickness ${mm(small.biceps)} -> ${mm(large.biceps)} mm, outer height ` +
        `${mm(small.bicepsOuter)} -> ${mm(large.bicepsOuter)} mm; ` +
        `anterior radius ${mm(small.plain.anterior)} -> ${mm(large.plain.anterior)} mm without the bulge, ` +
        `${mm(small.bulged.anterior)} -> ${mm(large.bulged.anterior)} mm with it (lift ${mm(lift)} mm); girth ` +
        `${mm(small.plain.girth)} -> ${mm(large.plain.girth)} mm without, ${mm(small.bulged.girth)} -> ` +
        `${mm(large.bulged.girth)} mm with`,
    );
    expect(small.flexion).toBeLessThan(30);
    expect(large.flexion).toBeGreaterThan(115);
    // The biceps shortens and swells off the humerus (measured: 14.2 -> 14.9 mm, both heads' mean
    // peak thickness b; 13.7 -> 13.6 while bellies on a bone were flattened at their own size, 14.2 ->
    // 16.1 round: src/muscles/bone-contact.ts), and its outer surface rises more, mostly by the
    // centre moving out (measured: outer height 16.2 -> 18.1 mm).
    expect(swell).toBeGreaterThan(0.0005);
    expect(rise).toBeGreaterThan(2 * swell);
    // The skin over it rises with that outer surface, the bulge alone (measured: 1.8 mm; 0.7 mm while
    // the push was the change of b alone, which missed the centre's shift).
    expect(lift).toBeGreaterThan(0.6 * rise);
    expect(lift).toBeLessThan(1.5 * rise);
    // And the girth grows with the bulge (measured +2.5 mm; +0.1 mm while the push was the change of
    // b alone, +5.6 mm on round bellies): the biceps and brachialis swell in front more than the
    // triceps thins behind. The plain skinning keeps the girth (measured 0.0 mm: src/skin/fit.ts
    // WEIGHT_FLOOR).
    expect(large.bulged.girth - small.bulged.girth).toBeGreaterThan(0.0015);
    expect(Math.abs(large.plain.girth - small.plain.girth)).toBeLessThan(0.0005);
    expect(Math.abs(large.plain.anterior - small.plain.anterior)).toBeLessThan(0.0005);
  });

  it("never pushes a vertex further than its own muscles' surfaces move", () => {
    for (const f of [0, 1656, 1686]) {
      measure(f);
      let most = 0,
        over = 0;
      for (let v = 0; v < fit.vertexCount; v++) {
        const push = Math.abs(vertexPush(bulge, v));
        most = Math.max(most, push);
        let own = 0;
        for (let k = 0; k < BULGE_INFLUENCES; k++) {
          const i = BULGE_INFLUENCES * v + k;
          if (bulge.weights[i] > 0) own = Math.max(own, Math.abs(bulge.values[bulge.slots[i]]));
        }
        over = Math.max(over, push - own);
      }
      expect(most, `frame ${f}`).toBeGreaterThan(0.002);
      expect(over, `frame ${f}`).toBeLessThanOrEqual(1e-9);
    }
  });

  it('keeps the lifted skin within 3 % of its rest volume on every checked frame of every shared clip', () => {
    // The muscles keep their own volumes (src/muscles/shape.ts), but the skin over a belly keeps its
    // fat's thickness and follows the belly's surface where it lies now: a belly that lengthens thins
    // under its skin, and the tendon it grows into lifts none. So the bulge changes the body's volume
    // a little (measured: up to 1.4 % on these frames, mostly less, thinning: thighs and hips flexed, elbows bent).
    let worst = 0,
      worstBulge = 0,
      frames = 0;
    for (const s of sharedSubjects()) {
      const skin = createSkinPose(s.fit);
      const restVolume = closedMeshVolume(updateSkinPose(s.fit, s.rest, skin).positions, s.fit.triangles);
      for (const pose of s.poses) {
        setBulge(s.bulge, s.muscles.evaluate(pose).metrics);
        const bulged = closedMeshVolume(updateSkinPose(s.fit, pose, skin, s.bulge).positions, s.fit.triangles);
        const plain = closedMeshVolume(updateSkinPose(s.fit, pose, skin).positions, s.fit.triangles);
        worst = Math.max(worst, Math.abs(bulged / restVolume - 1));
        worstBulge = Math.max(worstBulge, Math.abs(bulged / plain - 1));
        frames++;
      }
    }
    console.log(
      `lifted skin over ${frames} frames: largest volume change from rest ${(worst * 100).toFixed(2)} %, ` +
        `the bulge's own ${(worstBulge * 100).toFixed(2)} %`,
    );
    expect(frames).toBeGreaterThan(100);
    expect(worstBulge).toBeGreaterThan(0);
    expect(worstBulge).toBeLessThan(0.02);
    expect(worst).toBeLessThan(0.03);
  });

  it('keeps the FK joint centres inside the lifted skin (60_01, five frames)', () => {
    const joints = ['lfemur', 'rfemur', 'ltibia', 'rtibia', 'lclavicle', 'rclavicle', 'lhumerus', 'rhumerus'];
    const outside: string[] = [];
    const skin = createSkinPose(fit);
    for (const f of [0, 780, 1656, 1686, motion.frameCount - 1]) {
      const pose = computePose(skeleton, motion, f, createPose(skeleton));
      setBulge(bulge, muscles.evaluate(pose).metrics);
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
    const again = skinBulgeAtRest(fit, restFrame, muscles.system.elements.length);
    expect(again.slots).toEqual(bulge.slots);
    expect(again.weights).toEqual(bulge.weights);
    // The skin area following each muscle: the superficial ones get tens to hundreds of cm^2, deep
    // ones under them (vastus intermedius under the quadriceps, subscapularis under the scapula) a few.
    const vertexArea = vertexAreas(fit.bind, fit.triangles);
    const area = (name: string) => {
      const s = Array.from(bulge.muscles).indexOf(muscles.system.elements.findIndex((e) => e.name === name));
      let sum = 0;
      for (let i = 0; i < bulge.slots.length; i++)
        if (bulge.slots[i] === s) sum += bulge.weights[i] * vertexArea[Math.floor(i / BULGE_INFLUENCES)];
      return s < 0 ? 0 : sum;
    };
    // (Measured: biceps long head 63 cm^2, the deltoid's three parts 215 (they lie edge to edge as one
    // sheet: the middle one alone 21, 17 when the parts were separate tubes), triceps long head 147,
    // gastrocnemius 264, vastus lateralis 91; vastus intermedius 12, subscapularis 1. The vastus
    // intermedius had 2.5 while the bellies on their bones were flattened at their own size: at rest,
    // near its shortest, it now has the thickness of its longest length's shape grown with it,
    // bone-contact.ts, and its rest surface, which binds the skin, lies nearer the skin.)
    for (const name of ['BIClong_r', 'TRIlong_r', 'vaslat_l', 'gasmed_r'])
      expect(area(name), name).toBeGreaterThan(15e-4);
    expect(area('DELT1_r') + area('DELT2_r') + area('DELT3_r'), 'deltoid').toBeGreaterThan(15e-4);
    for (const name of ['vasint_r', 'SUBSC_r']) expect(area(name), name).toBeLessThan(15e-4);
    let sum = 0;
    for (let i = 0; i < bulge.weights.length; i += BULGE_INFLUENCES) {
      let w = 0;
      for (let k = 0; k < BULGE_INFLUENCES; k++) w += bulge.weights[i + k];
      expect(w).toBeLessThanOrEqual(1 + 1e-6);
      sum += w > 0 ? 1 : 0;
    }
    expect(sum / fit.vertexCount).toBeGreaterThan(0.25);
    // At rest the muscles are as bound: nothing moves.
    setBulge(bulge, restFrame.metrics);
    const a = updateSkinPose(fit, rest, createSkinPose(fit), bulge).positions;
    const b = updateSkinPose(fit, rest, createSkinPose(fit)).positions;
    let worst = 0;
    for (let i = 0; i < a.length; i++) worst = Math.max(worst, Math.abs(a[i] - b[i]));
    expect(worst).toBeLessThan(1e-6);
    // No muscle within reach: an empty binding.
    const far = new Float32Array(3 * fit.vertexCount).fill(100);
    expect(bindSkinBulge(fit, far, restFrame, muscles.system.elements.length).muscles).toHaveLength(0);
  });
});
