// The per-frame paths that run in Node, each as one step(k) over the salsa clip 60_01 fitted to
// subject 60 (metres; FK, body pose and muscles with its partner 61_01 too), for the garbage measurements (bench/garbage.ts records, tests/unit/alloc.test.ts
// bounds). Each step is what the app, its workers or the CLI run once per figure and frame, into
// buffers made here once; inputs that other stages produce (poses, body matrices, muscle rings) are
// computed up front, so a step measures its own path alone.
import { readFileSync } from 'node:fs';
import { basename, join } from 'node:path';

import { decodeAnatomyAsset } from '../src/anatomy/asset.ts';
import { fitBodies } from '../src/anatomy/body-fit.ts';
import type { BodyModel } from '../src/anatomy/body-model.ts';
import { loadBodyModel } from '../src/anatomy/body-model-io.ts';
import { createBodyPose, updateBodyPose } from '../src/anatomy/body-pose.ts';
import type { BonesHeader } from '../src/anatomy/types.ts';
import { parseAmc, parseAsf } from '../src/formats/index.ts';
import { buildSkeleton, computePose, computePoseAtTime, createPose, restPose } from '../src/kinematics/index.ts';
import { boneFieldOf } from '../src/muscles/bone-field.ts';
import { createMuscleEvaluator, createMuscleFrame, createMuscleLengthEvaluator } from '../src/muscles/evaluate.ts';
import { createMuscleSystem } from '../src/muscles/muscle-system.ts';
import { createTendonPathEvaluator, createTendonPathFrame } from '../src/muscles/tendon-paths.ts';
import {
  createSkinPose,
  decodeSkinAsset,
  fitSkin,
  poseDualQuats,
  setBulge,
  setSkinVolume,
  skinBulgeAtRest,
  updateSkinPose,
} from '../src/skin/index.ts';

export interface FramePath {
  /** As bench/ names the path's timing record, without ' (node)' (its garbage record adds ' garbage'). */
  name: string;
  /** One frame; k counts frames from 0 and may exceed the clip (steps wrap). */
  step: (k: number) => void;
  /** Frames a measurement takes (about 0.2-0.5 s of work here): cheap paths more. */
  frames: number;
}

const ROOT = join(import.meta.dirname, '..');
const CMU = join(ROOT, 'tests', 'fixtures', 'cmu');
const CLIPS = join(ROOT, 'public', 'clips');
/** Body matrices of this many frames spread over the clip feed the muscle paths. */
const MUSCLE_FRAMES = 300;
/** Muscle rings of this many frames feed the skin's bulge. */
const BULGE_FRAMES = 8;

/** One performer: its clip, poses at every frame and body matrices of MUSCLE_FRAMES, muscle system. */
function figure(asfFile: string, amcFile: string, bodyModel: BodyModel) {
  const asf = parseAsf(readFileSync(asfFile, 'utf8'), basename(asfFile));
  const motion = parseAmc(readFileSync(amcFile, 'utf8'), asf, basename(amcFile));
  const skeleton = buildSkeleton(asf);
  const n = motion.frameCount;
  const poses = Array.from({ length: n }, (_, f) => computePose(skeleton, motion, f, createPose(skeleton)));
  const fitted = fitBodies(skeleton, bodyModel);
  if (!fitted.supported) throw new Error(fitted.reason);
  const bodyFit = fitted;
  const bodyPose = createBodyPose(bodyFit);
  const rest = restPose(skeleton, createPose(skeleton));
  // With the bones, as the app's muscle layer: the bellies lie on them (bone-contact.ts).
  const bones = decodeAnatomyAsset<BonesHeader>(readFileSync(join(ROOT, 'public', 'anatomy', 'myosuite-bones.bin')));
  const system = createMuscleSystem(
    bodyFit.model,
    updateBodyPose(bodyFit, rest, bodyPose).scales,
    boneFieldOf(bodyFit.model, bones),
  );
  const worlds = Array.from({ length: MUSCLE_FRAMES }, (_, i) =>
    Float32Array.from(updateBodyPose(bodyFit, poses[Math.floor((i * n) / MUSCLE_FRAMES)], bodyPose).matrices),
  );
  const muscles = createMuscleEvaluator(system);
  const lengthsOnly = createMuscleLengthEvaluator(system);
  return {
    skeleton,
    motion,
    n,
    poses,
    pose: createPose(skeleton),
    bodyFit,
    bodyPose,
    rest,
    system,
    worlds,
    muscles,
    muscleFrame: createMuscleFrame(system),
    lengthsOnly,
    lengths: new Float32Array(system.elements.length),
  };
}

/**
 * Builds every path's inputs and buffers (several seconds: fits of bodies, muscles and skin). FK, the
 * body pose and the muscles run for both figures of the salsa couple (60_01 + 61_01) each frame, as
 * the player and the muscle worker do: one figure alone hides garbage a second one brings out (FK's
 * binding lookup did; so did the shape evaluator once a second muscle system had run).
 */
export function createFramePaths(): FramePath[] {
  const modelFile = join(ROOT, 'public', 'anatomy', 'myofullbody.json');
  const bodyModel = loadBodyModel(readFileSync(modelFile, 'utf8'), modelFile);
  const a = figure(join(CMU, '60', '60.asf'), join(CMU, '60', '60_01.amc'), bodyModel);
  const b = figure(join(CLIPS, '61', '61.asf'), join(CLIPS, '61', '61_01.amc'), bodyModel);
  const { skeleton, poses, n, bodyFit, bodyPose, rest, system, worlds, muscles, muscleFrame } = a;
  const both = Math.min(a.n, b.n);
  // Times between frames, as a player at a display rate other than the capture's asks for them.
  const times = taggedNumbers(Array.from({ length: both }, (_, f) => (f + 0.37) / a.motion.frameRate));
  const tendons = createTendonPathEvaluator(system.model);
  const tendonFrame = createTendonPathFrame(tendons.layout);

  const skinFitted = fitSkin(
    skeleton,
    decodeSkinAsset(readFileSync(join(ROOT, 'public', 'anatomy', 'sinew-skin.bin'))),
  );
  if (!skinFitted.supported) throw new Error(skinFitted.reason);
  const skinFit = skinFitted;
  const skin = createSkinPose(skinFit);
  const dq = new Float32Array(skin.dq.length);
  const metricsAt = (i: number): Float32Array => muscles.evaluate(worlds[i], muscleFrame).metrics.slice();
  const bulge = skinBulgeAtRest(
    skinFit,
    muscles.evaluate(updateBodyPose(bodyFit, rest, bodyPose).matrices, muscleFrame),
    system.elements.length,
  );
  const metrics = Array.from({ length: BULGE_FRAMES }, (_, i) =>
    metricsAt(Math.floor((i * MUSCLE_FRAMES) / BULGE_FRAMES)),
  );

  return [
    {
      name: 'fk',
      frames: 10000,
      step: (k) => {
        computePose(a.skeleton, a.motion, k % both, a.pose);
        computePose(b.skeleton, b.motion, k % both, b.pose);
      },
    },
    {
      name: 'fk interpolated',
      frames: 10000,
      step: (k) => {
        computePoseAtTime(a.skeleton, a.motion, times[k % both], a.pose);
        computePoseAtTime(b.skeleton, b.motion, times[k % both], b.pose);
      },
    },
    {
      name: 'body pose',
      frames: 3000,
      step: (k) => {
        updateBodyPose(a.bodyFit, a.poses[k % both], a.bodyPose);
        updateBodyPose(b.bodyFit, b.poses[k % both], b.bodyPose);
      },
    },
    { name: 'tendon paths', frames: 1000, step: (k) => tendons.evaluate(worlds[k % MUSCLE_FRAMES], tendonFrame) },
    {
      name: 'muscles evaluate',
      frames: 200,
      step: (k) => {
        a.muscles.evaluate(a.worlds[k % MUSCLE_FRAMES], a.muscleFrame);
        b.muscles.evaluate(b.worlds[k % MUSCLE_FRAMES], b.muscleFrame);
      },
    },
    {
      name: 'muscles lengths',
      frames: 500,
      step: (k) => {
        a.lengthsOnly.evaluate(a.worlds[k % MUSCLE_FRAMES], a.lengths);
        b.lengthsOnly.evaluate(b.worlds[k % MUSCLE_FRAMES], b.lengths);
      },
    },
    {
      name: 'skin bone dual quaternions',
      frames: 20000,
      step: (k) => poseDualQuats(poses[k % n], skinFit.bindRotations, skinFit.bindOffsets, skeleton.boneCount, dq),
    },
    { name: 'skin joint pushes', frames: 20000, step: (k) => setSkinVolume(skinFit.volume, poses[k % n]) },
    { name: 'skin bulge values', frames: 2000, step: (k) => setBulge(bulge, metrics[k % BULGE_FRAMES]) },
    { name: 'skin deform CPU reference', frames: 200, step: (k) => updateSkinPose(skinFit, poses[k % n], skin) },
    {
      name: 'skin deform CPU with bulge',
      frames: 200,
      step: (k) => {
        setBulge(bulge, metrics[k % BULGE_FRAMES]);
        updateSkinPose(skinFit, poses[k % n], skin, bulge);
      },
    },
  ];
}

/**
 * The values in an array of tagged elements (each number a heap object already), so that a step
 * passing one to a call allocates nothing: from an array of unboxed doubles (a Float64Array, or an
 * array of numbers only) V8 boxes the double at a call it does not inline, 16 bytes the caller
 * allocates (in the app, the player's time once per figure and frame), not the path measured.
 */
function taggedNumbers(values: number[]): number[] {
  const tagged: unknown[] = [''];
  for (const v of values) tagged.push(v);
  tagged.shift(); // the elements stay tagged: V8 never turns an array's elements kind back
  return tagged as number[];
}
