// The muscle system one figure runs on: the muscle set of the body model (muscle-set.ts), the model
// itself (its tendons' paths are computed from it every frame) and the subject's size per muscle.
// Built once per figure; plain data and typed arrays, so it goes to a worker by structured clone.
//
// Size: the figure's body pose scales every MyoSuite body to the subject (BodyPose.scales). A muscle
// takes the mean scale k of the bodies its path starts and ends on; its lengths scale by k and its
// volume by k^3 (shape.ts), so a taller subject's muscles are longer and proportionally thicker.
import type { BodyModel } from '../anatomy/body-model.ts';
import { type BoneContact, createBoneContact } from './bone-contact.ts';
import type { BoneField } from './bone-field.ts';
import { createMuscleSet, type MuscleInfo, type MuscleSet, PARAM, PARAM_STRIDE } from './muscle-set.ts';
import { originAreas } from './origin-areas.ts';

export interface MuscleSystem {
  /** The muscles in the model's actuator order (= set.muscles). */
  elements: MuscleInfo[];
  set: MuscleSet;
  model: BodyModel;
  /** Per muscle: the subject's size relative to the model. */
  scale: Float64Array;
  /** Per muscle: path length with the fibres at their optimal length, (L0 + LT) k, world units. */
  restLengths: Float64Array;
  /** Floats of one frame's input: the body pose's matrices (16 per body). */
  inputLength: number;
  /** Per muscle: its origin area (origin-areas.ts, ORIGIN_STRIDE floats; on the bones when they are given). */
  origins: Float64Array;
  /** The bones the single muscles' bellies lie on (absent: no bone field given, round bellies). */
  bones?: BoneContact;
}

/** Body index of the first and the last site of a tendon's path (-1 when it has none). */
function tendonEnds(model: BodyModel, tendon: number): [number, number] {
  const sites = model.tendons[tendon].objects.filter((o) => o.kind === 'site');
  if (sites.length === 0) return [-1, -1];
  const first = sites[0];
  const last = sites[sites.length - 1];
  return [model.siteBody[first.kind === 'site' ? first.site : 0], model.siteBody[last.kind === 'site' ? last.site : 0]];
}

/**
 * The system of a body model for a subject whose rest body pose has per-body `scales`
 * (BodyPose.scales); without them the muscles keep the model's size. With the model's bone field
 * (bone-field.ts) the single muscles' bellies lie on their bones.
 */
export function createMuscleSystem(model: BodyModel, scales?: ArrayLike<number>, bones?: BoneField): MuscleSystem {
  const set = createMuscleSet(model);
  const n = set.muscles.length;
  const scale = new Float64Array(n).fill(1);
  const restLengths = new Float64Array(n);
  set.muscles.forEach((m, i) => {
    if (scales) {
      const [a, b] = tendonEnds(model, m.tendon);
      if (a >= 0) scale[i] = (scales[a] + scales[b]) / 2;
    }
    restLengths[i] = set.params[i * PARAM_STRIDE + PARAM.restLength] * scale[i];
  });
  const system: MuscleSystem = {
    elements: set.muscles,
    set,
    model,
    scale,
    restLengths,
    inputLength: 16 * model.bodies.length,
    origins: originAreas(model, set, bones),
  };
  if (bones) system.bones = createBoneContact(model, set, bones);
  return system;
}
