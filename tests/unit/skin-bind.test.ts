// Binding a fitted skin in the skin-binding worker (src/workers/skin-bind-protocol.ts): what crosses
// to the worker survives a structured clone (no functions), and the worker's volume correction and
// bulge are exactly what the main thread would have bound.

import { readFileSync } from 'node:fs';

import { describe, expect, it } from 'vitest';

import { createPose, restPose } from '../../src/kinematics/index.ts';
import {
  bindSkin,
  createSkinMuscles,
  decodeSkinAsset,
  fitSkin,
  keepFrame,
  setSkinVolume,
  type SkinBinding,
  skinBindInput,
  skinBulgeAtRest,
  type SkinFit,
} from '../../src/skin/index.ts';
import { createSkinBindHandler, type SkinBindAnswer } from '../../src/workers/skin-bind-protocol.ts';
import { bodyModel, boneAsset, muscleSubject } from './muscle-subject.ts';

const asset = decodeSkinAsset(readFileSync('public/anatomy/sinew-skin.bin'));
const { skeleton } = muscleSubject('60', '60.asf');

function fitted(bindVolume: boolean): SkinFit {
  const fit = fitSkin(skeleton, asset, 'meters', undefined, bindVolume);
  if (!fit.supported) throw new Error(fit.reason);
  return fit;
}

describe('skin binding in a worker', () => {
  it('binds from a structured clone exactly as on the main thread', () => {
    const unbound = fitted(false);
    expect(unbound.volume.joints).toHaveLength(0);
    const muscles = createSkinMuscles(skeleton, bodyModel(), boneAsset())!;
    const rest = restPose(skeleton, createPose(skeleton));
    const restFrame = keepFrame(muscles.evaluate(rest));
    const count = muscles.system.elements.length;
    const replies: SkinBindAnswer[] = [];
    const handle = createSkinBindHandler((m) => replies.push(structuredClone(m)));
    handle({ type: 'bind', id: 7, input: structuredClone(skinBindInput(unbound, restFrame, count)) });
    expect(replies).toHaveLength(1);
    expect(replies[0]).toMatchObject({ type: 'bound', id: 7 });
    const { volume, bulge } = (replies[0] as { binding: SkinBinding }).binding;
    const direct = fitted(true).volume;
    expect(volume.joints.length).toBeGreaterThan(15); // hips, knees, spine, neck, shoulders, elbows, ...
    expect(Array.from(volume.joints)).toEqual(Array.from(direct.joints));
    expect(Array.from(volume.coefficients)).toEqual(Array.from(direct.coefficients));
    expect(Array.from(volume.weights)).toEqual(Array.from(direct.weights));
    const mainBulge = skinBulgeAtRest(unbound, restFrame, count);
    expect(Array.from(bulge!.weights)).toEqual(Array.from(mainBulge.weights));
    expect(Array.from(bulge!.muscles)).toEqual(Array.from(mainBulge.muscles));
    // Without muscles: the volume correction alone; and it is zero at the rest pose.
    const alone = bindSkin(skinBindInput(unbound, null, 0));
    expect(alone.bulge).toBeNull();
    setSkinVolume(alone.volume, rest);
    expect(Math.max(...alone.volume.values.map(Math.abs))).toBe(0);
  });
});
