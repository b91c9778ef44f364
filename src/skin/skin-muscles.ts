// The muscles under a skin (src/skin/bulge.ts): binding at rest, and for Node callers (the CLI, the
// tests) the figure's whole muscle chain, the same the app runs in the muscle worker: the MyoSuite
// body fit (src/anatomy/body-fit.ts), its body pose, the muscle system sized to the subject with its
// bellies on the bones (the bone field of src/muscles/bone-field.ts, as the app's muscle and skin
// layers build it: src/render/muscle-layer-kind.ts muscleSystemFor) and the per-frame muscle
// evaluation (src/muscles/evaluate.ts). Metres throughout.

import type { AnatomyAsset } from '../anatomy/asset.ts';
import { fitBodies } from '../anatomy/body-fit.ts';
import type { BodyModel } from '../anatomy/body-model.ts';
import { createBodyPose, updateBodyPose } from '../anatomy/body-pose.ts';
import type { BonesHeader } from '../anatomy/types.ts';
import { createPose, restPose } from '../kinematics/fk.ts';
import type { Pose, Skeleton } from '../kinematics/types.ts';
import { boneFieldOf } from '../muscles/bone-field.ts';
import { createMuscleEvaluator, createMuscleFrame, type MuscleFrame } from '../muscles/evaluate.ts';
import { createMuscleSystem, type MuscleSystem } from '../muscles/muscle-system.ts';
import { bindSkinBulge, type SkinBulge } from './bulge.ts';
import type { SkinFit } from './fit.ts';
import { createSkinPose, updateSkinPose } from './pose.ts';

/** Binds the fit's skin to the muscles at the skeleton's rest pose (`rest`: their frame then). */
export function skinBulgeAtRest(fit: SkinFit, rest: MuscleFrame, muscleCount: number): SkinBulge {
  const restSkin = updateSkinPose(
    fit,
    restPose(fit.skeleton, createPose(fit.skeleton, fit.units)),
    createSkinPose(fit),
  );
  return bindSkinBulge(fit, restSkin.positions, rest, muscleCount);
}

/** A copy of a muscle frame, kept past the next evaluation (a rest frame to bind to, frames to replay). */
export function keepFrame(frame: MuscleFrame): MuscleFrame {
  return { rings: frame.rings.slice(), metrics: frame.metrics.slice() };
}

export interface SkinMuscles {
  system: MuscleSystem;
  /** The muscles at a pose (metres) into the one frame it owns (overwritten by the next call). */
  evaluate(pose: Pose): MuscleFrame;
}

/**
 * The skeleton's muscles (null when the body model cannot be fitted to it: not CMU-style). `bones`:
 * the bone meshes the bellies lie on (public/anatomy/myosuite-bones.bin, what the app loads); null
 * draws them round, through the bones, as the app does when it cannot have them.
 */
export function createSkinMuscles(
  skeleton: Skeleton,
  model: BodyModel,
  bones: AnatomyAsset<BonesHeader> | null,
): SkinMuscles | null {
  const fit = fitBodies(skeleton, model, 'meters');
  if (!fit.supported) return null;
  const bodyPose = createBodyPose(fit);
  const rest = restPose(skeleton, createPose(skeleton, 'meters'));
  const field = bones ? boneFieldOf(fit.model, bones) : undefined;
  const system = createMuscleSystem(fit.model, updateBodyPose(fit, rest, bodyPose).scales, field);
  const evaluator = createMuscleEvaluator(system);
  const frame = createMuscleFrame(system);
  return {
    system,
    evaluate: (pose) => evaluator.evaluate(updateBodyPose(fit, pose, bodyPose).matrices, frame),
  };
}
