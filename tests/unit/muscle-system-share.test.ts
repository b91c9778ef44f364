// One muscle system per figure (src/render/muscle-layer-kind.ts muscleSystemFor): the muscle layer
// and the skin layers of a figure ask for it with the same body fit, rest pose and bones asset and
// get the same system, built once; another rest pose (another figure) or no bones is another one.
import { describe, expect, it } from 'vitest';

import { createPose, restPose } from '../../src/kinematics/index.ts';
import { muscleSystemFor } from '../../src/render/muscle-layer-kind.ts';
import { boneAsset, muscleSubject } from './muscle-subject.ts';

describe('muscleSystemFor', () => {
  it('builds one system per fit, rest pose and bones asset', async () => {
    const { skeleton, fit, system: reference } = muscleSubject('60', '60.asf');
    const rest = restPose(skeleton, createPose(skeleton, 'meters'));
    const bones = boneAsset();
    const first = muscleSystemFor(fit, rest, bones);
    expect(muscleSystemFor(fit, rest, bones)).toBe(first); // asked again while building: the same build
    const system = await first;
    expect(await muscleSystemFor(fit, rest, bones)).toBe(system);
    // It is the app's system: the bellies lie on the bones, the subject's size (the test chain's numbers).
    expect(system.bones).toBeDefined();
    expect(Array.from(system.restLengths)).toEqual(Array.from(reference.restLengths));

    const otherFigure = restPose(skeleton, createPose(skeleton, 'meters'));
    const other = await muscleSystemFor(fit, otherFigure, bones);
    expect(other).not.toBe(system);
    expect(Array.from(other.restLengths)).toEqual(Array.from(system.restLengths));
    const round = await muscleSystemFor(fit, rest, null);
    expect(round).not.toBe(system);
    expect(round.bones).toBeUndefined();
    expect(await muscleSystemFor(fit, rest)).toBe(round);
  });
});
