// The skin layers' binding (src/render/skin-layer.ts): both skin layers of a figure share one skin
// fit per body shape (skinFitFor); binding it (skinBindingFor, here on this thread: Node has no
// Worker) must leave that shared fit as it is, bind again for another muscle source, and give each
// layer its own per-frame pushes (boundFit), so no layer writes what another one reads.

import { readFileSync } from 'node:fs';

import { describe, expect, it } from 'vitest';

import { computePose, createPose, restPose } from '../../src/kinematics/index.ts';
import { boundFit, skinBindingFor, skinFitFor, type SkinMuscleSource } from '../../src/render/skin-layer.ts';
import {
  createSkinMuscles,
  decodeSkinAsset,
  keepFrame,
  NEUTRAL_SHAPE,
  setBulge,
  setSkinVolume,
} from '../../src/skin/index.ts';
import { bodyModel, boneAsset, loadMotion, muscleSubject } from './muscle-subject.ts';

const asset = decodeSkinAsset(readFileSync('public/anatomy/sinew-skin.bin'));
const { skeleton, place } = muscleSubject('60', '60.asf');
const rest = restPose(skeleton, createPose(skeleton));

describe('skin layer binding', () => {
  it('leaves the shared fit unbound, binds per muscle source and gives each layer its own pushes', async () => {
    const fit = skinFitFor(skeleton, asset, NEUTRAL_SHAPE);
    if (!fit.supported) throw new Error(fit.reason);
    const unbound = fit.volume;
    const alone = await skinBindingFor(fit, null);
    // The shared fit is the same object with the same (empty) correction: nothing wrote into it.
    expect(skinFitFor(skeleton, asset, NEUTRAL_SHAPE)).toBe(fit);
    expect(fit.volume).toBe(unbound);
    expect(fit.volume.joints).toHaveLength(0);
    expect(alone.volume.joints.length).toBeGreaterThan(15);
    expect(alone.bulge).toBeNull();
    expect(await skinBindingFor(fit, null)).toBe(alone);

    // Another muscle source is another binding, with a bulge.
    const chain = createSkinMuscles(skeleton, bodyModel(), boneAsset())!;
    const source: SkinMuscleSource = {
      system: chain.system,
      place: (pose, out) => void place(pose, out),
      rest: keepFrame(chain.evaluate(rest)),
    };
    const withMuscles = await skinBindingFor(fit, source);
    expect(withMuscles.bulge?.muscles.length).toBeGreaterThan(200);

    // Two layers on one binding: the same bound arrays, their own pushes.
    const a = boundFit(fit, withMuscles);
    const b = boundFit(fit, withMuscles);
    expect(a.fit.volume.slots).toBe(withMuscles.volume.slots);
    expect(a.bulge!.weights).toBe(withMuscles.bulge!.weights);
    const pose = createPose(skeleton);
    const motion = loadMotion('60', '60.asf', '60_01.amc');
    computePose(skeleton, motion, 1686, pose);
    setSkinVolume(a.fit.volume, pose);
    setBulge(a.bulge!, chain.evaluate(pose).metrics);
    expect(Math.max(...a.fit.volume.values.map(Math.abs))).toBeGreaterThan(0);
    expect(Math.max(...a.bulge!.values.map(Math.abs))).toBeGreaterThan(0);
    expect(Math.max(...b.fit.volume.values.map(Math.abs))).toBe(0);
    expect(Math.max(...b.bulge!.values.map(Math.abs))).toBe(0);
    expect(Math.max(...withMuscles.volume.values.map(Math.abs))).toBe(0);
  });
});
